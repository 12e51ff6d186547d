"""Validation inside training (issue 19): its files, the best policy and how it loads, early stopping, exact
resumes after SIGKILL and Ctrl-C, and that validation changes nothing of the training episodes."""

from __future__ import annotations

import csv
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
import yaml

from redcrl_jsbsim.agent.checkpoint import load_checkpoint, write_checkpoint
from redcrl_jsbsim.agent.config import ABSENT_BEFORE_VALIDATION
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.policy import load_policy, read_card
from redcrl_jsbsim.episodes.evaluation import wilson_interval
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.validation import FAILURES, TIMING_FIELDS, better, reselection_rank_key
from agent_support import SMALL, TINY, edit_checkpoint, load_script, run_cli, set_flags

NEAR = PROJECT_ROOT / "tests" / "data" / "near_target.yaml"
EPISODES = 6
COMMON = ["--algo", "td3", "--scenario", str(NEAR), "--seed", "3", "--device", "cpu", "--no-progress",
          *set_flags({**SMALL, "checkpoint_every": 2}), "--validate-every", "2", "--validation-episodes", "6"]
RESELECTING = [*COMMON, *set_flags({"reselect_top": 2, "reselect_episodes": 4, "reselect_scenarios": [str(TINY)],
                                    "reselect_scenario_episodes": 3})]
"""COMMON with the re-validation of the two best snapshots at the end, on NEAR and on TINY."""
train = load_script("train")
evaluate = load_script("evaluate")


def validation_rows(run: Path) -> list[dict[str, str]]:
    """validation.csv without its timing columns."""
    with open(run / "validation.csv", newline="") as f:
        return [{k: v for k, v in r.items() if k not in TIMING_FIELDS} for r in csv.DictReader(f)]


def episode_rows(run: Path) -> list[dict[str, str]]:
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in RunDir(run).read_csv()]


def best_record(run: Path) -> dict:
    """The best validation's record without its times (NaN as None, so that two records compare)."""
    record = load_checkpoint(run / "ckpt" / "best.pt")["validation"]
    return {k: None if isinstance(v, float) and math.isnan(v) else v for k, v in record.items()
            if k not in ("wall_s", "minutes")}


@pytest.fixture(scope="module")
def straight(tmp_path_factory: pytest.TempPathFactory) -> Path:
    run = tmp_path_factory.mktemp("validation") / "straight"
    assert train.main([*COMMON, "--episodes", str(EPISODES), "--run-dir", str(run)]) == 0
    return run


@pytest.fixture(scope="module")
def reselected(tmp_path_factory: pytest.TempPathFactory) -> Path:
    run = tmp_path_factory.mktemp("validation") / "reselected"
    assert train.main([*RESELECTING, "--episodes", str(EPISODES), "--run-dir", str(run)]) == 0
    return run


def reselection_rows(run: Path) -> list[dict[str, str]]:
    with open(run / "reselection.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_the_best_snapshots_play_again_and_the_best_mean_is_kept(reselected: Path, straight: Path) -> None:
    validations = validation_rows(reselected)
    assert validations == validation_rows(straight)  # re-validation comes after training and changes none of it
    ranked = sorted(validations, key=lambda r: reselection_rank_key(
        {"sr": float(r["sr"]), "mean_time_to_success_s": float(r["mean_time_to_success_s"] or "inf")}))
    candidates = [int(r["episode"]) for r in ranked[:2]]
    rows = reselection_rows(reselected)
    assert [(int(r["candidate_episode"]), r["scenario"]) for r in rows] == [
        (e, name) for e in candidates for name in (NEAR.stem, TINY.stem)]
    assert [r["seeds"] for r in rows] == ["3500..3503", "3500..3502"] * 2
    scores = {}
    for r in rows:
        n, won = int(r["episodes"]), int(r["successes"])
        assert won + sum(int(r[f]) for f in FAILURES) == n and float(r["sr"]) == won / n
        scores.setdefault(int(r["candidate_episode"]), []).append(won / n)
    mean = {e: sum(v) / len(v) for e, v in scores.items()}
    assert all(float(r["score"]) == pytest.approx(mean[int(r["candidate_episode"])]) for r in rows)
    winner = max(candidates, key=lambda e: mean[e])  # the first of equal means
    assert {int(r["candidate_episode"]) for r in rows if r["chosen"] == "1"} == {winner}
    record = load_checkpoint(reselected / "ckpt" / "best.pt")["validation"]
    assert record["episode"] == winner and record["reselection"]["score"] == pytest.approx(mean[winner])
    assert set(record["reselection"]["scenarios"]) == {NEAR.stem, TINY.stem}
    assert read_card(reselected / "best_policy.pt")["validation"]["reselection"] == record["reselection"]
    files = sorted((reselected / "ckpt" / "candidates").glob("*.pt"))
    assert [int(f.stem.split("_")[1]) for f in files] == sorted(candidates)
    chosen = load_checkpoint(reselected / "ckpt" / "candidates" / f"episode_{winner:06d}.pt")
    best = load_checkpoint(reselected / "ckpt" / "best.pt")
    actor = lambda state: state["agent"]["learner"]["actor"]  # noqa: E731
    assert all(torch.equal(actor(chosen)[k], actor(best)[k]) for k in actor(best))


@pytest.mark.slow
def test_a_resume_after_sigkill_reselects_the_same(reselected: Path, tmp_path: Path) -> None:
    cut = tmp_path / "cut"
    proc = subprocess.Popen([sys.executable, "-m", "redcrl_jsbsim.commands.train", *RESELECTING, "--episodes",
                             str(EPISODES), "--run-dir", str(cut)], cwd=PROJECT_ROOT,
                            env={**os.environ, "PYTHONPATH": str(PROJECT_ROOT)})
    try:
        while proc.poll() is None and len(RunDir(cut).read_csv()) < 5:
            time.sleep(0.01)
        proc.kill()
    finally:
        proc.wait()
    assert not (cut / "reselection.csv").exists()
    assert train.main(["--resume", str(cut), "--no-progress"]) == 0
    assert reselection_rows(cut) == reselection_rows(reselected)
    assert best_record(cut) == best_record(reselected)


def test_validation_writes_its_files(straight: Path) -> None:
    rows = validation_rows(straight)
    assert [(r["episode"], r["applied_at"]) for r in rows] == [("2", "4"), ("4", "6"), ("6", "6")]
    for r in rows:
        n, won = int(r["episodes"]), int(r["successes"])
        assert n == 6 and won + sum(int(r[f]) for f in FAILURES) == n
        assert float(r["sr"]) == won / n
        assert (float(r["sr_low"]), float(r["sr_high"])) == pytest.approx(wilson_interval(won, n))
    assert rows[0]["best"] == "1" and any(r["successes"] != "0" for r in rows)  # the best rule saw successes
    config = yaml.safe_load((straight / "config.yaml").read_text())
    assert (config["validate_every"], config["validation_episodes"], config["validation_seed"]) == (2, 6, 3000)
    best = [r for r in rows if r["best"] == "1"][-1]
    record = best_record(straight)
    assert (str(record["episode"]), record["seeds"]) == (best["episode"], "3000..3005")
    card = read_card(straight / "best_policy.pt")
    assert card["validation"]["sr"] == float(best["sr"]) and card["episodes"] == int(best["episode"])
    events = b"".join(p.read_bytes() for p in (straight / "tb").iterdir())
    assert b"eval/success_rate" in events and b"eval/sr_low" in events


def test_validation_draws_nothing_from_the_training_streams(straight: Path, tmp_path: Path) -> None:
    off = tmp_path / "off"
    assert train.main([*COMMON, "--validate-every", "0", "--episodes", str(EPISODES), "--run-dir", str(off)]) == 0
    assert episode_rows(off) == episode_rows(straight)
    assert not (off / "validation.csv").exists() and not (off / "ckpt" / "best.pt").exists()
    a, b = load_checkpoint(off)["agent"]["learner"], load_checkpoint(straight)["agent"]["learner"]
    assert all(torch.equal(a["actor"][k], b["actor"][k]) for k in a["actor"])


def test_the_best_policy_loads_through_evaluate_and_load_policy(straight: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    agent = load_policy(straight)
    assert "best validated policy" in capsys.readouterr().err
    best = load_checkpoint(straight / "ckpt" / "best.pt")["agent"]["learner"]["actor"]
    assert all(torch.equal(v, best[k]) for k, v in agent.learner.actor.state_dict().items())
    # on the validation seeds, evaluate.py gives the best validation's SR: the file is the policy validated
    code = evaluate.main(["--checkpoint", str(straight), "--scenario", str(NEAR), "--episodes", "6",
                          "--seed", "3000", "--no-progress"])
    out, err = capsys.readouterr()
    assert code == 0 and "best validated policy" in err and len(err.strip().splitlines()) == 1
    won = best_record(straight)["successes"]
    assert f"SR: {won / 6:.1%} ({won}/6)" in out
    assert evaluate.main(["--checkpoint", str(straight / "ckpt" / "latest.pt"), "--scenario", str(NEAR),
                          "--episodes", "1", "--no-progress"]) == 0
    assert "best" not in capsys.readouterr().err


def test_the_best_rule_and_the_interval() -> None:
    rec = lambda sr, tts: {"sr": sr, "mean_time_to_success_s": tts}  # noqa: E731
    assert better(rec(0.0, None), None)
    assert better(rec(0.5, 9.0), rec(0.4, 1.0)) and not better(rec(0.4, 1.0), rec(0.5, 9.0))
    assert better(rec(0.5, 8.0), rec(0.5, 9.0)) and not better(rec(0.5, 9.0), rec(0.5, 9.0))
    assert better(rec(0.0, None), rec(0.0, None)) is False  # no success twice: no new best
    for won, n in ((0, 4), (45, 50), (50, 50), (17, 100)):
        low, high = wilson_interval(won, n)
        p = won / n
        for bound in (low, high):  # the Wilson bounds solve (p - b)^2 = z^2 b (1 - b) / n
            if 0.0 < bound < 1.0:
                assert (p - bound) ** 2 == pytest.approx(1.959963984540054 ** 2 * bound * (1 - bound) / n)
        assert low <= p <= high


@pytest.mark.slow
def test_early_stop_after_patience(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = tmp_path / "r"
    code = train.main([*COMMON, "--patience", "1", "--early-stop-sr", "1", "--episodes", "40",
                       "--run-dir", str(run)])
    out = capsys.readouterr().out
    rows, played = validation_rows(run), len(RunDir(run).read_csv())
    assert code == 0 and "stopped early" in out and played < 40, out
    assert played == int(rows[-1]["applied_at"])  # it stopped where the deciding validation was applied
    assert rows[-1]["best"] == "0" or rows[-1]["sr"] == "1.0"
    assert all(r["best"] == "1" and r["sr"] != "1.0" for r in rows[:-1])  # nothing stopped it before
    assert train.main(["--resume", str(run), "--episodes", "41", "--no-progress"]) == 0
    assert len(RunDir(run).read_csv()) == played  # a run that stopped early stays stopped


@pytest.mark.parametrize("flags, what", [
    (["--validate-every", "-1"], "--validate-every"),
    (["--validation-episodes", "0"], "--validation-episodes"),
    (["--early-stop-sr", "1.5"], "early_stop_sr"),
    (["--early-stop-sr", "nan"], "early_stop_sr"),
    (["--patience", "3", "--validate-every", "0"], "patience"),
    (["--set", "validation_seed=2999"], "validation_seed"),
    (["--set", "validation_episodes=1001"], "validation_episodes"),
    (["--set", "validation_seed=3990", "--set", "validation_episodes=20"], "validation_episodes"),
    (["--set", "actor_ema_tau=2"], "actor_ema_tau"),
    (["--set", "validate_every=true"], "validate_every"),
    (["--set", "reselect_top=-1"], "reselect_top"),
    (["--set", "reselect_top=2", "--set", "reselect_seed=3020"], "reselect_seed"),
    (["--set", "reselect_top=2", "--set", "reselect_seed=3998"], "reselect_episodes"),
    (["--set", "reselect_top=2", "--set", "reselect_scenarios=[no_such_scenario]"], "reselect_scenarios"),
    (["--set", "mix_share=1.5"], "mix_share"),
    (["--set", "late_lr_factor=0"], "late_lr_factor"),
    (["--set", "late_lr_factor=1.5"], "late_lr_factor"),
    (["--set", "time_cost=-0.01"], "time_cost"),
    (["--set", "time_cost=2"], "time_cost"),
    (["--set", "time_cost=0.01", "--set", "gamma=1"], "time_cost"),
    (["--set", "demo_episodes=-1"], "demo_episodes"),
    (["--set", "demo_episodes=2.5"], "demo_episodes"),
    (["--set", "mix_share=0.5", "--set", "mix_scenarios=[no_such_scenario]"], "mix_scenarios"),
])
def test_bad_validation_values_exit_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                     flags: list[str], what: str) -> None:
    run = tmp_path / "r"
    code, err = run_cli(train.main, [*COMMON, "--episodes", "2", "--run-dir", str(run), *flags], capsys)
    lines = err.strip().splitlines()
    assert code == 2 and what in lines[-1] and not run.exists(), err
    assert len(lines) == 1 or lines[0].startswith("usage:"), err


def test_resume_refuses_validation_flags(straight: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err = run_cli(train.main, ["--resume", str(straight), "--patience", "2"], capsys)
    assert code == 2 and "--patience" in err and len(err.strip().splitlines()) == 1


def _train_process(run: Path) -> subprocess.Popen[str]:
    env = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
    return subprocess.Popen([sys.executable, "-m", "redcrl_jsbsim.commands.train", *COMMON, "--episodes",
                             str(EPISODES), "--run-dir", str(run)], cwd=PROJECT_ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _signal_after(run: Path, rows: int, sig: int) -> tuple[int, str]:
    """Start train.py, send ``sig`` once ``rows`` episodes are logged; its exit status and stderr."""
    proc = _train_process(run)
    try:
        deadline = time.monotonic() + 300
        while proc.poll() is None and time.monotonic() < deadline and len(RunDir(run).read_csv()) < rows:
            time.sleep(0.01)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err


@pytest.mark.slow
@pytest.mark.parametrize("sig, rows, code, in_flight", [(signal.SIGKILL, 5, -9, 4), (signal.SIGINT, 3, 130, 2)])
def test_a_resume_continues_validation_bit_for_bit(straight: Path, tmp_path: Path, sig: int, rows: int,
                                                   code: int, in_flight: int) -> None:
    """SIGKILL during episode 6 (the checkpoint of episode 4 holds the validation of episode 4 in flight);
    Ctrl-C during episode 4 (the run stops before applying the validation of episode 2, which the resume
    plays again and applies first)."""
    cut = tmp_path / "cut"
    status, err = _signal_after(cut, rows, sig)
    assert status == code and "Traceback" not in err, err
    assert len(RunDir(cut).read_csv()) < EPISODES, "the signal must stop the run before its end"
    state = load_checkpoint(cut)
    assert (state["progress"]["episode"], state["validation"]["pending"]["episode"]) == (4, in_flight)
    assert train.main(["--resume", str(cut), "--no-progress"]) == 0
    assert validation_rows(cut) == validation_rows(straight)
    assert episode_rows(cut) == episode_rows(straight)
    assert best_record(cut) == best_record(straight)
    a = load_checkpoint(cut / "ckpt" / "best.pt")["agent"]["learner"]["actor"]
    b = load_checkpoint(straight / "ckpt" / "best.pt")["agent"]["learner"]["actor"]
    assert all(torch.equal(a[k], b[k]) for k in a)


def test_a_run_from_before_validation_resumes_without_it(tmp_path: Path) -> None:
    """A run whose config.yaml and checkpoint predate the new keys goes on as it started (no validation, no EMA
    actor), and config.yaml gets the keys, so that later resumes agree with the new checkpoints."""
    run = tmp_path / "old"
    flags = COMMON[: COMMON.index("--validate-every")]  # SMALL: validate_every 0
    assert train.main([*flags, "--scenario", str(TINY), "--episodes", "1", "--run-dir", str(run)]) == 0
    new_keys = set(ABSENT_BEFORE_VALIDATION)
    config = yaml.safe_load((run / "config.yaml").read_text())
    (run / "config.yaml").write_text(yaml.safe_dump({k: v for k, v in config.items() if k not in new_keys},
                                                    sort_keys=False))

    def as_before(state: dict) -> None:
        state.pop("validation")
        for key in new_keys:
            state["config"].pop(key)

    edit_checkpoint(run, as_before)
    for episodes in ("2", "3"):
        assert train.main(["--resume", str(run), "--episodes", episodes, "--no-progress"]) == 0
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert {k: config[k] for k in new_keys} == ABSENT_BEFORE_VALIDATION
    assert len(RunDir(run).read_csv()) == 3 and not (run / "validation.csv").exists()


@pytest.mark.slow
def test_a_better_best_on_disk_is_never_replaced_by_a_worse_one(straight: Path, tmp_path: Path) -> None:
    """ckpt/best.pt newer and better than the checkpoint knows (found after it, then a crash) stays when the
    resumed run's validations are worse."""
    run = tmp_path / "run"
    shutil.copytree(straight, run)
    best = run / "ckpt" / "best.pt"
    state = load_checkpoint(best)
    state["validation"] = {**state["validation"], "sr": 1.0, "successes": 6, "episode": 5}
    save_best = {k: v for k, v in state.items() if k not in ("format", "version")}
    write_atomically(best, lambda f: write_checkpoint(f, save_best))
    (run / "best_policy.pt").unlink()  # as if killed between the two files
    edit_checkpoint(run, lambda s: s["validation"].update(best=None))  # the next validation is a new best to it
    before = best.read_bytes()
    assert train.main(["--resume", str(run), "--episodes", "10", "--no-progress"]) == 0
    rows = validation_rows(run)
    assert len(rows) == 5 and all(float(r["sr"]) < 1.0 for r in rows) and rows[3]["best"] == "1"
    assert best.read_bytes() == before
    assert read_card(run / "best_policy.pt")["validation"]["sr"] == 1.0  # the policy file follows best.pt
