"""--resume refuses what does not belong to the run; leftovers of killed processes are cleaned; a run can
always be resumed or is gone (issue 14)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import yaml

from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.flight.model_staging import STAGE_PREFIX, remove_stale_stages
from redcrl_jsbsim.paths import SCENARIOS_DIR
from redcrl_jsbsim.training.run_dir import RunDir
from agent_support import SMALL, TINY, edit_checkpoint, load_script, run_cli, save_state, set_flags, tree_digest

train = load_script("train")
RUN_FLAGS = ["--device", "cpu", "--no-progress", *set_flags(SMALL)]


def call(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    return run_cli(train.main, argv, capsys)


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A one-episode td3 run on a private copy of the tiny scenario."""
    root = tmp_path_factory.mktemp("finished")
    scenario = root / "tiny.yaml"
    scenario.write_text(TINY.read_text().replace("../../scenarios/", f"{SCENARIOS_DIR}/"))
    run = root / "run"
    assert train.main(["--algo", "td3", "--scenario", str(scenario), "--episodes", "1", "--run-dir", str(run),
                       *RUN_FLAGS]) == 0
    return run


@pytest.fixture
def run_copy(finished: Path, tmp_path: Path) -> Path:
    shutil.copytree(finished.parent, tmp_path / "copy")
    run = tmp_path / "copy" / "run"
    config = yaml.safe_load((run / "config.yaml").read_text())
    config["scenario"] = str(tmp_path / "copy" / "tiny.yaml")
    (run / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    state = load_checkpoint(run)
    state["run"]["scenario"] = config["scenario"]
    save_state(run, state)
    return run


def edit_config(run: Path, **changes) -> None:
    config = yaml.safe_load((run / "config.yaml").read_text())
    config.update(changes)
    (run / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))


@pytest.mark.parametrize("case, words", [
    ("other_algo", "algo: 'td3' to match"),
    ("other_config", "config.yaml: batch_size: 16 as in the checkpoint"),
    ("other_seed", "run.seed: 3 as in"),
    ("edited_scenario", "tiny.yaml: the scenario this run was trained on"),
    ("config_bytes", "config.yaml: a UTF-8 text config file"),
    ("config_list", "config.yaml: a YAML mapping of config keys"),
    ("config_algo", "config.yaml: algo: a text value"),
    ("csv_header", "episodes.csv: header: the columns"),
    ("csv_rows", "episodes.csv: row 1: episode 1"),
    ("ckpt_progress", "latest.pt: progress.episode: an integer >= 0"),
    ("ckpt_seed", "latest.pt: run.seed: an integer seed"),
    ("ckpt_hash", "latest.pt: run.scenario_sha256: the scenario's content hash (64 hex digits)"),
    ("ckpt_seeding", "latest.pt: run.seeding: a seeding scheme of this version (1 or 2), got 3"),
    ("ckpt_bytes", "latest.pt: a checkpoint written by train.py"),
    ("wrong_flag", "--algo: invalid choice"),
])
def test_resume_refuses_what_does_not_belong_to_the_run(run_copy: Path, capsys: pytest.CaptureFixture[str],
                                                        case: str, words: str) -> None:
    run = run_copy
    if case == "other_algo":  # a redcrl checkpoint in a td3 run directory
        edit_checkpoint(run, lambda s: s.update(algo="redcrl"))
    elif case == "other_config":
        edit_config(run, batch_size=32)
    elif case == "other_seed":
        edit_checkpoint(run, lambda s: s["run"].update(seed=4))
        edit_config(run, seed=3)
    elif case == "edited_scenario":
        path = run.parent / "tiny.yaml"
        path.write_text(path.read_text().replace("time_limit_s: 6\n", "time_limit_s: 7\n"))
        assert "time_limit_s: 7" in path.read_text()
    elif case == "config_bytes":
        (run / "config.yaml").write_bytes(bytes(range(256)))
    elif case == "config_list":
        (run / "config.yaml").write_text("- a\n- b\n")
    elif case == "config_algo":
        edit_config(run, algo=7)
    elif case == "csv_header":
        (run / "episodes.csv").write_text("a,b\n1,2\n")
    elif case == "csv_rows":
        text = (run / "episodes.csv").read_text().splitlines()
        (run / "episodes.csv").write_text(text[0] + "\n" + "x," + text[1].split(",", 1)[1] + "\n")
    elif case == "ckpt_progress":
        edit_checkpoint(run, lambda s: s["progress"].update(episode="one"))
    elif case == "ckpt_seed":
        edit_checkpoint(run, lambda s: s["run"].update(seed=-1))
    elif case == "ckpt_hash":
        edit_checkpoint(run, lambda s: s["run"].update(scenario_sha256="abc"))
    elif case == "ckpt_seeding":
        edit_checkpoint(run, lambda s: s["run"].update(seeding=3))
    elif case == "ckpt_bytes":
        RunDir(run).checkpoint_file.write_bytes(os.urandom(2000))
    before = tree_digest(run.parent)
    extra = ["--algo", "a2c"] if case == "wrong_flag" else []
    code, err = call(["--resume", str(run), "--episodes", "2", "--no-progress", *extra], capsys)
    assert code == 2 and words in err, err
    assert tree_digest(run.parent) == before


def test_resume_cleans_dead_writers_temp_files(run_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    pid = int(dead.stdout)  # a process that has ended
    stale = RunDir(run_copy).checkpoint_file.parent / f".latest.pt.{pid}.0123abcd.tmp"
    live = RunDir(run_copy).checkpoint_file.parent / f".latest.pt.{os.getpid()}.0123abcd.tmp"
    stale.write_bytes(b"half a checkpoint")
    live.write_bytes(b"being written")
    code, _ = call(["--resume", str(run_copy), "--episodes", "1", "--no-progress"], capsys)
    assert code == 0 and not stale.exists() and live.exists()


def test_staging_folders_of_dead_processes_are_removed(tmp_path: Path) -> None:
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / f"{STAGE_PREFIX}{int(dead.stdout)}-abc"
    mine = tmp_path / f"{STAGE_PREFIX}{os.getpid()}-abc"
    other = tmp_path / f"{STAGE_PREFIX}oldstyle"
    for folder in (stale, mine, other):
        (folder / "m").mkdir(parents=True)
    assert remove_stale_stages(tmp_path) == [stale]
    assert mine.exists() and other.exists() and not stale.exists()


def test_a_run_killed_before_its_first_checkpoint_can_be_resumed(run_copy: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    RunDir(run_copy).checkpoint_file.unlink()
    RunDir(run_copy).rewrite_csv([])  # what a SIGKILL during episode 1 leaves: config.yaml, a header-only CSV
    code, _ = call(["--resume", str(run_copy), "--episodes", "1", "--no-progress"], capsys)
    assert code == 0 and [r["episode"] for r in RunDir(run_copy).read_csv()] == ["1"]
    assert load_checkpoint(run_copy)["progress"]["episode"] == 1


def test_the_first_checkpoint_follows_the_first_episode(tmp_path: Path) -> None:
    from redcrl_jsbsim.agent.presets import make_config
    from redcrl_jsbsim.training.training import Trainer, train as train_loop

    trainer = Trainer(make_config("td3", {**SMALL, "checkpoint_every": 25}), TINY, seed=1,
                      device=torch.device("cpu"))
    run = RunDir(tmp_path / "r")
    run.create({"algo": "td3"})
    seen: list[bool] = []
    trainer.update_hooks.append(lambda n, r: seen.append(run.checkpoint_file.exists()) if trainer.episode == 1 else None)
    train_loop(trainer, run, episodes=2, progress=False)
    trainer.close()
    assert seen and all(seen)  # during episode 2 the checkpoint of episode 1 is on disk


def test_an_older_checkpoint_without_a_scenario_hash_resumes_with_a_warning(run_copy: Path,
                                                                           capsys: pytest.CaptureFixture[str]) -> None:
    edit_checkpoint(run_copy, lambda s: s["run"].pop("scenario_sha256"))
    code, err = call(["--resume", str(run_copy), "--episodes", "2", "--no-progress"], capsys)
    assert code == 0 and "warning: " in err and "run.scenario_sha256: absent" in err
    assert len(load_checkpoint(run_copy)["run"]["scenario_sha256"]) == 64  # stamped from now on
