"""The Ray backend and sweeps with runs on Ray, on a real local Ray (num_cpus=2), one session shared by the module
and shut down after it (the Ctrl-C test's sweep process starts its own)."""

from __future__ import annotations

import contextlib
import functools
import os
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest
import torch

from agent_support import SMALL, TINY, load_script, run_cli, set_flags, tiny_copy
from process_support import IGNORING_SIGINT, alive, children_of
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.commands import sweep
from redcrl_jsbsim.errors import WorkerFailure
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.experiments import sweep_ray
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.training import Trainer, train
from redcrl_jsbsim.training.worker_feed import WorkerFeed
from test_sweep import sweep_twice

ray = pytest.importorskip("ray")  # in [dev]; the import is the only thing skipped without it
ray_pool = pytest.importorskip("redcrl_jsbsim.episodes.ray_pool")
train_py = load_script("train")


@pytest.fixture(scope="module")
def local_ray():
    assert ray_pool.connect(num_cpus=2)
    yield
    started = children_of(os.getpid())  # raylet, gcs_server and the rest run under this process
    assert started
    ray.shutdown()
    assert alive(started, wait_s=30.0) == set(), "Ray left processes behind"


def test_training_on_ray_actors_finishes_episodes_and_writes_a_checkpoint(local_ray, tmp_path: Path) -> None:
    run = tmp_path / "run"
    code = train_py.main(["--algo", "redcrl", "--scenario", str(TINY), "--episodes", "4", "--seed", "2",
                          "--device", "cpu", "--no-progress", "--run-dir", str(run), "--workers", "2",
                          "--backend", "ray", *set_flags({**SMALL, "sync_every": 5})])
    assert code == 0
    rows = RunDir(run).read_csv()
    assert [int(r["episode"]) for r in rows] == [1, 2, 3, 4]
    state = load_checkpoint(run)
    assert state["progress"]["episode"] == 4 and state["progress"]["worker_starts"] == 2
    assert ray.is_initialized()  # a session it joined is left to its owner


def test_validation_on_ray_actors_gives_the_in_process_results(local_ray) -> None:
    """A validation on two Ray actors (the Ray pool's jobs) gives, episode by episode, what one process gives."""
    from redcrl_jsbsim.episodes.validators import InProcessValidator, PoolValidator, validation_job

    trainer = Trainer(make_config("td3", {**SMALL, "validation_episodes": 5}), TINY, seed=4, device=torch.device("cpu"))
    job = validation_job(trainer.config, trainer.scenario, trainer.agent.state_dict())
    trainer.close()
    strip = lambda results: [r._replace(act_time_s=0.0) for r in results]  # noqa: E731 (act time is wall time)
    played = []
    for validator in (PoolValidator(2, print, ray_pool.RayPool, ("Ray actor", "Ray actors")), InProcessValidator()):
        validator.start(job)
        played.append(strip(validator.result()))
        validator.close()
    assert [r.seed for r in played[0]] == list(range(3000, 3005))
    assert played[0] == played[1]


def test_a_killed_ray_evaluation_actor_is_replaced_and_its_episode_played_again(local_ray) -> None:
    from redcrl_jsbsim.episodes import iter_episodes
    from redcrl_jsbsim.episodes.parallel_eval import iter_parallel_episodes
    from redcrl_jsbsim.episodes.rollout import env_for
    from redcrl_jsbsim.guidance import ScriptedGuidance

    env = env_for(TINY)
    try:
        serial = list(iter_episodes(env, ScriptedGuidance.for_env(env), 6, 9, {"n_threats": 2}, (), False))
    finally:
        env.close()
    pools, messages = [], []
    make_pool = lambda *args, **kwargs: pools.append(ray_pool.RayPool(*args, **kwargs)) or pools[-1]  # noqa: E731
    episodes = iter_parallel_episodes(functools.partial(env_for, TINY), ScriptedGuidance.for_env, 6, 9,
                                      {"n_threats": 2}, 2, messages.append, make_pool=make_pool)
    played = [next(episodes)]
    victim = pools[0].pids()[0]  # playing an episode, or done with it and given the next
    os.kill(victim, signal.SIGKILL)
    played += episodes
    strip = lambda results: [r._replace(act_time_s=0.0) for r in results]  # noqa: E731 (act time is wall time)
    assert strip(played) == strip(serial)
    assert len(messages) == 1 and f"pid {victim} died (" in messages[0], messages
    assert "which is played again; started worker pid" in messages[0]


def test_train_on_ray_validates_in_process_without_a_spare_cpu(local_ray, tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    run = tmp_path / "run"
    code = train_py.main(["--algo", "td3", "--scenario", str(TINY), "--episodes", "2", "--seed", "2", "--device",
                          "cpu", "--no-progress", "--run-dir", str(run), "--workers", "1", "--backend", "ray",
                          *set_flags(SMALL), "--validate-every", "2", "--validation-episodes", "2"])
    out = capsys.readouterr().out
    assert code == 0 and "in the learner's process (no spare core)" in out  # 2 Ray CPUs: learner + 1 worker
    assert (run / "ckpt" / "best.pt").is_file() and len((run / "validation.csv").read_text().splitlines()) == 2


def test_a_sweep_with_ray_workers_joins_the_one_session(local_ray, tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "compare"
    assert sweep.main(["--algos", "td3", "--seeds", "0", "--scenario", str(TINY), "--episodes", "2", "--out", str(out),
                       "--workers", "1", "--backend", "ray", *set_flags(SMALL)]) == 0
    assert load_checkpoint(out / "td3_seed0")["progress"]["worker_starts"] == 1
    assert ray.is_initialized() and "wrote" in capsys.readouterr().out


def test_a_sweep_on_ray_runs_each_run_as_a_task_resumes_and_skips(local_ray, tmp_path: Path,
                                                                    capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "compare"
    first = sweep_twice(out, capsys, "--runs-on", "ray")
    for seed in (0, 1):
        assert f"started td3_seed{seed} on {socket.gethostname()} (log {out}/td3_seed{seed}.log)" in first
        assert "checkpoint:" in (out / f"td3_seed{seed}.log").read_text()  # train.py's output, written by the task
    assert not (out / sweep_ray.TOKEN_FILE).exists() and ray.is_initialized()  # a joined session is left open


def test_a_sweep_on_ray_refuses_a_run_no_node_can_hold(local_ray, tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    code, err = run_cli(sweep.main, ["--algos", "td3", "--scenario", str(TINY), "--out", str(tmp_path / "out"),
                                     "--runs-on", "ray", "--workers", "2"], capsys)
    assert code == 2 and err.startswith("error: --workers: at most 1 with --runs-on ray")
    assert not (tmp_path / "out").exists()


def test_a_node_that_does_not_see_out_reports_it_and_runs_nothing(local_ray, tmp_path: Path) -> None:
    from ray.util.queue import Queue

    (tmp_path / sweep_ray.TOKEN_FILE).write_text("another sweep's token")  # the same path, not the same OUT
    reports = Queue(actor_options={"num_cpus": 0})
    assert sweep_ray._run(str(tmp_path), "td3_seed0", ["--no-such-flag"], "this sweep's token", reports) is None
    assert reports.get(timeout=10) == ("td3_seed0", socket.gethostname(), False)
    assert list(tmp_path.iterdir()) == [tmp_path / sweep_ray.TOKEN_FILE]  # no log, no run directory
    reports.shutdown()


def descendants(pid: int) -> set[int]:
    """Every live process below ``pid`` in the process table."""
    found, todo = set(), [pid]
    while todo:
        children = children_of(todo.pop(), trackers=True)
        found |= children
        todo += children
    return found


def test_ctrl_c_stops_every_ray_run_with_a_checkpoint_and_leaves_no_process(tmp_path: Path) -> None:
    """A sweep process with its own local Ray, started with SIGINT ignored (as from `nohup ... &`); one SIGINT
    once both runs have played an episode."""
    out = tmp_path / "compare"
    runs = [out / "td3_seed0", out / "td3_seed1"]
    proc = subprocess.Popen([*IGNORING_SIGINT, "-m", "redcrl_jsbsim.sweep", "--algos", "td3", "--seeds", "0..1",
                             "--scenario", str(TINY), "--episodes", "1000", "--out", str(out), "--runs-on", "ray",
                             *set_flags(SMALL)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env={**os.environ, "PYTHONPATH": str(PROJECT_ROOT)})
    try:
        deadline = time.monotonic() + 120
        while not all((run / "episodes.csv").is_file() and RunDir(run).read_csv() for run in runs):
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.2)
        tree = descendants(proc.pid)
        trains = {p for p in tree if b"redcrl_jsbsim.commands.train" in Path(f"/proc/{p}/cmdline").read_bytes()}
        assert len(trains) == 2  # the runs, below Ray's workers, below the sweep
        proc.send_signal(signal.SIGINT)
        output, _ = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 130 and "run the same command again to resume" in output
    assert alive(tree, wait_s=30.0) == set(), "a process outlived the sweep"
    for run in runs:
        assert "interrupted: " in run.with_suffix(".log").read_text()  # the SIGINT path, not a kill
        assert sweep.run_status(run, 1000, None) == "interrupted"


@contextlib.contextmanager
def _td3_on_ray(scenario: Path, actors: int, tmp_path: Path):
    """(trainer, run, feed, reports): a tiny TD3 trainer fed by ``actors`` Ray actors."""
    trainer = Trainer(make_config("td3", {**SMALL, "sync_every": 5}), scenario, seed=3, device=torch.device("cpu"))
    run = RunDir(tmp_path / "run")
    run.create({"algo": "td3"})
    messages: list[str] = []
    try:
        with WorkerFeed(trainer, actors, ray_pool.RayPool, report=messages.append) as feed:
            yield trainer, run, feed, messages
    finally:
        trainer.close()


def test_a_killed_ray_actor_is_reported_and_replaced(local_ray, tmp_path: Path) -> None:
    with _td3_on_ray(TINY, 2, tmp_path) as (trainer, run, feed, messages):
        first = feed.run_episode()
        victim = feed.pool.pids()[0]
        os.kill(victim, signal.SIGKILL)
        assert train(trainer, run, episodes=5, progress=False, feed=feed) == "done"
        assert victim not in feed.pool.pids() and len(set(feed.pool.pids())) == 2
        # one report, although the dead actor had two calls in flight (its queued one is dropped silently)
        assert len(messages) == 1 and f"pid {victim}" in messages[0] and "died" in messages[0]
        assert trainer.episode == 5
        booked = first.steps + sum(int(r["steps"]) for r in run.read_csv())
        assert trainer.env_steps == booked == len(trainer.replay)  # only the killed actor's open episode is lost


def test_ray_actors_that_cannot_start_end_the_training_with_worker_failure(local_ray, tmp_path: Path) -> None:
    scenario = tiny_copy(tmp_path)
    with _td3_on_ray(scenario, 1, tmp_path) as (trainer, run, feed, messages):
        feed.run_episode()
        scenario.unlink()  # what a replacement actor reads is gone: it cannot start
        os.kill(feed.pool.pids()[0], signal.SIGKILL)
        with pytest.raises(WorkerFailure, match="rollout worker 0 died 3 times in a row before finishing an "
                                                r"episode \(last: .*ActorDiedError\)"):
            train(trainer, run, episodes=50, progress=False, feed=feed)
        assert messages == []  # no replacement ever started
