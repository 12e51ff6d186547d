"""Moving air on real JSBSim: wind triangle, turbulence, gusts, seeds, and the scenario's atmosphere section."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lrgde_support import write_scenario
from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.flight import STILL_AIR, Atmosphere, FlightCore, FlightStatus, Gust, InitialConditions, wind_from
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.episodes import iter_episodes, run_episodes
from redcrl_jsbsim.scenario import load_scenario

MODERATE = Atmosphere(turbulence=3, severity=4, windspeed_20ft_mps=15.4)
END_REASONS = {"success", "threat", "left_zone", "altitude", "diverged", "time_limit"}


def initial(core: FlightCore) -> InitialConditions:
    return InitialConditions(**core.spec.initial.model_dump())


def random_nz(core: FlightCore, ic: InitialConditions, air: Atmosphere, steps: int, seed: int, hold: int = 50):
    """Fly ``steps`` decisions of n_z drawn uniformly over +-nz_max, each held ``hold`` decisions."""
    rng = np.random.default_rng(seed)
    core.reset(ic, air)
    nz_max = core.spec.limits.nz_max_g
    states, statuses = [], []
    for k in range(steps):
        if k % hold == 0:
            nz = float(rng.uniform(-nz_max, nz_max))
        states.append(core.step(nz))
        statuses.append(core.status)
    return states, statuses


@pytest.mark.parametrize("name", ["f16", "c172x"])
def test_crosswind_drift_is_the_wind_triangle_and_altitude_and_airspeed_hold(name: str) -> None:
    core = FlightCore(name)
    ic = initial(core)  # heading north
    north, east = wind_from(10.0, 270.0)  # a 10 m/s west wind: a pure crosswind from the left
    core.reset(ic, Atmosphere(north, east))
    drift_errors = []
    for k in range(600):
        st = core.step(0.0)
        track = math.atan2(st.v_east_mps, st.v_north_mps)
        drift = math.degrees((track - st.yaw_rad + math.pi) % (2 * math.pi) - math.pi)
        triangle = math.degrees(math.atan2(10.0, st.tas_mps))  # air along the heading + wind across it
        drift_errors.append(abs(drift - triangle))
        assert abs(st.alt_m - ic.alt_m) <= 30.0
        assert abs(st.tas_mps / ic.tas_mps - 1.0) <= 0.03
    assert max(drift_errors[50:]) < 0.5  # after the first 5 s
    assert core.wind() == pytest.approx((north, east, 0.0), abs=1e-9)
    # turns in the same wind: altitude and true airspeed still held
    states, statuses = random_nz(core, ic, Atmosphere(north, east), 600, seed=0)
    assert all(s is FlightStatus.OK for s in statuses)
    assert max(abs(s.alt_m - ic.alt_m) for s in states) <= 30.0
    assert max(abs(s.tas_mps / ic.tas_mps - 1.0) for s in states) <= 0.03


@pytest.mark.parametrize("name, seed", [("f16", 1), ("f16", 2), ("c172x", 1), ("c172x", 2)])
def test_moderate_turbulence_for_ten_minutes_keeps_altitude(name: str, seed: int) -> None:
    core = FlightCore(name)
    ic = initial(core)
    air = Atmosphere(**{**MODERATE.__dict__, "seed": seed})
    states, statuses = random_nz(core, ic, air, 6000, seed=seed)  # 10 simulated minutes
    assert FlightStatus.DIVERGED not in statuses and all(math.isfinite(sum(s)) for s in states)
    assert max(abs(s.alt_m - ic.alt_m) for s in states) <= 60.0
    airspeeds = [s.tas_mps for s in states]
    assert np.std(airspeeds) > 0.2  # it was turbulent


def test_turbulence_is_bit_for_bit_per_seed_and_differs_between_seeds() -> None:
    core = FlightCore("f16")
    ic = initial(core)

    def run(seed: int) -> list:
        states, _ = random_nz(core, ic, Atmosphere(**{**MODERATE.__dict__, "seed": seed}), 200, seed=0)
        return states

    a, b, c = run(11), run(11), run(12)
    assert a == b
    assert a != c and abs(a[-1].alt_m - c[-1].alt_m) > 1e-6


def test_a_gust_blows_at_its_time() -> None:
    core = FlightCore("f16")
    core.reset(initial(core), Atmosphere(gusts=(Gust(2.0, 0.0, 6.0, 1.0, 2.0, 1.0),)))
    winds = []
    for _ in range(70):
        core.step(0.0)
        winds.append(core.wind())
    assert winds[15] == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)  # t = 1.6 s: not yet
    assert 1.0 < winds[24][1] < 5.0  # t = 2.5 s: rising
    assert winds[35][1] == pytest.approx(6.0, abs=1e-6)  # t = 3.6 s: holding
    assert winds[64] == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)  # t = 6.5 s: over


def test_severe_turbulence_on_the_c172x_is_flown_or_ends_with_a_reason(tmp_path: Path) -> None:
    path = write_scenario(tmp_path, {
        "aircraft": "c172x", "uav": {"altitude_m": [1000, 2000], "tas_mps": [45, 55]},
        "atmosphere": {"turbulence": {"model": "milspec", "severity": "severe"}},
    })
    env = LRGDEEnv(path)
    results = run_episodes(env, ScriptedGuidance.for_env(env), 3, seed=0, progress=False)
    assert {r.reason for r in results} <= END_REASONS
    env.close()


def test_env_weather_is_seeded_and_leaves_the_layout_alone() -> None:
    env, still = LRGDEEnv("lrgde_quick_wind"), LRGDEEnv("lrgde_quick")

    def first(e: LRGDEEnv, seed: int):
        e.reset(seed=seed)
        snap = e.snapshot()
        return e.flight.atmosphere, (snap.uav_e_m, snap.uav_n_m, snap.target, snap.threats)

    air_a, layout_a = first(env, 5)
    air_b, layout_b = first(env, 5)
    air_c, _ = first(env, 6)
    assert air_a == air_b and air_a != air_c and air_a is not STILL_AIR
    assert 0.0 <= air_a.wind_mps <= 30.0 and air_a.gusts
    assert layout_a == layout_b == first(still, 5)[1]  # the wind is drawn apart from the layout
    assert still.flight.atmosphere is STILL_AIR
    env.close()
    still.close()


@pytest.mark.parametrize("override, field", [
    ({"wind": {"speed_mps": -5}}, "atmosphere.wind.speed_mps"),
    ({"wind": {"from_deg": [10, 400]}}, "atmosphere.wind.from_deg"),
    ({"turbulence": {"model": "milspec", "severity": 9}}, "atmosphere.turbulence.severity"),
    ({"turbulence": {"model": "milspec", "severity": "extreme"}}, "atmosphere.turbulence.severity"),
    ({"turbulence": {"model": "vonkarman"}}, "atmosphere.turbulence.model"),
    ({"turbulence": {"windspeed_20ft_mps": -1}}, "atmosphere.turbulence.windspeed_20ft_mps"),
    ({"gusts": {"mean_interval_s": 10, "speed_mps": -2}}, "atmosphere.gusts.speed_mps"),
], ids=["negative_speed", "direction", "severity_range", "severity_name", "model", "w20", "gust_speed"])
def test_bad_atmosphere_values_name_file_and_field(tmp_path: Path, override: dict, field: str) -> None:
    path = write_scenario(tmp_path, {"atmosphere": override})
    with pytest.raises(ConfigError) as err:
        load_scenario(path)
    assert str(err.value).startswith(f"{path}: {field}")


@pytest.mark.parametrize("override, field", [
    ({"atmosphere": {"turbulence": {"model": "karman"}}}, "atmosphere.turbulence.model"),
    ({"sensor": {"errors": {"detection_probability": {"front": 1.5}}}}, "sensor.errors.detection_probability.front"),
], ids=["model", "probability"])
def test_evaluate_exits_2_with_one_line_on_bad_weather_and_sensor_values(tmp_path: Path, override: dict,
                                                                         field: str) -> None:
    """The CLI's side of the loader errors above and in test_sensor_errors (every ConfigError exits 2)."""
    path = write_scenario(tmp_path, override)
    proc = subprocess.run([sys.executable, "evaluate.py", "--scenario", str(path), "--episodes", "1", "--no-progress"],
                          cwd=PROJECT_ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {path}: {field}")  # a range names its end: [0]


def test_sweep_over_a_scenario_key_flies_the_same_seeds_per_value(tmp_path: Path) -> None:
    from redcrl_jsbsim.experiments.axis import parse_axis, scenario_axis, axis_table

    key, values = parse_axis("atmosphere.turbulence.severity=light,severe")
    assert (key, values) == ("atmosphere.turbulence.severity", ["light", "severe"])
    assert parse_axis("atmosphere.wind.speed_mps=0,12.5")[1] == [0, 12.5]
    for bad in ("atmosphere.wind.speed_mps", "=1,2", "a..b=1", "atmosphere.wind.speed_mps=1,,2"):
        with pytest.raises(ConfigError, match="--sweep"):
            parse_axis(bad)
    scenario = Path(__file__).parent / "data" / "tiny_quick.yaml"
    env = LRGDEEnv(scenario)
    policy = ScriptedGuidance.for_env(env)
    labels = []

    def play(options: dict, label: str):
        labels.append(label)
        return iter_episodes(env, policy, 2, 0, options, progress=False)

    summaries = scenario_axis(play, scenario, "atmosphere.wind.speed_mps", [0, 40])
    assert list(summaries) == [0, 40] and all(s.episodes == 2 for s in summaries.values())
    assert labels == ["atmosphere.wind.speed_mps=0", "atmosphere.wind.speed_mps=40"]
    assert env.flight.atmosphere.wind_mps == pytest.approx(40.0)  # the last point flew in its wind
    assert axis_table(summaries, key).startswith(f"| {key} | 0 | 40 |")
    with pytest.raises(ConfigError, match="atmosphere.wind.speed_mps"):
        scenario_axis(play, scenario, "atmosphere.wind.speed_mps", [5, -1])
    assert len(labels) == 2  # a bad value fails before any point flies
    env.close()


def test_evaluate_sweep_writes_table_json_and_plot(tmp_path: Path) -> None:
    scenario = Path(__file__).parent / "data" / "tiny_quick.yaml"
    proc = subprocess.run([sys.executable, "evaluate.py", "--scenario", str(scenario), "--episodes", "1",
                           "--sweep", "atmosphere.wind.speed_mps=0,20", "--out", str(tmp_path), "--no-progress"],
                          cwd=PROJECT_ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    stem = tmp_path / "sweep_atmosphere_wind_speed_mps"
    assert stem.with_suffix(".md").read_text() in proc.stdout
    assert [p["value"] for p in json.loads(stem.with_suffix(".json").read_text())["points"]] == [0, 20]
    assert stem.with_suffix(".png").read_bytes().startswith(b"\x89PNG")
