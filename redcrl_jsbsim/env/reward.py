"""Reward of spec section 2: basic + potential-based shaping + six decaying events.

R = R_b + F_P + F_E with F_P = gamma * Phi(s') - Phi(s) (so the discounted sum
of F_P over an episode telescopes to gamma^T Phi(s_T) - Phi(s_0), or to -Phi(s_0)
when a terminated episode's Phi(s_T) is zeroed) and
F_E = sum_j r_j exp(-k t_j), t_j = decisions since event j last occurred.
All weights come from the scenario's ``reward`` section, as do three readings of
the spec: which threats events 3, 4 and 6 count (``events_scope``), when event 3
fires (``front_gone_on``) and whether Phi(s_T) is 0 (``zero_terminal_potential``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal, NamedTuple

from redcrl_jsbsim.scenario.schema import Reward, Scenario

EVENT_NAMES = ("los_lock_in", "approach", "front_threat_gone", "fewer_threats", "los_unlock", "new_threat")
TERM_NAMES = ("basic", "potential", *EVENT_NAMES)
OUTCOME_SUCCESS, OUTCOME_FAILURE, OUTCOME_TAKEOVER = "success", "failure", "takeover"


class PotentialScale(NamedTuple):
    d_los_max_m: float  #: Phi_d is 0 at this distance and beyond
    sensor_range_m: float  #: Phi_thr is 0 for a threat at this range (and for an empty sector)
    w_distance: float
    w_azimuth: float
    w_threat: float
    threat_range: Literal["sensor", "influence"] = "sensor"  #: see :meth:`threat_bounds`

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> "PotentialScale":
        """Phi_d spans the zone's diagonal; Phi_thr the sensor range or each threat's radii."""
        w = scenario.reward.potential
        d_los_max = math.hypot(*scenario.zone.size_m)
        return cls(d_los_max, scenario.sensor.range_m, w.distance, w.azimuth, w.threat, w.threat_range)

    def threat_bounds(self, cutoff_radius_m: float, influence_radius_m: float) -> tuple[float, float]:
        """(x_min, x_max) of a threat's f_norm: (0, sensor range), or (cutoff, influence) radius."""
        if self.threat_range == "influence":
            return cutoff_radius_m, influence_radius_m
        return 0.0, self.sensor_range_m


def closeness(d: float, bounds: tuple[float, float]) -> float:
    """f_norm(d) = (x_max - d) / (x_max - x_min) clipped to [0, 1]: 1 at or inside x_min, 0 from x_max on.

    Written as ``1 - (d - x_min) / (x_max - x_min)`` so that x_min = 0 gives ``1 - d / x_max`` bit for bit,
    the form the sensor-range potential always had.
    """
    near, far = bounds
    if d >= far:
        return 0.0
    return 1.0 if d <= near else 1.0 - (d - near) / (far - near)


def potential(d_los: float, dpsi_los: float, threat_closeness: Sequence[float], p: PotentialScale) -> float:
    """Phi(s) = Phi_d + Phi_psi + sum_k Phi_thr_k (spec section 2), each weighted by the scenario.

    ``threat_closeness`` holds f_norm(d_thr_k) of each sector's threat (0 for an empty sector, see
    :func:`closeness`); the target's factors run from 0 to the zone diagonal and to pi, clipped to
    [0, 1] (written out: this runs every step).
    """
    fd = 1.0 - d_los / p.d_los_max_m
    fd = 0.0 if fd < 0.0 else fd
    fa = 1.0 - abs(dpsi_los) / math.pi
    threat = 0.0
    for ft in threat_closeness:
        threat += ft * ft
    return 0.5 * (p.w_distance * fd * fd + p.w_azimuth * fa * fa - p.w_threat * threat)


class EventInputs(NamedTuple):
    """The facts the six events compare between consecutive decisions."""

    los_locked: bool  #: |dpsi_LOS| within the sensor azimuth
    closing: bool  #: closure rate on the target > 0
    detected_mask: int  #: bit i = threat i is counted (in the field of view, or observed: ``events_scope``)
    front_mask: int  #: bit i = threat i is counted in the front sector


def fired_events(prev: EventInputs, cur: EventInputs,
                 front_undetected: bool = False) -> tuple[bool, bool, bool, bool, bool, bool]:
    """Which events occur on the step from ``prev`` to ``cur`` (order of EVENT_NAMES).

    ``front_threat_gone``: a threat that was in the front sector is not in it now
    (it left the sector or went out of sight), or with ``front_undetected`` is not
    counted in any sector now; ``new_threat``: a threat not counted before is
    counted now; ``fewer_threats``: the count of counted threats dropped.
    """
    front_now = cur.detected_mask if front_undetected else cur.front_mask
    return (
        cur.los_locked and not prev.los_locked,
        cur.closing and not prev.closing,
        (prev.front_mask & ~front_now) != 0,
        cur.detected_mask.bit_count() < prev.detected_mask.bit_count(),
        prev.los_locked and not cur.los_locked,
        (cur.detected_mask & ~prev.detected_mask) != 0,
    )


class RewardModel:
    """Keeps Phi(s) and the event clocks between steps; one instance per env."""

    __slots__ = ("gamma", "basic", "event_r", "decay", "front_undetected", "zero_terminal", "_phi", "_prev",
                 "_since")

    def __init__(self, reward: Reward) -> None:
        self.gamma = reward.gamma
        self.basic = {
            OUTCOME_SUCCESS: reward.basic.success,
            OUTCOME_FAILURE: reward.basic.failure,
            OUTCOME_TAKEOVER: reward.basic.takeover,
        }
        self.event_r = tuple(getattr(reward.events, name) for name in EVENT_NAMES)
        self.decay = reward.event_decay
        self.front_undetected = reward.front_gone_on == "undetected"
        self.zero_terminal = reward.zero_terminal_potential
        self._phi = 0.0
        self._prev: EventInputs | None = None
        self._since = [-1] * len(EVENT_NAMES)

    def reset(self, phi: float, events: EventInputs) -> None:
        self._phi = phi
        self._prev = events
        self._since = [-1] * len(EVENT_NAMES)

    @staticmethod
    def zero_terms() -> dict[str, float]:
        return dict.fromkeys(TERM_NAMES, 0.0)

    def step(self, phi: float, events: EventInputs, outcome: str | None,
             terminated: bool = False) -> tuple[float, dict[str, float]]:
        """Total reward and each term for the step that ended in (phi, events, outcome).

        ``terminated``: the episode ended in an absorbing state (not a truncation); with
        ``zero_terminal_potential`` its potential counts as 0.
        """
        basic = self.basic[outcome] if outcome is not None else 0.0
        if terminated and self.zero_terminal:
            phi = 0.0
        shaping = self.gamma * phi - self._phi
        terms = {"basic": basic, "potential": shaping}
        total = basic + shaping
        fired = fired_events(self._prev, events, self.front_undetected)  # type: ignore[arg-type]
        since, decay, exp, event_r = self._since, self.decay, math.exp, self.event_r
        for j, name in enumerate(EVENT_NAMES):
            t = since[j]
            if fired[j]:
                t = 0
            elif t >= 0:
                t += 1
            else:
                terms[name] = 0.0
                continue
            since[j] = t
            value = event_r[j] * exp(-decay * t)
            terms[name] = value
            total += value
        self._phi = phi
        self._prev = events
        return total, terms
