"""The recording's columns (table by table) and :class:`Frame`, one decision step as the MAVLink link sends it.

``air`` (version 2): the wind at the UAV (steady + gust + turbulence, north /
east / down, m/s: the velocity of the air) and what the agent sensed that step
(``info["sensed"]``): its navigation solution, the target's position as the
datalink gave it, the sensed line of sight and each sector's sensed threat
distance and bearing (an empty sector reads the sensor range and the sector's
centre, as in the observation). With perfect sensors these equal the truth.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

UAV_FIELDS: tuple[str, ...] = (
    "t_s", "lat_deg", "lon_deg", "alt_m", "roll_rad", "pitch_rad", "yaw_rad", "tas_mps",
    "v_north_mps", "v_east_mps", "v_down_mps", "nz_g", "alpha_rad", "throttle", "nz_cmd_g",
    "east_m", "north_m", "distance_to_target_m",
)
TARGET_FIELDS: tuple[str, ...] = (
    "target_east_m", "target_north_m", "target_lat_deg", "target_lon_deg", "target_alt_m",
    "target_speed_mps", "target_heading_rad",
)
THREAT_FIELDS: tuple[str, ...] = (
    "threat_east_m", "threat_north_m", "threat_lat_deg", "threat_lon_deg", "threat_alt_m",
    "threat_speed_mps", "threat_heading_rad",
)
RADII_FIELDS: tuple[str, ...] = ("threat_radius_m", "threat_cutoff_m")
AIR_FIELDS: tuple[str, ...] = (
    "wind_north_mps", "wind_east_mps", "wind_down_mps",
    "sensed_east_m", "sensed_north_m", "sensed_alt_m", "sensed_heading_rad", "sensed_tas_mps",
    "sensed_target_east_m", "sensed_target_north_m", "sensed_distance_m", "sensed_bearing_rad",
    "sensed_d_left_m", "sensed_d_front_m", "sensed_d_right_m",
    "sensed_dpsi_left_rad", "sensed_dpsi_front_rad", "sensed_dpsi_right_rad",
)
COLUMNS_V1: dict[str, tuple[str, ...]] = {
    "uav": UAV_FIELDS, "target": TARGET_FIELDS, "threats": THREAT_FIELDS, "threat_radii": RADII_FIELDS,
}
COLUMNS: dict[str, tuple[str, ...]] = {**COLUMNS_V1, "air": AIR_FIELDS}


Frame = NamedTuple("Frame", [
    *((name, float) for name in UAV_FIELDS + TARGET_FIELDS),
    *((name, np.ndarray) for name in THREAT_FIELDS),
    ("sectors", tuple),
    *((name, float) for name in AIR_FIELDS),
])
Frame.__doc__ = """The world at one decision step, as the MAVLink link consumes it: the tables' columns in their order
(threat fields as numpy rows over the threats), then the sector indices, then the ``air`` columns."""


def frame_at(tables: Mapping[str, np.ndarray], i: int) -> Frame:
    """Row ``i`` of recording tables (threat fields as numpy rows over the threats)."""
    threats = tables["threats"][i]
    return Frame(*tables["uav"][i].tolist(), *tables["target"][i].tolist(),
                 *(threats[:, j] for j in range(threats.shape[1])),
                 tuple(tables["sectors"][i].tolist()), *tables["air"][i].tolist())  # type: ignore[arg-type]
