"""Flying live: pacing to the wall clock, pausing, the hold mode and the operator's "next episode".

:class:`LiveControl` is an episode observer (placed after the links): after
every decision it waits until the step's simulated time is due (``t / speed``
wall seconds after the episode began) while keeping the links answering;
while the operator has paused it keeps waiting (simulated time stands still:
no ``step`` is taken) and the pause is not counted as late. A requested next
episode ends the current one with :class:`EpisodeRestart`, raised out of the
episode loop to the live command. :class:`OperatorPolicy` sets the policy
aside in the HOLD mode: the autopilot then flies a steady right turn of half
the aircraft's n_z limit, circling where it is.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from redcrl_jsbsim.env.contract import adapter_for
from redcrl_jsbsim.export.operator_link import EnvOperator

POLL_S = 0.02
"""Longest sleep between two services of the links while waiting."""
HOLD_ACTION = 0.5
"""The action (n_z / n_z max) of the HOLD mode: a right turn."""


class EpisodeRestart(Exception):
    """The operator asked for the next episode (MAV_CMD_MISSION_START)."""


class OperatorPolicy:
    """``policy`` in the POLICY mode, a steady turn in HOLD (the policy is not asked then)."""

    def __init__(self, policy: Any, operator: EnvOperator) -> None:
        self.policy, self.operator = policy, operator
        self._hold = np.array([HOLD_ACTION], dtype=np.float32)

    def reset(self) -> None:
        self.policy.reset()

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        return self._hold if self.operator.hold else self.policy.act(obs, info)


class LiveControl:
    """Paces episodes at ``speed`` x real time (None: as fast as they run) and honours pause / next episode."""

    def __init__(self, operator: EnvOperator, services: Sequence[Callable[[], None]],
                 speed: float | None = 1.0) -> None:
        self.operator, self.services, self.speed = operator, tuple(services), speed
        self._start = 0.0
        self._world: Any = None
        self.steps = 0

    def on_reset(self, env: Any, obs: np.ndarray, info: dict[str, Any], start: Any) -> None:
        self.operator.attach(env)
        self._world = adapter_for(env).world()
        self._start = time.monotonic()

    def on_step(self, env: Any, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None:
        self.steps += 1
        self.operator.stepped()
        t_s = self._world.snapshot().t_s
        due = None if self.speed is None else self._start + t_s / self.speed
        while True:
            if self.operator.restart_requested:
                raise EpisodeRestart
            now = time.monotonic()
            if self.operator.paused:
                self._wait(POLL_S)
                self._start += time.monotonic() - now  # a pause does not make the next steps late
                continue
            if due is None or now >= due:
                break
            self._wait(min(due - now, POLL_S))
        if due is None:
            self._serve()

    def _wait(self, seconds: float) -> None:
        self._serve()
        time.sleep(seconds)

    def _serve(self) -> None:
        for service in self.services:
            service()

    def on_episode_end(self, env: Any, info: dict[str, Any]) -> None:
        self._serve()

    def close(self) -> None:
        """The links are closed by their own observers."""
