"""Every preset trains for 2 short episodes through train.py and its checkpoint evaluates through evaluate.py;
evaluate.py --runs turns the runs into the paper's tables and a DSR plot."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest
import yaml

from redcrl_jsbsim.agent.presets import PRESETS
from redcrl_jsbsim.training.run_dir import CSV_FIELDS
from agent_support import SMALL, TINY, load_script, set_flags

train = load_script("train")
evaluate = load_script("evaluate")


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("runs")
    out = {}
    for algo in PRESETS:
        run_dir = root / algo
        code = train.main(["--algo", algo, "--scenario", str(TINY), "--episodes", "2", "--seed", "3",
                           "--run-dir", str(run_dir), "--device", "cpu", "--no-progress",
                           *set_flags(SMALL)])
        assert code == 0, algo
        out[algo] = run_dir
    return out


@pytest.mark.parametrize("algo", list(PRESETS))
def test_preset_trains_and_writes_its_run_directory(runs: dict[str, Path], algo: str) -> None:
    run_dir = runs[algo]
    config = yaml.safe_load((run_dir / "config.yaml").read_text())
    assert config["algo"] == algo and config["seed"] == 3 and config["batch_size"] == 16
    for key, value in PRESETS[algo].items():
        assert config[key] == value, key
    with open(run_dir / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["episode"] for r in rows] == ["1", "2"]
    assert tuple(rows[0]) == CSV_FIELDS
    assert int(rows[-1]["updates"]) > 50  # 120 steps, learning from step 20, one update per step
    assert all(r["reason"] in ("success", "threat", "left_zone", "altitude", "diverged", "time_limit") for r in rows)
    assert list((run_dir / "tb").glob("events.out.tfevents.*"))
    assert (run_dir / "ckpt" / "latest.pt").is_file()
    assert not list(run_dir.rglob("*.tmp"))


@pytest.mark.parametrize("algo", list(PRESETS))
def test_trained_checkpoint_evaluates(runs: dict[str, Path], algo: str, capsys: pytest.CaptureFixture[str]) -> None:
    code = evaluate.main(["--checkpoint", str(runs[algo]), "--scenario", str(TINY), "--episodes", "2",
                          "--no-progress"])
    out = capsys.readouterr().out
    assert code == 0
    assert "policy checkpoint" in out and "SR: " in out and "AIT: " in out


def test_runs_become_paper_tables_and_a_dsr_plot(runs: dict[str, Path], tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    chosen = [runs[a] for a in ("td3", "td3_blpn", "td3_amfer", "redcrl")]
    code = evaluate.main(["--runs", *map(str, chosen), "--out", str(tmp_path), "--test-episodes", "1",
                          "--no-progress"])
    assert code == 0
    text = (tmp_path / "comparison.md").read_text()
    assert text == capsys.readouterr().out.split("wrote ")[0].rstrip("\n") + "\n"
    for heading in ("paper Table 2", "paper Table 3", "paper Table 5"):
        assert heading in text
    header = next(line for line in text.splitlines() if line.startswith("|  |"))
    assert header.split("|")[2:6] == [" TD3 ", " TD3+BLPN ", " TD3+AMFER ", " REDCRL "]
    assert "| AIT |" in text and "SR (1 test episodes)" in text
    png = (tmp_path / "dsr.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 5000


def test_threat_sweep_prints_table_4(runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = evaluate.main(["--checkpoint", str(runs["redcrl"]), "--scenario", str(TINY), "--episodes", "1",
                          "--threat-sweep", "1..3", "--out", str(tmp_path), "--no-progress"])
    out = capsys.readouterr().out
    assert code == 0
    assert "| threats | 1 | 2 | 3 |" in out and "| episodes | 1 | 1 | 1 |" in out
    assert (tmp_path / "threat_sweep.md").read_text() in out
