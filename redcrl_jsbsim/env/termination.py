"""Why an episode ends: success, a threat's cutoff radius, or a takeover (spec section 1).

Each condition is a small class with one method, ``holds(facts)``, and the reason it reports; the
scenario's ``termination.conditions`` picks which of :data:`CONDITIONS` apply (default: all of
:data:`DEFAULT_CONDITIONS`). They are checked in the table's order, so one reason wins when several
hold on the same step: diverged (a non-finite state is meaningless), threat (failure), success,
left_zone, altitude, diverged (the aircraft left its flight envelope: loss of control), time_limit.
The first and the last always apply: a non-finite state cannot be stepped on, and recorders and the
weather size an episode by its time limit. Only ``time_limit`` is a Gymnasium truncation.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

from redcrl_jsbsim.env.choice import choose
from redcrl_jsbsim.scenario import Scenario
from redcrl_jsbsim.world import Threat

REASONS = ("success", "threat", "left_zone", "altitude", "diverged", "time_limit")


def first_threat_hit(e: float, n: float, threats: Sequence[Threat]) -> int:
    """Index of the first threat whose cutoff circle holds (e, n), or -1."""
    for i, threat in enumerate(threats):
        m = threat.motion
        de, dn, rc = m.e - e, m.n - n, threat.cutoff_radius_m
        if de * de + dn * dn <= rc * rc:
            return i
    return -1


def outcome_of(reason: str | None) -> str | None:
    """The basic-reward class of a reason: success, failure or takeover."""
    if reason is None:
        return None
    if reason == "success":
        return "success"
    return "failure" if reason == "threat" else "takeover"


class Facts(NamedTuple):
    """What the conditions look at after a step (ENU metres, the true state)."""

    non_finite: bool  #: the flight core's state holds a non-finite value
    out_of_envelope: bool  #: the aircraft left its flight envelope (speed or altitude)
    threat_hit: int  #: index of the first threat whose cutoff radius holds the UAV, or -1
    d_los: float  #: horizontal distance to the target
    r_det: float  #: this episode's success radius
    e: float
    n: float
    alt: float
    step: int  #: decisions so far


class Condition:
    """One way an episode ends: built from the scenario, it ``holds`` after a step or not."""

    reason: str  #: what ``info["reason"]`` says when it holds

    def __init__(self, scenario: Scenario) -> None:
        """Read the condition's parameters from the scenario (none by default)."""

    def holds(self, f: Facts) -> bool:
        raise NotImplementedError


class NonFinite(Condition):
    """A non-finite state (always checked first)."""

    reason = "diverged"

    def holds(self, f: Facts) -> bool:
        return f.non_finite


class ThreatCutoff(Condition):
    """Inside a threat's cutoff radius (``threats.cutoff_radius_m``): failure."""

    reason = "threat"

    def holds(self, f: Facts) -> bool:
        return f.threat_hit >= 0


class Success(Condition):
    """The target within R_det (``mission.r_det_m``, or the curriculum's stage)."""

    reason = "success"

    def holds(self, f: Facts) -> bool:
        return f.d_los <= f.r_det


class LeftZone(Condition):
    """Outside the zone's rectangle (``zone.size_m``)."""

    reason = "left_zone"

    def __init__(self, scenario: Scenario) -> None:
        self.half_e = scenario.zone.size_m[0] / 2
        self.half_n = scenario.zone.size_m[1] / 2

    def holds(self, f: Facts) -> bool:
        return not (-self.half_e <= f.e <= self.half_e and -self.half_n <= f.n <= self.half_n)


class Altitude(Condition):
    """Outside the zone's altitude band (``zone.alt_min_m``, ``zone.alt_max_m``)."""

    reason = "altitude"

    def __init__(self, scenario: Scenario) -> None:
        self.alt_min_m = scenario.zone.alt_min_m
        self.alt_max_m = scenario.zone.alt_max_m

    def holds(self, f: Facts) -> bool:
        return not self.alt_min_m <= f.alt <= self.alt_max_m


class OutOfEnvelope(Condition):
    """Outside the aircraft's flight envelope: loss of control, reported as ``diverged``."""

    reason = "diverged"

    def holds(self, f: Facts) -> bool:
        return f.out_of_envelope


class TimeLimit(Condition):
    """The scenario's time limit (``timing.time_limit_s``; always checked last): a truncation."""

    reason = "time_limit"

    def __init__(self, scenario: Scenario) -> None:
        self.max_steps = scenario.max_steps

    def holds(self, f: Facts) -> bool:
        return f.step >= self.max_steps


CONDITIONS = {"threat": ThreatCutoff, "success": Success, "left_zone": LeftZone, "altitude": Altitude,
              "out_of_envelope": OutOfEnvelope}
"""The conditions a scenario may choose (``termination.conditions``), in the order they are checked."""
DEFAULT_CONDITIONS = ("threat", "success", "left_zone", "altitude", "out_of_envelope")
"""What a scenario without ``termination.conditions`` uses (a condition added to the table is not in it)."""


class Termination:
    """The conditions of one scenario, checked in order: the first that holds names the reason."""

    __slots__ = ("conditions", "_checks")

    def __init__(self, scenario: Scenario) -> None:
        names = scenario.termination.conditions
        chosen = choose(CONDITIONS, DEFAULT_CONDITIONS if names is None else names, scenario.source,
                        "termination.conditions")
        self.conditions = (NonFinite(scenario), *(CONDITIONS[name](scenario) for name in chosen),
                           TimeLimit(scenario))
        self._checks = tuple((c.holds, c.reason) for c in self.conditions)  # bound once: this runs every step

    def reason(self, facts: Facts) -> str | None:
        """The reason of the first condition that holds, or None: the episode goes on."""
        for holds, reason in self._checks:
            if holds(facts):
                return reason
        return None
