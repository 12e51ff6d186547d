"""The env contract (env/contract.py): the trainer reads an env only through Gymnasium's API and the
documented info keys, so TD3 trains on Gymnasium's Pendulum-v1 through the same Trainer and train()."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

from agent_support import SMALL, TINY, one_torch_thread
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.env import contract
from redcrl_jsbsim.env.make import env_for
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.training import Trainer, train


def pendulum() -> gym.Env:
    """Pendulum-v1 acting in [-1, 1] (the actor's tanh range); 200-step episodes, truncated."""
    one = np.ones(1, np.float32)
    return gym.wrappers.RescaleAction(gym.make("Pendulum-v1"), -one, one)


def test_td3_trains_on_pendulum_through_the_trainer(tmp_path: Path) -> None:
    config = make_config("td3", {**SMALL, "learning_starts": 100, "update_every": 2, "checkpoint_every": 1})
    with one_torch_thread():
        trainer = Trainer(config, "Pendulum-v1", seed=3, device=torch.device("cpu"), env=pendulum())
        run = RunDir(tmp_path / "pendulum")
        run.create({"algo": "td3", "scenario": "Pendulum-v1"})
        try:
            assert train(trainer, run, episodes=2, progress=False) == "done"
        finally:
            trainer.close()
    rows = run.read_csv()
    assert [r["episode"] for r in rows] == ["1", "2"] and all(r["reason"] == "time_limit" for r in rows)
    assert trainer.env_steps == 400 == len(trainer.replay)
    assert trainer.updates == (400 - 100) // 2 + 1  # steps 100, 102, ..., 400
    assert int(rows[1]["updates"]) == trainer.updates and run.checkpoint_file.is_file()
    assert trainer.run_section()["scenario"] == "Pendulum-v1" and trainer.scenario_sha256 is None


def test_a_plain_env_gets_neutral_values() -> None:
    env = gym.make("Pendulum-v1")
    try:
        adapter = contract.adapter_for(env)
        assert type(adapter) is contract.EnvAdapter and adapter.name == "Pendulum-v1" and adapter.scenario is None
        assert adapter.reset_options(1000.0) == {} and math.isnan(adapter.decision_period_s)
        assert adapter.sectors({}) == contract.NO_SECTORS
        with pytest.raises(ConfigError, match="an LRGDE env"):
            adapter.world()
    finally:
        env.close()
    assert contract.end_reason({}, truncated=True) == "time_limit" and contract.end_reason({}, False) == "terminated"
    assert not contract.is_success({}, True) and contract.threat_index({}) == -1
    assert math.isnan(contract.distance_m({})) and math.isnan(contract.r_det_m({}))


def test_lrgde_is_behind_its_adapter() -> None:
    env = env_for(TINY)
    try:
        adapter = contract.adapter_for(env)
        sc = env.unwrapped.scenario
        assert isinstance(adapter, contract.LRGDEAdapter) and adapter.world() is env.unwrapped
        assert (adapter.name, adapter.decision_period_s, adapter.content_sha256()) == (
            sc.name, sc.timing.decision_period_s, sc.content_sha256())
        assert adapter.reset_options(1500.0) == {contract.R_DET: 1500.0}
        _, info = env.reset(seed=0, options=adapter.reset_options(1500.0))
        assert contract.r_det_m(info) == 1500.0 and set(contract.StepInfo.__annotations__) <= set(info)
        assert adapter.sectors(info) is info["sectors"]
    finally:
        env.close()
