"""Exports of an episode in weather: wind and sensed-vs-true values in the recording, exact re-simulation in
turbulence, TAS / ground speed / wind in the ACMI, WIND_COV and VFR_HUD on a real loopback MAVLink link."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from redcrl_jsbsim.export.mavlink_link import MavlinkLink  # sets MAVLINK20 first

from export_support import record_episodes
from redcrl_jsbsim.export.acmi import acmi_lines
from redcrl_jsbsim.export.recording import load_recording
from redcrl_jsbsim.export.verify import compare, resimulate
from test_mavlink import LOOPBACK, collect, ground_station

WEATHER = Path(__file__).parent / "data" / "export_weather.yaml"


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    return load_recording(record_episodes(tmp_path_factory.mktemp("weather"), 1, seed=2, scenario=WEATHER)[0])


def test_recording_carries_the_wind_and_what_was_sensed(recording):
    wind = np.hypot(recording["wind_north_mps"], recording["wind_east_mps"])
    assert 10.0 < wind.mean() < 20.0 and wind.std() > 0.1  # 15 m/s steady plus turbulence
    assert np.abs(recording["wind_down_mps"]).max() > 0.1
    nav_error = np.hypot(recording["sensed_east_m"] - recording["east_m"],
                         recording["sensed_north_m"] - recording["north_m"])
    assert nav_error.min() > 0.0 and nav_error.max() < 400.0
    assert not np.array_equal(recording["sensed_distance_m"], recording["distance_to_target_m"])
    assert not np.array_equal(recording["sensed_tas_mps"], recording["tas_mps"])


def test_an_episode_in_turbulence_resimulates_exactly(recording):
    deviation = compare(recording, resimulate(recording))
    assert deviation.exact, deviation.describe()


def test_acmi_has_true_airspeed_ground_speed_and_wind(recording):
    uav = [line for line in acmi_lines(recording) if line.startswith("100,")]
    last = dict(item.split("=", 1) for item in uav[-1].split(",")[1:] if "=" in item)
    assert float(last["TAS"]) == pytest.approx(recording["tas_mps"][-1], abs=0.01)
    ground = np.hypot(recording["v_north_mps"][-1], recording["v_east_mps"][-1])
    assert float(last["GroundSpeed"]) == pytest.approx(ground, abs=0.01)
    wind_n, wind_e = recording["wind_north_mps"][-1], recording["wind_east_mps"][-1]
    assert float(last["WindSpeed"]) == pytest.approx(np.hypot(wind_n, wind_e), abs=0.01)
    blowing_to = np.radians(float(last["WindDirection"]) + 180.0)  # it is the direction the wind comes from
    assert np.cos(blowing_to) * np.hypot(wind_n, wind_e) == pytest.approx(wind_n, abs=0.05)


def test_mavlink_sends_wind_cov_and_airspeed_apart_from_groundspeed(recording):
    gcs, port = ground_station()
    link = MavlinkLink(f"udpout:{LOOPBACK}:{port}")
    try:
        link.begin_episode()
        for i in range(recording.n_steps):
            link.send_frame(recording.frame(i))
        got = collect(gcs, until=lambda: True)
    finally:
        link.close()
        gcs.close()
    winds, huds = got["WIND_COV"], got["VFR_HUD"]
    assert len(winds) == len(huds) >= 0.95 * recording.n_steps
    last = recording.n_steps - 1
    assert winds[-1].wind_x == pytest.approx(recording["wind_north_mps"][last], abs=1e-4)
    assert winds[-1].wind_y == pytest.approx(recording["wind_east_mps"][last], abs=1e-4)
    assert winds[-1].wind_z == pytest.approx(recording["wind_down_mps"][last], abs=1e-4)
    assert huds[-1].airspeed == pytest.approx(recording["tas_mps"][last], rel=1e-6)
    ground = np.hypot(recording["v_north_mps"][last], recording["v_east_mps"][last])
    assert huds[-1].groundspeed == pytest.approx(ground, rel=1e-6)
    assert abs(huds[-1].airspeed - huds[-1].groundspeed) > 1.0  # in a 15 m/s wind they differ
