"""The process table, read from /proc: which children a process has, and whether processes have ended."""

from __future__ import annotations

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
