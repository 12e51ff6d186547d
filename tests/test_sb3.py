"""Other libraries on the env: Stable-Baselines3 (its env checker, examples/sb3_sac.py) and Gymnasium's async
vector env with real worker processes."""

from __future__ import annotations

import importlib.util
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import SAC
from stable_baselines3.common.env_checker import check_env

import redcrl_jsbsim
from redcrl_jsbsim.paths import PROJECT_ROOT

_spec = importlib.util.spec_from_file_location("sb3_sac", PROJECT_ROOT / "examples" / "sb3_sac.py")
sb3_sac = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(sb3_sac)


def test_sb3_check_env_is_clean() -> None:
    env = gym.make(redcrl_jsbsim.ENV_ID, scenario="lrgde_quick")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, warn=True)
    env.close()


def test_the_sb3_example_trains_saves_and_evaluates(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model_file = tmp_path / "sac.zip"
    assert sb3_sac.main(["--timesteps", "300", "--learning-starts", "100", "--eval-episodes", "1",
                         "--save", str(model_file)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("sac on lrgde_quick: 300 steps")
    assert "SR: " in out and "AIT: " in out
    model = SAC.load(model_file, device="cpu")
    assert model.num_timesteps == 300 and model._n_updates == 200  # one gradient step per env step after 100
    obs, _ = gym.make(redcrl_jsbsim.ENV_ID, scenario="lrgde_quick").reset(seed=0)
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (1,) and -1.0 <= action[0] <= 1.0


def test_the_sb3_example_reports_a_bad_scenario_in_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert sb3_sac.main(["--scenario", "no_such_scenario"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and "no_such_scenario" in err[0]


def test_async_vector_env_matches_the_sync_one_and_its_workers_end() -> None:
    kwargs = {"num_envs": 2, "scenario": "lrgde_quick"}
    sync = gym.make_vec(redcrl_jsbsim.ENV_ID, vectorization_mode="sync", **kwargs)
    workers = gym.make_vec(redcrl_jsbsim.ENV_ID, vectorization_mode="async", **kwargs)
    actions = np.array([[0.5], [-0.25]], dtype=np.float32)
    try:
        for vec in (sync, workers):
            vec.action_space.seed(0)
        a_obs, _ = sync.reset(seed=[4, 5])
        b_obs, _ = workers.reset(seed=[4, 5])
        assert np.array_equal(a_obs, b_obs)  # same seeds, same episodes bit for bit, in other processes
        for _ in range(30):
            a = sync.step(actions)
            b = workers.step(actions)
            for x, y in zip(a[:4], b[:4]):
                assert np.array_equal(x, y)
        assert np.array_equal(a[4]["state"], b[4]["state"])
    finally:
        sync.close()
        workers.close()
    assert not any(p.is_alive() for p in workers.processes)
