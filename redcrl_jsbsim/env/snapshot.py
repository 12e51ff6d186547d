"""Everything a recorder or a ground-station link needs about one instant, in one object.

Built only on request (``env.unwrapped.snapshot()``), so stepping pays nothing
for it. Positions come in both the local ENU frame and latitude/longitude;
targets and threats are on the ground (``alt_m`` = 0, MSL).
"""

from __future__ import annotations

from typing import NamedTuple

from redcrl_jsbsim.flight import OwnshipState


class EntitySnapshot(NamedTuple):
    e_m: float
    n_m: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    speed_mps: float
    heading_rad: float


class ThreatSnapshot(NamedTuple):
    e_m: float
    n_m: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    speed_mps: float
    heading_rad: float
    influence_radius_m: float
    cutoff_radius_m: float


class WorldSnapshot(NamedTuple):
    t_s: float  #: simulated time since the reset (s)
    step: int  #: decisions since the reset
    ownship: OwnshipState
    nz_cmd_g: float  #: the commanded steering load factor of the last step (0 after reset)
    uav_e_m: float
    uav_n_m: float
    target: EntitySnapshot
    threats: tuple[ThreatSnapshot, ...]
    sectors: tuple[int, int, int]  #: threat index seen per sector (left, front, right), -1 = empty
    r_det_m: float
    ref_lat_deg: float
    ref_lon_deg: float


def threat_label(index: int) -> str:
    """People count threats from 1; indices stay 0-based everywhere else."""
    return f"Threat {index + 1}"
