"""Argument types and the process entry shared by the command-line scripts (train.py, evaluate.py, replay, sweep)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import NoReturn

from redcrl_jsbsim import __version__, stopping
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.validate import check_seed


def process_entry(main: Callable[[], int]) -> Callable[[], NoReturn]:
    """A command's process entry (console script, ``python -m``, the checkout's scripts): stop handlers for
    SIGINT and SIGTERM first, whatever was inherited (:func:`redcrl_jsbsim.stopping.install`), then exit with
    ``main()``'s status. Once it has returned the process only exits, so a late signal (the second of two,
    arriving as an interrupted command returns) must not turn into a KeyboardInterrupt at exit. A failed write
    or read no command handled itself (a full disk: ENOSPC, EFBIG, EIO, a read-only folder) is one line naming
    the file and status 1."""
    def run() -> NoReturn:
        try:
            stopping.install()
            code = main()
            stopping.ignore_stops()
        except KeyboardInterrupt as exc:
            code = stopping.exit_status(exc)
        except OSError as exc:
            stopping.ignore_stops()
            print(f"error: {describe_os_error(exc)}", file=sys.stderr)
            code = 1
        sys.exit(code)
    return run


def bad_input(exc: ConfigError) -> int:
    """Print bad input's one line (``error: SOURCE: FIELD: expected``) on stderr; return its exit status, 2."""
    print(f"error: {exc}", file=sys.stderr)
    return 2


def describe_os_error(exc: OSError) -> str:
    """``FILE: what went wrong`` of a failed read or write (the file first, as in every error line)."""
    where = f"{exc.filename}: " if exc.filename is not None else ""
    return f"{where}{exc.strerror or exc}"


def add_version(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """``--version``: print the program name and the package version, exit 0."""
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    return parser


def _int_at_least(low: int, what: str, text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what}, got {text!r}") from None
    if value < low:
        raise argparse.ArgumentTypeError(f"{what}, got {text}")
    return value


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1, with the usual 'invalid value' message otherwise."""
    return _int_at_least(1, "a positive integer", text)


def non_negative_int(text: str) -> int:
    """argparse type: an integer >= 0."""
    return _int_at_least(0, "an integer >= 0", text)


def positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a positive number, got {text!r}") from None
    if not 0.0 < value < float("inf"):
        raise argparse.ArgumentTypeError(f"a positive number, got {text}")
    return value


def seed(text: str) -> int:
    """argparse type: a seed, an integer 0..2**63-1."""
    try:
        return check_seed(int(text), None)
    except (ValueError, ConfigError):
        raise argparse.ArgumentTypeError(f"an integer 0..2**63-1, got {text!r}") from None
