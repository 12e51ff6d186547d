"""The reward's terms: each a small class whose ``value`` is its part of one step's reward.

:data:`TERMS` maps a name to its class; the scenario's ``reward.terms`` picks which are paid (default:
:data:`TERM_NAMES`, the paper's reward) and :class:`~redcrl_jsbsim.env.reward.RewardModel` sums them in
the table's order. Every term reads its weights from the scenario's ``reward`` section and reports its
value under its name in ``info["reward_terms"]``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from redcrl_jsbsim.scenario.schema import Reward

EVENT_NAMES = ("los_lock_in", "approach", "front_threat_gone", "fewer_threats", "los_unlock", "new_threat")
TERM_NAMES = ("basic", "potential", *EVENT_NAMES)
"""The paper's reward: what a scenario without ``reward.terms`` pays (a term added to the table is not in it)."""
OUTCOME_SUCCESS, OUTCOME_FAILURE, OUTCOME_TAKEOVER = "success", "failure", "takeover"


class StepFacts(NamedTuple):
    """What the terms look at for the step that just ended."""

    phi: float  #: Phi(s') of the new state
    fired: tuple[bool, ...]  #: which events occurred, in the order of EVENT_NAMES
    outcome: str | None  #: success, failure, takeover, or None while the episode runs
    terminated: bool  #: the episode ended in an absorbing state (not a truncation)


class Term:
    """One part of the reward; ``reset`` at the start of an episode with Phi(s_0), then ``value`` per step."""

    def __init__(self, reward: Reward, name: str) -> None:
        """Read the term's weights from the scenario's ``reward`` section."""

    def reset(self, phi: float) -> None:
        """Forget the previous episode (nothing to forget by default)."""

    def value(self, now: StepFacts) -> float:
        raise NotImplementedError


class Basic(Term):
    """R_b: ``reward.basic``'s success, failure or takeover reward on the step the episode ends, else 0."""

    def __init__(self, reward: Reward, name: str) -> None:
        b = reward.basic
        self.by_outcome = {OUTCOME_SUCCESS: b.success, OUTCOME_FAILURE: b.failure, OUTCOME_TAKEOVER: b.takeover}

    def value(self, now: StepFacts) -> float:
        return self.by_outcome[now.outcome] if now.outcome is not None else 0.0


class Shaping(Term):
    """F_P = gamma Phi(s') - Phi(s) (``reward.gamma``); with ``zero_terminal_potential`` Phi(s_T) = 0 on a
    terminated step."""

    def __init__(self, reward: Reward, name: str) -> None:
        self.gamma = reward.gamma
        self.zero_terminal = reward.zero_terminal_potential
        self._phi = 0.0

    def reset(self, phi: float) -> None:
        self._phi = phi

    def value(self, now: StepFacts) -> float:
        phi = 0.0 if now.terminated and self.zero_terminal else now.phi
        shaping = self.gamma * phi - self._phi
        self._phi = phi
        return shaping


class Event(Term):
    """One event of F_E: pays r_j exp(-event_decay t) (``reward.events.<name>``, ``reward.event_decay``),
    t = decisions since it last occurred; 0 until it first does."""

    def __init__(self, reward: Reward, name: str) -> None:
        self.index = EVENT_NAMES.index(name)
        self.r_j = getattr(reward.events, name)
        self.decay = reward.event_decay
        self._since = -1

    def reset(self, phi: float) -> None:
        self._since = -1

    def value(self, now: StepFacts) -> float:
        t = self._since
        if now.fired[self.index]:
            t = 0
        elif t >= 0:
            t += 1
        else:
            return 0.0
        self._since = t
        return self.r_j * math.exp(-self.decay * t)


TERMS: dict[str, type[Term]] = {"basic": Basic, "potential": Shaping, **dict.fromkeys(EVENT_NAMES, Event)}
"""The terms a scenario may choose (``reward.terms``), in the order they are summed."""
