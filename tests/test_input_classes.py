"""The last holes in input checking, closed as classes (issue 21): what a checkpoint or a recording holds is
checked like the same value in a file, and physically implausible aircraft and scenario values are refused
with the allowed range. Each ends in one `error: <file>: <field>: <expected>` line and exit status 2."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from agent_support import SMALL, TINY, edit_checkpoint, load_script, run_cli, set_flags, tiny_copy
from export_support import synthetic_recording
from redcrl_jsbsim import playback
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.recording import save_recording
from redcrl_jsbsim.flight import load_aircraft
from redcrl_jsbsim.paths import AIRCRAFT_DIR, PROJECT_ROOT, SCENARIOS_DIR
from redcrl_jsbsim.training.run_dir import RunDir

train = load_script("train")
evaluate = load_script("evaluate")


def one_error_line(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in err, err
    return lines[0]


# -- aircraft and scenario values no aircraft or mission has -------------------------------------------------

@pytest.mark.parametrize("section, key, value, allowed", [
    ("limits", "n_max_g", 1e6, "less than or equal to 15"), ("limits", "nz_max_g", 1e6, "less than or equal to 15"),
    ("limits", "n_min_g", -1e6, "greater than or equal to -10"),
    ("limits", "roll_rate_max_dps", 1e5, "less than or equal to 720"),
    ("limits", "alpha_max_deg", 400.0, "less than or equal to 90"),
    ("envelope", "alt_max_m", 1e6, "less than or equal to 30000"),
    ("envelope", "tas_max_mps", 1e5, "less than or equal to 1200"),
])
def test_implausible_aircraft_values_are_refused_with_the_range(tmp_path: Path, section: str, key: str,
                                                                value: float, allowed: str) -> None:
    data = yaml.safe_load((AIRCRAFT_DIR / "f16.yaml").read_text())
    data[section][key] = value
    (tmp_path / "f16x.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=rf"f16x.yaml: {section}.{key}: Input should be {allowed}"):
        load_aircraft("f16x", tmp_path)


def test_an_implausible_aircraft_is_one_line_from_the_command_line(tmp_path: Path) -> None:
    data = yaml.safe_load((AIRCRAFT_DIR / "f16.yaml").read_text())
    data["limits"]["n_max_g"] = 1e6  # the load factor of no airframe
    (tmp_path / "f16.yaml").write_text(yaml.safe_dump(data))
    done = subprocess.run([sys.executable, "-m", "redcrl_jsbsim.commands.evaluate", "--scenario", str(TINY),
                           "--episodes", "1", "--no-progress"], cwd=PROJECT_ROOT, capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(PROJECT_ROOT), "REDCRL_AIRCRAFT_DIR": str(tmp_path)},
                          timeout=120)
    assert done.returncode == 2
    assert one_error_line(done.stderr).startswith(f"error: {tmp_path / 'f16.yaml'}: limits.n_max_g: Input should be "
                                                  "less than or equal to 15")


def test_threat_radii_larger_than_the_zone_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = yaml.safe_load((SCENARIOS_DIR / "lrgde_quick.yaml").read_text())
    data["threats"]["influence_radius_m"] = [1200, 15000]  # the zone is 20 km wide
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    code, err = run_cli(evaluate.main, ["--scenario", str(path), "--episodes", "1", "--no-progress"], capsys)
    assert code == 2
    assert one_error_line(err) == (f"error: {path}: threats.influence_radius_m: influence radii at most half the "
                                   "zone's smaller side (10000 m: a threat area that fits in the zone), got up to "
                                   "15000 m")


# -- what a checkpoint holds ---------------------------------------------------------------------------------

def new_run(path: Path, scenario: Path, capsys: pytest.CaptureFixture[str]) -> Path:
    assert train.main(["--algo", "td3", "--scenario", str(scenario), "--seed", "1", "--episodes", "1", "--device",
                       "cpu", "--no-progress", "--run-dir", str(path), *set_flags(SMALL)]) == 0
    capsys.readouterr()
    return path


def test_a_checkpoint_trained_on_another_scenario_is_refused(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    other = tiny_copy(tmp_path)  # the same content in another file: only the scenario identity differs
    mine, theirs = new_run(tmp_path / "mine", TINY, capsys), new_run(tmp_path / "theirs", other, capsys)
    shutil.copy(RunDir(theirs).checkpoint_file, RunDir(mine).checkpoint_file)
    code, err = run_cli(train.main, ["--resume", str(mine), "--episodes", "2", "--no-progress"], capsys)
    assert code == 2
    line = one_error_line(err)
    assert line.startswith(f"error: {RunDir(mine).checkpoint_file}: run.scenario: the run's scenario {TINY} ")
    assert line.endswith(f"but the checkpoint was trained on {other}")


@pytest.mark.parametrize("edit, field", [
    (lambda s: s["agent"]["learner"]["actor"].__setitem__(
        next(iter(s["agent"]["learner"]["actor"])), s["agent"]["learner"]["actor"][
            next(iter(s["agent"]["learner"]["actor"]))] * float("nan")), "agent.learner.actor."),
    (lambda s: s["replay"].__setitem__("obs", np.full_like(s["replay"]["obs"], np.inf)), "replay.obs"),
    (lambda s: s["progress"].__setitem__("wall_s", float("nan")), "progress.wall_s"),
    (lambda s: s["agent"]["noise"].__setitem__("sigma", -1.0), "noise.sigma"),
], ids=["nan_weight", "inf_replay", "nan_wall_time", "negative_sigma"])
def test_damaged_checkpoint_values_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str], edit,
                                               field: str) -> None:
    run = new_run(tmp_path / "r", TINY, capsys)
    edit_checkpoint(run, edit)
    code, err = run_cli(train.main, ["--resume", str(run), "--episodes", "2", "--no-progress"], capsys)
    assert code == 2 and one_error_line(err).startswith(f"error: {RunDir(run).checkpoint_file}: {field}"), err


# -- what a recording holds ----------------------------------------------------------------------------------

def tampered(tmp_path: Path, table: str | None = None, index: tuple = (), value: float = 0.0, header=None) -> Path:
    path = save_recording(synthetic_recording(20), tmp_path / "ep.npz")
    with np.load(path, allow_pickle=False) as data:
        contents = {name: data[name] for name in data.files}
    if table is not None:
        contents[table] = contents[table].copy()
        contents[table][index] = value
    if header is not None:
        h = json.loads(str(contents["header"]))
        header(h)
        contents["header"] = np.array(json.dumps(h))
    np.savez(path, **contents)
    return path


@pytest.mark.parametrize("table, index, value", [("actions", (3, 0), np.nan), ("uav", (5, 1), np.inf),
                                                 ("reward", (2,), np.nan), ("threats", (4, 0, 1), -np.inf),
                                                 ("threat_radii", (0, 0), -5.0), ("uav", (6, 0), -1.0)])
@pytest.mark.parametrize("flags", [[], ["--verify"]], ids=["describe", "verify"])
def test_non_finite_or_impossible_recording_values_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                                 table: str, index: tuple, value: float,
                                                                 flags: list[str]) -> None:
    path = tampered(tmp_path, table, index, value)
    code, err = run_cli(playback.main, [str(path), *flags], capsys)
    assert code == 2 and one_error_line(err).startswith(f"error: {path}: "), err
    assert table in one_error_line(err)


def test_a_recordings_embedded_scenario_is_checked_on_every_load(tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    path = tampered(tmp_path, header=lambda h: h["scenario"]["resolved"]["threats"].update(count=-3))
    code, err = run_cli(playback.main, [str(path)], capsys)  # only describing it, no --verify
    assert code == 2 and one_error_line(err).startswith(f"error: {path}: header.scenario.resolved: threats.count")
