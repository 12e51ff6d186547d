"""Tacview CSV export: one file per object, named ``Name (Pilot) [Color].csv`` as Tacview expects.

Tacview reads the object name from the first part of the file name and its
colour from the bracket, so opening the files together (File > Open, then
File > Merge) shows the UAV in blue, the target in green and the threats in
red. Time is seconds since the episode start; angles in degrees; altitude in
metres above mean sea level.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

import numpy as np

from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.env.snapshot import threat_label
from redcrl_jsbsim.export.recording import Recording

CSV_COLUMNS: tuple[str, ...] = ("Time", "Longitude", "Latitude", "Altitude", "Roll (deg)", "Pitch (deg)", "Yaw (deg)")


class CsvTrack(NamedTuple):
    """One object's track; the columns are those of CSV_COLUMNS; ``pilot`` may be empty."""

    name: str
    pilot: str
    color: str
    lon_deg: np.ndarray
    lat_deg: np.ndarray
    alt_m: np.ndarray
    roll_deg: np.ndarray
    pitch_deg: np.ndarray
    yaw_deg: np.ndarray

    @property
    def file_name(self) -> str:
        pilot = f" ({self.pilot})" if self.pilot else ""
        return f"{self.name}{pilot} [{self.color}].csv"


def csv_tracks(recording: Recording) -> Iterator[CsvTrack]:
    a = recording.columns()
    zeros = np.zeros(recording.n_steps)
    yield CsvTrack(recording.header.aircraft.upper(), "UAV", "Blue", a["lon_deg"], a["lat_deg"], a["alt_m"],
                   np.degrees(a["roll_rad"]), np.degrees(a["pitch_rad"]), np.degrees(a["yaw_rad"]) % 360.0)
    yield CsvTrack("Target", "", "Green", a["target_lon_deg"], a["target_lat_deg"], a["target_alt_m"],
                   zeros, zeros, np.degrees(a["target_heading_rad"]) % 360.0)
    threat_yaw = np.degrees(a["threat_heading_rad"]) % 360.0
    for k in range(recording.n_threats):
        yield CsvTrack(threat_label(k), "", "Red", a["threat_lon_deg"][:, k], a["threat_lat_deg"][:, k],
                       a["threat_alt_m"][:, k], zeros, zeros, threat_yaw[:, k])


def write_csv(recording: Recording, directory: str | Path) -> list[Path]:
    """Write one CSV per object into ``directory`` (created if needed); returns the paths."""
    directory = Path(directory)
    t = recording["t_s"] - recording["t_s"][0]
    written = []
    for track in csv_tracks(recording):
        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        writer.writerow(CSV_COLUMNS)
        for i in range(recording.n_steps):
            writer.writerow((f"{t[i]:.3f}", f"{track.lon_deg[i]:.8f}", f"{track.lat_deg[i]:.8f}",
                             f"{track.alt_m[i]:.2f}", f"{track.roll_deg[i]:.2f}", f"{track.pitch_deg[i]:.2f}",
                             f"{track.yaw_deg[i]:.2f}"))
        data = text.getvalue().encode("utf-8")
        written.append(write_atomically(directory / track.file_name, lambda handle, data=data: handle.write(data)))
    return written
