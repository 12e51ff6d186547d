"""The one local worker pool (multiprocessing, spawn context): training rollouts and parallel evaluation.

Each worker is a daemon child with two one-way pipes: messages in (read by a thread) and results out. This side
keeps the other end of each pipe and nothing else, so a worker sees EOF on its inbox the moment the pool closes
it or its parent dies, and leaves at once, mid-episode or not: none outlives its parent. Workers ignore SIGINT
and SIGTERM (their parent's to handle). A spawned child gets its parent's ``sys.path``; Ray actors and run
subprocesses get :func:`import_path`. Training (no ``jobs``): every worker plays on with the newest
:meth:`~LocalPool.publish`-ed state; evaluation (``jobs``): each worker plays one job at a time. A dead worker
is left to ``on_death`` (:mod:`~redcrl_jsbsim.episodes.deaths`).
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import queue
import sys
import threading
from collections.abc import Callable
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any

from redcrl_jsbsim.episodes.deaths import NewWorker
from redcrl_jsbsim.episodes.workers import RolloutWorker
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.stopping import ignore_stops

PACKAGE_PARENT = str(Path(__file__).resolve().parents[2])
"""First on a worker's PYTHONPATH, so it imports this checkout of the package where the path exists."""
JOIN_TIMEOUT_S = 5.0
"""How long a pool waits for a worker to leave before it kills it."""


def import_path(rest: str) -> str:
    """The PYTHONPATH of a worker or run started elsewhere: this package's folder first, then ``rest``."""
    return os.pathsep.join(p for p in (PACKAGE_PARENT, rest) if p)


class _Inbox:
    """The child's end of its inbox, read by a thread: each message in turn, or (``repeat``) the newest one,
    None while nothing newer came since the last :meth:`take`."""

    def __init__(self, conn: Connection, repeat: bool) -> None:
        self._messages: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._repeat, self._started = repeat, False
        threading.Thread(target=self._receive, args=(conn,), daemon=True).start()

    def _receive(self, conn: Connection) -> None:
        try:
            while True:
                self._messages.put(conn.recv())
        except (EOFError, OSError):
            os._exit(0)  # the pool closed or its process died: leave now, mid-episode or not

    def take(self) -> Any:
        if not self._repeat:
            return self._messages.get()
        message = None if self._started else self._messages.get()
        self._started = True
        while not self._messages.empty():
            message = self._messages.get()
        return message


def _child_main(player: Callable[[Any], Any], spec: Any, what: str, repeat: bool, inbox: Connection,
                outbox: Connection) -> None:
    ignore_stops()  # SIGINT and SIGTERM are the parent's to handle; it ends its workers
    messages = _Inbox(inbox, repeat)
    try:
        worker = player(spec)
    except ConfigError as exc:  # bad input (say a file it reads went away since its parent started):
        print(f"error: {what}: {exc}", file=sys.stderr, flush=True)  # the death of a worker that cannot start
        os._exit(2)
    while True:
        result = worker.play(messages.take())
        try:
            outbox.send(result)
        except (BrokenPipeError, OSError):
            os._exit(0)  # the parent is gone


class Worker:
    """One worker process of a :class:`LocalPool` (``slot``, ``pid``, ``job``: the job it is playing)."""

    def __init__(self, context: Any, slot: int, spec: Any, player: Callable[[Any], Any], what: str,
                 repeat: bool) -> None:
        inbox, self.to_child = context.Pipe(duplex=False)  # (receiving end, sending end)
        self.from_child, outbox = context.Pipe(duplex=False)
        name = what.format(slot=slot)
        self.process = context.Process(target=_child_main, args=(player, spec, name, repeat, inbox, outbox),
                                       daemon=True, name=name.replace(" ", "-"))
        self.process.start()
        inbox.close()
        outbox.close()
        self.slot, self.pid, self.job = slot, self.process.pid, None

    def send(self, message: Any) -> None:
        with contextlib.suppress(BrokenPipeError, OSError):  # it died: the pool's poll says so
            self.to_child.send(message)

    def exit_code(self) -> int | None:
        """The child's exit status once it has left (a closed pipe can come just before the exit)."""
        self.process.join(JOIN_TIMEOUT_S)
        return self.process.exitcode

    def end(self) -> None:
        """Close both pipes (the child leaves), wait for it, kill it if it does not."""
        for conn in (self.to_child, self.from_child):
            conn.close()
        self.process.join(JOIN_TIMEOUT_S)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()


class LocalPool:
    """``n`` local worker processes, the one in ``slot`` playing ``player(make_spec(slot))`` (picklable; by
    default training's :class:`~redcrl_jsbsim.episodes.workers.RolloutWorker`); ``report(message)`` hears about
    deaths and replacements. With ``jobs`` (next one last) each worker plays one at a time; ``on_death`` (by
    default :class:`~redcrl_jsbsim.episodes.deaths.NewWorker`) decides what a dead worker's slot gets."""

    def __init__(self, n: int, make_spec: Callable[[int], Any], report: Callable[[str], None], *,
                 player: Callable[[Any], Any] | None = None, what: str = "rollout worker {slot}",
                 jobs: list[Any] | None = None, on_death: Any = None) -> None:
        self._context = mp.get_context("spawn")
        self._make_spec, self._what = make_spec, what
        self._player = RolloutWorker if player is None else player
        self.report = report
        self.jobs = jobs
        self._on_death = NewWorker() if on_death is None else on_death
        self._state: Any = None
        self._workers: list[Worker] = []
        try:
            for slot in range(n):
                self._workers.append(self._start(slot))
        except BaseException:
            self.close()
            raise

    def _start(self, slot: int) -> Worker:
        w = Worker(self._context, slot, self._make_spec(slot), self._player, self._what, self.jobs is None)
        if self._state is not None:
            w.send(self._state)
        if self.jobs:
            self._give(w)
        return w

    def _give(self, w: Worker) -> None:
        w.job = self.jobs.pop()
        w.send(w.job)

    def pids(self) -> list[int]:
        return [w.pid for w in self._workers]

    def publish(self, state: Any) -> None:
        """Newest weights, noise schedule and R_det to every worker (they pick it up at their next episode)."""
        self._state = state
        for w in self._workers:
            w.send(state)

    def poll(self, timeout: float | None) -> list[Any]:
        """The results finished so far (waiting up to ``timeout`` s for one, None: until one); dead workers are
        left to ``on_death``; idle workers get the next jobs."""
        by_conn = {w.from_child: w for w in self._workers}
        sentinels = {w.process.sentinel: w for w in self._workers}
        out, dead = [], []
        for item in wait([*by_conn, *sentinels], timeout):
            if item in by_conn:
                try:
                    out.append(item.recv())
                except (EOFError, OSError):
                    dead.append(by_conn[item])
                    continue
                by_conn[item].job = None
                self._on_death.finished(by_conn[item])
            else:
                dead.append(sentinels[item])
        for w in dict.fromkeys(dead):
            code = w.exit_code()
            w.end()
            self._on_death.died(self, w, f"exit code {code}")
        for w in self._workers:
            if w.job is None and self.jobs:
                self._give(w)
        return out

    def restart(self, w: Worker) -> Worker:
        """A new worker in ``w``'s place (with the newest state, or the next job)."""
        replacement = self._start(w.slot)
        self._workers[self._workers.index(w)] = replacement
        return replacement

    def drop(self, w: Worker) -> None:
        """No worker in ``w``'s place."""
        self._workers.remove(w)

    def close(self) -> None:
        """End every worker (their unfinished episodes are dropped) and wait for them."""
        for w in self._workers:
            w.end()
        self._workers = []
