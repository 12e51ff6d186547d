"""Checks shared by every entry point: numbers, seeds and output paths, each failing as a ConfigError.

The command-line tools run these before any simulation or any file, so a bad
argument costs nothing and leaves nothing behind.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Annotated, Any

from pydantic import Strict

from redcrl_jsbsim.errors import ConfigError

Real = Annotated[float, Strict()]
"""A pydantic number field: an int or a float, never a bool or a string (a bool is not a distance). Models
using it set ``allow_inf_nan=False``, so it is finite as well."""
Int = Annotated[int, Strict()]

MAX_SEED = 2**63 - 1
"""Largest seed (numpy's SeedSequence takes any integer >= 0; this keeps seed + episode an int64)."""


def is_real(value: Any) -> bool:
    """A finite int or float that is not a bool."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def check_seed(value: Any, source: str | Path | None, field: str = "seed") -> int:
    """A seed: an integer 0..2**63-1 (numpy refuses negative seeds)."""
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= MAX_SEED:
        raise ConfigError(source, field, f"an integer seed 0..{MAX_SEED}, got {value!r}")
    return value


def _existing_ancestor(path: Path) -> Path:
    ancestor = path.absolute()
    while not ancestor.exists():
        ancestor = ancestor.parent
    return ancestor


def check_output_dir(path: str | Path, flag: str) -> Path:
    """``path`` is a directory, or can be created, and can be written to."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ConfigError(path, flag, "a directory, but this is an existing file")
    ancestor = _existing_ancestor(path)
    if not ancestor.is_dir():
        raise ConfigError(path, flag, f"a path that can be created, but {ancestor} is a file")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise ConfigError(path, flag, f"a writable location, but {ancestor} is not writable")
    return path


def check_output_file(path: str | Path, flag: str, suffixes: tuple[str, ...] = ()) -> Path:
    """``path`` names a file (with one of ``suffixes``) that can be written: not a directory, its folder writable."""
    path = Path(path)
    name = path.name.lower()
    if suffixes and (not name.endswith(suffixes) or name in suffixes):
        raise ConfigError(path, flag, f"a file name ending in {' or '.join(suffixes)}")
    if path.is_dir():
        raise ConfigError(path, flag, "a file name, but this is a directory")
    if path.exists() and not os.access(path, os.W_OK):
        raise ConfigError(path, flag, "a writable file, but this one is read-only")
    check_output_dir(path.parent, flag)
    return path
