"""The in-process learner: the trainer's observer in its own episodes (:meth:`Trainer.run_episode`).

It stores every step once, with the final distance of a success (for ADT stage switches, see
:mod:`redcrl_jsbsim.agent.replay.stage_switch`), and makes the updates the schedule
(:mod:`~redcrl_jsbsim.training.schedule`) calls for after each step.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.replay import SequenceReplay
from redcrl_jsbsim.episodes.rollout import EpisodeStart


class LearningRun(Protocol):
    """What the in-process learner uses of its :class:`~redcrl_jsbsim.training.training.Trainer`."""

    config: AgentConfig
    replay: SequenceReplay
    env_steps: int

    def learn(self) -> None:
        """Make the updates due on the step just stored."""


class InProcessLearning:
    """The trainer's observer in its own episodes: stores every step once and learns when an update is due."""

    def __init__(self, trainer: LearningRun) -> None:
        self.trainer = trainer
        self._obs: np.ndarray | None = None

    def on_reset(self, env: Any, obs: np.ndarray, info: dict[str, Any], start: EpisodeStart) -> None:
        self._obs = obs

    def on_step(self, env: Any, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None:
        t = self.trainer
        success = terminated and info["reason"] == "success"
        t.replay.add(self._obs, action, reward, obs, terminated, truncated,
                     success_distance_m=info["distance_to_target_m"] if success else None)
        t.env_steps += 1
        t.learn()
        self._obs = obs

    def on_episode_end(self, env: Any, info: dict[str, Any]) -> None:
        """Nothing left: every step was stored as it came."""

    def close(self) -> None:
        """Holds nothing open."""
