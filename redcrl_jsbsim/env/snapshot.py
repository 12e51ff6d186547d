"""Everything a recorder or a ground-station link needs about one instant, in one object.

Built only on request (``env.unwrapped.snapshot()``), so stepping pays nothing
for it. Positions come in both the local ENU frame and latitude/longitude;
targets and threats are on the ground (``alt_m`` = 0, MSL).
"""

from __future__ import annotations

from typing import NamedTuple

from redcrl_jsbsim.env.sensor_errors import Sensed
from redcrl_jsbsim.flight import OwnshipState
from redcrl_jsbsim.world import LocalFrame, World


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
    wind_ned_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)  #: wind at the UAV (steady + gust + turbulence)
    sensed: Sensed | None = None  #: what the agent saw this step (info["sensed"]); truth is in the fields above


def threat_label(index: int) -> str:
    """People count threats from 1; indices stay 0-based everywhere else."""
    return f"Threat {index + 1}"


class SnapshotBuilder:
    """Builds the snapshots of one episode; fixed threats are built once (recorders ask every step)."""

    __slots__ = ("_frame", "_world", "_threats", "_static")

    def __init__(self, frame: LocalFrame, world: World) -> None:
        self._frame, self._world = frame, world
        self._threats: tuple[ThreatSnapshot, ...] | None = None
        self._static = not any(t.motion.moving for t in world.threats)

    def build(self, t_s: float, step: int, st: OwnshipState, nz_cmd_g: float, sectors: tuple[int, int, int],
              r_det_m: float, wind: tuple[float, float, float], sensed: Sensed) -> WorldSnapshot:
        frame, world = self._frame, self._world
        ue, un = frame.to_enu(st.lat_deg, st.lon_deg)
        tgt = world.target
        target = EntitySnapshot(tgt.e, tgt.n, *frame.to_latlon(tgt.e, tgt.n), 0.0, tgt.speed, tgt.heading)
        threats = self._threats
        if threats is None:
            threats = tuple(
                ThreatSnapshot(m.e, m.n, *frame.to_latlon(m.e, m.n), 0.0, m.speed, m.heading,
                               t.influence_radius_m, t.cutoff_radius_m)
                for t in world.threats for m in (t.motion,)
            )
            if self._static:
                self._threats = threats
        return WorldSnapshot(t_s, step, st, nz_cmd_g, ue, un, target, threats, sectors, r_det_m,
                             frame.lat0_deg, frame.lon0_deg, wind, sensed)
