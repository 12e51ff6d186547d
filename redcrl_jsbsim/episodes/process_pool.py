"""Rollout workers as local processes (multiprocessing, spawn context): the default, no service needed.

Each worker has two one-way pipes: states in (a reader thread keeps only the newest, so the learner never
waits on a worker busy in an episode) and whole episodes out. Workers ignore SIGINT and SIGTERM (they are the
learner's to handle) and leave as soon as the learner's end of their pipe closes, so no worker outlives it, even when
the learner is killed. A worker that dies is reported and replaced; only its unfinished episode is lost.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import threading
from collections.abc import Callable
from multiprocessing.connection import Connection, wait
from typing import Any

from redcrl_jsbsim.stopping import ignore_stops
from redcrl_jsbsim.episodes.piped_process import PipedProcess, build_or_leave, send_or_leave
from redcrl_jsbsim.episodes.workers import EpisodeData, RolloutWorker, WorkerSpec, WorkerState, count_failed_start

def _worker_main(spec: WorkerSpec, states: Connection, episodes: Connection) -> None:
    ignore_stops()  # SIGINT and SIGTERM are the parent's to handle; it ends its workers
    worker = build_or_leave(lambda: RolloutWorker(spec), f"rollout worker {spec.slot}")
    newest: list[WorkerState | None] = [None]
    arrived = threading.Event()

    def receive() -> None:
        try:
            while True:
                message = states.recv()
                if message is None:
                    break
                newest[0] = message
                arrived.set()
        except (EOFError, OSError):
            pass
        os._exit(0)  # the learner closed or died: leave now, mid-episode or not

    threading.Thread(target=receive, daemon=True).start()
    arrived.wait()
    while True:
        state = newest[0]
        send_or_leave(episodes, worker.play(state if state is not worker.state else None))


class _Process(PipedProcess):
    def __init__(self, context: Any, spec: WorkerSpec) -> None:
        super().__init__(context, _worker_main, (spec,), f"rollout-worker-{spec.slot}")
        self.spec = spec


class ProcessPool:
    """N local worker processes. ``make_spec(slot)`` gives the spec of a new worker in ``slot``;
    ``report(message)`` hears about deaths and replacements."""

    def __init__(self, n: int, make_spec: Callable[[int], WorkerSpec], report: Callable[[str], None],
                 start_method: str = "spawn") -> None:
        self._context = mp.get_context(start_method)
        self._make_spec = make_spec
        self._report = report
        self._state: WorkerState | None = None
        self._workers: list[_Process] = []
        self._failed_starts = [0] * n
        try:
            for slot in range(n):
                self._workers.append(_Process(self._context, make_spec(slot)))
        except BaseException:
            self.close()
            raise

    def pids(self) -> list[int]:
        return [w.process.pid for w in self._workers]

    def publish(self, state: WorkerState) -> None:
        """Newest weights, noise schedule and R_det to every worker (they pick it up at their next episode)."""
        self._state = state
        for w in self._workers:
            w.send(state)

    def poll(self, timeout: float) -> list[EpisodeData]:
        """The episodes finished so far (waiting up to ``timeout`` s for one); dead workers are replaced."""
        by_conn = {w.from_child: w for w in self._workers}
        sentinels = {w.process.sentinel: w for w in self._workers}
        ready = wait([*by_conn, *sentinels], timeout)
        out, dead = [], []
        for item in ready:
            if item in by_conn:
                try:
                    out.append(item.recv())
                    self._failed_starts[by_conn[item].spec.slot] = 0
                except (EOFError, OSError):
                    dead.append(by_conn[item])
            else:
                dead.append(sentinels[item])
        for w in dict.fromkeys(dead):
            self._replace(w)
        return out

    def _replace(self, w: _Process) -> None:
        code = w.exit_code()
        w.end()
        slot = w.spec.slot
        count_failed_start(self._failed_starts, slot, f"last exit code {code}")
        replacement = _Process(self._context, self._make_spec(slot))
        self._workers[self._workers.index(w)] = replacement
        if self._state is not None:
            replacement.send(self._state)
        self._report(f"rollout worker {slot} (pid {w.process.pid}) died (exit code {code}); its unfinished "
                     f"episode is lost; started worker pid {replacement.process.pid} in its place")

    def close(self) -> None:
        """End every worker (their unfinished episodes are dropped) and wait for them."""
        for w in self._workers:
            w.end()
        self._workers = []
