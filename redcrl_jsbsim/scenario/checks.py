"""Consistency checks that need several fields at once (the schema checks fields one by one).

Each check names the one field a user should change. They run in the loader
after the schema, and :func:`check_aircraft_fit` runs when the env knows which
aircraft flies the scenario (the scenario layer does not import the flight layer).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Iterator, Protocol

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.scenario.schema import ConstantVelocity, Scenario, Waypoints

Problem = tuple[str, str]  # (field path, what was expected)


class Envelope(Protocol):
    alt_min_m: float
    alt_max_m: float
    tas_min_mps: float
    tas_max_mps: float


def check_scenario(scenario: Scenario, source: str | Path | None) -> None:
    """Raise :class:`ConfigError` for the first inconsistency found."""
    for field, expected in _problems(scenario):
        raise ConfigError(source, field, expected)


def check_aircraft_fit(scenario: Scenario, source: str | Path | None, aircraft: str, envelope: Envelope) -> None:
    """The UAV's start altitudes and speeds must lie where the aircraft trims."""
    for field, (lo, hi), (lo_ok, hi_ok), what, unit in (
        ("uav.altitude_m", scenario.uav.altitude_m, (envelope.alt_min_m, envelope.alt_max_m), "altitudes", "m"),
        ("uav.tas_mps", scenario.uav.tas_mps, (envelope.tas_min_mps, envelope.tas_max_mps), "airspeeds", "m/s"),
    ):
        if lo < lo_ok or hi > hi_ok:
            raise ConfigError(source, field, f"{what} within the {aircraft} envelope {lo_ok:g}..{hi_ok:g} {unit}, "
                                             f"got [{lo:g}, {hi:g}]")


def min_launch_to_target_m(scenario: Scenario) -> float:
    """Smallest possible start distance between the UAV and the target."""
    area, (te, tn) = scenario.uav.launch_area, scenario.target.start_m
    (ce, cn), (w, h) = area.center_m, area.size_m
    de = max(abs(te - ce) - w / 2, 0.0)
    dn = max(abs(tn - cn) - h / 2, 0.0)
    return math.hypot(de, dn)


def _inside_zone(scenario: Scenario, e: float, n: float) -> bool:
    half_e, half_n = scenario.zone.size_m[0] / 2, scenario.zone.size_m[1] / 2
    return -half_e <= e <= half_e and -half_n <= n <= half_n


def _problems(s: Scenario) -> Iterator[Problem]:
    steps = s.timing.decision_period_s * s.timing.physics_hz
    if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
        yield "timing.decision_period_s", (
            f"a whole number of physics steps at {s.timing.physics_hz:g} Hz, got {s.timing.decision_period_s:g} s "
            f"= {steps:g} steps"
        )
    zone = s.zone
    if zone.alt_min_m >= zone.alt_max_m:
        yield "zone.alt_max_m", f"greater than zone.alt_min_m = {zone.alt_min_m:g}, got {zone.alt_max_m:g}"
    alt = s.uav.altitude_m
    if alt[0] <= zone.alt_min_m or alt[1] >= zone.alt_max_m:
        yield "uav.altitude_m", (
            f"start altitudes strictly inside the zone's band {zone.alt_min_m:g}..{zone.alt_max_m:g} m, "
            f"got [{alt[0]:g}, {alt[1]:g}]"
        )
    (ce, cn), (w, h) = s.uav.launch_area.center_m, s.uav.launch_area.size_m
    for e, n in ((ce - w / 2, cn - h / 2), (ce + w / 2, cn + h / 2)):
        if not _inside_zone(s, e, n):
            yield "uav.launch_area", (
                f"a launch area inside the zone (+-{zone.size_m[0] / 2:g} m east, +-{zone.size_m[1] / 2:g} m north), "
                f"got corner ({e:g}, {n:g})"
            )
            break
    if not _inside_zone(s, *s.target.start_m):
        yield "target.start_m", f"a start point inside the zone, got {list(s.target.start_m)}"
    yield from _target_motion_problems(s)
    yield from _threat_problems(s)
    yield from _detection_problems(s)


def _target_motion_problems(s: Scenario) -> Iterator[Problem]:
    motion = s.target.motion
    if isinstance(motion, Waypoints):
        for i, (e, n) in enumerate(motion.waypoints_m):
            if not _inside_zone(s, e, n):
                yield f"target.motion.waypoints_m[{i}]", f"a waypoint inside the zone, got [{e:g}, {n:g}]"
    elif isinstance(motion, ConstantVelocity):
        reach = motion.speed_mps[1] * s.timing.time_limit_s
        te, tn = s.target.start_m
        for heading in _extreme_headings(*motion.heading_deg):
            e = te + reach * math.sin(math.radians(heading))
            n = tn + reach * math.cos(math.radians(heading))
            if not _inside_zone(s, e, n):
                yield "target.motion.speed_mps", (
                    f"a target that stays inside the zone until the time limit ({s.timing.time_limit_s:g} s); "
                    f"at {motion.speed_mps[1]:g} m/s heading {heading:g} deg it reaches ({e:.0f}, {n:.0f})"
                )
                break


def _extreme_headings(lo: float, hi: float) -> list[float]:
    """Headings in [lo, hi] where east or north displacement is extreme: the ends and the cardinal points."""
    cardinals = [90.0 * k for k in range(math.floor(lo / 90.0), math.ceil(hi / 90.0) + 1) if lo <= 90.0 * k <= hi]
    return [lo, hi, *cardinals]


def _threat_centres(s: Scenario) -> Iterator[tuple[float, float]]:
    """Extreme threat centres: every launch-area corner and centre x both ends of the along and lateral ranges."""
    t, (te, tn) = s.threats, s.target.start_m
    (ce, cn), (w, h) = s.uav.launch_area.center_m, s.uav.launch_area.size_m
    for ue, un in ((ce, cn), (ce - w / 2, cn - h / 2), (ce - w / 2, cn + h / 2), (ce + w / 2, cn - h / 2),
                   (ce + w / 2, cn + h / 2)):
        de, dn = te - ue, tn - un
        length = math.hypot(de, dn)
        left_e, left_n = (-dn / length, de / length) if length > 0 else (-1.0, 0.0)
        for along in t.along_fraction:
            for offset in t.lateral_offset_m:
                yield ue + along * de + offset * left_e, un + along * dn + offset * left_n


def _threat_problems(s: Scenario) -> Iterator[Problem]:
    t = s.threats
    half = min(s.zone.size_m) / 2
    if t.influence_radius_m[1] > half:
        yield "threats.influence_radius_m", (
            f"influence radii at most half the zone's smaller side ({half:g} m: a threat area that fits in the "
            f"zone), got up to {t.influence_radius_m[1]:g} m"
        )
    if t.cutoff_radius_m[1] > t.influence_radius_m[0]:
        yield "threats.cutoff_radius_m", (
            f"cutoff radii at most the smallest influence radius ({t.influence_radius_m[0]:g} m), "
            f"got up to {t.cutoff_radius_m[1]:g} m"
        )
    outside = next(((e, n) for e, n in _threat_centres(s) if not _inside_zone(s, e, n)), None)
    if outside is not None:
        yield "threats.lateral_offset_m", (
            f"threat areas inside the zone (+-{s.zone.size_m[0] / 2:g} m east, +-{s.zone.size_m[1] / 2:g} m north); "
            f"a threat can be placed at ({outside[0]:.0f}, {outside[1]:.0f})"
        )
    if t.count == 0:
        return
    lateral = t.lateral_offset_m
    o_min = 0.0 if lateral[0] <= 0.0 <= lateral[1] else min(abs(lateral[0]), abs(lateral[1]))
    length = min_launch_to_target_m(s)
    cutoff = t.cutoff_radius_m[1]
    to_target = math.hypot((1.0 - t.along_fraction[1]) * length, o_min)
    if to_target <= cutoff:
        yield "threats.along_fraction", (
            f"threat areas that keep the target's start outside every cutoff radius: a threat can sit "
            f"{to_target:.0f} m from it with cutoff radius up to {cutoff:g} m (lower the upper fraction)"
        )
    to_uav = math.hypot(t.along_fraction[0] * length, o_min)
    if to_uav <= cutoff:
        yield "threats.along_fraction", (
            f"threat areas that keep the UAV's start outside every cutoff radius: a threat can sit "
            f"{to_uav:.0f} m from it with cutoff radius up to {cutoff:g} m (raise the lower fraction)"
        )


def _detection_problems(s: Scenario) -> Iterator[Problem]:
    c = s.curriculum
    if c.r_det_min_m != s.mission.r_det_m:
        yield "curriculum.r_det_min_m", (
            f"the scenario's own mission.r_det_m = {s.mission.r_det_m:g} (or leave it out), got {c.r_det_min_m:g}"
        )
    if c.r_det_max_m < c.r_det_min_m:
        yield "curriculum.r_det_max_m", f"at least mission.r_det_m = {c.r_det_min_m:g}, got {c.r_det_max_m:g}"
    length = min_launch_to_target_m(s)
    if c.r_det_max_m >= length:
        yield "curriculum.r_det_max_m", (
            f"less than the closest possible start distance to the target ({length:.0f} m), so that no "
            f"episode starts as a success; got {c.r_det_max_m:g}"
        )
    if s.sensor.front_half_width_deg >= s.sensor.azimuth_deg:
        yield "sensor.front_half_width_deg", (
            f"less than sensor.azimuth_deg = {s.sensor.azimuth_deg:g}, got {s.sensor.front_half_width_deg:g}"
        )
