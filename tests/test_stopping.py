"""Every long command stops on SIGINT and SIGTERM with its checkpoint or its results, even when started with
SIGINT ignored (``nohup cmd &``, job scripts): exit 130 / 143, nothing left running (issue 21)."""

from __future__ import annotations

import os
import signal
import subprocess
from pathlib import Path

import pytest

from agent_support import SMALL, TINY, set_flags
from process_support import IGNORING_SIGINT, alive, children_of, wait_for
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.commands import sweep
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.training.run_dir import RunDir

ENV = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
TRAIN = ["-m", "redcrl_jsbsim.commands.train", "--algo", "td3", "--scenario", str(TINY), "--seed", "2",
         "--device", "cpu", "--no-progress", *set_flags(SMALL)]
SIGNALS = pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])


def start(args: list[str], cwd: Path = PROJECT_ROOT) -> subprocess.Popen:
    return subprocess.Popen([*IGNORING_SIGINT, *args], cwd=cwd, env=ENV, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def finish(proc: subprocess.Popen, timeout_s: float = 300.0) -> tuple[str, str]:
    try:
        out, err = proc.communicate(timeout=timeout_s)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert "Traceback" not in err, err
    return out, err


@SIGNALS
def test_train_py_started_with_sigint_ignored_stops_with_a_checkpoint(tmp_path: Path, signum: int) -> None:
    run = tmp_path / "r"
    proc = start([*TRAIN, "--episodes", "1000", "--run-dir", str(run), "--workers", "1"])
    wait_for(lambda: RunDir(run).checkpoint_file.is_file() and len(RunDir(run).read_csv()) >= 2, proc,
             what="two episodes")
    workers = children_of(proc.pid)
    proc.send_signal(signum)
    out, err = finish(proc)
    assert proc.returncode == 128 + signum, err  # 130 or 143
    assert f"{signal.Signals(signum).name}: finishing this episode" in out and "interrupted: " in out
    assert load_checkpoint(run)["progress"]["episode"] == len(RunDir(run).read_csv()) >= 2
    assert alive(workers) == set()


def test_evaluate_started_with_sigint_ignored_prints_the_finished_episodes(tmp_path: Path) -> None:
    record = tmp_path / "rec"
    proc = start(["-m", "redcrl_jsbsim.commands.evaluate", "--scenario", str(TINY), "--episodes", "100000",
                  "--no-progress", "--record", str(record)])
    wait_for(lambda: record.is_dir() and len(list(record.glob("*.npz"))) >= 2, proc, what="two episodes")
    proc.send_signal(signal.SIGINT)
    out, err = finish(proc)
    assert proc.returncode == 130 and "interrupted after " in err, err
    done = int(err.split("interrupted after ")[1].split()[0])
    assert done >= 2 and "SR: " in out and f"/{done})" in out


def test_a_local_sweep_passes_sigterm_to_every_run(tmp_path: Path) -> None:
    out = tmp_path / "compare"
    runs = [out / "td3_seed0", out / "td3_seed1"]
    proc = start(["-m", "redcrl_jsbsim.sweep", "--algos", "td3", "--seeds", "0..1", "--scenario", str(TINY),
                  "--episodes", "1000", "--out", str(out), "--parallel", "2", *set_flags(SMALL)])
    wait_for(lambda: all(RunDir(r).csv_file.is_file() and RunDir(r).read_csv() for r in runs), proc,
             what="an episode of each run")
    trains = children_of(proc.pid)
    assert len(trains) == 2
    proc.send_signal(signal.SIGTERM)
    text, err = finish(proc)
    assert proc.returncode == 143 and "run the same command again to resume" in err, err
    assert alive(trains) == set()
    for run in runs:
        log = run.with_suffix(".log").read_text()
        assert "SIGTERM: finishing this episode" in log and "interrupted: " in log  # each run got the SIGTERM
        assert sweep.run_status(run, 1000, None) == "interrupted"
