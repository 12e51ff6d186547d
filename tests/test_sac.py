"""SAC, the second learner: its squashed Gaussian's log-density, training (MLP and BLPN actors) with a
learned temperature, an exact resume, and a policy file that load_policy and evaluate.py --checkpoint use."""

from __future__ import annotations

import math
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
from redcrl_jsbsim.runner.run_dir import RunDir
from redcrl_jsbsim.runner.training import Trainer, train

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


def recorder(trainer: Trainer) -> list[tuple]:
    log: list[tuple] = []
    trainer.update_hooks.append(
        lambda n, r: log.append((n, r.critic_loss, r.actor_loss, r.q_mean, r.td_abs.tobytes())))
    return log


def flat(learner: SAC) -> dict[str, torch.Tensor]:
    modules = {"actor": learner.actor, "critics": learner.critics, "critics_target": learner.critics_target}
    out = {f"{m}.{k}": v for m, mod in modules.items() for k, v in mod.state_dict().items()}
    return {**out, "log_temperature": learner.log_temperature.detach()}


@pytest.mark.slow  # 70 s (MLP) and 100 s (BLPN) on the 2-core machine
@pytest.mark.parametrize("algo", ["sac", "sac_blpn"])
def test_sac_trains_and_resumes_bit_for_bit(tmp_path: Path, algo: str) -> None:
    straight, run_a = new_run(tmp_path, "a", algo)
    assert isinstance(straight.agent.learner, SAC)
    start = {k: v.clone() for k, v in flat(straight.agent.learner).items()}
    log_a = recorder(straight)
    train(straight, run_a, episodes=4, progress=False)

    first, run_b = new_run(tmp_path, "b", algo)
    log_b = recorder(first)
    train(first, run_b, episodes=2, progress=False)
    first.close()
    resumed = Trainer.from_checkpoint(run_b.checkpoint_file, CPU, algo=algo)
    log_resumed = recorder(resumed)
    train(resumed, run_b, episodes=4, progress=False)

    assert straight.env_steps >= 200 and len(log_resumed) >= 100
    assert log_b + log_resumed == log_a  # bit for bit, update by update
    a, b = flat(straight.agent.learner), flat(resumed.agent.learner)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    assert straight.agent.noise_rng.bit_generator.state == resumed.agent.noise_rng.bit_generator.state
    ra, rb = straight.replay.state_dict(), resumed.replay.state_dict()
    assert all(np.array_equal(ra[k], rb[k]) for k in ra)
    # it learned: every network moved, the temperature left its start, the losses are finite
    assert all(not torch.equal(start[k], a[k]) for k in a if k.endswith("weight"))
    assert straight.agent.learner.temperature != pytest.approx(math.exp(start["log_temperature"].item()), abs=1e-4)
    assert all(math.isfinite(r[1]) and (r[2] is None or math.isfinite(r[2])) for r in log_a)
    for t in (straight, resumed):
        t.close()


def test_sac_exports_a_policy_file_that_load_policy_and_evaluate_use(tmp_path: Path,
                                                                     capsys: pytest.CaptureFixture[str]) -> None:
    trainer, run = new_run(tmp_path, "run", "sac")
    train(trainer, run, episodes=1, progress=False)
    trainer.close()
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
