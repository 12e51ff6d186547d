"""Atomic file writes: readers see the old file or the complete new one, never half of one.

Every exporter writes through :func:`write_atomically` so an interrupted run
(Ctrl-C, a full disk, an exception half-way through an ACMI file) leaves no
truncated output behind for a user or a later tool to trip over; logs that grow
(episodes.csv) append through :func:`append_durably`. Both fsync what they wrote.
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
    """Run ``write`` on a temporary file next to ``path``, sync it, rename it over ``path``, sync the folder.

    The temporary file lives in the same directory so that ``os.replace`` is a
    rename on one file system (atomic on POSIX and Windows). It is created with
    mode 0o666 so the final file respects the user's umask like any ``open``.
    The data is flushed and fsynced before the rename and the folder after it, so
    after a power loss ``path`` is the old file or the complete new one. A write
    that fails (a full disk, a file-size limit, an I/O error, a read-only folder)
    removes the temporary file and raises the OSError with ``path`` as its file name.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}{TEMP_SUFFIX}")
    try:
        make_folder(path.parent)
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        try:
            with os.fdopen(fd, "wb") as handle:
                write(handle)
                handle.flush()
                os.fsync(handle.fileno())
            os.replace(tmp, path)
        except BaseException:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            raise
        sync_folder(path.parent)
    except OSError as exc:
        raise naming(exc, path) from None
    return path


def append_durably(path: str | Path, data: bytes) -> None:
    """Append ``data`` to ``path`` (created if absent) and fsync it: all of it or none. A write that fails
    part-way is cut off again (the file keeps its old length) and raised with ``path`` as its file name."""
    path = Path(path)
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
    except OSError as exc:
        raise naming(exc, path) from None
    try:
        size = os.fstat(fd).st_size
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            os.fsync(fd)
        except OSError as exc:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, size)  # shrinking needs no space
            raise naming(exc, path) from None
    finally:
        os.close(fd)


def make_folder(folder: Path) -> None:
    """``mkdir -p``, each folder it creates synced into its parent."""
    if folder.is_dir():
        return
    make_folder(folder.parent)
    with contextlib.suppress(FileExistsError):
        folder.mkdir()
        sync_folder(folder.parent)


def sync_folder(folder: Path) -> None:
    """fsync a folder, so the names created or renamed in it survive a power loss."""
    fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def naming(exc: OSError, path: Path) -> OSError:
    """``exc`` with ``path`` as its file name when it had none or named a temporary file (the user's file)."""
    if exc.filename is not None and TEMP_SUFFIX not in str(exc.filename):
        return exc
    return OSError(exc.errno, exc.strerror or str(exc), str(path))
