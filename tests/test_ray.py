"""The Ray backend on a real local Ray (num_cpus=2), one session shared by the module and shut down after it."""

from __future__ import annotations

from pathlib import Path

import pytest

from agent_support import SMALL, TINY, load_script, set_flags
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.runner.run_dir import RunDir
from test_workers import alive, children_of

ray = pytest.importorskip("ray")  # in [dev]; the import is the only thing skipped without it
ray_pool = pytest.importorskip("redcrl_jsbsim.runner.ray_pool")
train_py = load_script("train")


@pytest.fixture(scope="module")
def local_ray():
    import os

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


def test_a_sweep_with_ray_workers_joins_the_one_session(local_ray, tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    from redcrl_jsbsim.commands import sweep

    out = tmp_path / "compare"
    assert sweep.main(["--algos", "td3", "--seeds", "0", "--scenario", str(TINY), "--episodes", "2", "--out", str(out),
                       "--workers", "1", "--backend", "ray", *set_flags(SMALL)]) == 0
    assert load_checkpoint(out / "td3_seed0")["progress"]["worker_starts"] == 1
    assert ray.is_initialized() and "wrote" in capsys.readouterr().out
