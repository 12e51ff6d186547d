"""Evaluation spread over worker processes: the same seeded episodes, the same results, in the same order.

Episode ``i`` is reset with seed ``seed + i`` whichever process plays it, and each process builds its own env
and policy from the two picklable factories, so a deterministic policy (scripted guidance, a trained agent
acting without noise) gives every episode exactly as :func:`~redcrl_jsbsim.episodes.evaluation.iter_episodes`
does. Each worker plays one episode at a time; results come back in episode order. Observers that only depend
on the episode (a recorder naming its files by episode and seed) see the same episodes as in one process.

A worker that dies (killed, out of memory, a crash in native code) is reported and replaced, and its episode
is played again from its seed by the replacement, so the results are still those of the serial evaluation.
An episode whose worker dies :data:`MAX_DEATHS` times raises :class:`~redcrl_jsbsim.errors.WorkerFailure`.
Workers ignore SIGINT and SIGTERM (they are the caller's), and leave as soon as the caller's end of their pipe
closes, so none outlives the evaluation or the process that started it, even when that one is killed.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import queue
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from multiprocessing.connection import Connection, wait
from typing import Any

import gymnasium as gym
import torch
from tqdm import tqdm

from redcrl_jsbsim.errors import WorkerFailure
from redcrl_jsbsim.stopping import ignore_stops
from redcrl_jsbsim.episodes.piped_process import PipedProcess, build_or_leave, send_or_leave
from redcrl_jsbsim.episodes.rollout import EpisodeObserver, EpisodeResult, EpisodeStart, Policy, run_episode

MAX_DEATHS = 3
"""Worker deaths while playing one episode before the evaluation gives up."""

ObserverFactory = Callable[[], Sequence[EpisodeObserver]]
Factories = tuple[Callable[[], gym.Env], Callable[[gym.Env], Policy], ObserverFactory | None]


def _worker_main(factories: Factories, starts: Connection, results: Connection) -> None:
    ignore_stops()  # SIGINT and SIGTERM are the parent's to handle; it ends its workers
    torch.set_num_threads(1)
    todo: queue.SimpleQueue[EpisodeStart] = queue.SimpleQueue()

    def receive() -> None:
        try:
            while True:
                todo.put(starts.recv())
        except (EOFError, OSError):
            os._exit(0)  # the evaluation ended or its process died: leave now, mid-episode or not

    threading.Thread(target=receive, daemon=True).start()
    make_env, make_policy, make_observers = factories
    env = build_or_leave(make_env, "evaluation worker")
    policy = build_or_leave(lambda: make_policy(env), "evaluation worker")
    observers = build_or_leave(make_observers, "evaluation worker") if make_observers else ()
    while True:
        send_or_leave(results, run_episode(env, policy, todo.get(), observers))


class _Worker(PipedProcess):
    def __init__(self, context: Any, factories: Factories) -> None:
        super().__init__(context, _worker_main, (factories,), "evaluation-worker")
        self.playing: EpisodeStart | None = None

    def play(self, start: EpisodeStart) -> None:
        self.playing = start
        self.send(start)


def _report_to_stderr(message: str) -> None:
    tqdm.write(message, file=sys.stderr)  # above a progress bar, if there is one


def iter_parallel_episodes(make_env: Callable[[], gym.Env], make_policy: Callable[[gym.Env], Policy],
                           n_episodes: int, seed: int, options: dict[str, Any] | None, workers: int,
                           report: Callable[[str], None] = _report_to_stderr,
                           make_observers: ObserverFactory | None = None) -> Iterator[EpisodeResult]:
    """Episodes ``0 .. n - 1`` (seeds ``seed + i``) on ``workers`` processes, yielded in order; ``report``
    hears of every worker that died and the one started in its place. ``make_observers`` (picklable) gives each
    worker its observers of every episode it plays (``evaluate.py --record`` with ``--workers``)."""
    pool = _Pool((make_env, make_policy, make_observers), [EpisodeStart(i, seed + i, dict(options or {})) for i in range(n_episodes)],
                 report)
    try:
        for _ in range(min(workers, n_episodes)):
            pool.start_worker()
        for i in range(n_episodes):
            while i not in pool.finished:
                pool.collect()
            yield pool.finished.pop(i)
    finally:
        pool.close()


class _Pool:
    """The evaluation's workers and the episodes not yet played (``todo``, next one last)."""

    def __init__(self, factories: Factories, starts: list[EpisodeStart], report: Callable[[str], None]) -> None:
        self.context = mp.get_context("spawn")
        self.factories = factories
        self.todo = starts[::-1]
        self.finished: dict[int, EpisodeResult] = {}
        self.deaths = [0] * len(starts)
        self.workers: list[_Worker] = []
        self.report = report

    def start_worker(self) -> _Worker:
        w = _Worker(self.context, self.factories)
        self.workers.append(w)
        w.play(self.todo.pop())
        return w

    def collect(self) -> None:
        """Wait for the next finished episodes; give the idle workers the next ones; replace the dead."""
        by_conn = {w.from_child: w for w in self.workers}
        by_sentinel = {w.process.sentinel: w for w in self.workers}
        ready = wait([*by_conn, *by_sentinel])
        for w in dict.fromkeys(by_conn[x] if x in by_conn else by_sentinel[x] for x in ready):
            if self._drain(w) or not w.process.is_alive():
                self._replace(w)
            elif w.playing is None and self.todo:
                w.play(self.todo.pop())

    def _drain(self, w: _Worker) -> bool:
        """Take every result ``w`` has sent; True when its pipe is closed (it died)."""
        while w.from_child.poll():
            try:
                result = w.from_child.recv()
            except (EOFError, OSError):
                return True
            self.finished[result.episode] = result
            w.playing = None
        return False

    def _replace(self, w: _Worker) -> None:
        code, lost = w.exit_code(), w.playing
        w.end()
        self.workers.remove(w)
        message = f"evaluation worker pid {w.process.pid} died (exit code {code}) "
        if lost is None:
            message += "idle"
        else:
            self.deaths[lost.episode] += 1
            if self.deaths[lost.episode] >= MAX_DEATHS:
                raise WorkerFailure(f"evaluation episode {lost.episode} (seed {lost.seed}) ended its worker "
                                    f"process {MAX_DEATHS} times (last exit code {code})")
            self.todo.append(lost)
            message += f"playing episode {lost.episode} (seed {lost.seed}), which is played again"
        if self.todo:
            message += f"; started worker pid {self.start_worker().process.pid} in its place"
        self.report(message)

    def close(self) -> None:
        for w in self.workers:
            w.end()
        self.workers = []
