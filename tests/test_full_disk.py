"""Full disks and failed writes (issue 21): a write that fails (EFBIG under a file-size limit, ENOSPC on a full
file system, a read-only folder) ends the command with one line naming the file, status 1; the last good
checkpoint stays loadable and nothing half-written is left under a final name. Every writer of a run is
covered: the checkpoint, episodes.csv, the TensorBoard log and recordings."""

from __future__ import annotations

import contextlib
import os
import resource
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from agent_support import SMALL, TINY, set_flags
from process_support import wait_for
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.atomic import TEMP_SUFFIX
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.training.resume import read_episode_rows
from redcrl_jsbsim.training.run_dir import RunDir

ENV = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
IGNORING_SIGXFSZ = [sys.executable, "-c", "import os, signal, sys; signal.signal(signal.SIGXFSZ, signal.SIG_IGN); "
                    "os.execv(sys.executable, [sys.executable, *sys.argv[1:]])"]
"""Without SIGXFSZ ignored a process that passes its file-size limit is killed; ignored, the write fails: EFBIG."""
TRAIN = ["-m", "redcrl_jsbsim.commands.train", "--algo", "td3", "--scenario", str(TINY), "--seed", "6",
         "--device", "cpu", "--no-progress", *set_flags({**SMALL, "checkpoint_every": 1})]


def one_error_line(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip() and "finishing this episode" not in line]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def no_temporary_files(folder: Path) -> None:
    assert not [p for p in folder.rglob(f"*{TEMP_SUFFIX}")], "a half-written file was left behind"


def test_a_checkpoint_past_the_file_size_limit_keeps_the_last_one(tmp_path: Path) -> None:
    run = RunDir(tmp_path / "r")
    proc = subprocess.Popen([*IGNORING_SIGXFSZ, *TRAIN, "--episodes", "50", "--run-dir", str(run.path)],
                            cwd=PROJECT_ROOT, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(run.checkpoint_file.is_file, proc, what="the first checkpoint")
        # The next checkpoint is ~4 KB larger (the replay grows); every other file stays far below this.
        limit = run.checkpoint_file.stat().st_size + 1000
        resource.prlimit(proc.pid, resource.RLIMIT_FSIZE, (limit, limit))
        _, err = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 1
    line = one_error_line(err)
    assert line.startswith(f"error: {run.checkpoint_file}: File too large; the last checkpoint is "), line
    no_temporary_files(run.path)
    kept = load_checkpoint(run.checkpoint_file)["progress"]["episode"]
    assert kept >= 1 and len(read_episode_rows(run, kept)) >= kept
    done = subprocess.run([sys.executable, *TRAIN[:2], "--resume", str(run.path), "--episodes", str(kept + 1),
                           "--no-progress"], cwd=PROJECT_ROOT, env=ENV, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert [int(r["episode"]) for r in run.read_csv()] == list(range(1, kept + 2))


WRITERS = {
    "episodes.csv": "run = RunDir(folder); run.create({'algo': 'td3'}); target = run.csv_file; "
                    "write = lambda: run.append_csv({'episode': 1, 'reason': 'x' * 200})",
    "tensorboard": "log = EventLog(folder / 'tb'); target = log.file; "
                   "write = lambda: log.write({f'tag{i}': float(i) for i in range(40)}, 7)",
    "recording": "target = folder / 'ep.npz'; target.write_bytes(b'old'); "
                 "write = lambda: save_recording(synthetic_recording(), target)",
    "checkpoint": "target = folder / 'latest.pt'; target.write_bytes(b'old'); "
                  "write = lambda: write_atomically(target, lambda f: write_checkpoint(f, STATE))",
}
CHILD = """
import resource, signal, sys
from pathlib import Path
sys.path.insert(0, {tests!r})
from export_support import synthetic_recording
from redcrl_jsbsim.agent.checkpoint import write_checkpoint
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.export.recording import save_recording
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.tb_events import EventLog
import torch
STATE = {{'algo': 'td3', 'obs_dim': 1, 'act_dim': 1, 'config': {{}}, 'agent': {{'w': torch.zeros(10_000)}}}}
folder = Path({folder!r})
{setup}
before = target.read_bytes()
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
resource.setrlimit(resource.RLIMIT_FSIZE, (len(before) + 40, len(before) + 40))
try:
    write()
except OSError as exc:
    assert target.read_bytes() == before, 'the file changed'
    print(exc.errno, exc.filename == str(target), flush=True)
"""


@pytest.mark.parametrize("writer", list(WRITERS))
def test_every_writer_fails_whole_and_names_its_file(tmp_path: Path, writer: str) -> None:
    """A real EFBIG in the middle of each writer: the OSError names the user's file and the file is unchanged
    (an append is cut back, an atomic write leaves the old file and no temporary one)."""
    code = CHILD.format(tests=str(PROJECT_ROOT / "tests"), folder=str(tmp_path), setup=WRITERS[writer])
    done = subprocess.run([sys.executable, "-c", code], env=ENV, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    assert done.stdout.split() == [str(27), "True"]  # EFBIG, and the file named is the target
    no_temporary_files(tmp_path)


@contextlib.contextmanager
def read_only(folder: Path):
    """``folder`` read-only for this user: a read-only bind mount for root (whom modes do not stop), else
    mode 0o555."""
    if os.geteuid() != 0:
        folder.chmod(0o555)
        try:
            yield
        finally:
            folder.chmod(0o755)
        return
    subprocess.run(["mount", "--bind", str(folder), str(folder)], check=True)
    try:
        subprocess.run(["mount", "-o", "remount,bind,ro", str(folder)], check=True)
        yield
    finally:
        subprocess.run(["umount", str(folder)], check=True)


def test_a_resume_in_a_read_only_folder_is_one_line(tmp_path: Path) -> None:
    run = RunDir(tmp_path / "r")
    first = subprocess.run([sys.executable, *TRAIN, "--episodes", "1", "--run-dir", str(run.path)], cwd=PROJECT_ROOT,
                           env=ENV, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stderr
    with read_only(run.path):
        done = subprocess.run([sys.executable, *TRAIN[:2], "--resume", str(run.path), "--episodes", "2",
                               "--no-progress"], cwd=PROJECT_ROOT, env=ENV, capture_output=True, text=True,
                              timeout=300)
    assert done.returncode == 1
    assert one_error_line(done.stderr).startswith(f"error: {run.path}/"), done.stderr
    assert load_checkpoint(run.checkpoint_file)["progress"]["episode"] == 1
    no_temporary_files(run.path)
