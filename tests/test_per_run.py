"""evaluate.py --runs ... --per-run (issue 19's per-seed table): one row per training run, checked against the run's
files; the test evaluations kept under the run and reused; the plot; bad input exits 2 with one line."""

from __future__ import annotations

import contextlib
import csv
import io
import shutil
from collections import Counter
from pathlib import Path

import pytest
import yaml

from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.training.run_dir import RunDir
from agent_support import SMALL, TINY, load_script, run_cli, set_flags

NEAR = PROJECT_ROOT / "tests" / "data" / "near_target.yaml"
train = load_script("train")
evaluate = load_script("evaluate")
N = 2
TESTED = {"tiny_quick": TINY, "near_target": NEAR}


def per_run(runs: list[Path], out: Path, *more: str) -> tuple[int, str]:
    """evaluate.py --per-run on the test scenarios, N episodes each; its status and stdout."""
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        code = evaluate.main(["--runs", *map(str, runs), "--per-run", "--test-episodes", str(N), "--test-scenarios",
                              *map(str, TESTED.values()), "--out", str(out), "--no-progress", *more])
    return code, printed.getvalue()


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A REDCRL run validated every 2 episodes and a TD3 run without validation (as runs before it were)."""
    root = tmp_path_factory.mktemp("per_run")
    common = ["--scenario", str(TINY), "--device", "cpu", "--no-progress"]
    assert train.main(["--algo", "redcrl", *common, "--episodes", "4", "--seed", "3", "--run-dir", str(root / "redcrl"),
                       *set_flags({**SMALL, "validate_every": 2}), "--validation-episodes", "2"]) == 0
    assert train.main(["--algo", "td3", *common, "--episodes", "3", "--seed", "1", "--run-dir", str(root / "td3"),
                       *set_flags(SMALL)]) == 0
    return {"redcrl": root / "redcrl", "td3": root / "td3"}


@pytest.fixture(scope="module")
def first(runs: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("table")
    code, printed = per_run([runs["td3"], runs["redcrl"]], out)
    assert code == 0
    return out, printed


def table(out: Path) -> tuple[list[str], dict[str, list[str]]]:
    """per_run.md's header and rows (by preset and seed, e.g. "REDCRL 3"; the scripted guidance's by name)."""
    lines = [line for line in (out / "per_run.md").read_text().splitlines() if line.startswith("| ")]
    cells = [[c.strip() for c in line.strip("|").split(" | ")] for line in lines]
    return cells[0], {" ".join(c[:2]) if c[1] != "–" else c[0]: c for c in cells[1:]}


def at(episode: int, wall_s: float, updates: int) -> str:
    return f"{episode} ({wall_s / 60:.1f} min, {updates:,} updates)"


def kept_cell(folder: Path) -> str:
    """The SR cell of a kept evaluation, from its episodes.csv."""
    with open(folder / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["seed"]) for r in rows] == list(range(1000, 1000 + N))
    reasons = Counter(r["reason"] for r in rows if r["success"] == "0").most_common()
    sr = f"{100 * sum(r['success'] == '1' for r in rows) / N:.0f} %"
    return f"{sr} ({', '.join(f'{k} {n}' for k, n in reasons)})" if reasons else sr


def lt_cell(run: Path) -> str:
    rows = RunDir(run).read_csv()
    lt = next((r for r in rows if float(r["dsr_reported"]) >= 0.8), None)
    if lt is None:
        return f"not reached (peak DSR {max(float(r['dsr_reported']) for r in rows):.2f})"
    return at(int(lt["episode"]), float(lt["wall_s"]), int(lt["updates"]))


def test_rows_and_columns_follow_the_run_files(runs: dict[str, Path], first: tuple[Path, str]) -> None:
    out, printed = first
    header, rows = table(out)
    assert header[:6] == ["preset", "seed", "run: episodes / minutes / updates", "LT: episode (minutes, updates)",
                          "policy tested: episode (minutes, updates)", "its validation SR [95 %]"]
    assert header[6:] == [f"test SR {name} (seeds 1000..{999 + N})" for name in TESTED]
    assert list(rows) == ["TD3 1", "REDCRL 3", "scripted guidance"]
    for key, algo in (("TD3 1", "td3"), ("REDCRL 3", "redcrl")):
        episodes = RunDir(runs[algo]).read_csv()
        last = episodes[-1]
        assert rows[key][2] == f"{len(episodes)} / {float(last['wall_s']) / 60:.1f} / {int(last['updates']):,}"
        assert rows[key][3] == lt_cell(runs[algo])
        assert rows[key][6:] == [kept_cell(runs[algo] / "tests" / f"{name}_1000_{N}") for name in TESTED]
    last = RunDir(runs["td3"]).read_csv()[-1]
    latest = at(3, float(last["wall_s"]), int(last["updates"]))
    assert rows["TD3 1"][4:6] == [f"latest checkpoint (no validation): {latest}", "–"]
    with open(runs["redcrl"] / "validation.csv", newline="") as f:
        best = [r for r in csv.DictReader(f) if r["best"] == "1"][-1]
    assert rows["REDCRL 3"][4] == f"best: {at(int(best['episode']), float(best['wall_s']), int(best['updates']))}"
    pct = lambda v: f"{100 * float(v):.0f} %"  # noqa: E731
    assert rows["REDCRL 3"][5] == f"{pct(best['sr'])} [{pct(best['sr_low'])}, {pct(best['sr_high'])}] of 2"
    assert rows["scripted guidance"][6:] == [kept_cell(out / "tests" / f"scripted_{name}_1000_{N}") for name in TESTED]
    text = (out / "per_run.md").read_text()
    assert f"- REDCRL, 1 run: test SR tiny_quick median {rows['REDCRL 3'][6].split(' (')[0]}" in text
    assert "0/1 reached DSR 0.8" in text and text in printed
    assert printed.count("evaluated, kept in") == 6 and "reused" not in printed


def test_the_evaluations_are_those_of_a_plain_evaluation(runs: dict[str, Path], first: tuple[Path, str],
                                                          tmp_path: Path) -> None:
    out, _ = first
    for flags, kept in ((["--policy", "scripted"], out / "tests" / f"scripted_near_target_1000_{N}"),
                        (["--checkpoint", str(runs["redcrl"])], runs["redcrl"] / "tests" / f"near_target_1000_{N}")):
        plain = tmp_path / kept.name
        assert evaluate.main([*flags, "--scenario", str(NEAR), "--episodes", str(N), "--seed", "1000", "--out",
                              str(plain), "--no-progress"]) == 0
        assert (plain / "episodes.csv").read_text() == (kept / "episodes.csv").read_text()


def test_a_second_call_reuses_every_evaluation(runs: dict[str, Path], first: tuple[Path, str]) -> None:
    out, _ = first
    text = (out / "per_run.md").read_text()
    folders = [out, runs["td3"], runs["redcrl"]]
    kept = {p: p.stat().st_mtime_ns for folder in folders for p in folder.rglob("summary.json")}
    code, printed = per_run([runs["td3"], runs["redcrl"]], out)
    assert code == 0 and (out / "per_run.md").read_text() == text
    assert printed.count("reused in") == 6 and "evaluated" not in printed
    assert len(kept) == 6 and {p: p.stat().st_mtime_ns for p in kept} == kept


def test_an_added_run_is_the_only_one_evaluated(runs: dict[str, Path], first: tuple[Path, str],
                                                tmp_path: Path) -> None:
    out, _ = first
    added = tmp_path / "learnt"  # the REDCRL run, as if it had succeeded every episode with a DSR window of 2
    shutil.copytree(runs["redcrl"], added, ignore=shutil.ignore_patterns("tests"))
    config = yaml.safe_load((added / "config.yaml").read_text())
    (added / "config.yaml").write_text(yaml.safe_dump({**config, "dsr_window": 2, "seed": 9}))
    rows = RunDir(added).read_csv()
    RunDir(added).rewrite_csv([{**r, "success_reported": 1, "dsr_reported": min(i, 2) / 2}
                               for i, r in enumerate(rows, 1)])
    code, printed = per_run([runs["td3"], runs["redcrl"], added], out)
    assert code == 0 and printed.count("reused in") == 6
    assert [line.split(" on ")[0] for line in printed.splitlines() if "evaluated, kept" in line] == [str(added)] * 2
    _, table_rows = table(out)
    assert table_rows["REDCRL 9"][3] == at(2, float(rows[1]["wall_s"]), int(rows[1]["updates"])) == lt_cell(added)
    assert table_rows["REDCRL 9"][6:] == table_rows["REDCRL 3"][6:]  # the same policy file
    assert "- REDCRL, 2 runs:" in printed and "1/2 reached DSR 0.8" in printed


def test_the_plot(first: tuple[Path, str]) -> None:
    out, printed = first
    png = (out / "per_run.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 5000
    assert f"wrote {out / 'per_run.md'} and {out / 'per_run.png'}" in printed


@pytest.mark.parametrize("case", ["no run", "no episodes", "no test episodes", "per-run without runs",
                                  "test scenarios without per-run", "bad scenario"])
def test_bad_input_is_one_line_and_status_2(runs: dict[str, Path], tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str], case: str) -> None:
    bare = tmp_path / "bare"
    bare.mkdir()
    shutil.copy(runs["td3"] / "config.yaml", bare)
    out = tmp_path / "out"
    run = str(runs["td3"])
    argv, words = {
        "no run": (["--runs", str(tmp_path / "gone"), "--per-run"], f"{tmp_path / 'gone'}: a run directory"),
        "no episodes": (["--runs", str(bare), "--per-run"], f"{bare / 'episodes.csv'}: at least one finished"),
        "no test episodes": (["--runs", run, "--per-run", "--test-episodes", "0"], "--test-episodes: at least 1"),
        "per-run without runs": (["--per-run"], "--per-run: --runs RUN_DIR"),
        "test scenarios without per-run": (["--runs", run, "--test-scenarios", "lrgde_quick"], "--test-scenarios"),
        "bad scenario": (["--runs", run, "--per-run", "--test-scenarios", str(tmp_path / "nope.yaml")], "nope.yaml"),
    }[case]
    code, err = run_cli(evaluate.main, [*argv, "--out", str(out), "--no-progress"], capsys)
    assert code == 2 and err.startswith("error: ") and words in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()
