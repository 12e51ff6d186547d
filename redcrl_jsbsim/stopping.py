"""How every long command stops: SIGINT (Ctrl-C) and SIGTERM (Slurm, Kubernetes, systemd, Ray, ``timeout``).

A command's process entry (:func:`redcrl_jsbsim.cli.process_entry`) calls :func:`install` first, so both
signals reach it whatever disposition it inherited: a program started by ``cmd &`` from a non-interactive shell
(``nohup``, job scripts, many CI runners) inherits SIGINT *ignored*, and Python then never raises
KeyboardInterrupt. From then on either signal raises :class:`Stopped`, a KeyboardInterrupt, so every
``except KeyboardInterrupt`` clean-up of the project runs for SIGTERM too. Where work can finish cleanly (the
training loop) :class:`Graceful` takes the first signal as a request instead, and the second one raises.

Exit statuses: 128 + the signal number, as a shell reports a process the signal ended: 130 (SIGINT), 143 (SIGTERM);
see :func:`exit_status`. Worker processes ignore both (:func:`ignore_stops`: their parent ends them), and a
child that runs a command gets the default dispositions back (:func:`reset_in_child`), never an inherited ignore.
"""

from __future__ import annotations

import signal
from collections.abc import Callable
from typing import Any, Protocol

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_received: list[int] = []
"""The stop signals this process received since :func:`install` (or the last :class:`Graceful` scope)."""


class Stopped(KeyboardInterrupt):
    """A stop signal arrived where the work cannot end cleanly (or a second one arrived)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)

    @property
    def status(self) -> int:
        """The process exit status for it: 128 + the signal number."""
        return 128 + self.signum


def _raise(signum: int, frame: Any) -> None:
    _received.append(signum)
    raise Stopped(signum)


def install() -> None:
    """At a command's start: SIGINT and SIGTERM unblocked, each raising :class:`Stopped`, whatever was
    inherited (an ignored SIGINT from ``cmd &``, a mask from Ray's workers)."""
    _received.clear()
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)
    for signum in STOP_SIGNALS:
        signal.signal(signum, _raise)


def ignore_stops() -> dict[int, Any]:
    """Ignore both signals (a clean-up that must not be cut, a worker); the handlers before, for :func:`restore`."""
    return {signum: signal.signal(signum, signal.SIG_IGN) for signum in STOP_SIGNALS}


def restore(previous: dict[int, Any]) -> None:
    """Put back the handlers :func:`ignore_stops` returned."""
    for signum, handler in previous.items():
        signal.signal(signum, handler)


def reset_in_child() -> None:
    """In a child between fork and exec: default dispositions and an unblocked mask, so the command it runs
    stops on the signals even before its :func:`install` (an inherited SIG_IGN would outlive exec)."""
    for signum in STOP_SIGNALS:
        signal.signal(signum, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)


def received() -> int | None:
    """The first stop signal received (None: none)."""
    return _received[0] if _received else None


def exit_status(exc: BaseException | None = None) -> int:
    """The status of a stopped command: 128 + the signal (of ``exc`` if it is :class:`Stopped`, else the first
    received); 130 for a KeyboardInterrupt with no signal recorded (an in-process caller's own Ctrl-C)."""
    if isinstance(exc, Stopped):
        return exc.status
    return 128 + (received() or signal.SIGINT)


class Stoppable(Protocol):
    stop_requested: bool

    def request_stop(self) -> None:
        """Set ``stop_requested``: end the work at its next clean point."""


class Graceful:
    """A scope where the first stop signal calls ``target.request_stop()`` and calls ``say`` with a message (the
    work ends at its next clean point); a second one raises :class:`Stopped`. The handlers before are restored."""

    def __init__(self, target: Stoppable, say: Callable[[str], None], finishing: str) -> None:
        self.target = target
        self.say = say
        self.finishing = finishing
        self.previous: dict[int, Any] = {}

    def __enter__(self) -> Graceful:
        _received.clear()
        try:
            self.previous = {signum: signal.signal(signum, self._handle) for signum in STOP_SIGNALS}
        except ValueError:  # not the main thread: signals cannot reach us anyway
            self.previous = {}
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        _received.append(signum)
        if self.target.stop_requested:
            raise Stopped(signum)
        self.target.request_stop()
        self.say(f"{signal.Signals(signum).name}: {self.finishing} (a second SIGINT or SIGTERM aborts)")

    def __exit__(self, *exc: Any) -> None:
        restore(self.previous)
