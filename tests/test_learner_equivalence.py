"""The faster update is the same method: the learner before issue 9 (tests/reference_learner.py) and the
package's learner, started from the same weights and fed the same seeded batches, give the same losses,
|TD|, Q and parameters to 1e-5 over 50 updates, for redcrl (BLPN, MFTE importance weights), td3 (MLP) and
rtd3 (one-way LSTM); many of the windows are padded (episodes of 3 to 12 steps against a 10-step window)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.parts import build_replay
from redcrl_jsbsim.agent.presets import make_config
from agent_support import one_torch_thread
from reference_learner import ReferenceTD3

CPU = torch.device("cpu")
UPDATES = 50
TOL = {"rtol": 1e-5, "atol": 1e-5}


@pytest.fixture(autouse=True)
def _one_thread():
    with one_torch_thread():
        yield


def seeded_batches(config, n: int) -> list:
    """n batches from the preset's own sampler over short synthetic episodes, priorities set along the way."""
    replay = build_replay(config, 11, 1)
    rng = np.random.default_rng(5)
    while len(replay) < 1500:
        steps = int(rng.integers(3, 13))
        obs = rng.standard_normal(11).astype(np.float32)
        for t in range(steps):
            nxt = rng.standard_normal(11).astype(np.float32)
            terminated = t == steps - 1 and rng.random() < 0.7
            replay.add(obs, rng.uniform(-1, 1, 1).astype(np.float32), float(rng.normal()), nxt, terminated,
                       t == steps - 1 and not terminated)
            obs = nxt
    batches = []
    for _ in range(n):
        batch = replay.sample(config.batch_size, rng)
        replay.update_priorities(batch.indices, rng.random(config.batch_size) * 2.0)
        batches.append(batch)
    return batches


def modules(learner) -> dict[str, torch.Tensor]:
    return {f"{name}.{k}": v for name in ("actor", "critics", "actor_target", "critics_target")
            for k, v in getattr(learner, name).state_dict().items()}


@pytest.mark.parametrize("algo", ["redcrl", "td3", "rtd3"])
def test_new_update_equals_the_reference_formulation(algo: str) -> None:
    config = make_config(algo, {"buffer_size": 3000})
    agent = Agent(config, 11, 1, CPU, seed=9)
    new = agent.learner
    ref = ReferenceTD3(new.actor, new.critics, config, seed=int(new.generator.initial_seed()))
    batches = seeded_batches(config, UPDATES + 1)
    if config.window > 1:
        assert (~batches[0].mask).any(axis=1).mean() > 0.2, "the batches must hold padded windows"
    assert modules(new).keys() == modules(ref).keys()
    for batch in batches[:UPDATES]:
        a, b = new.update(batch), ref.update(batch)
        np.testing.assert_allclose(a.td_abs, b.td_abs, **TOL)
        assert a.critic_loss == pytest.approx(b.critic_loss, rel=1e-5, abs=1e-5)
        assert a.q_mean == pytest.approx(b.q_mean, rel=1e-5, abs=1e-5)
        assert (a.actor_loss is None) == (b.actor_loss is None)
        if a.actor_loss is not None:
            assert a.actor_loss == pytest.approx(b.actor_loss, rel=1e-5, abs=1e-5)
    got, want = modules(new), modules(ref)
    for key in want:
        torch.testing.assert_close(got[key], want[key], **TOL, msg=key)
    start = modules(Agent(config, 11, 1, CPU, seed=9).learner)
    moved = [k for k in want if not torch.equal(want[k], start[k])]
    assert len(moved) == len(want), "every parameter must have been trained for the comparison to mean something"
    np.testing.assert_allclose(new.td_errors(batches[-1]), ref.td_errors(batches[-1]), **TOL)
