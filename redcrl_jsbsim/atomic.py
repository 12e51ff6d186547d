"""Atomic file writes: readers see the old file or the complete new one, never half of one.

Every exporter writes through :func:`write_atomically` so an interrupted run
(Ctrl-C, a full disk, an exception half-way through an ACMI file) leaves no
truncated output behind for a user or a later tool to trip over.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO


TEMP_SUFFIX = ".tmp"
_TEMP_NAME = re.compile(r"\..+\.(\d+)\.[0-9a-f]{8}\.tmp")


def pid_alive(pid: int) -> bool:
    """Whether a process ``pid`` exists (on this machine)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True  # someone else's process, or not a pid we can ask about: keep its files
    return True


def remove_stale_temps(directory: str | Path) -> list[Path]:
    """Delete the temporary files :func:`write_atomically` left in ``directory`` when its process was killed
    (their names carry the writer's pid; files of live processes stay). Returns what was removed."""
    removed = []
    with contextlib.suppress(FileNotFoundError, NotADirectoryError):
        for entry in Path(directory).iterdir():
            match = _TEMP_NAME.fullmatch(entry.name)
            if match and entry.is_file() and not pid_alive(int(match.group(1))):
                with contextlib.suppress(FileNotFoundError):
                    entry.unlink()
                    removed.append(entry)
    return removed


def write_atomically(path: str | Path, write: Callable[[BinaryIO], None]) -> Path:
    """Run ``write`` on a temporary file next to ``path``, then rename it over ``path``.

    The temporary file lives in the same directory so that ``os.replace`` is a
    rename on one file system (atomic on POSIX and Windows). It is created with
    mode 0o666 so the final file respects the user's umask like any ``open``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}{TEMP_SUFFIX}")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as handle:
            write(handle)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    return path
