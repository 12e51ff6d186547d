"""Reward of spec section 2: basic + potential-based shaping + six decaying events.

R = R_b + F_P + F_E with F_P = gamma * Phi(s') - Phi(s) (so the discounted sum
of F_P over an episode telescopes to gamma^T Phi(s_T) - Phi(s_0), or to -Phi(s_0)
when a terminated episode's Phi(s_T) is zeroed) and
F_E = sum_j r_j exp(-k t_j), t_j = decisions since event j last occurred.
Each term is a class of :mod:`redcrl_jsbsim.env.reward_terms`; the scenario's ``reward.terms`` picks
them (default: all eight). All weights come from the scenario's ``reward`` section, as do three readings of
the spec: which threats events 3, 4 and 6 count (``events_scope``), when event 3
fires (``front_gone_on``) and whether Phi(s_T) is 0 (``zero_terminal_potential``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Literal, NamedTuple

from redcrl_jsbsim.env.choice import choose
from redcrl_jsbsim.env.reward_terms import EVENT_NAMES, TERM_NAMES, TERMS, StepFacts
from redcrl_jsbsim.scenario.schema import Reward, Scenario

__all__ = ["EVENT_NAMES", "TERM_NAMES", "EventInputs", "PotentialScale", "RewardModel", "closeness", "fired_events",
           "potential"]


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
    """The scenario's reward terms and the previous step's event inputs; one instance per env."""

    __slots__ = ("front_undetected", "names", "terms", "_values", "_prev")

    def __init__(self, reward: Reward, source: str | Path | None = None) -> None:
        """``source``: the scenario file, named by the error for an unknown term in ``reward.terms``."""
        self.front_undetected = reward.front_gone_on == "undetected"
        self.names = tuple(choose(TERMS, TERM_NAMES if reward.terms is None else reward.terms, source,
                                  "reward.terms"))
        self.terms = tuple(TERMS[name](reward, name) for name in self.names)
        self._values = tuple(term.value for term in self.terms)  # bound once: this runs every step
        self._prev: EventInputs | None = None

    def reset(self, phi: float, events: EventInputs) -> None:
        self._prev = events
        for term in self.terms:
            term.reset(phi)

    def zero_terms(self) -> dict[str, float]:
        """Every term at 0 (``info["reward_terms"]`` of a reset)."""
        return dict.fromkeys(self.names, 0.0)

    def step(self, phi: float, events: EventInputs, outcome: str | None,
             terminated: bool = False) -> tuple[float, dict[str, float]]:
        """Total reward and each term for the step that ended in (phi, events, outcome).

        ``terminated``: the episode ended in an absorbing state (not a truncation); with
        ``zero_terminal_potential`` its potential counts as 0.
        """
        now = StepFacts(phi, fired_events(self._prev, events, self.front_undetected),  # type: ignore[arg-type]
                        outcome, terminated)
        values = [value(now) for value in self._values]
        self._prev = events
        return sum(values, 0.0), dict(zip(self.names, values))
