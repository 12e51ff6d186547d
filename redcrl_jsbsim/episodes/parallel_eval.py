"""Evaluation spread over worker processes: the same seeded episodes, the same results, in the same order.

Episode ``i`` is reset with seed ``seed + i`` whichever process plays it, and each process builds its own env
and policy from the two picklable factories, so a deterministic policy (scripted guidance, a trained agent
acting without noise) gives every episode exactly as :func:`~redcrl_jsbsim.episodes.evaluation.iter_episodes`
does. Each worker plays one episode at a time; results come back in episode order. Observers that only depend
on the episode (a recorder naming its files by episode and seed) see the same episodes as in one process.

A worker that dies (killed, out of memory, a crash in native code) is reported and replaced, and its episode
is played again from its seed by the replacement, so the results are still those of the serial evaluation.
An episode whose worker dies :data:`~redcrl_jsbsim.episodes.deaths.MAX_DEATHS` times raises
:class:`~redcrl_jsbsim.errors.WorkerFailure`. The workers are a :class:`~redcrl_jsbsim.episodes.pool.LocalPool`
with :class:`~redcrl_jsbsim.episodes.deaths.PlayAgain` (or Ray actors, the same rule): none outlives the
evaluation or the process that started it.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import gymnasium as gym
import torch
from tqdm import tqdm

from redcrl_jsbsim.episodes.deaths import PlayAgain
from redcrl_jsbsim.episodes.pool import LocalPool
from redcrl_jsbsim.episodes.rollout import EpisodeObserver, EpisodeResult, EpisodeStart, Policy, run_episode

ObserverFactory = Callable[[], Sequence[EpisodeObserver]]
Factories = tuple[Callable[[], gym.Env], Callable[[gym.Env], Policy], ObserverFactory | None]


class _EvaluationPlayer:
    """In an evaluation worker: its own env, policy and observers, playing the episodes it is sent."""

    def __init__(self, factories: Factories) -> None:
        torch.set_num_threads(1)
        make_env, make_policy, make_observers = factories
        self.env = make_env()
        self.policy = make_policy(self.env)
        self.observers = make_observers() if make_observers else ()

    def play(self, start: EpisodeStart) -> EpisodeResult:
        return run_episode(self.env, self.policy, start, self.observers)


def _report_to_stderr(message: str) -> None:
    tqdm.write(message, file=sys.stderr)  # above a progress bar, if there is one


def iter_parallel_episodes(make_env: Callable[[], gym.Env], make_policy: Callable[[gym.Env], Policy],
                           n_episodes: int, seed: int, options: dict[str, Any] | None, workers: int,
                           report: Callable[[str], None] = _report_to_stderr,
                           make_observers: ObserverFactory | None = None,
                           make_pool: Callable[..., Any] = LocalPool) -> Iterator[EpisodeResult]:
    """Episodes ``0 .. n - 1`` (seeds ``seed + i``) on ``workers`` processes, yielded in order; ``report``
    hears of every worker that died and the one started in its place. ``make_observers`` (picklable) gives each
    worker its observers of every episode it plays (``evaluate.py --record`` with ``--workers``). ``make_pool``:
    the local pool, or one with its interface (episodes.ray_pool.RayPool: Ray actors)."""
    factories = (make_env, make_policy, make_observers)
    starts = [EpisodeStart(i, seed + i, dict(options or {})) for i in range(n_episodes)]
    pool = make_pool(min(workers, n_episodes), lambda slot: factories, report, player=_EvaluationPlayer,
                     what="evaluation worker", jobs=starts[::-1], on_death=PlayAgain())
    try:
        finished: dict[int, EpisodeResult] = {}
        for i in range(n_episodes):
            while i not in finished:
                finished.update((r.episode, r) for r in pool.poll(None))
            yield finished.pop(i)
    finally:
        pool.close()
