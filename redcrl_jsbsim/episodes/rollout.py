"""The one episode loop: every episode of the project (training, evaluation, threat sweeps, recording, the
live MAVLink link, rollout workers) is played by :func:`run_episode`, on an env made by :func:`~redcrl_jsbsim.env.make.make_env`.

Observers see each reset with its :class:`EpisodeStart` (the episode's index, seed, reset options, R_det
and threat count among them, and the curriculum stage), every step, and the episode's end. A trainer learns
through the same hook: its in-process learner is an observer.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any, NamedTuple, Protocol

import gymnasium as gym
import numpy as np

from redcrl_jsbsim.env import contract
from redcrl_jsbsim.env.make import env_for, make_env

__all__ = ["EpisodeObserver", "EpisodeResult", "EpisodeStart", "Policy", "env_for", "make_env", "run_episode"]


class Policy(Protocol):
    """Anything that acts: scripted guidance, a random policy, a trained agent."""

    def reset(self) -> None:
        """Forget the previous episode (histories, filters)."""

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        """The action for this observation (``info`` is the env's info of the same step)."""


class EpisodeStart(NamedTuple):
    """What an episode was started with: everything needed to play it again."""

    episode: int
    seed: int | None
    options: dict[str, Any]
    """The reset options (``r_det_m``, ``n_threats``, ...; empty = the scenario's own values)."""
    stage: int | None = None
    """The curriculum stage of a training episode (None in evaluation)."""


class EpisodeObserver(Protocol):
    """Sees every reset and step of an episode (the recorder, the MAVLink link and the in-process learner)."""

    def on_reset(self, env: gym.Env, obs: np.ndarray, info: dict[str, Any], start: EpisodeStart) -> None: ...

    def on_step(self, env: gym.Env, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None: ...

    def on_episode_end(self, env: gym.Env, info: dict[str, Any]) -> None: ...

    def close(self) -> None: ...


class EpisodeResult(NamedTuple):
    episode: int
    seed: int
    reason: str  #: :func:`~redcrl_jsbsim.env.contract.end_reason` (LRGDE: success, threat, left_zone, ...)
    success: bool
    threat_index: int
    steps: int
    sim_time_s: float
    episode_return: float
    final_distance_m: float
    r_det_m: float
    act_time_s: float  #: wall time spent in policy.act over the episode


def run_episode(env: gym.Env, policy: Policy, start: EpisodeStart,
                observers: Sequence[EpisodeObserver] = ()) -> EpisodeResult:
    """Play one episode from ``env.reset(seed=start.seed, options=start.options)`` to its end."""
    obs, info = env.reset(seed=start.seed, options=start.options or None)
    policy.reset()
    for observer in observers:
        observer.on_reset(env, obs, info, start)
    steps, ret, act_time = 0, 0.0, 0.0
    while True:
        t0 = time.perf_counter()
        action = policy.act(obs, info)
        act_time += time.perf_counter() - t0
        obs, reward, terminated, truncated, info = env.step(action)
        steps += 1
        ret += float(reward)
        for observer in observers:
            observer.on_step(env, action, obs, reward, terminated, truncated, info)
        if terminated or truncated:
            break
    for observer in observers:
        observer.on_episode_end(env, info)
    reason = contract.end_reason(info, truncated)
    dt = contract.adapter_for(env).decision_period_s
    return EpisodeResult(start.episode, start.seed, reason, reason == contract.SUCCESS, contract.threat_index(info),
                         steps, steps * dt, ret, contract.distance_m(info), contract.r_det_m(info), act_time)
