"""Episode recordings: the file format (one compact, self-describing file per episode).

File format ``redcrl-episode`` version 2: one ``.npz`` file per episode (a zip
of ``.npy`` arrays, deflate-compressed except ``uav``), readable without this package by
``numpy.load(path, allow_pickle=False)``:

- ``header``: a 0-d unicode array holding one JSON object (see
  :class:`EpisodeHeader`): format name and version, seed, episode index, env id,
  the reset options, the scenario (file path, SHA-256 and text of the file, and
  the fully resolved, validated scenario, ``base:`` files merged in, so the
  episode can be re-simulated after the files changed or on another machine),
  aircraft, reference latitude/longitude of the local ENU frame, decision
  period, R_det and curriculum stage, outcome, software versions, the
  ``events`` list (:class:`~redcrl_jsbsim.export.events.EpisodeEvent`),
  ``columns``: the column names of the tables below, and, only when an
  operator edited the episode, ``edits``: ``[{"step": i, "kind": ...}, ...]``
  (:mod:`redcrl_jsbsim.env.operator`, applied before action i), which
  re-simulation hands in again at the same decisions.
- ``uav`` (N, len(UAV_FIELDS)), ``target`` (N, len(TARGET_FIELDS)) and
  ``threats`` (N, K, len(THREAT_FIELDS)), float64: one row per decision step;
  row 0 is the state after reset, row i the state after the i-th action.
  Angles in radians, lengths in metres, yaw and headings = true heading
  (0 = north, clockwise), n_z in g with positive = right, ``t_s`` = decisions
  x decision period, east/north in the scenario's local ENU frame.
- ``threat_radii`` (K, 2): influence and cutoff radius of each threat. After
  operator edits K is the most threats the episode had; a threat slot that is
  empty on a row holds NaN there, and its radii are those of its first row.
- ``sectors`` (N, 3) int16: threat index in the (left, front, right) sector, -1 empty.
- ``air`` (N, len(AIR_FIELDS)): the wind at the UAV and what the agent sensed
  (see :mod:`redcrl_jsbsim.export.columns`). New in version 2; a version-1 file
  (still air, perfect sensors) loads with zero wind and NaN sensed values.
- ``reward`` (N,): the reward of the step that led to each row (row 0: 0).
- ``actions`` (N - 1, action_dim), in the dtype the policy produced: the exact
  actions to feed ``env.step`` again after ``env.reset(seed, options)``.

In memory, :class:`Recording` gives every column by name: ``rec["lat_deg"]``
(N,), ``rec["threat_east_m"]`` (N, K), ``rec["threat_cutoff_m"]`` (K,).
"""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.columns import (AIR_FIELDS, COLUMNS, COLUMNS_V1, RADII_FIELDS, TARGET_FIELDS,
                                          THREAT_FIELDS, UAV_FIELDS, Frame, frame_at)
from redcrl_jsbsim.export.events import EpisodeEvent
from redcrl_jsbsim.export.header_checks import check_edits, check_header_types, parse_events
from redcrl_jsbsim.scenario import validate_scenario

FORMAT_NAME = "redcrl-episode"
FORMAT_VERSION = 2
READABLE_VERSIONS = (1, 2)  #: version 1 had no ``air`` table (always still air, perfect sensors)

_STORED_TABLES = frozenset({"uav"})
OPTIONAL_KEYS = frozenset({"edits"})
FINITE_TABLES = ("uav", "target", "threat_radii", "reward", "actions")
"""Tables whose every number is finite (``air`` holds NaN where a sensor saw nothing, ``threats`` in a slot that
is empty on a row: the whole slot, see :func:`_check_threat_slots`)."""
_COLUMN_INDEX: dict[str, tuple[str, int]] = {
    name: (table, i) for table, names in COLUMNS.items() for i, name in enumerate(names)
}


@dataclass(frozen=True)
class ScenarioSource:
    """The scenario as it was when the episode ran: the file for people, ``resolved`` for re-simulation."""

    path: str
    sha256: str
    text: str
    resolved: dict[str, Any]

    @classmethod
    def from_scenario(cls, scenario: Any) -> ScenarioSource:
        """From a loaded :class:`~redcrl_jsbsim.scenario.Scenario` (``source`` may be None if built in code)."""
        path = scenario.source
        text = Path(path).read_text(encoding="utf-8") if path is not None else ""
        return cls(path=str(path) if path is not None else "", sha256=hashlib.sha256(text.encode("utf-8")).hexdigest(),
                   text=text, resolved=scenario.model_dump(mode="json"))


@dataclass
class EpisodeHeader:
    """Everything about an episode that is not a per-step array."""

    seed: int | None
    episode_index: int
    env_id: str
    options: dict[str, Any]
    scenario: ScenarioSource
    aircraft: str
    ref_lat_deg: float
    ref_lon_deg: float
    decision_period_s: float
    r_det_m: float
    stage: int | None = None
    reason: str | None = None
    threat_index: int = -1
    software: dict[str, str] = field(default_factory=dict)
    edits: list[dict[str, Any]] = field(default_factory=list)
    """Operator edits, ``{"step": i, **edit_to_json(edit)}`` (written only when there are any)."""

    def to_json(self) -> dict[str, Any]:
        """A shallow view for json.dumps (dataclasses.asdict would deep-copy the resolved scenario)."""
        data = {f.name: getattr(self, f.name) for f in fields(self)}
        data["scenario"] = vars(self.scenario)
        if not self.edits:  # an unedited episode's file stays what it was before edits existed
            del data["edits"]
        return data

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> EpisodeHeader:
        values = dict(data)
        values["scenario"] = ScenarioSource(**values["scenario"])
        return cls(**values)


@dataclass
class Recording:
    """One episode: header, tables (see the module docstring) and events; columns by name with ``rec[name]``."""

    header: EpisodeHeader
    tables: dict[str, np.ndarray]
    events: list[EpisodeEvent]

    def __getitem__(self, name: str) -> np.ndarray:
        where = _COLUMN_INDEX.get(name)
        if where is None:
            return self.tables[name]
        table, i = where
        return self.tables[table][..., i]

    @property
    def n_steps(self) -> int:
        """Rows (decision steps including the reset state)."""
        return int(self.tables["uav"].shape[0])

    @property
    def n_threats(self) -> int:
        return int(self.tables["threat_radii"].shape[0])

    def columns(self) -> dict[str, np.ndarray]:
        """Every recorded quantity by name (the actions excluded: they are the input)."""
        named = {name: self[name] for name in _COLUMN_INDEX}
        return {**named, "sectors": self.tables["sectors"], "reward": self.tables["reward"]}

    def frame(self, i: int) -> Frame:
        """Row ``i`` as a :class:`Frame`, the form the MAVLink link sends."""
        return frame_at(self.tables, i)


def save_recording(recording: Recording, path: str | Path) -> Path:
    """Write ``recording`` to ``path`` (.npz) atomically."""
    header = {"format": FORMAT_NAME, "version": FORMAT_VERSION, **recording.header.to_json(),
              "n_steps": recording.n_steps, "columns": COLUMNS,
              "events": [e.to_json() for e in recording.events]}
    payload = {"header": np.array(json.dumps(header, allow_nan=True, sort_keys=True)), **recording.tables}
    # np.savez's layout (one .npy per array), built in memory and written in one go. The full-precision
    # own-ship table hardly compresses (about 10 %) yet would be most of the deflate time, so it is
    # stored; the others (mostly constant positions, the header text) deflate at the fastest level.
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, value in payload.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=False)
            compression = zipfile.ZIP_STORED if name in _STORED_TABLES else zipfile.ZIP_DEFLATED
            archive.writestr(zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0)), member.getbuffer(),
                             compress_type=compression, compresslevel=1)
    data = buffer.getbuffer()
    return write_atomically(path, lambda handle: handle.write(data))


def load_recording(path: str | Path) -> Recording:
    """Read a recording; anything that is not a complete version-1 or -2 episode file is a ConfigError."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(path, None, "episode recording not found (expected a .npz file written by --record)")
    try:
        with np.load(path, allow_pickle=False) as data:
            contents = {name: data[name] for name in data.files}
    except Exception as exc:  # numpy raises many kinds for a damaged zip
        why = f"{exc.__class__.__name__}: {exc}"
        raise ConfigError(path, None, f"not a readable .npz episode recording ({why})") from None
    header, version = _parse_header(path, contents.pop("header", None))
    events = parse_events(path, header.pop("events"))
    n_steps = header.pop("n_steps")
    columns = header.pop("columns")
    expected = COLUMNS if version == FORMAT_VERSION else COLUMNS_V1
    if columns != {name: list(names) for name, names in expected.items()}:
        raise ConfigError(path, "header.columns", f"the version-{version} columns {expected}")
    if version == 1 and isinstance(contents.get("uav"), np.ndarray):
        air = np.full((contents["uav"].shape[0], len(AIR_FIELDS)), np.nan)
        air[:, :3] = 0.0
        contents["air"] = air
    _check_tables(path, contents, n_steps)
    validate_scenario(header["scenario"]["resolved"], f"{path}: header.scenario.resolved")  # always, not only to verify
    return Recording(header=EpisodeHeader.from_json(header), tables=contents, events=events)


def _parse_header(path: Path, raw: np.ndarray | None) -> tuple[dict[str, Any], int]:
    if raw is None or raw.shape != () or raw.dtype.kind != "U":
        raise ConfigError(path, "header", "a JSON header array (file not written by redcrl_jsbsim --record)")
    try:
        header = json.loads(str(raw))
    except json.JSONDecodeError as exc:
        raise ConfigError(path, "header", f"valid JSON ({exc})") from None
    if not isinstance(header, dict):
        raise ConfigError(path, "header", f"a JSON object, got {type(header).__name__}")
    if header.get("format") != FORMAT_NAME:
        raise ConfigError(path, "header.format", f"'{FORMAT_NAME}', got {header.get('format')!r}")
    version = header.get("version")
    if type(version) is not int or version not in READABLE_VERSIONS:
        raise ConfigError(path, "header.version", f"one of {READABLE_VERSIONS}, got {version!r}")
    del header["format"], header["version"]
    expected = {f.name for f in EpisodeHeader.__dataclass_fields__.values()} | {"events", "n_steps", "columns"}
    missing = expected - header.keys() - OPTIONAL_KEYS
    if missing:
        raise ConfigError(path, "header", f"the keys {sorted(missing)} (missing)")
    unknown = header.keys() - expected
    if unknown:
        raise ConfigError(path, "header", f"only the version-{version} keys; unknown {sorted(unknown)}")
    check_header_types(path, header)
    check_edits(path, header.setdefault("edits", []))
    return header, version


def _check_tables(path: Path, tables: Mapping[str, np.ndarray], n_steps: int) -> None:
    """Shapes agree with each other and with the header, so exporters can index without checks."""
    radii = tables.get("threat_radii")
    if radii is None or radii.ndim != 2:
        raise ConfigError(path, "threat_radii", f"a (K, {len(RADII_FIELDS)}) array")
    k = radii.shape[0]
    shapes = {"uav": (n_steps, len(UAV_FIELDS)), "target": (n_steps, len(TARGET_FIELDS)),
              "threats": (n_steps, k, len(THREAT_FIELDS)), "threat_radii": (k, len(RADII_FIELDS)),
              "sectors": (n_steps, 3), "reward": (n_steps,), "air": (n_steps, len(AIR_FIELDS))}
    for name, shape in shapes.items():
        if name not in tables:
            raise ConfigError(path, name, "a per-episode array (missing)")
        if tables[name].shape != shape:
            raise ConfigError(path, name, f"shape {shape}, got {tables[name].shape}")
    actions = tables.get("actions")
    if actions is None or actions.ndim != 2 or actions.shape[0] != max(n_steps - 1, 0):
        got = None if actions is None else actions.shape
        raise ConfigError(path, "actions", f"shape ({max(n_steps - 1, 0)}, action_dim), got {got}")
    if n_steps < 1:
        raise ConfigError(path, "uav", "at least one row")
    for name in FINITE_TABLES:
        values = tables[name]
        if values.dtype.kind not in "fiu":
            raise ConfigError(path, name, f"an array of numbers, got dtype {values.dtype}")
        bad = np.argwhere(~np.isfinite(values))
        if bad.size:
            raise ConfigError(path, name, f"finite numbers, got {values[tuple(bad[0])]} at index {bad[0].tolist()}")
    if (tables["threat_radii"] <= 0).any() or (np.diff(tables["uav"][:, 0]) < 0).any():
        raise ConfigError(path, "threat_radii / uav.t_s", "radii > 0 and time stamps that never go back")
    _check_threat_slots(path, tables["threats"])


def _check_threat_slots(path: Path, threats: np.ndarray) -> None:
    """Each threat slot of a row is finite, or NaN as a whole (empty after operator edits); never inf."""
    if threats.dtype.kind != "f":
        raise ConfigError(path, "threats", f"an array of numbers, got dtype {threats.dtype}")
    nan = np.isnan(threats)
    bad = np.argwhere(np.isinf(threats) | (nan & ~nan.all(axis=-1, keepdims=True)))
    if bad.size:
        raise ConfigError(path, "threats", f"finite numbers (or a slot NaN as a whole), got "
                                           f"{threats[tuple(bad[0])]} at index {bad[0].tolist()}")
