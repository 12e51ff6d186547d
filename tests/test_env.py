"""The LRGDE Gymnasium env on real JSBSim: API conformance, determinism, episode ends, options, snapshot."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import redcrl_jsbsim
from lrgde_support import rollout, write_scenario
from redcrl_jsbsim.env import LRGDEEnv, WorldSnapshot
from redcrl_jsbsim.env.reward import TERM_NAMES
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.guidance import ScriptedGuidance

INFO_KEYS = {"state", "sensed", "reason", "threat_index", "distance_to_target_m", "reward_terms", "r_det_m", "sectors",
             "nz_cmd_g"}


@pytest.fixture(scope="module")
def quick() -> LRGDEEnv:
    env = LRGDEEnv("lrgde_quick")
    yield env
    env.close()


def straight(obs: np.ndarray, info: dict) -> np.ndarray:
    return np.zeros(1, dtype=np.float32)


def test_check_env_passes_without_any_warning() -> None:
    env = gym.make(redcrl_jsbsim.ENV_ID, scenario="lrgde_quick")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


def test_gymnasium_make_and_make_vec() -> None:
    assert redcrl_jsbsim.ENV_ID == "redcrl_jsbsim/LRGDE-v0"
    env = gym.make(redcrl_jsbsim.ENV_ID, scenario="lrgde_quick")
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs) and set(info) == INFO_KEYS
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert isinstance(reward, float) and env.observation_space.contains(obs)
    assert env.unwrapped.scenario.name == "lrgde_quick"
    env.close()
    vec = gym.make_vec(redcrl_jsbsim.ENV_ID, num_envs=2, vectorization_mode="sync", scenario="lrgde_quick")
    obs, info = vec.reset(seed=[1, 2])
    assert obs.shape == (2, 11) and obs.dtype == np.float32 and not np.array_equal(obs[0], obs[1])
    obs, reward, terminated, truncated, info = vec.step(np.zeros((2, 1), dtype=np.float32))
    assert reward.shape == (2,) and info["state"].shape == (2, 19)
    vec.close()
    default = gym.make(redcrl_jsbsim.ENV_ID)  # default scenario
    assert default.unwrapped.scenario.name == "lrgde_default"
    default.close()


def test_spaces_and_info(quick: LRGDEEnv) -> None:
    assert quick.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    assert quick.observation_space.shape == (11,) and quick.observation_space.dtype == np.float32
    obs, info = quick.reset(seed=5)
    assert set(info) == INFO_KEYS
    assert info["state"].shape == (19,) and info["state"].dtype == np.float64
    assert info["reason"] is None and info["threat_index"] == -1 and info["nz_cmd_g"] == 0.0
    assert set(info["reward_terms"]) == set(TERM_NAMES)
    assert info["r_det_m"] == quick.scenario.r_det_m
    obs, reward, terminated, truncated, info = quick.step(np.array([0.5], dtype=np.float32))
    assert info["nz_cmd_g"] == pytest.approx(0.5 * quick.nz_max_g)
    assert info["state"][3] == info["distance_to_target_m"]
    assert len(info["sectors"]) == 3


def _trajectory(env: LRGDEEnv, seed: int, actions: np.ndarray) -> list[tuple]:
    obs, info = env.reset(seed=seed)
    out = [(obs.tobytes(), info["state"].tobytes())]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs.tobytes(), info["state"].tobytes(), reward, terminated, truncated))
        if terminated or truncated:
            break
    return out


def test_same_seed_same_trajectory_bit_for_bit_and_seeds_differ(quick: LRGDEEnv) -> None:
    actions = np.random.default_rng(0).uniform(-1, 1, (300, 1)).astype(np.float32)
    first = _trajectory(quick, 11, actions)
    _trajectory(quick, 12, actions)  # something else in between
    assert _trajectory(quick, 11, actions) == first
    fresh = LRGDEEnv("lrgde_quick")
    assert _trajectory(fresh, 11, actions) == first  # a fresh instance too
    fresh.close()
    assert _trajectory(quick, 12, actions)[0] != first[0]


def test_success_exactly_when_the_target_is_within_r_det(quick: LRGDEEnv) -> None:
    policy = ScriptedGuidance.for_env(quick)
    (_, info0), steps = rollout(quick, policy.act, seed=0)
    *before, (obs, reward, terminated, truncated, info) = steps
    assert info["reason"] == "success" and terminated and not truncated
    assert info["distance_to_target_m"] <= quick.scenario.r_det_m
    assert all(s[4]["distance_to_target_m"] > quick.scenario.r_det_m for s in before)
    assert info["reward_terms"]["basic"] == 10.0


def test_a_larger_r_det_option_ends_sooner_and_only_for_that_episode(quick: LRGDEEnv) -> None:
    policy = ScriptedGuidance.for_env(quick)
    _, normal = rollout(quick, policy.act, seed=0)
    _, easy = rollout(quick, policy.act, seed=0, options={"r_det_m": 3000.0})
    assert easy[-1][4]["reason"] == "success" and easy[-1][4]["r_det_m"] == 3000.0
    assert 2000.0 < easy[-1][4]["distance_to_target_m"] <= 3000.0 and len(easy) < len(normal)
    assert quick.reset(seed=0)[1]["r_det_m"] == quick.scenario.r_det_m


def test_failure_inside_a_cutoff_radius(tmp_path: Path) -> None:
    path = write_scenario(tmp_path, {"uav": {"heading_offset_deg": 0}, "target": {"motion": {"speed_mps": 0}},
                                     "threats": {"count": 1, "along_fraction": 0.5, "lateral_offset_m": 0}})
    env = LRGDEEnv(path)
    _, steps = rollout(env, straight, seed=4)
    *before, (obs, reward, terminated, truncated, info) = steps
    assert info["reason"] == "threat" and info["threat_index"] == 0 and terminated and not truncated
    assert info["reward_terms"]["basic"] == -10.0  # the scenario's failure reward (lrgde_quick: -10)
    snap = env.snapshot()
    threat = snap.threats[0]
    assert math.hypot(snap.uav_e_m - threat.e_m, snap.uav_n_m - threat.n_m) <= threat.cutoff_radius_m
    assert all(s[4]["reason"] is None for s in before)
    env.close()


def test_time_limit_is_a_truncation(tmp_path: Path) -> None:
    env = LRGDEEnv(write_scenario(tmp_path, {"timing": {"time_limit_s": 2.0}}))
    _, steps = rollout(env, straight, seed=1)
    assert len(steps) == 20
    *_, (obs, reward, terminated, truncated, info) = steps
    assert info["reason"] == "time_limit" and truncated and not terminated
    assert info["reward_terms"]["basic"] == -1.0
    env.close()


def test_leaving_the_zone_is_a_termination(tmp_path: Path) -> None:
    env = LRGDEEnv(write_scenario(tmp_path, {"uav": {"heading_offset_deg": 180}, "threats": {"count": 0}}))
    _, steps = rollout(env, straight, seed=2)
    info = steps[-1][4]
    assert info["reason"] == "left_zone" and steps[-1][2] and not steps[-1][3]
    half = env.scenario.zone.size_m[0] / 2
    snap = env.snapshot()
    assert max(abs(snap.uav_e_m), abs(snap.uav_n_m)) > half
    env.close()


def test_lock_in_event_fires_on_the_step_the_target_enters_the_sensor_azimuth(tmp_path: Path) -> None:
    env = LRGDEEnv(write_scenario(tmp_path, {"uav": {"heading_offset_deg": 150}, "threats": {"count": 0}}))
    (_, info0), steps = rollout(env, lambda o, i: np.ones(1, dtype=np.float32), seed=0, max_steps=400)
    bearings = [abs(info0["state"][4])] + [abs(s[4]["state"][4]) for s in steps]
    locked = [b <= math.pi / 2 for b in bearings]
    flip = next(k for k in range(1, len(locked)) if locked[k] and not locked[k - 1])
    lock_in = [s[4]["reward_terms"]["los_lock_in"] for s in steps]
    assert lock_in[flip - 1] == 1.0 and all(v == 0.0 for v in lock_in[: flip - 1])
    assert lock_in[flip] == pytest.approx(math.exp(-1.0))
    env.close()


def test_reset_options(quick: LRGDEEnv, tmp_path: Path) -> None:
    quick.reset(seed=0, options={"n_threats": 4})
    assert len(quick.snapshot().threats) == 4
    quick.reset(seed=0)
    assert len(quick.snapshot().threats) == quick.scenario.threats.count
    for options, field in (({"n_treats": 3}, "n_treats"), ({"n_threats": -1}, "n_threats"),
                           ({"n_threats": 2.5}, "n_threats"), ({"r_det_m": 0.0}, "r_det_m"),
                           ({"r_det_m": float("nan")}, "r_det_m")):
        with pytest.raises(ConfigError) as err:
            quick.reset(seed=0, options=options)
        assert err.value.field == field and err.value.source == "reset options"
    env = LRGDEEnv("lrgde_quick")
    with pytest.raises(ConfigError, match="n_threats"):
        env.reset(seed=0, options={"scenario": "lrgde_default", "n_threats": -3})
    assert env.scenario.name == "lrgde_quick"  # a bad option changed nothing
    env.reset(seed=0, options={"scenario": "lrgde_default"})
    assert env.scenario.name == "lrgde_default" and len(env.snapshot().threats) == 5
    env.reset(seed=0)
    assert env.scenario.name == "lrgde_default"  # the scenario option stays
    slow = write_scenario(tmp_path, {"uav": {"altitude_m": [1000, 2000], "tas_mps": [45, 55]}})
    env.reset(seed=0, options={"scenario": slow, "aircraft": "c172x"})
    assert env.flight.spec.name == "c172x" and env.nz_max_g == pytest.approx(0.7)
    with pytest.raises(ConfigError, match="uav.altitude_m: altitudes within the c172x envelope"):
        env.reset(seed=0, options={"scenario": "lrgde_quick"})
    env.close()


def test_snapshot_is_complete(quick: LRGDEEnv) -> None:
    quick.reset(seed=9)
    obs, *_, info = quick.step(np.array([0.2], dtype=np.float32))
    snap = quick.snapshot()
    assert isinstance(snap, WorldSnapshot)
    assert snap.step == 1 and snap.t_s == pytest.approx(0.1) and snap.nz_cmd_g == info["nz_cmd_g"]
    assert (snap.ref_lat_deg, snap.ref_lon_deg) == (quick.scenario.reference.lat_deg, quick.scenario.reference.lon_deg)
    assert snap.sectors == info["sectors"] and snap.r_det_m == info["r_det_m"]
    frame = quick._frame
    assert frame.to_enu(snap.ownship.lat_deg, snap.ownship.lon_deg) == (snap.uav_e_m, snap.uav_n_m)
    assert math.hypot(snap.target.e_m - snap.uav_e_m, snap.target.n_m - snap.uav_n_m) == pytest.approx(
        info["distance_to_target_m"])
    for entity in (snap.target, *snap.threats):
        e, n = frame.to_enu(entity.lat_deg, entity.lon_deg)
        assert (e, n) == pytest.approx((entity.e_m, entity.n_m), abs=1e-6)
    assert len(snap.threats) == 2
    assert all(0 < t.cutoff_radius_m <= t.influence_radius_m for t in snap.threats)


def test_moving_threats_and_target_move_with_the_episode() -> None:
    env = LRGDEEnv("lrgde_moving_threats")
    env.reset(seed=0)
    before = env.snapshot()
    for _ in range(100):
        env.step(np.zeros(1, dtype=np.float32))
    after = env.snapshot()
    for t0, t1 in zip(before.threats, after.threats):
        assert math.hypot(t1.e_m - t0.e_m, t1.n_m - t0.n_m) == pytest.approx(10.0 * t0.speed_mps, rel=1e-6)
    assert math.hypot(after.target.e_m - before.target.e_m, after.target.n_m - before.target.n_m) > 0
    env.close()


def test_bad_actions_and_render_mode(quick: LRGDEEnv) -> None:
    quick.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        quick.step(np.array([np.nan], dtype=np.float32))
    obs, *_, info = quick.step(np.array([7.0], dtype=np.float32))  # clipped like the space
    assert info["nz_cmd_g"] == quick.nz_max_g
    with pytest.raises(ConfigError, match="render_mode: None or 'rgb_array', got 'human'"):
        LRGDEEnv("lrgde_quick", render_mode="human")
