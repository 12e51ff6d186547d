"""train.py and evaluate.py on bad input: `error: ...`, exit status 2, no traceback, nothing written."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from agent_support import SMALL, TINY, load_script, run_cli, set_flags, tree_digest

train = load_script("train")
evaluate = load_script("evaluate")


def run_train(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    return run_cli(train.main, argv, capsys)


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    run = tmp_path_factory.mktemp("cli") / "run"
    assert train.main(["--algo", "td3", "--scenario", str(TINY), "--episodes", "1", "--run-dir", str(run),
                       "--device", "cpu", "--no-progress", *set_flags(SMALL)]) == 0
    return run


def base(tmp_path: Path, *extra: str) -> list[str]:
    return ["--scenario", str(TINY), "--episodes", "1", "--run-dir", str(tmp_path / "run"), "--no-progress", *extra]


@pytest.mark.parametrize("case", ["unknown_algo_flag", "unknown_algo_in_file", "unknown_hyper_parameter",
                                  "wrong_type", "bad_set_syntax", "missing_config", "broken_yaml", "bad_scenario",
                                  "out_of_range", "zero_minutes", "undiscounted_shaping"])
def test_bad_input_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str) -> None:
    cfg = tmp_path / "cfg.yaml"
    argv = {
        "unknown_algo_flag": ["--algo", "a2c"],
        "unknown_algo_in_file": ["--config", str(cfg)],
        "unknown_hyper_parameter": ["--algo", "td3", "--config", str(cfg)],
        "wrong_type": ["--algo", "td3", "--set", "batch_size=big"],
        "bad_set_syntax": ["--algo", "td3", "--set", "batch_size"],
        "missing_config": ["--algo", "td3", "--config", str(tmp_path / "absent.yaml")],
        "broken_yaml": ["--algo", "td3", "--config", str(cfg)],
        "bad_scenario": ["--algo", "td3", "--scenario", str(tmp_path / "nope.yaml")],
        "out_of_range": ["--algo", "td3", "--set", "gamma=1.5"],
        "zero_minutes": ["--algo", "td3", "--max-minutes", "0"],
        # reward.gamma 1 and the agent told to take the scenario's gamma
        "undiscounted_shaping": ["--algo", "td3", "--scenario", "lrgde_pursuit", "--set", "gamma=null"],
    }[case]
    cfg.write_text({"unknown_algo_in_file": "algo: a2c\n", "unknown_hyper_parameter": "learning_rate: 0.1\n",
                    "broken_yaml": "batch_size: [1, 2\n"}.get(case, "{}\n"))
    before = tree_digest(tmp_path)
    code, err = run_train(base(tmp_path) + argv, capsys)
    assert code == 2
    assert "error" in err
    expected = {"unknown_algo_flag": "invalid choice: 'a2c'", "unknown_algo_in_file": "algo: one of ddpg",
                "unknown_hyper_parameter": "learning_rate: a known hyper-parameter", "wrong_type": "batch_size: a",
                "bad_set_syntax": "--set: NAME=VALUE", "missing_config": "absent.yaml",
                "broken_yaml": "valid YAML", "bad_scenario": "nope.yaml", "out_of_range": "--set: gamma: a number in (0, 1]",
                "zero_minutes": "--max-minutes: a positive number, got 0",
                "undiscounted_shaping": "lrgde_pursuit.yaml: reward.gamma: below 1"}[case]
    assert expected in err
    if case in ("unknown_algo_in_file", "unknown_hyper_parameter", "broken_yaml"):
        assert str(cfg) in err
    assert tree_digest(tmp_path) == before and not (tmp_path / "run").exists()


def test_a_wall_time_budget_stops_the_run_with_a_checkpoint(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = tmp_path / "run"
    argv = ["--algo", "td3", *base(tmp_path)[:-3], "--episodes", "5", "--run-dir", str(run), "--device", "cpu",
            "--no-progress", "--max-minutes", "1e-4", *set_flags(SMALL)]
    assert train.main(argv) == 0
    out = capsys.readouterr().out
    assert "out of time: 1 episodes" in out  # the budget is checked before each episode; the first one overran it
    assert len((run / "episodes.csv").read_text().splitlines()) == 2 and (run / "ckpt" / "latest.pt").is_file()


def test_run_dir_that_cannot_be_created(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    code, err = run_train(["--algo", "td3", *base(tmp_path)[:-3], "--run-dir", str(blocker / "run")], capsys)
    assert code == 2 and f"{blocker}" in err and "is a file" in err
    assert blocker.read_text() == "x" and [p.name for p in tmp_path.iterdir()] == ["a_file"]


def test_existing_run_is_not_overwritten(finished_run: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before = tree_digest(finished_run)
    code, err = run_train(["--algo", "td3", "--scenario", str(TINY), "--run-dir", str(finished_run)], capsys)
    assert code == 2 and "--resume" in err
    assert tree_digest(finished_run) == before


@pytest.mark.parametrize("damage", ["corrupt", "missing", "other_algo", "changed_seed"])
def test_resume_refuses_bad_checkpoints_and_changes_nothing(finished_run: Path, tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str], damage: str) -> None:
    import shutil

    run = tmp_path / "copy"
    shutil.copytree(finished_run, run)
    ckpt = run / "ckpt" / "latest.pt"
    argv = ["--resume", str(run), "--episodes", "2", "--no-progress"]
    if damage == "corrupt":
        ckpt.write_bytes(ckpt.read_bytes()[:1000])
    elif damage == "missing":
        ckpt.unlink()
    elif damage == "other_algo":
        argv += ["--algo", "redcrl"]
    else:
        argv += ["--seed", "9"]
    before = tree_digest(run)
    code, err = run_train(argv, capsys)
    assert code == 2
    expected = {"corrupt": str(ckpt), "missing": str(ckpt), "other_algo": "algo: 'redcrl'",
                "changed_seed": "--seed"}[damage]
    assert expected in err
    assert tree_digest(run) == before


@pytest.mark.skipif(torch.cuda.is_available(), reason="this machine has CUDA")
def test_cuda_requested_without_cuda(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err = run_train(["--algo", "td3", *base(tmp_path), "--device", "cuda"], capsys)
    assert code == 2 and "CUDA is not available" in err and not (tmp_path / "run").exists()


@pytest.mark.parametrize("damage", ["missing", "corrupt"])
def test_evaluate_refuses_bad_checkpoints(finished_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                          damage: str) -> None:
    path = tmp_path / "bad.pt"
    if damage == "corrupt":
        path.write_bytes(b"PK\x03\x04 definitely not a checkpoint")
    code = evaluate.main(["--checkpoint", str(path), "--scenario", str(TINY), "--episodes", "1", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and f"error: {path}" in err and "Traceback" not in err


def test_evaluate_runs_refuses_a_directory_that_is_not_a_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = evaluate.main(["--runs", str(tmp_path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and "a run directory made by train.py" in err and not (tmp_path / "out").exists()
