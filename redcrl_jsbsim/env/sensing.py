"""What the UAV's sensor sees: the nearest threat in each of three front sectors.

Bearings are relative to the UAV's heading, in radians, negative = left. With
``a`` the sensor azimuth (90 deg: the front hemisphere) and ``f`` the front
half-width (30 deg), the sectors are (spec section 1):
left ``-a <= b < -f``, front ``-f <= b <= f``, right ``f < b <= a``; anything
else is behind and unseen, as is anything farther than the sensor range.

An empty sector reads as distance = sensor range (the normalisation maximum,
so its threat potential is 0) and bearing = the sector's centre, never as a
zero that would mean "a threat right here"; its index is -1.
"""

from __future__ import annotations

import math
from typing import Iterable, NamedTuple, Sequence

from redcrl_jsbsim.world import Threat

LEFT, FRONT, RIGHT = 0, 1, 2
SECTOR_NAMES: tuple[str, str, str] = ("left", "front", "right")
"""The sectors in index order: the order of ``info['sectors']`` (see docs/ARCHITECTURE.md)."""
EMPTY = -1
_PI, _TAU = math.pi, 2.0 * math.pi


def relative_bearing(de: float, dn: float, heading: float) -> float:
    """Bearing of the offset (east, north) relative to ``heading``, in [-pi, pi)."""
    return (math.atan2(de, dn) - heading + _PI) % _TAU - _PI


class SensorReading(NamedTuple):
    """Per sector (left, front, right): threat index or -1, distance (m), relative bearing (rad)."""

    index: tuple[int, int, int]
    distance: tuple[float, float, float]
    bearing: tuple[float, float, float]
    detected_mask: int  #: bit i set = threat i is seen in some sector
    front_mask: int  #: bit i set = threat i is seen in the front sector

    @property
    def detected_count(self) -> int:
        return self.detected_mask.bit_count()

    def event_masks(self, observed_only: bool) -> tuple[int, int]:
        """(detected, front) masks for the reward's events: every threat in the field of view, or with
        ``observed_only`` each sector's nearest only (the threats the observation shows)."""
        if not observed_only:
            return self.detected_mask, self.front_mask
        seen = 0
        for i in self.index:
            if i >= 0:
                seen |= 1 << i
        front = self.index[FRONT]
        return seen, (1 << front if front >= 0 else 0)


class Sensor:
    """Sector geometry and range of the front-hemisphere sensor."""

    __slots__ = ("range_m", "azimuth_rad", "front_half_width_rad", "centres")

    def __init__(self, range_m: float, azimuth_deg: float = 90.0, front_half_width_deg: float = 30.0) -> None:
        if not 0.0 < front_half_width_deg < azimuth_deg <= 90.0:
            raise ValueError(f"need 0 < front half-width ({front_half_width_deg}) < azimuth ({azimuth_deg}) <= 90")
        self.range_m = float(range_m)
        self.azimuth_rad = math.radians(azimuth_deg)
        self.front_half_width_rad = math.radians(front_half_width_deg)
        side = 0.5 * (self.azimuth_rad + self.front_half_width_rad)
        self.centres = (-side, 0.0, side)

    def sector_of(self, bearing: float) -> int:
        """LEFT, FRONT, RIGHT, or EMPTY for a bearing behind the sensor."""
        f = self.front_half_width_rad
        if bearing < -f:
            return LEFT if bearing >= -self.azimuth_rad else EMPTY
        if bearing <= f:
            return FRONT
        return RIGHT if bearing <= self.azimuth_rad else EMPTY

    def empty_reading(self) -> SensorReading:
        r = self.range_m
        return SensorReading((EMPTY, EMPTY, EMPTY), (r, r, r), self.centres, 0, 0)

    def scan(self, e: float, n: float, heading: float, threats: Sequence[Threat]) -> SensorReading:
        """Nearest threat per sector seen from (e, n) flying ``heading`` (ties: lower index)."""
        return self.pick(self.hits(e, n, heading, threats))

    def hits(self, e: float, n: float, heading: float, threats: Sequence[Threat]) -> list[tuple[int, float, float]]:
        """(index, distance, relative bearing) of every threat within range, in index order."""
        r = self.range_m
        out = []
        atan2, hypot = math.atan2, math.hypot
        for i, threat in enumerate(threats):
            m = threat.motion
            de, dn = m.e - e, m.n - n
            d = hypot(de, dn)
            if d <= r:
                out.append((i, d, (atan2(de, dn) - heading + _PI) % _TAU - _PI))
        return out

    def pick(self, hits: Iterable[tuple[int, float, float]]) -> SensorReading:
        """The reading of these (index, distance, bearing) hits: nearest per sector, none behind."""
        best = [EMPTY, EMPTY, EMPTY]
        r = self.range_m
        dist = [r, r, r]
        bearing = list(self.centres)
        detected = front = 0
        sector_of = self.sector_of
        for i, d, b in hits:
            k = sector_of(b)
            if k == EMPTY:
                continue
            detected |= 1 << i
            if k == FRONT:
                front |= 1 << i
            if best[k] == EMPTY or d < dist[k]:
                best[k], dist[k], bearing[k] = i, d, b
        return SensorReading(tuple(best), tuple(dist), tuple(bearing), detected, front)  # type: ignore[arg-type]
