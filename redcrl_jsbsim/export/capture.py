"""From the env to recording tables: flat rows per decision step, tables once per episode.

Each step's ``WorldSnapshot`` is flattened at once into a reused float64
buffer (own-ship | target | sectors), so nothing per step stays alive as
Python objects; the threats' columns are written only when the snapshot's
threats tuple changes (the env reuses it while no threat moves) and filled
forward at the end. That keeps recording within a few percent of an env step
(bench/recording.py). The live MAVLink link converts single snapshots through
the same rows, so a playback and a live link send the same numbers.
"""

from collections.abc import Mapping
from itertools import chain
from typing import Any

import numpy as np

from redcrl_jsbsim.env import contract
from redcrl_jsbsim.env.operator import edit_to_json
from redcrl_jsbsim.env.sensor_errors import Sensed
from redcrl_jsbsim.env.snapshot import EntitySnapshot, ThreatSnapshot, WorldSnapshot
from redcrl_jsbsim.export.events import EpisodeEvent, EventTracker
from redcrl_jsbsim.export.columns import AIR_FIELDS, RADII_FIELDS, TARGET_FIELDS, THREAT_FIELDS, UAV_FIELDS, Frame, frame_at
from redcrl_jsbsim.export.recording import EpisodeHeader, Recording, ScenarioSource
from redcrl_jsbsim.export.software import software_versions
from redcrl_jsbsim.flight import OwnshipState

_OWNSHIP_AFTER_TIME = ("lat_deg", "lon_deg", "alt_m", "roll_rad", "pitch_rad", "yaw_rad", "tas_mps",
                       "v_north_mps", "v_east_mps", "v_down_mps", "nz_g", "alpha_rad", "throttle")
if (OwnshipState._fields[1:] != _OWNSHIP_AFTER_TIME or UAV_FIELDS[1:14] != _OWNSHIP_AFTER_TIME
        or ThreatSnapshot._fields[:7] != EntitySnapshot._fields
        or len(ThreatSnapshot._fields) != len(THREAT_FIELDS) + len(RADII_FIELDS)
        or tuple(f"target_{n}" for n in ("east_m", "north_m", *EntitySnapshot._fields[2:])) != TARGET_FIELDS
        or Sensed._fields[-1] != "reading" or len(AIR_FIELDS) != 3 + len(Sensed._fields[:-1]) + 6):
    raise ImportError("redcrl_jsbsim.export.capture: the env's snapshot fields no longer match the recording columns")

_U, _T, _THREAT_WIDTH = len(UAV_FIELDS), len(TARGET_FIELDS), len(ThreatSnapshot._fields)
_HEAD = _U + _T + 3 + len(AIR_FIELDS)


def head_row(s: WorldSnapshot, distance_m: float) -> tuple[float, ...]:
    """uav (UAV_FIELDS order) | target (TARGET_FIELDS order) | sectors | air (AIR_FIELDS), as one flat tuple."""
    sensed = s.sensed
    r = sensed.reading  # type: ignore[union-attr]
    return (s.t_s, *s.ownship[1:], s.nz_cmd_g, s.uav_e_m, s.uav_n_m, distance_m, *s.target, *s.sectors,
            *s.wind_ned_mps, *sensed[:-1], *r.distance, *r.bearing)  # type: ignore[index]


def threat_row(s: WorldSnapshot) -> tuple[float, ...]:
    """Every threat's snapshot fields (THREAT_FIELDS then RADII_FIELDS), threat after threat."""
    return tuple(chain.from_iterable(s.threats))


def tables_from_rows(head: np.ndarray, threats: np.ndarray, n_threats: int) -> dict[str, np.ndarray]:
    """Split flat rows into the uav/target/threats/threat_radii/sectors tables (copies, contiguous); a threat
    slot that is empty (NaN) on the first row takes its radii from its first row that holds it."""
    n = head.shape[0]
    per_threat = threats.reshape(n, n_threats, _THREAT_WIDTH)
    radii = per_threat[0, :, len(THREAT_FIELDS):]
    if n_threats and np.isnan(radii).any():  # only after operator edits
        first = np.argmax(~np.isnan(per_threat[:, :, -1]), axis=0)
        radii = per_threat[first, np.arange(n_threats), len(THREAT_FIELDS):]
    return {
        "uav": head[:, :_U].copy(),
        "target": head[:, _U:_U + _T].copy(),
        "threats": np.ascontiguousarray(per_threat[:, :, :len(THREAT_FIELDS)]),
        "threat_radii": np.ascontiguousarray(radii),
        "sectors": head[:, _U + _T:_U + _T + 3].astype(np.int16),
        "air": head[:, _U + _T + 3:].copy(),
    }


def frame_from_snapshot(snapshot: WorldSnapshot, distance_m: float) -> Frame:
    """One snapshot as a :class:`Frame`, through the same rows as the recorder's."""
    head = np.array([head_row(snapshot, distance_m)], dtype=np.float64)
    threats = np.array([threat_row(snapshot)], dtype=np.float64).reshape(1, -1)
    return frame_at(tables_from_rows(head, threats, len(snapshot.threats)), 0)


def jsonable_options(options: Mapping[str, Any] | None) -> dict[str, Any]:
    """Reset options as JSON values (paths as strings, numpy scalars as Python numbers)."""
    out: dict[str, Any] = {}
    for key, value in (options or {}).items():
        if isinstance(value, np.generic):
            value = value.item()
        elif value is not None and not isinstance(value, (bool, int, float, str)):
            value = str(value)
        out[str(key)] = value
    return out


class EpisodeCapture:
    """Accumulate one episode of an env (its LRGDE world, :meth:`~redcrl_jsbsim.env.contract.EnvAdapter.world`)
    into a :class:`Recording`.

    The row buffers are sized for the scenario's longest episode and reused
    across episodes; they grow (doubling) should an episode run longer.
    """

    def __init__(self) -> None:
        self._tracker = EventTracker()
        self._header: EpisodeHeader | None = None
        self._head = np.empty((0, _HEAD))
        self._threats = np.empty((0, 0))
        self._written = np.empty(0, dtype=bool)  # row i holds threat columns
        self._last_threats: tuple | None = None
        self._n = 0
        self._n_threats = 0
        self._actions: list[list[float]] = []
        self._action_dtype = np.dtype(np.float32)  # the policy's, from its first action
        self._rewards: list[float] = []
        self._events: list[EpisodeEvent] = []
        self._scenario: tuple[Any, ScenarioSource] | None = None
        self._world: Any = None

    def _scenario_source(self, scenario: Any) -> ScenarioSource:
        """Read and dump the scenario once per scenario object, not once per episode."""
        if self._scenario is None or self._scenario[0] is not scenario:
            self._scenario = (scenario, ScenarioSource.from_scenario(scenario))
        return self._scenario[1]

    def begin(self, env: Any, info: Mapping[str, Any], seed: int | None, episode_index: int,
              options: Mapping[str, Any] | None, env_id: str, stage: int | None = None) -> None:
        """Call right after ``env.reset``."""
        adapter = contract.adapter_for(env)
        core = self._world = adapter.world()
        snapshot = core.snapshot()
        scenario = core.scenario
        self._header = EpisodeHeader(
            seed=seed, episode_index=episode_index, env_id=env_id, options=jsonable_options(options),
            scenario=self._scenario_source(scenario), aircraft=core.flight.spec.name,
            ref_lat_deg=snapshot.ref_lat_deg, ref_lon_deg=snapshot.ref_lon_deg,
            decision_period_s=scenario.timing.decision_period_s, r_det_m=contract.r_det_m(info), stage=stage,
            software=software_versions(),
        )
        self._n_threats = len(snapshot.threats)
        rows, width = scenario.max_steps + 1, self._n_threats * _THREAT_WIDTH
        if self._head.shape[0] < rows or self._threats.shape[1] != width:
            self._head = np.empty((rows, _HEAD))
            self._threats = np.empty((rows, width))
            self._written = np.empty(rows, dtype=bool)
        self._n = 0
        self._last_threats = None
        self._append(snapshot, contract.distance_m(info))
        self._actions, self._rewards = [], []
        self._events = self._tracker.reset(adapter, snapshot.t_s, info, stage)

    def add(self, env: Any, action: Any, reward: float, info: Mapping[str, Any]) -> None:
        """Call right after ``env.step(action)``."""
        snapshot = self._world.snapshot()
        self._append(snapshot, contract.distance_m(info))
        action = np.asarray(action)
        self._actions.append(action.tolist())  # exact for every float dtype; the dtype is kept beside
        self._action_dtype = action.dtype
        self._rewards.append(float(reward))
        edits = self._world.edits
        if len(edits) != len(self._header.edits):  # type: ignore[union-attr]
            self._header.edits = [{"step": step, **edit_to_json(e)} for step, e in edits]  # type: ignore[union-attr]
        events = self._tracker.step(snapshot.step, snapshot.t_s, info)
        if events:
            self._events.extend(events)
            if info.get(contract.REASON) is not None:
                self._header.reason = info[contract.REASON]  # type: ignore[union-attr]
                self._header.threat_index = contract.threat_index(info)  # type: ignore[union-attr]

    def _append(self, snapshot: WorldSnapshot, distance_m: float) -> None:
        n = self._n
        if n == self._head.shape[0]:
            self._head = np.concatenate([self._head, np.empty_like(self._head)])
            self._threats = np.concatenate([self._threats, np.empty_like(self._threats)])
            self._written = np.concatenate([self._written, np.empty_like(self._written)])
        self._head[n] = head_row(snapshot, distance_m)
        changed = snapshot.threats is not self._last_threats
        if changed:
            row = threat_row(snapshot)
            if len(row) != self._threats.shape[1]:  # the operator changed the threats
                row = self._fit_threat_row(row)
            self._threats[n] = row
            self._last_threats = snapshot.threats
        self._written[n] = changed
        self._n = n + 1

    def _fit_threat_row(self, row: tuple[float, ...]) -> tuple[float, ...]:
        """Widen the threat buffer to ``row`` (new slots NaN so far) or pad ``row`` with NaN to the buffer."""
        width = self._threats.shape[1]
        if len(row) > width:
            wider = np.full((self._threats.shape[0], len(row)), np.nan)
            wider[:, :width] = self._threats
            self._threats, width = wider, len(row)
            self._n_threats = width // _THREAT_WIDTH
        return row + (np.nan,) * (width - len(row))

    def recording(self) -> Recording:
        if self._header is None:
            raise RuntimeError("EpisodeCapture.recording() before begin()")
        n = self._n
        last_written = np.maximum.accumulate(np.where(self._written[:n], np.arange(n), 0))
        tables = tables_from_rows(self._head[:n], self._threats[last_written], self._n_threats)
        tables["reward"] = np.concatenate(([0.0], np.asarray(self._rewards, dtype=np.float64)))
        actions = np.array(self._actions, dtype=self._action_dtype)  # the policy's dtype: bit-identical re-runs
        tables["actions"] = actions.reshape(len(self._actions), -1) if self._actions else actions.reshape(0, 1)
        return Recording(header=self._header, tables=tables, events=list(self._events))
