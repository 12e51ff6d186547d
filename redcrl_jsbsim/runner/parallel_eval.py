"""Evaluation spread over worker processes: the same seeded episodes, the same results, in the same order.

Episode ``i`` is reset with seed ``seed + i`` whichever process plays it, and each process builds its own env
and policy from the two picklable factories, so a deterministic policy (scripted guidance, a trained agent
acting without noise) gives every episode exactly as :func:`~redcrl_jsbsim.runner.evaluation.iter_episodes`
does. Results come back in episode order (``Pool.imap``). Workers ignore Ctrl-C and end with the pool.
"""

from __future__ import annotations

import multiprocessing as mp
import signal
from collections.abc import Callable, Iterator
from typing import Any

import gymnasium as gym
import torch

from redcrl_jsbsim.runner.rollout import EpisodeResult, EpisodeStart, Policy, run_episode

_worker: dict[str, Any] = {}


def _init(make_env: Callable[[], gym.Env], make_policy: Callable[[gym.Env], Policy]) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    torch.set_num_threads(1)
    env = make_env()
    _worker.update(env=env, policy=make_policy(env))


def _play(start: EpisodeStart) -> EpisodeResult:
    return run_episode(_worker["env"], _worker["policy"], start)


def iter_parallel_episodes(make_env: Callable[[], gym.Env], make_policy: Callable[[gym.Env], Policy],
                           n_episodes: int, seed: int, options: dict[str, Any] | None, workers: int
                           ) -> Iterator[EpisodeResult]:
    """Episodes ``0 .. n - 1`` (seeds ``seed + i``) on ``workers`` processes, yielded in order."""
    starts = [EpisodeStart(i, seed + i, dict(options or {})) for i in range(n_episodes)]
    with mp.get_context("spawn").Pool(workers, initializer=_init, initargs=(make_env, make_policy)) as pool:
        yield from pool.imap(_play, starts)
