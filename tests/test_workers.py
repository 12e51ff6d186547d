"""Rollout workers as real local processes: training, a killed worker, Ctrl-C and resume, parallel evaluation."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch

from agent_support import SMALL, TINY, load_script, set_flags
from process_support import alive, children_of
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.export.recording import load_recording
from redcrl_jsbsim.export.verify import compare, resimulate
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.episodes.pool import LocalPool
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.training import Trainer, train
from redcrl_jsbsim.training.worker_feed import WorkerFeed

train_py = load_script("train")
evaluate_py = load_script("evaluate")
FAST = {**SMALL, "sync_every": 5}


def test_two_workers_train_a_few_episodes_and_write_a_checkpoint(tmp_path: Path) -> None:
    run = tmp_path / "run"
    code = train_py.main(["--algo", "redcrl", "--scenario", str(TINY), "--episodes", "6", "--seed", "1",
                          "--device", "cpu", "--no-progress", "--run-dir", str(run), "--workers", "2",
                          "--record-every", "2", *set_flags(FAST)])
    assert code == 0
    rows = RunDir(run).read_csv()
    assert [int(r["episode"]) for r in rows] == list(range(1, 7))
    assert all(0 <= int(r["policy_version"]) <= int(r["updates"]) for r in rows)
    state = load_checkpoint(run)
    assert state["progress"]["episode"] == 6 and state["progress"]["worker_starts"] == 2
    assert state["progress"]["env_steps"] == sum(int(r["steps"]) for r in rows)
    recorded = sorted((run / "episodes").glob("worker*/*.npz"))
    assert {p.parent.name for p in recorded} <= {"worker000", "worker001"} and recorded
    for path in recorded:  # every 2nd episode of each worker, each re-simulating exactly from its header
        recording = load_recording(path)
        assert (recording.header.episode_index + 1) % 2 == 0 and "r_det_m" in recording.header.options
        assert compare(recording, resimulate(recording)).exact
    assert children_of(os.getpid()) == set()  # every worker ended with the run


def test_a_killed_worker_is_reported_and_replaced(tmp_path: Path) -> None:
    trainer = Trainer(make_config("td3", FAST), TINY, seed=3, device=torch.device("cpu"))
    run = RunDir(tmp_path / "run")
    run.create({"algo": "td3"})
    messages: list[str] = []
    try:
        with WorkerFeed(trainer, 2, LocalPool, report=messages.append) as feed:
            first = feed.run_episode()
            victim = feed.pool.pids()[0]
            os.kill(victim, signal.SIGKILL)
            assert train(trainer, run, episodes=5, progress=False, feed=feed) == "done"
            assert victim not in feed.pool.pids() and len(feed.pool.pids()) == 2
        assert len(messages) == 1 and f"pid {victim}" in messages[0] and "died" in messages[0]
        assert trainer.worker_starts == 3 and trainer.episode == 5
        booked = first.steps + sum(int(r["steps"]) for r in run.read_csv())
        assert trainer.env_steps == booked == len(trainer.replay)  # only the killed worker's open episode is lost
    finally:
        trainer.close()
    assert children_of(os.getpid()) == set()


def test_ctrl_c_with_workers_checkpoints_ends_every_child_and_resume_continues(tmp_path: Path) -> None:
    run = tmp_path / "run"
    argv = [sys.executable, "train.py", "--algo", "td3", "--scenario", str(TINY), "--episodes", "200", "--seed", "4",
            "--device", "cpu", "--no-progress", "--run-dir", str(run), "--workers", "2", *set_flags(FAST)]
    proc = subprocess.Popen(argv, cwd=PROJECT_ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env={**os.environ, "PYTHONPATH": str(PROJECT_ROOT)})
    try:
        deadline = time.monotonic() + 240
        while len(RunDir(run).read_csv()) < 3:
            assert proc.poll() is None and time.monotonic() < deadline, proc.stdout.read() if proc.poll() else ""
            time.sleep(0.2)
        workers = children_of(proc.pid, trackers=True)
        assert len(children_of(proc.pid)) == 2
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, out
    assert alive(workers) == set(), "no orphaned worker"
    done = load_checkpoint(run)["progress"]["episode"]
    assert done >= 3 and len(RunDir(run).read_csv()) >= done
    assert train_py.main(["--resume", str(run), "--episodes", str(done + 2), "--no-progress", "--workers", "1"]) == 0
    assert [int(r["episode"]) for r in RunDir(run).read_csv()] == list(range(1, done + 3))


@pytest.mark.parametrize("argv, message", [
    (["--workers", "-1"], "--workers"),
    (["--workers", "two"], "--workers"),
    (["--workers", "2", "--backend", "ray", "--ray-address", "not an address"], "error: --ray-address"),
    (["--ray-address", "127.0.0.1:6379"], "error: --ray-address"),
    (["--workers", "1", "--backend", "ray", "--ray-address", "127.0.0.1:1"], "error: --ray-address"),
    (["--backend", "ray"], "error: --workers"),
    (["--workers", "1", "--mavlink", "udpout:127.0.0.1:14550"], "error: --mavlink"),
])
def test_bad_worker_flags_exit_2_and_write_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                  argv: list[str], message: str) -> None:
    try:
        code = train_py.main(["--algo", "td3", "--scenario", str(TINY), "--run-dir", str(tmp_path / "run"), *argv])
    except SystemExit as exc:  # argparse
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err
    assert not (tmp_path / "run").exists()


def test_parallel_evaluation_equals_serial_episode_by_episode(tmp_path: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    checkpoint = tmp_path / "agent"
    assert train_py.main(["--algo", "redcrl", "--scenario", str(TINY), "--episodes", "2", "--device", "cpu",
                          "--no-progress", "--run-dir", str(checkpoint), *set_flags(SMALL)]) == 0
    for policy in (["--policy", "scripted"], ["--checkpoint", str(checkpoint)]):
        args = evaluate_py.build_parser().parse_args(["--scenario", str(TINY), "--episodes", "5", "--seed", "9",
                                                      "--no-progress", "--n-threats", "2", *policy])
        args.policy = args.policy or "checkpoint"
        env = evaluate_py.env_from_args(args)
        try:
            agent = evaluate_py.make_policy(args, env)
            serial = list(evaluate_py.episodes(args, env, agent)({"n_threats": 2}, "serial"))
            args.workers = 2
            parallel = list(evaluate_py.episodes(args, env, agent)({"n_threats": 2}, "parallel"))
        finally:
            env.close()
        same = lambda r: r._replace(act_time_s=0.0)  # noqa: E731 (wall time is the only difference)
        assert [same(r) for r in parallel] == [same(r) for r in serial]
        assert [r.episode for r in parallel] == list(range(5)) and len({r.episode_return for r in serial}) > 1
    assert children_of(os.getpid()) == set()
    code = evaluate_py.main(["--scenario", str(TINY), "--episodes", "2", "--workers", "2", "--policy", "random"])
    assert code == 2 and "error: --workers" in capsys.readouterr().err
