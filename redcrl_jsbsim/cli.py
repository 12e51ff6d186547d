"""Argument types and the process entry shared by the command-line scripts (train.py, evaluate.py, replay, sweep)."""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Callable
from typing import NoReturn

from redcrl_jsbsim import __version__
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.validate import check_seed


def process_entry(main: Callable[[], int]) -> Callable[[], NoReturn]:
    """A command's process entry (console script, ``python -m``, the checkout's scripts): exit with ``main()``'s
    status. Once it has returned the process only exits, so a late Ctrl-C (the second of two, arriving as an
    interrupted command returns 130) must not turn into a KeyboardInterrupt at exit (status -2)."""
    def run() -> NoReturn:
        try:
            code = main()
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        except KeyboardInterrupt:
            code = 130
        sys.exit(code)
    return run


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
