"""One process per run folder: a second train.py, --resume or sweep on a folder in use refuses with one line
naming the holder (exit 2); the lock of a killed process is taken over (issue 21). Real processes throughout."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

from agent_support import SMALL, TINY, set_flags
from process_support import wait_for
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.locking import LOCK_FILE
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.training.run_dir import RunDir

ENV = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
FLAGS = ["--device", "cpu", "--no-progress", *set_flags(SMALL)]


def command(*args: str, timeout_s: float = 300.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", *args], cwd=PROJECT_ROOT, env=ENV, capture_output=True, text=True,
                          timeout=timeout_s)


def refused_by(done: subprocess.CompletedProcess, folder: Path, pid: int) -> None:
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert lines[0].startswith(f"error: {folder}: ") and f"in use by process {pid} on " in lines[0], lines[0]


def test_a_run_in_use_is_refused_and_a_dead_holder_is_taken_over(tmp_path: Path) -> None:
    out = tmp_path / "compare"
    run = out / "td3_seed2"
    first = subprocess.Popen([sys.executable, "-m", "redcrl_jsbsim.commands.train", "--algo", "td3", "--scenario",
                              str(TINY), "--seed", "2", "--episodes", "1000", "--run-dir", str(run), *FLAGS],
                             cwd=PROJECT_ROOT, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for(lambda: RunDir(run).checkpoint_file.is_file(), first, what="the first checkpoint")
        before = list(run.iterdir())
        refused_by(command("redcrl_jsbsim.commands.train", "--resume", str(run), "--no-progress"), run, first.pid)
        refused_by(command("redcrl_jsbsim.sweep", "--algos", "td3", "--seeds", "2", "--scenario", str(TINY),
                           "--episodes", "1000", "--out", str(out), *FLAGS[:2]), run, first.pid)
        assert list(run.iterdir()) == before  # nothing written by the refused commands
    finally:
        first.send_signal(signal.SIGKILL)
        first.wait()
    assert f"process {first.pid} on " in (run / LOCK_FILE).read_text()  # left by the dead process
    episodes = load_checkpoint(run)["progress"]["episode"] + 1
    done = command("redcrl_jsbsim.commands.train", "--resume", str(run), "--episodes", str(episodes), "--no-progress")
    assert done.returncode == 0, done.stderr
    assert load_checkpoint(run)["progress"]["episode"] == episodes


def test_a_second_sweep_on_the_same_folder_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "compare"
    out.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; from redcrl_jsbsim.locking import FolderLock; "
                               f"FolderLock({str(out)!r}, 'sweep').acquire(); print('held', flush=True); "
                               "time.sleep(600)"], env=ENV, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        refused_by(command("redcrl_jsbsim.sweep", "--algos", "td3", "--scenario", str(TINY), "--out", str(out)),
                   out, holder.pid)
    finally:
        holder.kill()
        holder.wait()
    assert sorted(p.name for p in out.iterdir()) == [LOCK_FILE]
