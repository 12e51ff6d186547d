"""SAC, the second learner: its squashed Gaussian's log-density, training with a learned temperature, and a
policy file that load_policy and evaluate.py --checkpoint use. Its exact resume (MLP and BLPN actors) is
tests/test_resume.py's (slow)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

import redcrl_jsbsim
from agent_support import SMALL, TINY, load_script
from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.agent.sac import SAC, squashed
from redcrl_jsbsim.policy import export_policy
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.training import Trainer, train

CPU = torch.device("cpu")


def test_squashed_log_density_is_the_change_of_variables() -> None:
    """log pi(a) = log N(u) - log(1 - tanh(u)^2), checked against torch.distributions."""
    g = torch.Generator().manual_seed(0)
    mean, std, eps = torch.randn(5, 2, generator=g), torch.rand(5, 2, generator=g) + 0.1, torch.randn(5, 2, generator=g)
    action, log_prob = squashed(mean, std, eps)
    u = mean + std * eps
    expected = torch.distributions.Normal(mean, std).log_prob(u) - torch.log(1 - torch.tanh(u) ** 2)
    assert torch.equal(action, torch.tanh(u))
    torch.testing.assert_close(log_prob, expected.sum(-1), rtol=1e-5, atol=1e-5)


def new_run(tmp_path: Path, name: str, algo: str) -> tuple[Trainer, RunDir]:
    trainer = Trainer(make_config(algo, SMALL), TINY, seed=7, device=CPU)
    run = RunDir(tmp_path / name)
    run.create({"algo": algo})
    return trainer, run


def flat(learner: SAC) -> dict[str, torch.Tensor]:
    modules = {"actor": learner.actor, "critics": learner.critics, "critics_target": learner.critics_target}
    out = {f"{m}.{k}": v.clone() for m, mod in modules.items() for k, v in mod.state_dict().items()}
    return {**out, "log_temperature": learner.log_temperature.detach().clone()}


def test_sac_exports_a_policy_file_that_load_policy_and_evaluate_use(tmp_path: Path,
                                                                     capsys: pytest.CaptureFixture[str]) -> None:
    """(The exact resume of both presets is tests/test_resume.py's, marked slow.)"""
    trainer, run = new_run(tmp_path, "run", "sac")
    start = flat(trainer.agent.learner)
    train(trainer, run, episodes=1, progress=False)
    trainer.close()
    learned = flat(trainer.agent.learner)  # it learned: every layer moved, and the temperature
    assert trainer.updates > 30 and all(not torch.equal(start[k], learned[k]) for k in start if "weight" in k)
    assert not torch.equal(start["log_temperature"], learned["log_temperature"])
    out = tmp_path / "sac.pt"
    card = export_policy(run.path, out)
    assert card["algo"] == "sac" and card["updates"] > 0
    full, small = Agent.from_checkpoint(run.path, CPU), redcrl_jsbsim.load_policy(out)
    assert isinstance(small.learner, SAC)
    obs = np.random.default_rng(0).uniform(-1, 1, (12, 11)).astype(np.float32)
    full.reset()
    small.reset()
    actions = [(full.act(o), small.act(o)) for o in obs]
    assert all(np.array_equal(a, b) for a, b in actions)  # deterministic: tanh of the mean
    assert len({float(a[0]) for a, _ in actions}) > 1
    evaluate = load_script("evaluate")
    assert evaluate.main(["--checkpoint", str(out), "--scenario", str(TINY), "--episodes", "1",
                          "--no-progress"]) == 0
    assert "SR" in capsys.readouterr().out


def test_exploring_sac_samples_from_the_agents_stream() -> None:
    """Exploration is the policy's own sample, drawn from the agent's noise stream: same seed, same actions;
    it differs from the deterministic action and stays in [-1, 1]."""
    config = make_config("sac", {**SMALL, "gamma": 0.9})
    acts = []
    for _ in range(2):
        agent = Agent(config, 11, 1, CPU, seed=4)
        agent.explore = True
        agent.reset()
        obs = np.full(11, 0.3, np.float32)
        acts.append([agent.act(obs) for _ in range(5)])
    assert all(np.array_equal(a, b) for a, b in zip(*acts))
    deterministic = agent.policy_action(*agent.history.window())
    assert not np.array_equal(acts[0][-1], deterministic) and all(np.all(np.abs(a) <= 1) for a in acts[0])
