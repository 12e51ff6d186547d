"""The training mix (AgentConfig ``mix_scenarios``, ``mix_share``): a share of training episodes plays on other
scenarios, picked by each episode's env seed, and a run with it resumes bit for bit."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from agent_support import SMALL, TINY, TINY_WIDE
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.env import contract
from redcrl_jsbsim.env.make import env_for
from redcrl_jsbsim.episodes.seeding import episode_seed, mix_draw
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.training import Trainer, train

CPU = torch.device("cpu")
MIXED = {**SMALL, "mix_scenarios": [str(TINY_WIDE)], "mix_share": 0.5}


def test_the_draw_sends_the_share_of_episodes_to_the_mix_and_back() -> None:
    env = env_for(TINY)
    try:
        adapter = contract.adapter_for(env, ([str(TINY_WIDE)], 0.3))
        names = []
        for e in range(400):
            seed = episode_seed(7, e)
            options = adapter.reset_options(1500.0, mix_draw(seed))
            assert options[contract.R_DET] == 1500.0  # the curriculum's R_det in either scenario
            env.reset(seed=seed, options=options)
            names.append(env.unwrapped.scenario.name)
        assert set(names) == {"tiny_quick", "tiny_wide"}
        assert 0.24 < names.count("tiny_wide") / len(names) < 0.36
        assert mix_draw(123) == mix_draw(123) and 0.0 <= mix_draw(123) < 1.0
        assert contract.adapter_for(env, ([str(TINY_WIDE)], 0.0)).reset_options(1500.0, 0.0) == {
            contract.R_DET: 1500.0}  # share 0: no mix
    finally:
        env.close()


def test_a_mix_scenario_must_fly_the_same_aircraft_at_the_same_rates(tmp_path: Path) -> None:
    slower = tmp_path / "slower.yaml"
    slower.write_text(f"base: {TINY_WIDE}\nname: slower\ntiming: {{decision_period_s: 0.2}}\n")
    env = env_for(TINY)
    try:
        with pytest.raises(ConfigError, match="mix_scenarios.*rates"):
            contract.adapter_for(env, ([str(slower)], 0.5))
        with pytest.raises(ConfigError, match="mix_scenarios.*no_such"):
            contract.adapter_for(env, (["no_such_scenario"], 0.5))
    finally:
        env.close()


class ScenarioLog:
    """Observer that keeps the scenario name of every episode the trainer plays."""

    def __init__(self) -> None:
        self.names: list[str] = []

    def on_reset(self, env, obs, info, start) -> None:
        self.names.append(env.unwrapped.scenario.name)

    def on_step(self, *args) -> None:
        """Only resets matter."""

    def on_episode_end(self, env, info) -> None:
        """Only resets matter."""

    def close(self) -> None:
        """Holds nothing open."""


def _run(tmp_path: Path, name: str, episodes: int, log: ScenarioLog) -> Trainer:
    trainer = Trainer(make_config("redcrl", MIXED), TINY, seed=4, device=CPU)
    trainer.add_observer(log)
    run = RunDir(tmp_path / name)
    run.create({"algo": "redcrl"})
    train(trainer, run, episodes=episodes, progress=False)
    return trainer


def test_a_mixed_run_plays_both_scenarios_and_resumes_bit_for_bit(tmp_path: Path) -> None:
    straight_log, first_log, resumed_log = ScenarioLog(), ScenarioLog(), ScenarioLog()
    straight = _run(tmp_path, "a", 8, straight_log)
    first = _run(tmp_path, "b", 4, first_log)
    first.close()
    resumed = Trainer.from_checkpoint(RunDir(tmp_path / "b").checkpoint_file, CPU, algo="redcrl")
    resumed.add_observer(resumed_log)
    train(resumed, RunDir(tmp_path / "b"), episodes=8, progress=False)
    try:
        assert set(straight_log.names) == {"tiny_quick", "tiny_wide"}
        assert first_log.names + resumed_log.names == straight_log.names
        rows_a, rows_b = (
            [{k: v for k, v in r.items() if k != "wall_s"} for r in RunDir(tmp_path / n).read_csv()] for n in "ab")
        assert len(rows_a) == 8 and rows_a == rows_b
        a, b = straight.agent.learner.actor.state_dict(), resumed.agent.learner.actor.state_dict()
        assert all(torch.equal(a[k], b[k]) for k in a)
        stored = load_checkpoint(RunDir(tmp_path / "b").checkpoint_file)["config"]
        assert stored["mix_share"] == 0.5 and stored["mix_scenarios"] == [str(TINY_WIDE)]
    finally:
        straight.close()
        resumed.close()
