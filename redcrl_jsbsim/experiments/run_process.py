"""One run of a sweep as a ``train.py`` child process (on this machine, or on a Ray node: experiments.sweep_ray).

The child gets its own session, so a Ctrl-C at the terminal reaches only its parent, which passes exactly one
signal on (a second one makes train.py abort without its checkpoint). It starts with SIGINT and SIGTERM at their
default dispositions and unblocked (a sweep started by ``cmd &`` ignores SIGINT and Ray's worker processes block
it; a child inherits both) and is sent SIGINT when its parent dies
(``PR_SET_PDEATHSIG``), so it never outlives the process that started it and still writes its checkpoint.
"""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
from collections.abc import Mapping
from typing import IO

from redcrl_jsbsim.stopping import reset_in_child

TRAIN_MODULE = "redcrl_jsbsim.commands.train"
PR_SET_PDEATHSIG = 1
_LIBC = ctypes.CDLL(None, use_errno=True)  # loaded here: the child between fork and exec should only call it


def _end_with_parent(parent: int) -> None:
    """In the child before exec: SIGINT and SIGTERM at their defaults and unblocked (never an ignore or a mask
    inherited from a background shell or Ray), and SIGINT when the parent dies (gone already: no run)."""
    reset_in_child()
    _LIBC.prctl(PR_SET_PDEATHSIG, signal.SIGINT, 0, 0, 0)
    if os.getppid() != parent:
        os._exit(130)


def start_train(argv: list[str], log: IO[str], env: Mapping[str, str] | None = None) -> subprocess.Popen:
    """``python -m redcrl_jsbsim.commands.train ARGV`` with this interpreter, stdout and stderr into ``log``."""
    parent = os.getpid()
    return subprocess.Popen([sys.executable, "-m", TRAIN_MODULE, *argv], stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True, env=env, preexec_fn=lambda: _end_with_parent(parent))
