"""Worker processes that die: evaluation workers are replaced and their episode played again (the results
stay the serial ones), work that keeps killing its workers ends in one error line and status 1 (evaluate.py
and train.py), and evaluation workers end with a killed parent. Every death is a real SIGKILL of a real
worker process, injected through the env factory or by deleting the file a replacement has to read
(the Ray actors: tests/test_ray.py)."""

from __future__ import annotations

import functools
import os
import pickle
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import gymnasium as gym
import pytest

from agent_support import SMALL, TINY, load_script, set_flags, tiny_copy
from process_support import alive, children_of
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.episodes import iter_episodes
from redcrl_jsbsim.episodes.parallel_eval import iter_parallel_episodes
from redcrl_jsbsim.episodes.rollout import env_for
from redcrl_jsbsim.training.run_dir import RunDir

train_py = load_script("train")
evaluate_py = load_script("evaluate")


class _KilledAtSeed(gym.Wrapper):
    """Its process is SIGKILLed when reset with ``seed``: once (the first to create ``marker``) or always."""

    def __init__(self, env: gym.Env, seed: int, marker: Path | None) -> None:
        super().__init__(env)
        self.kill_seed, self.marker = seed, marker

    def reset(self, *, seed=None, options=None):
        if seed == self.kill_seed:
            if self.marker is None:
                os.kill(os.getpid(), signal.SIGKILL)
            try:
                self.marker.touch(exist_ok=False)
                os.kill(os.getpid(), signal.SIGKILL)
            except FileExistsError:
                pass
        return super().reset(seed=seed, options=options)


def _env(kill_seed: int | None = None, marker: Path | None = None) -> gym.Env:
    env = env_for(TINY)
    return env if kill_seed is None else _KilledAtSeed(env, kill_seed, marker)


def _scripted(env: gym.Env) -> ScriptedGuidance:
    return ScriptedGuidance.for_env(env)


def _always_killed_at_seed_1(args) -> gym.Env:
    return _env(kill_seed=1)


def _same(results):
    return [r._replace(act_time_s=0.0) for r in results]  # wall time is the only difference


def test_a_config_error_crosses_a_process_boundary_whole() -> None:
    # a worker's bad input reaches its pool (a Ray actor's creation error is pickled) with its file and field
    error = pickle.loads(pickle.dumps(ConfigError("scenarios/x.yaml", "timing.dt", "a positive number")))
    assert isinstance(error, ConfigError) and (error.source, error.field) == ("scenarios/x.yaml", "timing.dt")
    assert str(error) == "scenarios/x.yaml: timing.dt: a positive number"


def test_a_killed_evaluation_worker_is_replaced_and_its_episode_played_again(tmp_path: Path) -> None:
    env = _env()
    try:
        serial = list(iter_episodes(env, _scripted(env), 6, 9, {"n_threats": 2}, (), False))
    finally:
        env.close()
    messages: list[str] = []
    make_env = functools.partial(_env, 11, tmp_path / "killed_once")
    parallel = list(iter_parallel_episodes(make_env, _scripted, 6, 9, {"n_threats": 2}, 2, report=messages.append))
    assert (tmp_path / "killed_once").exists(), "the episode of seed 11 killed its first worker"
    assert _same(parallel) == _same(serial) and [r.episode for r in parallel] == list(range(6))
    assert len(messages) == 1, messages
    assert "died (exit code -9) playing episode 2 (seed 11), which is played again" in messages[0]
    assert "started worker pid" in messages[0]
    assert children_of(os.getpid()) == set()


def test_an_episode_that_keeps_killing_its_worker_ends_evaluate_with_one_line_and_status_1(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(evaluate_py, "env_from_args", _always_killed_at_seed_1)
    code = evaluate_py.main(["--scenario", str(TINY), "--episodes", "4", "--seed", "0", "--workers", "2",
                             "--policy", "scripted", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 1, err
    assert "error: evaluation episode 1 (seed 1) ended its worker process 3 times (last exit code -9)" in err
    assert err.count("played again") == 2 and "Traceback" not in err
    assert children_of(os.getpid()) == set()


def test_evaluation_workers_end_with_their_killed_parent() -> None:
    argv = [sys.executable, "evaluate.py", "--policy", "scripted", "--scenario", "lrgde_default", "--episodes",
            "200", "--workers", "2", "--no-progress"]
    proc = subprocess.Popen(argv, cwd=PROJECT_ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            env={**os.environ, "PYTHONPATH": str(PROJECT_ROOT)})
    try:
        deadline = time.monotonic() + 60
        while len(children_of(proc.pid)) < 2:
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.1)
        workers = children_of(proc.pid)
        time.sleep(3.0)  # they are playing 100 km episodes
        assert proc.poll() is None, "still evaluating"
        proc.kill()
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stdout.close()
    assert alive(workers, wait_s=5.0) == set(), "no orphaned evaluation worker"


def test_rollout_workers_that_cannot_start_end_train_with_one_line_status_1_and_the_checkpoint(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scenario = tiny_copy(tmp_path)
    run = tmp_path / "run"
    finished = threading.Event()

    def pull_the_scenario_and_kill_the_worker() -> None:  # what a replacement reads is gone: it can't start
        while not RunDir(run).checkpoint_file.exists():
            if finished.wait(0.05):
                return
        scenario.unlink()
        for pid in children_of(os.getpid()):
            os.kill(pid, signal.SIGKILL)

    saboteur = threading.Thread(target=pull_the_scenario_and_kill_the_worker)
    saboteur.start()
    try:
        code = train_py.main(["--algo", "td3", "--scenario", str(scenario), "--episodes", "500", "--seed", "5",
                              "--device", "cpu", "--no-progress", "--run-dir", str(run), "--workers", "1",
                              *set_flags({**SMALL, "sync_every": 5})])
    finally:
        finished.set()
        saboteur.join()
    err = capsys.readouterr().err
    assert code == 1, err
    assert "error: rollout worker 0 died 3 times in a row before finishing an episode (last exit code 2)" in err
    assert f"the last checkpoint is {RunDir(run).checkpoint_file}" in err and "Traceback" not in err
    assert RunDir(run).checkpoint_file.exists()
    assert alive(children_of(os.getpid())) == set()
