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
from collections.abc import Iterator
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
    """ISO UTC time of local solar noon on REFERENCE_DATE, so the replay is in daylight."""
    seconds = round((12.0 - ref_lon_deg / 15.0) * 3600.0) % 86400
    hours, rest = divmod(int(seconds), 3600)
    return f"{REFERENCE_DATE}T{hours:02d}:{rest // 60:02d}:{rest % 60:02d}Z"


def acmi_lines(recording: Recording) -> Iterator[str]:
    """The file's lines, without line ends (a newline inside escaped text is part of its line)."""
    h = recording.header
    a = recording.columns()
    yield "FileType=text/acmi/tacview"
    yield "FileVersion=2.2"
    outcome = h.reason or "no outcome"
    scenario_name = Path(h.scenario.path).stem
    globals_ = {
        "ReferenceTime": reference_time(h.ref_lon_deg),
        "ReferenceLongitude": f"{h.ref_lon_deg:.7f}",
        "ReferenceLatitude": f"{h.ref_lat_deg:.7f}",
        "Title": f"REDCRL episode {h.episode_index}: {scenario_name}, seed {h.seed}, {outcome}",
        "DataSource": describe_software(h.software),
        "DataRecorder": "redcrl_jsbsim.export.acmi",
        "Category": "Reinforcement-learning guidance episode",
        "Briefing": (f"Aircraft {h.aircraft}, {recording.n_threats} threats, R_det {h.r_det_m:.0f} m\n"
                     f"Scenario {h.scenario.path} (sha256 {h.scenario.sha256[:12]})"),
    }
    for key, value in globals_.items():
        yield f"0,{key}={escape_text(value)}"

    wind_speed = np.hypot(a["wind_north_mps"], a["wind_east_mps"])
    wind_from = (np.degrees(np.arctan2(-a["wind_east_mps"], -a["wind_north_mps"])) % 360.0).round(1) % 360.0
    ground_speed = np.hypot(a["v_north_mps"], a["v_east_mps"])
    target_yaw = np.degrees(a["target_heading_rad"]) % 360.0
    threat_yaw = np.degrees(a["threat_heading_rad"]) % 360.0
    last_written: dict[int, str] = {}
    events_by_step = _events_by_step(recording.events)
    for i in range(recording.n_steps):
        yield f"#{a['t_s'][i]:.3f}"
        uav_t = _transform(h, a["lon_deg"][i], a["lat_deg"][i], a["alt_m"][i],
                           np.degrees(a["roll_rad"][i]), np.degrees(a["pitch_rad"][i]),
                           np.degrees(a["yaw_rad"][i]) % 360.0)
        dynamic = (f"TAS={a['tas_mps'][i]:.2f},AOA={np.degrees(a['alpha_rad'][i]):.2f},Throttle={a['throttle'][i]:.3f},"
                   f"CommandedNz={a['nz_cmd_g'][i]:.4f},AchievedNz={a['nz_g'][i]:.4f},"
                   f"GroundSpeed={ground_speed[i]:.2f},WindSpeed={wind_speed[i]:.2f},WindDirection={wind_from[i]:.1f}")
        static = "" if i else (f",Type=Air+FixedWing,Name={escape_text(h.aircraft.upper())},CallSign=UAV,"
                               "Color=Blue,Coalition=Allies")
        yield f"{object_id(UAV_ID)},T={uav_t},{dynamic}{static}"

        tgt_t = _transform(h, a["target_lon_deg"][i], a["target_lat_deg"][i], a["target_alt_m"][i],
                           0.0, 0.0, target_yaw[i])
        if last_written.get(TARGET_ID) != tgt_t:
            last_written[TARGET_ID] = tgt_t
            static = "" if i else ",Type=Ground+Vehicle,Name=Target,Color=Green,Coalition=Allies"
            yield f"{object_id(TARGET_ID)},T={tgt_t}{static}"

        for k in range(recording.n_threats):
            thr_t = _transform(h, a["threat_lon_deg"][i, k], a["threat_lat_deg"][i, k], a["threat_alt_m"][i, k],
                               0.0, 0.0, threat_yaw[i, k])
            if last_written.get(threat_id(k)) == thr_t:
                continue
            last_written[threat_id(k)] = thr_t
            yield f"{object_id(threat_id(k))},T={thr_t}" + ("" if i else _threat_properties(recording, k))

        for event in events_by_step.get(i, ()):
            yield from _event_lines(event)


def _transform(h, lon: float, lat: float, alt: float, roll: float, pitch: float, yaw: float) -> str:
    """One T form for every object (6 components) so Tacview never has to upgrade a representation."""
    return (f"{lon - h.ref_lon_deg:.7f}|{lat - h.ref_lat_deg:.7f}|{alt:.2f}"
            f"|{roll:.2f}|{pitch:.2f}|{yaw:.2f}")


def _threat_properties(recording: Recording, k: int) -> str:
    radius = float(recording["threat_radius_m"][k])
    cutoff = float(recording["threat_cutoff_m"][k])
    moving = np.ptp(recording["threat_east_m"][:, k]) > 0 or np.ptp(recording["threat_north_m"][:, k]) > 0
    kind = "Ground+AntiAircraft" if moving else "Ground+Static+AntiAircraft"
    label = escape_text(f"influence {radius:.0f} m, cutoff {cutoff:.0f} m")
    return (f",Type={kind},Name={threat_label(k)},Color=Red,Coalition=Enemies,"
            f"Radius={radius:.1f},EngagementRange={radius:.1f},EngagementRange2={cutoff:.1f},Label={label}")


def _events_by_step(events: list[EpisodeEvent]) -> dict[int, list[EpisodeEvent]]:
    grouped: dict[int, list[EpisodeEvent]] = {}
    for event in events:
        grouped.setdefault(event.step, []).append(event)
    return grouped


def _event_lines(event: EpisodeEvent) -> Iterator[str]:
    uav = object_id(UAV_ID)
    text = escape_text(event.text.replace("|", "/"))  # '|' separates the event's fields
    if event.kind in ("stage", "success", "takeover"):
        yield f"0,Event=Bookmark|{uav}|{text}"
    elif event.kind == "failure":
        yield f"0,Event=Bookmark|{uav}|{object_id(threat_id(event.threat))}|{text}"
        yield f"0,Event=Destroyed|{uav}|"
    else:
        yield f"0,Event=Message|{uav}|{object_id(threat_id(event.threat))}|{text}"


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
