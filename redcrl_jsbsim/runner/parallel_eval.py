"""Evaluation spread over worker processes: the same seeded episodes, the same results, in the same order.

Episode ``i`` is reset with seed ``seed + i`` whichever process plays it, and each process builds its own env
and policy from the two picklable factories, so a deterministic policy (scripted guidance, a trained agent
acting without noise) gives every episode exactly as :func:`~redcrl_jsbsim.runner.evaluation.iter_episodes`
does. Each worker plays one episode at a time; results come back in episode order.

A worker that dies (killed, out of memory, a crash in native code) is reported and replaced, and its episode
is played again from its seed by the replacement, so the results are still those of the serial evaluation.
An episode whose worker dies :data:`MAX_DEATHS` times raises :class:`~redcrl_jsbsim.errors.WorkerFailure`.
Workers ignore Ctrl-C (it is the caller's), and leave as soon as the caller's end of their pipe closes, so
none outlives the evaluation or the process that started it, even when that one is killed.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import queue
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from multiprocessing.connection import Connection, wait
from typing import Any

import gymnasium as gym
import torch
from tqdm import tqdm

from redcrl_jsbsim.errors import WorkerFailure
from redcrl_jsbsim.runner.piped_process import PipedProcess, build_or_leave, send_or_leave
from redcrl_jsbsim.runner.rollout import EpisodeResult, EpisodeStart, Policy, run_episode

MAX_DEATHS = 3
"""Worker deaths while playing one episode before the evaluation gives up."""

Factories = tuple[Callable[[], gym.Env], Callable[[gym.Env], Policy]]


def _worker_main(factories: Factories, starts: Connection, results: Connection) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    torch.set_num_threads(1)
    todo: queue.SimpleQueue[EpisodeStart] = queue.SimpleQueue()

    def receive() -> None:
        try:
            while True:
                todo.put(starts.recv())
        except (EOFError, OSError):
            os._exit(0)  # the evaluation ended or its process died: leave now, mid-episode or not

    threading.Thread(target=receive, daemon=True).start()
    make_env, make_policy = factories
    env = build_or_leave(make_env, "evaluation worker")
    policy = build_or_leave(lambda: make_policy(env), "evaluation worker")
    while True:
        send_or_leave(results, run_episode(env, policy, todo.get()))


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
                           report: Callable[[str], None] = _report_to_stderr) -> Iterator[EpisodeResult]:
    """Episodes ``0 .. n - 1`` (seeds ``seed + i``) on ``workers`` processes, yielded in order; ``report``
    hears of every worker that died and the one started in its place."""
    context = mp.get_context("spawn")
    factories = (make_env, make_policy)
    todo = [EpisodeStart(i, seed + i, dict(options or {})) for i in reversed(range(n_episodes))]
    finished: dict[int, EpisodeResult] = {}
    deaths = [0] * n_episodes
    pool: list[_Worker] = []
    try:
        for _ in range(min(workers, n_episodes)):
            pool.append(_Worker(context, factories))
            pool[-1].play(todo.pop())
        for i in range(n_episodes):
            while i not in finished:
                _collect(pool, todo, finished, deaths, lambda: _Worker(context, factories), report)
            yield finished.pop(i)
    finally:
        for w in pool:
            w.end()


def _collect(pool: list[_Worker], todo: list[EpisodeStart], finished: dict[int, EpisodeResult],
             deaths: list[int], new_worker: Callable[[], _Worker], report: Callable[[str], None]) -> None:
    """Wait for the next finished episodes; give the idle workers the next ones; replace the dead."""
    by_conn = {w.from_child: w for w in pool}
    by_sentinel = {w.process.sentinel: w for w in pool}
    ready = wait([*by_conn, *by_sentinel])
    for w in dict.fromkeys(by_conn[x] if x in by_conn else by_sentinel[x] for x in ready):
        if _drain(w, finished) or not w.process.is_alive():
            _replace(pool, w, todo, deaths, new_worker, report)
        elif w.playing is None and todo:
            w.play(todo.pop())


def _drain(w: _Worker, finished: dict[int, EpisodeResult]) -> bool:
    """Take every result ``w`` has sent; True when its pipe is closed (it died)."""
    while w.from_child.poll():
        try:
            result = w.from_child.recv()
        except (EOFError, OSError):
            return True
        finished[result.episode] = result
        w.playing = None
    return False


def _replace(pool: list[_Worker], w: _Worker, todo: list[EpisodeStart], deaths: list[int],
             new_worker: Callable[[], _Worker], report: Callable[[str], None]) -> None:
    code, lost = w.exit_code(), w.playing
    w.end()
    pool.remove(w)
    what = "idle"
    if lost is not None:
        deaths[lost.episode] += 1
        if deaths[lost.episode] >= MAX_DEATHS:
            raise WorkerFailure(f"evaluation episode {lost.episode} (seed {lost.seed}) ended its worker process "
                                f"{MAX_DEATHS} times (last exit code {code})")
        todo.append(lost)
        what = f"playing episode {lost.episode} (seed {lost.seed}), which is played again"
    if not todo:
        report(f"evaluation worker pid {w.process.pid} died (exit code {code}) {what}")
        return
    replacement = new_worker()
    pool.append(replacement)
    replacement.play(todo.pop())
    report(f"evaluation worker pid {w.process.pid} died (exit code {code}) {what}; started worker pid "
           f"{replacement.process.pid} in its place")
