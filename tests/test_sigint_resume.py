"""A real training process interrupted by SIGINT (Ctrl-C) and resumed ends exactly where an uninterrupted run
ends: the same episodes.csv rows (wall time aside) and the same network parameters (issue 14)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import torch

from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.training.run_dir import RunDir
from agent_support import SMALL, TINY, load_script, set_flags
from process_support import IGNORING_SIGINT

train = load_script("train")
EPISODES = 6
COMMON = ["--algo", "td3", "--scenario", str(TINY), "--seed", "3", "--device", "cpu", "--no-progress",
          *set_flags(SMALL)]


def rows_without_wall_time(run: Path) -> list[dict[str, str]]:
    return [{k: v for k, v in row.items() if k != "wall_s"} for row in RunDir(run).read_csv()]


def interrupt_after(run: Path, rows: int, timeout_s: float = 300.0) -> int:
    """Start train.py in its own process with SIGINT ignored (as `nohup ... &` does), send SIGINT once ``rows``
    episodes are logged; its exit status."""
    env = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
    proc = subprocess.Popen([*IGNORING_SIGINT, "-m", "redcrl_jsbsim.commands.train", *COMMON, "--episodes",
                             str(EPISODES), "--run-dir", str(run)], cwd=PROJECT_ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + timeout_s
        while proc.poll() is None and time.monotonic() < deadline:
            logged = RunDir(run).read_csv()
            if len(logged) >= rows:
                # Half an episode later (its length from the log): in the middle of episode rows + 1.
                time.sleep(0.5 * (float(logged[-1]["wall_s"]) - float(logged[-2]["wall_s"])))
                proc.send_signal(signal.SIGINT)
                break
            time.sleep(0.01)
        _, err = proc.communicate(timeout=timeout_s)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert "Traceback" not in err, err
    return proc.returncode


def test_sigint_then_resume_equals_an_uninterrupted_run(tmp_path: Path) -> None:
    straight, cut = tmp_path / "straight", tmp_path / "cut"
    assert train.main([*COMMON, "--episodes", str(EPISODES), "--run-dir", str(straight)]) == 0

    assert interrupt_after(cut, rows=2) == 130
    logged = len(RunDir(cut).read_csv())
    assert 2 <= logged < EPISODES, "the interrupt must stop the run before its end"
    assert load_checkpoint(cut)["progress"]["episode"] == logged  # the cut episode finished and was kept
    assert train.main(["--resume", str(cut), "--no-progress"]) == 0

    assert rows_without_wall_time(cut) == rows_without_wall_time(straight)
    a, b = load_checkpoint(straight), load_checkpoint(cut)
    assert a["progress"]["env_steps"] == b["progress"]["env_steps"]
    learner_a, learner_b = a["agent"]["learner"], b["agent"]["learner"]
    assert learner_a["updates"] == learner_b["updates"] > 0
    for key in ("actor", "critics", "actor_target", "critics_target"):
        pa, pb = learner_a[key], learner_b[key]
        assert pa.keys() == pb.keys() and all(torch.equal(pa[k], pb[k]) for k in pa), key


def test_two_ctrl_c_before_the_first_checkpoint_leave_no_run_directory(tmp_path: Path) -> None:
    """A second Ctrl-C aborts at once; with no checkpoint yet there is nothing to resume, so nothing stays."""
    run = tmp_path / "r"
    env = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "redcrl_jsbsim.commands.train", *COMMON, "--scenario",
                             "lrgde_quick", "--seed", "0", "--episodes", "3", "--run-dir", str(run)],
                            cwd=PROJECT_ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:  # seed 0's first episode: 1000 decisions to the time limit, 1.7 s (seed 3's: a threat hit in 0.28 s,
        # which could end before the signals came)
        assert "run dir" in proc.stdout.readline()  # printed just before the first episode
        time.sleep(0.3)  # in train(): early in the first episode, or just before it (the same guarantee)
        proc.send_signal(signal.SIGINT)
        time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert "aborted before the first checkpoint" in err and not run.exists()


def test_train_py_finds_its_defaults_from_another_directory(tmp_path: Path) -> None:
    """Default scenario and run-dir root come from the package, not the working directory."""
    env = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
    done = subprocess.run([sys.executable, str(PROJECT_ROOT / "train.py"), "--algo", "td3", "--episodes", "1",
                           "--run-dir", str(tmp_path / "r"), "--device", "cpu", "--no-progress",
                           *set_flags(SMALL)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    assert "td3 on lrgde_quick" in done.stdout and len(RunDir(tmp_path / "r").read_csv()) == 1
