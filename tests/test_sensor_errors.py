"""Sensor errors: navigation Gauss-Markov error, detection probability, range / bearing noise, target datalink."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from lrgde_support import write_scenario
from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.env.sensing import EMPTY, FRONT, LEFT, Sensor
from redcrl_jsbsim.env.sensor_errors import SensorErrorModel
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.scenario import load_scenario
from redcrl_jsbsim.scenario.realism import SensorErrors
from redcrl_jsbsim.world import Stationary, Threat

SENSOR = Sensor(5000.0, 90.0, 30.0)


def model(dt: float = 0.1, **errors) -> SensorErrorModel:
    return SensorErrorModel(SensorErrors.model_validate(errors), SENSOR, dt)


def threat_at(e: float, n: float) -> Threat:
    return Threat(Stationary(e, n), 1000.0, 500.0)


def sense(m: SensorErrorModel, threats: tuple[Threat, ...] = ()):
    """What the model reports at the origin, flying north at 1000 m and 200 m/s."""
    return m.sense(0.0, 0.0, 1000.0, 0.0, 200.0, SENSOR.hits(0.0, 0.0, 0.0, threats))


def test_navigation_error_wanders_as_a_gauss_markov_process() -> None:
    m = model(navigation={"position_sigma_m": 50.0, "heading_sigma_deg": 2.0, "correlation_time_s": 20.0})
    m.reset(np.random.default_rng(0), 0.0, 0.0)
    east = []
    for _ in range(40_000):
        m.advance(0.0, 0.0)
        east.append(sense(m).e_m)
    x = np.array(east)
    a = math.exp(-0.1 / 20.0)
    assert np.std(x) == pytest.approx(50.0, rel=0.15)
    assert np.corrcoef(x[:-1], x[1:])[0, 1] == pytest.approx(a, abs=2e-3)  # correlated, not white
    assert np.corrcoef(x[:-200], x[200:])[0, 1] == pytest.approx(a**200, abs=0.1)  # and it decays over tau


def test_detection_probability_per_sector_and_step() -> None:
    m = model(detection_probability={"left": 0.0, "front": 0.5, "right": 1.0})
    m.reset(np.random.default_rng(1), 0.0, 0.0)
    ahead, left = threat_at(0.0, 2000.0), threat_at(-2000.0, 1000.0)
    seen = [sense(m, (ahead, left)).reading.index for _ in range(4000)]
    assert all(s[LEFT] == EMPTY for s in seen)
    assert np.mean([s[FRONT] == 0 for s in seen]) == pytest.approx(0.5, abs=0.03)


def test_range_and_bearing_noise() -> None:
    m = model(range_sigma_m=40.0, bearing_sigma_deg=1.0)
    m.reset(np.random.default_rng(2), 0.0, 0.0)
    readings = [sense(m, (threat_at(0.0, 3000.0),)).reading for _ in range(4000)]
    d = np.array([r.distance[FRONT] for r in readings])
    b = np.array([r.bearing[FRONT] for r in readings])
    assert d.mean() == pytest.approx(3000.0, abs=3.0) and d.std() == pytest.approx(40.0, rel=0.1)
    assert np.degrees(b).std() == pytest.approx(1.0, rel=0.1)


def test_target_link_is_delayed_by_whole_decisions() -> None:
    m = model(target={"delay_decisions": 3})
    m.reset(np.random.default_rng(3), 0.0, 100.0)
    sensed = []
    for k in range(1, 8):
        m.advance(10.0 * k, 100.0)
        sensed.append(sense(m).target_e_m)
    assert sensed == [0.0, 0.0, 0.0, 10.0, 20.0, 30.0, 40.0]  # decision k sees the position of k - 3


def test_perfect_sensors_see_the_truth_and_noisy_ones_are_seeded() -> None:
    env = LRGDEEnv("lrgde_quick")
    _, info = env.reset(seed=4)
    assert info["sensed"].d_los_m == info["state"][3] and info["sensed"].reading.index == info["sectors"]
    env.close()
    noisy = LRGDEEnv("lrgde_quick_noisy")

    def roll(seed: int) -> list:
        obs, info = noisy.reset(seed=seed)
        out = [(obs, info["sensed"], info["state"])]
        for _ in range(30):
            obs, *_, info = noisy.step(np.array([0.3], dtype=np.float32))
            out.append((obs, info["sensed"], info["state"]))
        return out

    a, b, c = roll(4), roll(4), roll(5)
    assert all(np.array_equal(x[0], y[0]) and x[1] == y[1] for x, y in zip(a, b))
    assert not np.array_equal(a[-1][0], c[-1][0])
    obs, sensed, truth = a[-1]
    decoded = noisy.observation_scale.decode(obs)
    assert decoded.d_los_m == pytest.approx(sensed.d_los_m, rel=1e-5)  # the observation is the sensed value
    assert decoded.v_mps == pytest.approx(sensed.tas_mps, rel=1e-5)
    assert abs(sensed.d_los_m - truth[3]) > 1.0 and abs(sensed.tas_mps - truth[0]) > 1e-3  # not the truth
    noisy.close()


def test_sensor_errors_leave_the_layout_and_the_flight_alone() -> None:
    clean, noisy = LRGDEEnv("lrgde_quick"), LRGDEEnv("lrgde_quick_noisy")
    for env in (clean, noisy):
        env.reset(seed=8)
        for _ in range(20):
            env.step(np.array([-0.5], dtype=np.float32))
    assert clean.flight.state == noisy.flight.state
    assert clean.snapshot().threats == noisy.snapshot().threats


@pytest.mark.parametrize("errors, field", [
    ({"detection_probability": 1.2}, "sensor.errors.detection_probability.left"),
    ({"detection_probability": {"right": -0.1}}, "sensor.errors.detection_probability.right"),
    ({"range_sigma_m": -3}, "sensor.errors.range_sigma_m"),
    ({"navigation": {"position_sigma_m": -1}}, "sensor.errors.navigation.position_sigma_m"),
    ({"navigation": {"correlation_time_s": 0}}, "sensor.errors.navigation.correlation_time_s"),
    ({"target": {"delay_decisions": -1}}, "sensor.errors.target.delay_decisions"),
    ({"target": {"delay_decisions": 1.5}}, "sensor.errors.target.delay_decisions"),
    ({"noise": 3}, "sensor.errors.noise"),
], ids=["p_scalar", "p_sector", "range", "nav", "tau", "delay", "delay_type", "unknown"])
def test_bad_sensor_error_values_name_file_and_field(tmp_path: Path, errors: dict, field: str) -> None:
    path = write_scenario(tmp_path, {"sensor": {"errors": errors}})
    with pytest.raises(ConfigError) as err:
        load_scenario(path)
    assert str(err.value).startswith(f"{path}: {field}")
