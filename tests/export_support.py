"""Shared by the export tests: real recorded episodes, a hand-built recording for edge cases, distances."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from redcrl_jsbsim.export.events import EpisodeEvent
from redcrl_jsbsim.export.recording import (
    AIR_FIELDS, TARGET_FIELDS, THREAT_FIELDS, UAV_FIELDS, EpisodeHeader, Recording, ScenarioSource,
)
from redcrl_jsbsim.scenario import load_scenario
from redcrl_jsbsim.world.geodesy import LocalFrame

REF_LAT, REF_LON = 40.0, 20.0


def synthetic_recording(n_steps: int = 120, dt: float = 0.1, stage_note: str = "plain") -> Recording:
    """A UAV in a right turn, a target driving east, one stationary and one moving threat."""
    frame = LocalFrame(REF_LAT, REF_LON)
    t = np.arange(n_steps) * dt
    yaw = 0.05 * t
    east, north = 2000.0 * np.sin(yaw), -4000.0 + 2000.0 * (1.0 - np.cos(yaw))
    te, tn = 8000.0 + 10.0 * t, np.full(n_steps, 9000.0)
    thr_e = np.stack([np.full(n_steps, 3000.0), -4000.0 + 5.0 * t], axis=1)
    thr_n = np.stack([np.full(n_steps, 4000.0), np.full(n_steps, 6000.0)], axis=1)
    to_latlon = np.vectorize(frame.to_latlon)
    lat, lon = to_latlon(east, north)
    tlat, tlon = to_latlon(te, tn)
    thr_lat, thr_lon = to_latlon(thr_e, thr_n)
    ones = np.ones(n_steps)
    uav_columns = {
        "t_s": t, "lat_deg": lat, "lon_deg": lon, "alt_m": 5000.0 + 0.01 * np.arange(n_steps),
        "roll_rad": 0.4 * ones, "pitch_rad": 0.02 * ones, "yaw_rad": yaw, "tas_mps": 250.0 * ones,
        "v_north_mps": 250.0 * np.cos(yaw), "v_east_mps": 250.0 * np.sin(yaw), "v_down_mps": 0.0 * ones,
        "nz_g": 0.48 * ones, "alpha_rad": 0.03 * ones, "throttle": 0.7 * ones, "nz_cmd_g": 0.5 * ones,
        "east_m": east, "north_m": north, "distance_to_target_m": np.hypot(te - east, tn - north),
    }
    target_columns = {
        "target_east_m": te, "target_north_m": tn, "target_lat_deg": tlat, "target_lon_deg": tlon,
        "target_alt_m": 0.0 * ones, "target_speed_mps": 10.0 * ones, "target_heading_rad": np.pi / 2 * ones,
    }
    threat_columns = {
        "threat_east_m": thr_e, "threat_north_m": thr_n, "threat_lat_deg": thr_lat, "threat_lon_deg": thr_lon,
        "threat_alt_m": np.zeros((n_steps, 2)), "threat_speed_mps": np.stack([0.0 * ones, 5.0 * ones], axis=1),
        "threat_heading_rad": np.stack([0.0 * ones, np.pi / 2 * ones], axis=1),
    }
    air_columns = {
        "wind_north_mps": 3.0 * ones, "wind_east_mps": -4.0 * ones, "wind_down_mps": 0.0 * ones,
        "sensed_east_m": east + 20.0, "sensed_north_m": north, "sensed_alt_m": uav_columns["alt_m"],
        "sensed_heading_rad": yaw, "sensed_tas_mps": 250.0 * ones, "sensed_target_east_m": te,
        "sensed_target_north_m": tn, "sensed_distance_m": uav_columns["distance_to_target_m"],
        "sensed_bearing_rad": 0.0 * ones, **{f"sensed_d_{k}_m": 5000.0 * ones for k in ("left", "front", "right")},
        **{f"sensed_dpsi_{k}_rad": b * ones for k, b in (("left", -1.0), ("front", 0.0), ("right", 1.0))},
    }
    tables = {
        "uav": np.stack([uav_columns[name] for name in UAV_FIELDS], axis=-1),
        "air": np.stack([air_columns[name] for name in AIR_FIELDS], axis=-1),
        "target": np.stack([target_columns[name] for name in TARGET_FIELDS], axis=-1),
        "threats": np.stack([threat_columns[name] for name in THREAT_FIELDS], axis=-1),
        "threat_radii": np.array([[5000.0, 2000.0], [3000.0, 1000.0]]),
        "sectors": np.where(np.arange(n_steps)[:, None] > 10, [-1, 0, -1], [-1, -1, -1]).astype(np.int16),
        "reward": np.zeros(n_steps), "actions": np.full((n_steps - 1, 1), 0.125, dtype=np.float32),
    }
    events = [
        EpisodeEvent(0, 0.0, "stage", f"Curriculum stage 2: R_det = 2000 m, {stage_note}"),
        EpisodeEvent(11, 11 * dt, "sector_enter", "Threat 1 entered the front sector", 0, "front"),
        EpisodeEvent(n_steps - 1, (n_steps - 1) * dt, "failure", "Failure: inside the cutoff radius of Threat 1", 0),
    ]
    header = EpisodeHeader(
        seed=7, episode_index=3, env_id="redcrl_jsbsim/LRGDE-v0", options={"n_threats": 2},
        scenario=ScenarioSource("scenarios/x.yaml", "0" * 64, "name: x\n",
                                {**load_scenario("lrgde_default").model_dump(mode="json"), "name": "x"}),
        aircraft="f16", ref_lat_deg=REF_LAT, ref_lon_deg=REF_LON, decision_period_s=dt, r_det_m=2000.0, stage=2,
        reason="threat", threat_index=0, software={"redcrl-jsbsim": "0.1.0", "jsbsim": "1.3.3"},
    )
    return Recording(header=header, tables=tables, events=events)


SHORT_SCENARIO = Path(__file__).parent / "data" / "export_short.yaml"


class ThreatSeeker:
    """A policy that turns towards threat 0 until it is inside its cutoff radius: a failure on demand."""

    def __init__(self, env) -> None:
        self.env = env.unwrapped

    def reset(self) -> None:
        pass

    def act(self, obs: np.ndarray, info: dict) -> np.ndarray:
        s = self.env.snapshot()
        threat = s.threats[0]
        bearing = math.atan2(threat.e_m - s.uav_e_m, threat.n_m - s.uav_n_m)
        error = (bearing - s.ownship.yaw_rad + math.pi) % (2 * math.pi) - math.pi
        return np.array([np.clip(3.0 * error, -1.0, 1.0)], dtype=np.float32)


def record_episodes(directory: Path, n_episodes: int, seed: int = 0, stage: int | None = None,
                    seek_threat: bool = False, scenario: str | Path = SHORT_SCENARIO) -> list[Path]:
    """Record a real evaluation (one env, reused across episodes), by default on the short export scenario.

    The scripted guidance mostly succeeds; ``seek_threat`` flies into threat 0 instead.
    """
    from redcrl_jsbsim.env import LRGDEEnv
    from redcrl_jsbsim.export.observers import EpisodeRecorder
    from redcrl_jsbsim.guidance import ScriptedGuidance
    from redcrl_jsbsim.episodes import EpisodeStart, run_episode

    env = LRGDEEnv(scenario)
    try:
        recorder = EpisodeRecorder(directory)
        policy = ThreatSeeker(env) if seek_threat else ScriptedGuidance.for_env(env)
        for i in range(n_episodes):
            run_episode(env, policy, EpisodeStart(i, seed + i, {}, stage), [recorder])
        return recorder.written
    finally:
        env.close()


def metres_between(frame: LocalFrame, lat_a: np.ndarray, lon_a: np.ndarray, lat_b: np.ndarray,
                   lon_b: np.ndarray) -> np.ndarray:
    """Horizontal distance of two positions in the recording's local frame (metres)."""
    return np.hypot((lat_a - lat_b) * frame.m_per_deg_lat, (lon_a - lon_b) * frame.m_per_deg_lon)
