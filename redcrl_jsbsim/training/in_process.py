"""The in-process learner: the trainer's observer in its own episodes (:meth:`Trainer.run_episode`).

It stores every step once, with the final distance of a success (for ADT stage switches, see
:mod:`redcrl_jsbsim.agent.replay.stage_switch`), and makes the updates the schedule
(:mod:`~redcrl_jsbsim.training.schedule`) calls for after each step.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from redcrl_jsbsim.env import contract
from redcrl_jsbsim.episodes.rollout import EpisodeStart


class LearningRun(Protocol):
    """What the in-process learner uses of its :class:`~redcrl_jsbsim.training.training.Trainer`."""

    def store_step(self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray, terminated: bool,
                   truncated: bool, success_distance_m: float | None) -> None:
        """Store one step, count it and make the updates due on it."""


class InProcessLearning:
    """The trainer's observer in its own episodes: stores every step once and learns when an update is due."""

    def __init__(self, trainer: LearningRun) -> None:
        self.trainer = trainer
        self._obs: np.ndarray | None = None

    def on_reset(self, env: Any, obs: np.ndarray, info: dict[str, Any], start: EpisodeStart) -> None:
        self._obs = obs

    def on_step(self, env: Any, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None:
        success = contract.is_success(info, terminated)
        self.trainer.store_step(self._obs, action, reward, obs, terminated, truncated,
                                contract.distance_m(info) if success else None)
        self._obs = obs

    def on_episode_end(self, env: Any, info: dict[str, Any]) -> None:
        """Nothing left: every step was stored as it came."""

    def close(self) -> None:
        """Holds nothing open."""
