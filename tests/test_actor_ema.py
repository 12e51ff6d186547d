"""The Polyak-averaged (EMA) actor (``actor_ema_tau``, issue 19): the average it keeps, and that validation, export
and evaluation act with it while training acts with the online actor; off by default, with nothing of it kept."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.parts import build_replay
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.policy import export_policy, load_policy
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.training import Trainer, train
from agent_support import SMALL, TINY, one_torch_thread

CPU = torch.device("cpu")
OBS, ACT = 11, 1


def _agent(tau: float) -> tuple[Agent, list]:
    config = make_config("td3", {**SMALL, "actor_ema_tau": tau, "gamma": 0.99})
    agent = Agent(config, OBS, ACT, CPU, seed=0)
    replay = build_replay(config, OBS, ACT)
    rng = np.random.default_rng(0)
    obs = rng.standard_normal(OBS).astype(np.float32)
    for t in range(300):  # episodes of 30 synthetic steps
        end, next_obs = (t + 1) % 30 == 0, rng.standard_normal(OBS).astype(np.float32)
        replay.add(obs, rng.uniform(-1, 1, ACT).astype(np.float32), float(rng.normal()), next_obs, end, False)
        obs = rng.standard_normal(OBS).astype(np.float32) if end else next_obs
    return agent, [replay.sample(config.batch_size, rng) for _ in range(6)]


def test_the_average_follows_each_actor_step() -> None:
    with one_torch_thread():
        agent, batches = _agent(0.2)
        learner = agent.learner
        expected = [p.detach().clone() for p in learner.actor.parameters()]
        for batch in batches:
            learner.update(batch)
            if learner.updates % learner.config.policy_delay == 0:
                expected = [(1 - 0.2) * e + 0.2 * p.detach() for e, p in zip(expected, learner.actor.parameters())]
        ema = list(learner.actor_ema.parameters())
        assert all(torch.allclose(e, m, atol=1e-6) for e, m in zip(expected, ema))
        assert not all(torch.equal(m, p) for m, p in zip(ema, learner.actor.parameters()))
        assert learner.eval_actor is learner.actor_ema


def test_off_by_default_nothing_changes() -> None:
    with one_torch_thread():
        agent, batches = _agent(0.0)
        assert agent.learner.actor_ema is None and agent.learner.eval_actor is agent.learner.actor
        assert "actor_ema" not in agent.learner.state_dict()


def test_evaluation_and_export_act_with_the_average(tmp_path: Path, capsys) -> None:
    with one_torch_thread():
        trainer = Trainer(make_config("td3", {**SMALL, "actor_ema_tau": 0.05}), TINY, seed=2, device=CPU)
        run = RunDir(tmp_path / "r")
        run.create({"algo": "td3"})
        train(trainer, run, episodes=2, progress=False)
        trainer.close()
        ema = trainer.agent.learner.actor_ema.state_dict()
        card = export_policy(run.path, tmp_path / "p.pt")
        for source in (run.path, tmp_path / "p.pt"):  # the run's checkpoint, and its policy file
            agent = load_policy(source)
            assert all(torch.equal(agent.learner.eval_actor.state_dict()[k], v) for k, v in ema.items())
            obs = np.full(OBS, 0.3, np.float32)
            agent.reset()
            action = agent.act(obs)
            with torch.inference_mode():
                window = [torch.as_tensor(x).unsqueeze(0) for x in agent.history.window()]
                assert np.array_equal(action, trainer.agent.learner.actor_ema(*window)[0].numpy())
        assert card["episodes"] == 2
