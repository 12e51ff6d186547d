"""The env contract: what the episode loop, the trainer and the exporters read of an env.

They use Gymnasium's API (``reset``, ``step``, the spaces) and the ``info`` keys of :class:`StepInfo`, read
with the functions below (an absent key has its neutral value, so any Gymnasium env can be played and
trained on). What only LRGDE has sits behind :func:`adapter_for`: :class:`LRGDEAdapter` for LRGDE (its
scenario and what the trainer takes from it, reset options with the scenario mix of training, the world and the
threats in its sensor sectors for the exporters), :class:`EnvAdapter`'s neutral values for any other env (no
scenario: the trainer's curriculum is one fixed stage, no reset options, empty sectors).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypedDict

import gymnasium as gym

from redcrl_jsbsim.env.lrgde import LRGDEEnv
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.scenario import Scenario, load_scenario

REASON, THREAT_INDEX, DISTANCE, R_DET = "reason", "threat_index", "distance_to_target_m", "r_det_m"
"""The info keys the project reads (:class:`StepInfo`)."""
SUCCESS = "success"
"""The ``reason`` of a success."""
NO_SECTORS: tuple[int, int, int] = (-1, -1, -1)
"""Empty (left, front, right) sensor sectors (:meth:`EnvAdapter.sectors`)."""


class StepInfo(TypedDict, total=False):
    """The ``info`` keys read by the episode loop, the trainer and the exporters (LRGDE fills all of them)."""

    reason: str | None
    """Why the episode ended (None while it runs); ``"success"`` is a success. Absent: ``"time_limit"`` on a
    truncation, else ``"terminated"``."""
    threat_index: int
    """The threat that ended it (-1: none; absent: -1)."""
    distance_to_target_m: float
    """Distance to the target (absent: NaN); a success's is kept with it for stage switches."""
    r_det_m: float
    """The episode's detection range (absent: NaN)."""


def end_reason(info: dict[str, Any], truncated: bool) -> str:
    """The ``reason`` of an episode's last step (its neutral value without one)."""
    reason = info.get(REASON)
    if reason is not None:
        return str(reason)
    return "time_limit" if truncated else "terminated"


def is_success(info: dict[str, Any], terminated: bool) -> bool:
    """Whether a step ended the episode in a success."""
    return terminated and info.get(REASON) == SUCCESS


def threat_index(info: dict[str, Any]) -> int:
    """``info["threat_index"]`` (-1 without one)."""
    return int(info.get(THREAT_INDEX, -1))


def distance_m(info: dict[str, Any]) -> float:
    """``info["distance_to_target_m"]`` (NaN without one)."""
    return float(info.get(DISTANCE, math.nan))


def r_det_m(info: dict[str, Any]) -> float:
    """``info["r_det_m"]`` (NaN without one)."""
    return float(info.get(R_DET, math.nan))


class EnvAdapter:
    """What the trainer and the exporters need beyond Gymnasium's API, with the neutral values of a plain env."""

    def __init__(self, env: gym.Env) -> None:
        self.scenario: Scenario | None = None
        """The LRGDE scenario (its curriculum range for the trainer; None: a plain env)."""
        self.name = env.spec.id if env.spec is not None else type(env.unwrapped).__name__
        """The scenario's name (a plain env: its Gymnasium id)."""
        self.source: Path | None = None
        """The scenario file (None: none)."""
        self.aircraft: str | None = None
        """The aircraft's name (None: a plain env)."""
        self.decision_period_s = math.nan
        """Simulated seconds per step (NaN: unknown)."""
        self.reward_gamma = 1.0
        """The shaping discount of the env's reward (1: undiscounted, or no shaping)."""
        self.zero_terminal_potential = False
        self.success_bonus = 0.0
        """The reward part of a success (what ``stage_switch: relabel`` takes off)."""

    def content_sha256(self) -> str | None:
        """The scenario's content hash, checked on resume (None: nothing to check)."""
        return None

    def reset_options(self, r_det: float, draw: float = 1.0) -> dict[str, Any]:
        """The reset options of a training episode at ``r_det``; ``draw`` in [0, 1) picks its scenario
        (:func:`~redcrl_jsbsim.episodes.seeding.mix_draw`)."""
        return {}

    def sectors(self, info: dict[str, Any]) -> tuple[int, int, int]:
        """The threat index in each (left, front, right) sensor sector after a step, -1 empty (the events)."""
        return NO_SECTORS

    def world(self) -> LRGDEEnv:
        """The LRGDE env underneath, for the exporters (snapshots, aircraft, edits); a ConfigError otherwise."""
        raise ConfigError(self.name, None, "an LRGDE env (recording and live links draw its world snapshots)")


class LRGDEAdapter(EnvAdapter):
    """LRGDE: its scenario's values and its world; with ``mix`` (scenario names or files, a share) that share
    of training episodes plays on the mix's scenarios, picked by draw, the rest on the env's own."""

    def __init__(self, env: gym.Env, mix: tuple[Sequence[str], float] = ((), 0.0)) -> None:
        super().__init__(env)
        self.core: LRGDEEnv = env.unwrapped
        self.scenario = sc = self.core.scenario
        self.mix = [_mix_scenario(name, sc) for name in mix[0]] if mix[1] else []
        """The scenarios a share :attr:`mix_share` of training episodes plays on (AgentConfig ``mix_scenarios``)."""
        self.mix_share = mix[1] if self.mix else 0.0
        self.name, self.source, self.decision_period_s = sc.name, sc.source, sc.timing.decision_period_s
        self.aircraft = self.core.flight.spec.name
        self.reward_gamma, self.zero_terminal_potential = sc.reward.gamma, sc.reward.zero_terminal_potential
        self.success_bonus = sc.reward.basic.success

    def content_sha256(self) -> str | None:
        return self.core.scenario.content_sha256()

    def reset_options(self, r_det: float, draw: float = 1.0) -> dict[str, Any]:
        if not self.mix:
            return {R_DET: r_det}
        chosen = self.mix[int(draw / self.mix_share * len(self.mix))] if draw < self.mix_share else self.scenario
        return {R_DET: r_det, "scenario": chosen}

    def sectors(self, info: dict[str, Any]) -> tuple[int, int, int]:
        return info["sectors"]

    def world(self) -> LRGDEEnv:
        return self.core


def _mix_scenario(name: str, own: Scenario) -> Scenario:
    """Scenario ``name`` of a training mix: it loads, and flies ``own``'s aircraft at its rates (a ConfigError
    naming ``mix_scenarios`` otherwise)."""
    try:
        sc = load_scenario(name)
    except ConfigError as exc:
        raise ConfigError(None, "mix_scenarios", f"scenario names or files, got {name!r} ({exc})") from None
    if (sc.aircraft, sc.timing.physics_hz, sc.timing.decision_period_s) != (
            own.aircraft, own.timing.physics_hz, own.timing.decision_period_s):
        raise ConfigError(None, "mix_scenarios", f"scenarios with the training scenario's aircraft and rates "
                          f"({own.aircraft}, {own.timing.physics_hz:g} Hz, {own.timing.decision_period_s:g} s), "
                          f"got {name!r}")
    return sc


def adapter_for(env: gym.Env, mix: tuple[Sequence[str], float] = ((), 0.0)) -> EnvAdapter:
    """The adapter of ``env``: :class:`LRGDEAdapter` for LRGDE (with a training ``mix``: names, share), the
    neutral :class:`EnvAdapter` otherwise (a plain env has no scenarios to mix)."""
    return LRGDEAdapter(env, mix) if isinstance(env.unwrapped, LRGDEEnv) else EnvAdapter(env)
