"""Soak test (issue 21, marked slow): hours of training with two rollout workers while one worker is SIGKILLed
every few minutes and the learner is SIGTERMed and resumed every half hour. The run must end with the episodes
it was asked for (every row 1..N once, the checkpoint at N), the learner's memory and open files flat within
each session, and no process left behind.

    REDCRL_SOAK_S=7200 python -m pytest -m slow tests/test_soak.py -s     # the 2-hour soak (the default)
    REDCRL_SOAK_S=240 python -m pytest -m slow tests/test_soak.py -s      # a 4-minute check of the test itself

The kill intervals scale with the duration: a worker every duration / 40 (3 min for 2 h; at least 20 s), the
learner every duration / 4 (30 min for 2 h); ``REDCRL_SOAK_WORKER_KILL_S`` and ``REDCRL_SOAK_LEARNER_TERM_S``
override them. The figures (episodes, RSS and open files at start and end, kills survived) are printed and
written as JSON to ``REDCRL_SOAK_REPORT`` (default: soak.json in the test's tmp_path).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from agent_support import SMALL, TINY, set_flags
from process_support import alive, children_of, wait_for
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.training.run_dir import RunDir

DURATION_S = float(os.environ.get("REDCRL_SOAK_S", 7200))
WORKER_KILL_S = float(os.environ.get("REDCRL_SOAK_WORKER_KILL_S", max(DURATION_S / 40, 20.0)))
LEARNER_TERM_S = float(os.environ.get("REDCRL_SOAK_LEARNER_TERM_S", DURATION_S / 4))
RSS_GROWTH = 1.25
"""Largest RSS ratio (end / start of a learner session, past its warm-up) taken as flat."""
FD_SLACK = 2
"""Open files a session may end with above its start (a replacement worker's pipes being set up)."""
ENV = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
TRAIN = [sys.executable, "-m", "redcrl_jsbsim.commands.train", "--no-progress"]


def usage(pid: int) -> tuple[int, int]:
    """(resident set size in KiB, open file descriptors) of a live process."""
    status = Path(f"/proc/{pid}/status").read_text()
    rss = next(int(line.split()[1]) for line in status.splitlines() if line.startswith("VmRSS:"))
    return rss, len(os.listdir(f"/proc/{pid}/fd"))


def session(argv: list[str], run: RunDir, length_s: float, seen: set[int], figures: dict) -> subprocess.Popen:
    """One learner session: started, a worker SIGKILLed every WORKER_KILL_S, SIGTERMed after ``length_s``."""
    proc = subprocess.Popen([*TRAIN, *argv], cwd=PROJECT_ROOT, env=ENV, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    seen.add(proc.pid)
    rows_before = len(run.read_csv())
    wait_for(lambda: len(run.read_csv()) >= rows_before + 2, proc, timeout_s=300, what="the session's episodes")
    start, samples = time.monotonic(), []
    next_kill = start + WORKER_KILL_S
    while time.monotonic() - start < length_s:
        assert proc.poll() is None, proc.stderr.read()
        time.sleep(max(0.0, min(next_kill, start + length_s) - time.monotonic()))
        workers = sorted(children_of(proc.pid))
        assert len(workers) == 2 or time.monotonic() < next_kill + 30, f"workers {workers}"
        seen.update(workers)
        samples.append(usage(proc.pid))  # steady state: just before a kill, or the SIGTERM
        if time.monotonic() >= next_kill and workers:
            os.kill(workers[figures["worker_kills"] % len(workers)], signal.SIGKILL)
            figures["worker_kills"] += 1
            next_kill += WORKER_KILL_S
    seen.update(children_of(proc.pid))
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 143 and "Traceback" not in err, err
    figures["learner_terms"] += 1
    (rss0, fds0), (rss1, fds1) = samples[0], samples[-1]
    figures["sessions"].append({"rss_kib": [rss0, rss1], "fds": [fds0, fds1], "samples": len(samples)})
    assert rss1 <= RSS_GROWTH * rss0 and fds1 <= fds0 + FD_SLACK, figures["sessions"][-1]
    assert load_checkpoint(run.path)["progress"]["episode"] == len(run.read_csv())  # the SIGTERM checkpointed
    return proc


@pytest.mark.slow
def test_soak_with_killed_workers_and_a_terminated_learner(tmp_path: Path) -> None:
    run = RunDir(tmp_path / "soak")
    seen: set[int] = set()
    figures: dict = {"duration_s": DURATION_S, "worker_kill_s": WORKER_KILL_S, "learner_term_s": LEARNER_TERM_S,
                     "worker_kills": 0, "learner_terms": 0, "sessions": []}
    workers = ["--workers", "2", "--backend", "process", "--episodes", str(10**6)]
    argv = ["--algo", "td3", "--scenario", str(TINY), "--seed", "8", "--device", "cpu", "--run-dir", str(run.path),
            *workers, *set_flags(SMALL)]
    began = time.monotonic()
    while time.monotonic() - began < DURATION_S:
        left = DURATION_S - (time.monotonic() - began)
        session(argv, run, min(LEARNER_TERM_S, left), seen, figures)
        argv = ["--resume", str(run.path), *workers]
    asked = len(run.read_csv()) + 3  # the last session is asked to end the run: three more episodes
    done = subprocess.run([*TRAIN, "--resume", str(run.path), "--workers", "2", "--episodes", str(asked)],
                          cwd=PROJECT_ROOT, env=ENV, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    rows = run.read_csv()
    figures.update(episodes=len(rows), asked=asked, updates=load_checkpoint(run.path)["agent"]["learner"]["updates"])
    figures["left_running"] = sorted(alive(seen, wait_s=30.0))
    sessions = figures["sessions"]
    figures["start"] = {"rss_kib": sessions[0]["rss_kib"][0], "fds": sessions[0]["fds"][0]}
    figures["end"] = {"rss_kib": sessions[-1]["rss_kib"][1], "fds": sessions[-1]["fds"][1]}
    report = Path(os.environ.get("REDCRL_SOAK_REPORT", tmp_path / "soak.json"))
    report.write_text(json.dumps(figures, indent=1) + "\n")
    print(f"\nsoak: {DURATION_S:.0f} s, {len(rows)} episodes of {asked} asked, {figures['worker_kills']} worker "
          f"SIGKILLs and {figures['learner_terms']} learner SIGTERMs survived; learner RSS {figures['start']['rss_kib']}"
          f" -> {figures['end']['rss_kib']} KiB, fds {figures['start']['fds']} -> {figures['end']['fds']}; "
          f"left running: {figures['left_running']}; report {report}")
    assert [int(r["episode"]) for r in rows] == list(range(1, asked + 1))
    assert load_checkpoint(run.path)["progress"]["episode"] == asked
    assert figures["left_running"] == [] and figures["worker_kills"] >= 1 and figures["learner_terms"] >= 1
