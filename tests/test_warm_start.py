"""``train.py --init-from``: a new run starts from another run's networks (a checkpoint: actor, critics and
targets; a policy file: the actor), with its own replay (or, with ``--init-replay``, the source's), optimisers
and seeds; bad sources exit 2 and write nothing; the start is recorded in config.yaml, the checkpoint and an
exported policy's card."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from agent_support import SMALL, TINY, load_script, set_flags
from redcrl_jsbsim.agent.checkpoint import checkpoint_path, load_checkpoint
from redcrl_jsbsim.policy import export_policy
from redcrl_jsbsim.training.run_dir import RunDir


def _train(*args: str) -> int:
    return load_script("train").main(["--algo", "redcrl", "--scenario", str(TINY), "--device", "cpu",
                                      "--no-progress", *set_flags(SMALL), *args])


@pytest.fixture(scope="module")
def source(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("warm") / "source"
    assert _train("--episodes", "2", "--seed", "3", "--run-dir", str(path)) == 0
    return path


def _learner(run: Path) -> dict:
    return load_checkpoint(run)["agent"]["learner"]


def _same(a: dict, b: dict) -> bool:
    return set(a) == set(b) and all(torch.equal(a[k], b[k]) for k in a)


def test_a_run_started_from_a_checkpoint_starts_from_its_networks(source: Path, tmp_path: Path) -> None:
    run = tmp_path / "tuned"
    # One episode, too short for an update (learning starts later): the networks are still the source's.
    assert _train("--episodes", "1", "--seed", "5", "--run-dir", str(run), "--init-from", str(source),
                  "--set", "learning_starts=100000", "--set", "lr_actor=1e-5") == 0
    theirs, ours = _learner(source), _learner(run)
    assert ours["updates"] == 0
    for part in ("actor", "critics", "actor_target", "critics_target"):
        assert _same(ours[part], theirs[part]), part
    state = load_checkpoint(run)
    assert state["run"]["init_from"] == str(checkpoint_path(source).resolve())
    assert state["config"]["lr_actor"] == 1e-5 and state["progress"]["episode"] == 1
    assert RunDir(run).read_config()["init_from"] == str(checkpoint_path(source).resolve())
    card = export_policy(run, tmp_path / "p.pt")
    assert card["init_from"] == state["run"]["init_from"] and card["episodes"] == 1


def test_a_fresh_run_differs_and_a_policy_file_gives_the_actor_only(source: Path, tmp_path: Path) -> None:
    fresh, from_policy = tmp_path / "fresh", tmp_path / "from_policy"
    flags = ("--episodes", "1", "--seed", "5", "--set", "learning_starts=100000")
    assert _train(*flags, "--run-dir", str(fresh)) == 0
    export_policy(source, tmp_path / "p.pt")
    assert _train(*flags, "--run-dir", str(from_policy), "--init-from", str(tmp_path / "p.pt")) == 0
    theirs, fresh_l, ours = _learner(source), _learner(fresh), _learner(from_policy)
    assert not _same(fresh_l["actor"], theirs["actor"])
    assert _same(ours["actor"], theirs["actor"]) and _same(ours["actor_target"], theirs["actor"])
    assert _same(ours["critics"], fresh_l["critics"])  # the run's own fresh critics, from its seed


def test_then_it_learns_from_there(source: Path, tmp_path: Path) -> None:
    run = tmp_path / "tuned"
    assert _train("--episodes", "2", "--seed", "5", "--run-dir", str(run), "--init-from", str(source)) == 0
    ours, theirs = _learner(run), _learner(source)
    assert ours["updates"] > 0 and not _same(ours["actor"], theirs["actor"])


def test_init_replay_starts_from_the_sources_buffer(source: Path, tmp_path: Path) -> None:
    run, fresh = tmp_path / "tuned", tmp_path / "fresh"
    flags = ("--episodes", "1", "--seed", "5", "--set", "learning_starts=100000", "--init-from", str(source))
    assert _train(*flags, "--init-replay", "--run-dir", str(run)) == 0
    assert _train(*flags, "--run-dir", str(fresh)) == 0
    theirs, ours, empty = (load_checkpoint(p)["replay"] for p in (source, run, fresh))
    n = theirs["head"]
    assert n > 0 and ours["head"] > n and empty["head"] == ours["head"] - n  # the source's, then this run's episode
    for name in ("obs", "action", "reward", "terminated"):
        assert (ours[name][:n] == theirs[name][:n]).all(), name
    assert RunDir(run).read_config()["init_replay"] is True


@pytest.mark.parametrize("problem", ["absent", "shape", "resume", "replay_of_a_policy", "replay_alone",
                                     "replay_layout"])
def test_a_bad_init_from_exits_2_and_writes_nothing(problem: str, source: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    run = tmp_path / "run"
    if problem == "absent":
        code = _train("--episodes", "1", "--run-dir", str(run), "--init-from", str(tmp_path / "nothing.pt"))
    elif problem == "shape":
        code = _train("--episodes", "1", "--run-dir", str(run), "--init-from", str(source),
                      "--set", "lstm_hidden=4")
    elif problem == "replay_of_a_policy":
        export_policy(source, tmp_path / "p.pt")
        code = _train("--episodes", "1", "--run-dir", str(run), "--init-from", str(tmp_path / "p.pt"), "--init-replay")
    elif problem == "replay_alone":
        code = _train("--episodes", "1", "--run-dir", str(run), "--init-replay")
    elif problem == "replay_layout":
        code = _train("--episodes", "1", "--run-dir", str(run), "--init-from", str(source), "--init-replay",
                      "--set", "n_step=3")
    else:
        before = checkpoint_path(source).read_bytes()
        code = load_script("train").main(["--resume", str(source), "--init-from", str(source), "--no-progress"])
        assert checkpoint_path(source).read_bytes() == before
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err and not run.exists()
    expected = {"absent": "nothing.pt", "shape": "config.lstm_hidden", "resume": "--init-from",
                "replay_of_a_policy": "replay", "replay_alone": "init_replay", "replay_layout": "config.n_step"}[problem]
    assert expected in err, err
