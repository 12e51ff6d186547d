"""Tacview ACMI 2.2 export of a recorded episode, as text (.txt.acmi) or zipped (.zip.acmi).

Objects (ids are hexadecimal, no prefix): the UAV ``100`` as ``Air+FixedWing``
with ``T=lon|lat|alt|roll|pitch|yaw`` plus TAS (true airspeed), AOA, throttle,
the commanded / achieved n_z, the ground speed and the wind at the UAV (speed
and the direction it blows from, degrees) as properties (visible in Tacview's
raw telemetry window);
the target ``200`` as a ``Ground+Vehicle``; threat i as ``30i`` (hex), a
``Ground+AntiAircraft`` whose ``Radius`` and ``EngagementRange`` are the
influence radius and ``EngagementRange2`` the cutoff radius, so Tacview draws
both spheres. Longitudes and latitudes are offsets from ``ReferenceLongitude``
/ ``ReferenceLatitude`` (7 decimals, about 1 cm). Events go on object 0 as
``Event=Bookmark`` (stage, outcome), ``Event=Message`` (sector changes) and
``Event=Destroyed`` (the UAV entered a cutoff radius).
"""

from __future__ import annotations

import io
import zipfile
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.env.snapshot import threat_label
from redcrl_jsbsim.export.events import EpisodeEvent
from redcrl_jsbsim.export.recording import Recording
from redcrl_jsbsim.export.software import describe_software

TEXT_SUFFIX = ".txt.acmi"
ZIP_SUFFIX = ".zip.acmi"
UAV_ID = 0x100
TARGET_ID = 0x200
THREAT_ID0 = 0x300
REFERENCE_DATE = "2024-06-21"
"""A fixed date keeps exports deterministic; the hour is local solar noon at the reference longitude."""


def object_id(index: int) -> str:
    return format(index, "x")


def threat_id(index: int) -> int:
    return THREAT_ID0 + index


def escape_text(text: str) -> str:
    """ACMI text escaping: backslash and comma get a backslash, a newline is written as backslash-newline."""
    return text.replace("\r", "").replace("\\", "\\\\").replace(",", "\\,").replace("\n", "\\\n")


def reference_time(ref_lon_deg: float) -> str:
    """ISO UTC time of local solar noon on REFERENCE_DATE, so the playback is in daylight."""
    seconds = round((12.0 - ref_lon_deg / 15.0) * 3600.0) % 86400
    hours, rest = divmod(int(seconds), 3600)
    return f"{REFERENCE_DATE}T{hours:02d}:{rest // 60:02d}:{rest % 60:02d}Z"


def acmi_lines(recording: Recording) -> Iterator[str]:
    """The file's lines, without line ends (a newline inside escaped text is part of its line)."""
    header, steps = acmi_frames(recording)
    yield from header
    for lines in steps:
        yield from lines


def acmi_frames(recording: Recording, writer: AcmiWriter | None = None) -> tuple[list[str], Iterator[list[str]]]:
    """(header lines, the lines of each step in turn): the file in parts, for streaming; ``writer``: a fresh
    :class:`AcmiWriter` of the recording's reference to watch (a live playback asks it for the state)."""
    h = recording.header
    writer = writer or AcmiWriter(h.ref_lat_deg, h.ref_lon_deg, h.aircraft)
    outcome = h.reason or "no outcome"
    header = writer.header_lines(
        f"REDCRL episode {h.episode_index}: {Path(h.scenario.path).stem}, seed {h.seed}, {outcome}",
        describe_software(h.software), "redcrl_jsbsim.export.acmi",
        (f"Aircraft {h.aircraft}, {recording.n_threats} threats, R_det {h.r_det_m:.0f} m\n"
         f"Scenario {h.scenario.path} (sha256 {h.scenario.sha256[:12]})"))
    return header, _step_lines(recording, writer)


def _step_lines(recording: Recording, writer: AcmiWriter) -> Iterator[list[str]]:
    a = recording.columns()
    derived = derived_columns(a)
    moving = [bool(np.nanmax(a["threat_east_m"][:, k]) > np.nanmin(a["threat_east_m"][:, k])
                   or np.nanmax(a["threat_north_m"][:, k]) > np.nanmin(a["threat_north_m"][:, k]))
              for k in range(recording.n_threats)]
    radii = list(zip(a["threat_radius_m"].tolist(), a["threat_cutoff_m"].tolist()))
    events_by_step = _events_by_step(recording.events)
    for i in range(recording.n_steps):
        row = {name: column[i] for name, column in a.items() if name not in _PER_EPISODE}
        yield writer.frame_lines(row, {name: column[i] for name, column in derived.items()},
                                 radii, moving, events_by_step.get(i, ()))


_PER_EPISODE = frozenset({"threat_radius_m", "threat_cutoff_m"})


def derived_columns(a) -> dict[str, np.ndarray]:
    """Ground speed, wind speed / direction (from, degrees) and the yaws in degrees, of columns or one row."""
    return {
        "wind_speed": np.hypot(a["wind_north_mps"], a["wind_east_mps"]),
        "wind_from": (np.degrees(np.arctan2(-a["wind_east_mps"], -a["wind_north_mps"])) % 360.0).round(1) % 360.0,
        "ground_speed": np.hypot(a["v_north_mps"], a["v_east_mps"]),
        "target_yaw": np.degrees(a["target_heading_rad"]) % 360.0,
        "threat_yaw": np.degrees(a["threat_heading_rad"]) % 360.0,
    }


class AcmiWriter:
    """ACMI 2.2 lines, one decision step at a time (the file export and the live Tacview stream share it).

    Only what changed is written (an object's T when it moved); an object's
    static properties go with its first line; a threat slot that empties (NaN
    after an operator edit) is removed (``-id``) and comes back with its
    properties. :meth:`state_lines` is everything a viewer that joins now needs.
    """

    def __init__(self, ref_lat_deg: float, ref_lon_deg: float, aircraft: str) -> None:
        self.ref_lat_deg, self.ref_lon_deg, self.aircraft = ref_lat_deg, ref_lon_deg, aircraft
        self._last: dict[int, str] = {}  # object id -> its last T
        self._static: dict[int, str] = {}  # object id -> the static properties it was introduced with
        self._dynamic = ""
        self.time_s = 0.0

    def header_lines(self, title: str, source: str, recorder: str, briefing: str) -> list[str]:
        globals_ = {
            "ReferenceTime": reference_time(self.ref_lon_deg),
            "ReferenceLongitude": f"{self.ref_lon_deg:.7f}",
            "ReferenceLatitude": f"{self.ref_lat_deg:.7f}",
            "Title": title, "DataSource": source, "DataRecorder": recorder,
            "Category": "Reinforcement-learning guidance episode", "Briefing": briefing,
        }
        return ["FileType=text/acmi/tacview", "FileVersion=2.2",
                *(f"0,{key}={escape_text(value)}" for key, value in globals_.items())]

    def state_lines(self) -> list[str]:
        """A time frame with every object as it is now, its static properties included."""
        lines = [f"#{self.time_s:.3f}"]
        for obj, t in self._last.items():
            dynamic = f",{self._dynamic}" if obj == UAV_ID else ""
            lines.append(f"{object_id(obj)},T={t}{dynamic}{self._static[obj]}")
        return lines

    def remove_all(self) -> list[str]:
        """Remove every object (a new episode follows on the same stream)."""
        lines = [f"-{object_id(obj)}" for obj in self._last]
        self._last.clear()
        self._static.clear()
        return lines

    def frame_lines(self, row, derived, radii, moving, events=(), time_offset_s: float = 0.0) -> list[str]:
        """The lines of one step: ``row`` one recording row by column name (threat columns per threat),
        ``derived`` :func:`derived_columns` of it, ``radii`` (influence, cutoff) and ``moving`` per threat."""
        self.time_s = float(row["t_s"]) + time_offset_s
        lines = [f"#{self.time_s:.3f}"]
        d = derived
        uav_t = self._transform(row["lon_deg"], row["lat_deg"], row["alt_m"], np.degrees(row["roll_rad"]),
                                np.degrees(row["pitch_rad"]), np.degrees(row["yaw_rad"]) % 360.0)
        self._dynamic = (
            f"TAS={row['tas_mps']:.2f},AOA={np.degrees(row['alpha_rad']):.2f},Throttle={row['throttle']:.3f},"
            f"CommandedNz={row['nz_cmd_g']:.4f},AchievedNz={row['nz_g']:.4f},GroundSpeed={d['ground_speed']:.2f},"
            f"WindSpeed={d['wind_speed']:.2f},WindDirection={d['wind_from']:.1f}")
        lines.append(self._object(UAV_ID, uav_t, lambda: f",Type=Air+FixedWing,Name="
                                  f"{escape_text(self.aircraft.upper())},CallSign=UAV,Color=Blue,Coalition=Allies",
                                  self._dynamic, always=True))
        tgt_t = self._transform(row["target_lon_deg"], row["target_lat_deg"], row["target_alt_m"], 0.0, 0.0,
                                d["target_yaw"])
        lines.append(self._object(TARGET_ID, tgt_t, lambda: _TARGET_PROPERTIES))
        for k in range(len(radii)):
            obj = threat_id(k)
            if not np.isfinite(row["threat_lat_deg"][k]):
                if obj in self._last:
                    lines.append(f"-{object_id(obj)}")
                    del self._last[obj], self._static[obj]
                continue
            thr_t = self._transform(row["threat_lon_deg"][k], row["threat_lat_deg"][k], row["threat_alt_m"][k],
                                    0.0, 0.0, d["threat_yaw"][k])
            lines.append(self._object(obj, thr_t, lambda: _threat_properties(k, *radii[k], moving[k])))
        for event in events:
            lines.extend(_event_lines(event))
        return [line for line in lines if line]

    def _object(self, obj: int, t: str, static: Callable[[], str], dynamic: str = "", always: bool = False) -> str:
        """The object's line, or '' when nothing about it changed; ``static()`` is asked for a new object only."""
        new = obj not in self._last
        if not (new or always or self._last[obj] != t):
            return ""
        self._last[obj] = t
        if not new:
            return f"{object_id(obj)},T={t}" + (f",{dynamic}" if dynamic else "")
        self._static[obj] = props = static()
        return f"{object_id(obj)},T={t}" + (f",{dynamic}" if dynamic else "") + props

    def _transform(self, lon: float, lat: float, alt: float, roll: float, pitch: float, yaw: float) -> str:
        """One T form for every object (6 components) so Tacview never has to upgrade a representation."""
        return (f"{lon - self.ref_lon_deg:.7f}|{lat - self.ref_lat_deg:.7f}|{alt:.2f}"
                f"|{roll:.2f}|{pitch:.2f}|{yaw:.2f}")


_TARGET_PROPERTIES = ",Type=Ground+Vehicle,Name=Target,Color=Green,Coalition=Allies"


def _threat_properties(k: int, radius: float, cutoff: float, moving: bool) -> str:
    kind = "Ground+AntiAircraft" if moving else "Ground+Static+AntiAircraft"
    label = escape_text(f"influence {radius:.0f} m, cutoff {cutoff:.0f} m")
    return (f",Type={kind},Name={threat_label(k)},Color=Red,Coalition=Enemies,"
            f"Radius={radius:.1f},EngagementRange={radius:.1f},EngagementRange2={cutoff:.1f},Label={label}")


def _events_by_step(events: list[EpisodeEvent]) -> dict[int, list[EpisodeEvent]]:
    grouped: dict[int, list[EpisodeEvent]] = {}
    for event in events:
        grouped.setdefault(event.step, []).append(event)
    return grouped


def _bookmark(uav: str, event: EpisodeEvent, text: str) -> Iterator[str]:
    yield f"0,Event=Bookmark|{uav}|{text}"


def _destroyed(uav: str, event: EpisodeEvent, text: str) -> Iterator[str]:
    yield f"0,Event=Bookmark|{uav}|{object_id(threat_id(event.threat))}|{text}"
    yield f"0,Event=Destroyed|{uav}|"


def _message(uav: str, event: EpisodeEvent, text: str) -> Iterator[str]:
    yield f"0,Event=Message|{uav}|{object_id(threat_id(event.threat))}|{text}"


_EVENT_LINES = {"stage": _bookmark, "success": _bookmark, "takeover": _bookmark, "failure": _destroyed}
"""ACMI lines per event kind; any other kind (a threat's sensing events) is a message."""


def _event_lines(event: EpisodeEvent) -> Iterator[str]:
    text = escape_text(event.text.replace("|", "/"))  # '|' separates the event's fields
    return _EVENT_LINES.get(event.kind, _message)(object_id(UAV_ID), event, text)


def acmi_text(recording: Recording) -> str:
    return "\n".join(acmi_lines(recording)) + "\n"


def write_acmi(recording: Recording, path: str | Path) -> Path:
    """Write ``path`` as text or zip depending on its suffix; the zip holds exactly one text file."""
    path = Path(path)
    name = path.name.lower()
    if not (name.endswith(TEXT_SUFFIX) or name.endswith(ZIP_SUFFIX)) or name in (TEXT_SUFFIX, ZIP_SUFFIX):
        raise ConfigError(str(path), "--acmi", f"a file name ending in {TEXT_SUFFIX} or {ZIP_SUFFIX}")
    data = acmi_text(recording).encode("utf-8")
    if name.endswith(TEXT_SUFFIX):
        return write_atomically(path, lambda handle: handle.write(data))
    member = path.name[: -len(ZIP_SUFFIX)] + TEXT_SUFFIX

    def write_zip(handle: io.BufferedIOBase) -> None:
        with zipfile.ZipFile(handle, "w", compression=zipfile.ZIP_DEFLATED) as archive:
            info = zipfile.ZipInfo(member, date_time=(2024, 6, 21, 12, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, data)

    return write_atomically(path, write_zip)  # type: ignore[arg-type]
