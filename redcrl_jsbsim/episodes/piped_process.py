"""A local worker process with two one-way pipes, as both local pools use it (training rollouts, evaluation).

``target(*args, inbox, outbox)`` runs in a daemon child of the spawn context; this side keeps the other end
of each pipe (``to_child`` to send, ``from_child`` to receive) and nothing else, so the child sees EOF on its
inbox the moment this side closes it or dies, which is how workers know to leave.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any, TypeVar

from redcrl_jsbsim.errors import ConfigError

T = TypeVar("T")

JOIN_TIMEOUT_S = 5.0
"""How long :meth:`PipedProcess.end` waits for a worker to leave before it kills it."""


class PipedProcess:
    def __init__(self, context: Any, target: Callable[..., None], args: tuple[Any, ...], name: str) -> None:
        inbox, self.to_child = context.Pipe(duplex=False)  # (receiving end, sending end)
        self.from_child, outbox = context.Pipe(duplex=False)
        self.process = context.Process(target=target, args=(*args, inbox, outbox), daemon=True, name=name)
        self.process.start()
        inbox.close()
        outbox.close()

    def send(self, message: Any) -> None:
        try:
            self.to_child.send(message)
        except (BrokenPipeError, OSError):
            pass  # it died: its pool's poll says so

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


def build_or_leave(build: Callable[[], T], what: str) -> T:
    """In the child: ``build()``, or, on bad input (say a file it reads went away since its parent started),
    one error line and exit status 2, which the pool sees as the death of a worker that could not start."""
    try:
        return build()
    except ConfigError as exc:
        print(f"error: {what}: {exc}", file=sys.stderr, flush=True)
        os._exit(2)


def send_or_leave(outbox: Connection, message: Any) -> None:
    """In the child: send ``message``, or leave at once if the parent is gone."""
    try:
        outbox.send(message)
    except (BrokenPipeError, OSError):
        os._exit(0)
