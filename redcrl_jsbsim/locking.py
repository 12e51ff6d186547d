"""One process per folder: an exclusive ``flock`` on ``FOLDER/.lock`` held while a run (or a sweep) uses it.

The lock file holds the holder's pid, host and command line, so a second ``train.py``, ``--resume`` or sweep on
a folder in use refuses with one line naming that process (:class:`~redcrl_jsbsim.errors.ConfigError`,
status 2). The kernel drops a ``flock`` when its process ends, however it ends (SIGKILL, a crash), so a lock
file left by a dead process is simply taken over. The descriptor is close-on-exec: worker processes never
hold it. ``flock`` is per machine: on NFS it is emulated (Linux >= 2.6.12) and only as good as the server's locks.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import socket
import sys
from pathlib import Path

from redcrl_jsbsim.errors import ConfigError

LOCK_FILE = ".lock"


class FolderLock:
    """The lock of ``folder`` (which must exist when :meth:`acquire` is called)."""

    def __init__(self, folder: str | Path, what: str = "run") -> None:
        self.folder = Path(folder)
        self.file = self.folder / LOCK_FILE
        self.what = what
        self._fd: int | None = None

    def acquire(self) -> FolderLock:
        """Take the lock, or ConfigError naming the process that holds it."""
        if self._fd is not None:
            return self
        try:
            fd, stamped = os.open(self.file, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666), True
        except OSError as exc:
            try:  # a read-only folder or file: still lockable (the write that fails later says so)
                fd, stamped = os.open(self.file, os.O_RDONLY | os.O_CLOEXEC), False
            except OSError:
                raise ConfigError(self.folder, None, f"a folder this process can lock ({exc.strerror})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            holder = os.pread(fd, 4096, 0).decode("utf-8", "replace").strip() or "another process"
            os.close(fd)
            if exc.errno not in (errno.EWOULDBLOCK, errno.EACCES):
                raise ConfigError(self.folder, None, f"a folder that can be locked ({exc.strerror})") from None
            raise ConfigError(self.folder, None, f"a {self.what} folder no other process uses; it is in use by "
                                                 f"{holder} (wait for it to end or stop it)") from None
        stamp = f"process {os.getpid()} on {socket.gethostname()} ({' '.join(sys.argv)[:300]})\n".encode()
        with contextlib.suppress(OSError):  # a full disk: the lock holds all the same, only unnamed
            if stamped:
                os.ftruncate(fd, 0)
                os.pwrite(fd, stamp, 0)
        self._fd = fd
        return self

    def release(self) -> None:
        """Let the folder go (the file stays: removing it could let two processes lock two different files)."""
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.close(self._fd)
            self._fd = None

    def __enter__(self) -> FolderLock:
        return self.acquire()

    def __exit__(self, *exc: object) -> None:
        self.release()
