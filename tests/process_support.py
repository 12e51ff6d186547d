"""The process table, read from /proc: which children a process has, and whether processes have ended."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path


def children_of(pid: int, trackers: bool = False) -> set[int]:
    """Live (not zombie) processes whose parent is ``pid``, from the process table; multiprocessing's
    resource tracker (one per parent, it ends with it) only when ``trackers``."""
    found = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
                tracker = b"resource_tracker" in (entry / "cmdline").read_bytes()
            except OSError:
                continue
            if int(fields[1]) == pid and fields[0] != "Z" and (trackers or not tracker):
                found.add(int(entry.name))
    return found


def alive(pids: set[int], wait_s: float = 10.0) -> set[int]:
    """Those of ``pids`` still running (neither gone nor zombies) after up to ``wait_s`` s."""
    def running(p: int) -> bool:
        try:
            return Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
        except OSError:
            return False
    deadline = time.monotonic() + wait_s
    while any(running(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    return {p for p in pids if running(p)}


IGNORING_SIGINT = [sys.executable, "-c", "import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_IGN); "
                   "os.execv(sys.executable, [sys.executable, *sys.argv[1:]])"]
"""A prefix that runs ``python ARGS`` with SIGINT ignored, as ``cmd &`` from a non-interactive shell (nohup, job
scripts, CI runners) starts it: the disposition survives exec."""


def wait_for(condition, proc: subprocess.Popen, timeout_s: float = 180.0, what: str = "the condition") -> None:
    """Poll ``condition()`` until true; fail if ``proc`` ends first or time runs out."""
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert proc.poll() is None, f"the process ended (status {proc.returncode}) before {what}"
        assert time.monotonic() < deadline, f"{what} did not happen within {timeout_s:.0f} s"
        time.sleep(0.1)
