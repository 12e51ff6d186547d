"""evaluate.py's outputs (issue 19): --out DIR for a plain evaluation (episodes.csv, summary.json), and --record
with --workers N writing the same recordings as in one process."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from redcrl_jsbsim.episodes.evaluation import EPISODE_FIELDS
from agent_support import TINY, load_script, run_cli

evaluate = load_script("evaluate")
BASE = ["--policy", "scripted", "--scenario", str(TINY), "--episodes", "3", "--seed", "40", "--no-progress"]


def test_out_writes_the_episodes_and_the_summary(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert evaluate.main([*BASE, "--out", str(tmp_path / "o")]) == 0
    printed = capsys.readouterr().out
    with open(tmp_path / "o" / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == EPISODE_FIELDS
    assert [r["seed"] for r in rows] == ["40", "41", "42"] and [r["episode"] for r in rows] == ["0", "1", "2"]
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    won = sum(r["success"] == "1" for r in rows)
    assert summary["episodes"] == 3 and summary["successes"] == won and summary["seeds"] == "40..42"
    assert summary["sr_low"] <= summary["success_rate"] <= summary["sr_high"]
    assert f"SR: {won / 3:.1%} ({won}/3)" in printed
    assert sum(int(r["steps"]) for r in rows) > 0 and all(r["reason"] for r in rows)


def test_out_that_is_a_file_exits_2_before_playing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "f").write_text("x")
    code, err = run_cli(evaluate.main, [*BASE, "--out", str(tmp_path / "f")], capsys)
    assert code == 2 and "--out" in err and len(err.strip().splitlines()) == 1


def test_record_with_workers_writes_the_same_files(tmp_path: Path) -> None:
    assert evaluate.main([*BASE, "--record", str(tmp_path / "serial")]) == 0
    assert evaluate.main([*BASE, "--record", str(tmp_path / "parallel"), "--workers", "2"]) == 0
    serial = sorted(p.name for p in (tmp_path / "serial").iterdir())
    assert len(serial) == 3 and serial == sorted(p.name for p in (tmp_path / "parallel").iterdir())
    for name in serial:  # byte for byte
        assert (tmp_path / "serial" / name).read_bytes() == (tmp_path / "parallel" / name).read_bytes(), name
