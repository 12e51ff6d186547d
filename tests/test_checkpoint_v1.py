"""Checkpoints written before issue 9 still load and continue the run they came from.

tests/data/checkpoint_v1_<algo>.pt were written by the trainer with the learner as it was before issue 9
(format version 1), by tests/data/make_v1_checkpoints.py in the commit that added them (`git log --
tests/data/checkpoint_v1_redcrl.pt`): two episodes of tiny_quick with a 200-transition buffer. That script
recorded, in checkpoint_v1_expected.json, what that learner gave right after loading (actor and critic
outputs on four probe windows, padded ones included) and over the next 30 updates (losses, Q, |TD| of every
sampled transition, each update sampling the checkpoint's own replay with its own RNG and re-scoring it).
The current agent loads the same files (as evaluate.py does; resuming training from them is refused since
issue 14, for the scenario hash they lack) and its learner must give the same figures to 1e-5.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.agent.parts import build_replay
from agent_support import one_torch_thread

DATA = Path(__file__).parent / "data"
EXPECTED = json.loads((DATA / "checkpoint_v1_expected.json").read_text())
TOL = {"rtol": 1e-5, "atol": 1e-5}


@pytest.fixture(autouse=True)
def _one_thread():
    with one_torch_thread():
        yield


def probe_windows(window: int) -> tuple[torch.Tensor, ...]:
    """The probe windows the expectations were computed on (same generator, same order of draws)."""
    g = torch.Generator().manual_seed(123)
    obs = torch.randn(4, window, 11, generator=g)
    act = torch.rand(4, window, 1, generator=g) * 2 - 1
    mask = torch.ones(4, window, dtype=torch.bool)
    for row, real in enumerate([window, max(1, window - 1), 1, max(1, window // 2)]):
        mask[row, : window - real] = False
    obs[~mask], act[~mask] = 0.0, 0.0
    action = torch.rand(4, 1, generator=g) * 2 - 1
    return obs, act, mask, action


def check_outputs(learner, window: int, expected: dict) -> None:
    obs, act, mask, action = probe_windows(window)
    with torch.no_grad():
        np.testing.assert_allclose(learner.actor(obs, act, mask).flatten().numpy(), expected["actor"], **TOL)
        np.testing.assert_allclose(learner.actor_target(obs, act, mask).flatten().numpy(), expected["actor_target"],
                                   **TOL)
        for name in ("critics", "critics_target"):
            for critic, want in zip(getattr(learner, name), expected[name], strict=True):
                np.testing.assert_allclose(critic(obs, act, mask, action).numpy(), want, **TOL)


@pytest.mark.parametrize("algo", ["redcrl", "td3", "rtd3"])
def test_a_format_1_checkpoint_loads_and_continues_as_before(algo: str) -> None:
    file = DATA / f"checkpoint_v1_{algo}.pt"
    agent = Agent.from_checkpoint(file, torch.device("cpu"), obs_dim=11, act_dim=1)
    state = load_checkpoint(file, algo=algo)
    replay = build_replay(agent.config, 11, 1)
    replay.load_state_dict(state["replay"])
    rng = np.random.default_rng()
    rng.bit_generator.state = state["replay_rng"]
    learner, expected = agent.learner, EXPECTED[algo]
    check_outputs(learner, agent.config.window, expected["at_load"])
    for want in expected["updates"]:
        batch = replay.sample(agent.config.batch_size, rng)
        got = learner.update(batch)
        replay.update_priorities(batch.indices, got.td_abs)
        np.testing.assert_allclose(got.td_abs, want["td_abs"], **TOL)
        assert got.critic_loss == pytest.approx(want["critic_loss"], rel=1e-5, abs=1e-5)
        assert got.q_mean == pytest.approx(want["q_mean"], rel=1e-5, abs=1e-5)
        assert (got.actor_loss is None) == (want["actor_loss"] is None)
        if got.actor_loss is not None:
            assert got.actor_loss == pytest.approx(want["actor_loss"], rel=1e-5, abs=1e-5)
    check_outputs(learner, agent.config.window, expected["after_updates"])
    assert all(g["fused"] for g in learner.critic_optimizer.param_groups)  # this code's Adam, not the file's


def test_the_fixtures_are_format_1() -> None:
    for algo in ("redcrl", "td3", "rtd3"):
        version = load_checkpoint(DATA / f"checkpoint_v1_{algo}.pt", algo=algo)["version"]
        assert version == 1 == EXPECTED[algo]["version"]
