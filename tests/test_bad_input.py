"""Hostile input, class by class: each ends in one `error: <file>: <field>: <expected>` line, exit status 2,
no traceback and no file written; nothing absurd is accepted silently (issue 14)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest
import yaml
from gymnasium.error import ClosedEnvironmentError

from redcrl_jsbsim import playback
from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.recording import load_recording, save_recording
from redcrl_jsbsim.flight import load_aircraft
from redcrl_jsbsim.paths import AIRCRAFT_DIR, SCENARIOS_DIR
from redcrl_jsbsim.safe_yaml import MAX_BYTES
from redcrl_jsbsim.scenario import load_scenario
from agent_support import SMALL, TINY, load_script, run_cli, set_flags, tree_digest
from export_support import synthetic_recording

train = load_script("train")
evaluate = load_script("evaluate")
ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{n}: &{n} [{', '.join([f'*{p}'] * 9)}]\n" for p, n in zip("abcdefgh", "bcdefghi"))
RANDOM_BYTES = bytes(range(256)) * 8


def one_error_line(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 or lines[-1].startswith(("usage:", "train", "evaluate")) or "error:" in lines[-1], err
    return lines[-1]


def scenario_data() -> dict:
    return yaml.safe_load((SCENARIOS_DIR / "lrgde_quick.yaml").read_text())


def write_scenario(tmp_path: Path, section: str, key: str, value: object) -> Path:
    data = scenario_data()
    data.setdefault(section, {})[key] = value
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


# -- YAML: aliases, size, bytes ---------------------------------------------------------------------------

@pytest.mark.parametrize("content", [ALIAS_BOMB.encode(), RANDOM_BYTES, b"a: 1\n" + b"#" * MAX_BYTES,
                                     b"[" * 100_000], ids=["alias_bomb", "random_bytes", "too_big", "deep"])
def test_hostile_yaml_is_one_error_everywhere(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                              content: bytes) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(content)
    with pytest.raises(ConfigError) as err:
        load_scenario(bad)
    assert err.value.source == str(bad)
    aircraft_dir = tmp_path / "aircraft"
    aircraft_dir.mkdir()
    (aircraft_dir / "evil.yaml").write_bytes(content)
    with pytest.raises(ConfigError, match="evil.yaml"):
        load_aircraft("evil", aircraft_dir)
    before = tree_digest(tmp_path)
    code, err_text = run_cli(train.main, ["--algo", "td3", "--config", str(bad), "--run-dir", str(tmp_path / "run")],
                          capsys)
    assert code == 2 and one_error_line(err_text).startswith(f"error: {bad}")
    assert tree_digest(tmp_path) == before


def test_an_alias_in_a_scenario_is_refused_with_its_line(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text((SCENARIOS_DIR / "lrgde_quick.yaml").read_text() + "extra: &x 1\nmore: *x\n")
    with pytest.raises(ConfigError, match=r"aliases \(\*name\) are not allowed at line \d+"):
        load_scenario(path)


# -- numbers: non-finite, bools, ranges, geometry ----------------------------------------------------------

@pytest.mark.parametrize("section, key, value, field", [
    ("reward", "event_decay", float("nan"), "reward.event_decay"),
    ("sensor", "range_m", float("inf"), "sensor.range_m"),
    ("zone", "size_m", [float("nan"), 20000], "zone.size_m[0]"),
    ("mission", "r_det_m", True, "mission.r_det_m"),
    ("timing", "physics_hz", 1e6, "timing.physics_hz"),
    ("threats", "lateral_offset_m", [-90000, 90000], "threats.lateral_offset_m"),
    ("threats", "count", 2.0, "threats.count"),
    ("sensor", "range_m", "5000", "sensor.range_m"),
])
def test_scenario_numbers_are_finite_typed_and_sensible(tmp_path: Path, section: str, key: str, value: object,
                                                        field: str) -> None:
    path = write_scenario(tmp_path, section, key, value)
    with pytest.raises(ConfigError) as err:
        load_scenario(path)
    assert err.value.field == field, str(err.value)


def test_reward_weights_must_be_finite(tmp_path: Path) -> None:
    data = scenario_data()
    data["reward"] = {"potential": {"distance": float("nan")}}
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"reward.potential.distance: Input should be a finite number"):
        load_scenario(path)


@pytest.mark.parametrize("section, key, value", [("autopilot", "kp_nz", float("nan")),
                                                 ("envelope", "alt_max_m", float("inf")),
                                                 ("limits", "nz_max_g", True)])
def test_aircraft_numbers_are_finite_and_typed(tmp_path: Path, section: str, key: str, value: object) -> None:
    data = yaml.safe_load((AIRCRAFT_DIR / "f16.yaml").read_text())
    data[section][key] = value
    (tmp_path / "f16x.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=rf"f16x.yaml: {section}.{key}: Input should be a (finite|valid) number"):
        load_aircraft("f16x", tmp_path)


@pytest.mark.parametrize("flags, words", [
    (["--set", "max_grad_norm=nan"], "max_grad_norm: a finite number"),
    (["--set", "lr_critic=inf"], "lr_critic: a finite number"),
    (["--set", "lr_critic=.inf"], "lr_critic: a finite number"),
    (["--set", "buffer_size=1000000000000"], "buffer_size: an integer 1..100000000"),
    (["--set", "batch_size=true"], "batch_size: an integer, got True"),
    (["--seed", "-1"], "--seed: an integer 0..2**63-1"),
    (["--set", "history_len=100000"], "history_len: an integer 1..1000"),
])
def test_train_refuses_absurd_hyper_parameters_before_anything(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                               flags: list[str], words: str) -> None:
    code, err = run_cli(train.main, ["--algo", "td3", "--scenario", str(TINY), "--run-dir", str(tmp_path / "r"),
                                  *flags], capsys)
    assert code == 2 and words in err and not (tmp_path / "r").exists()


@pytest.mark.parametrize("text, words", [("seed: -3\n", "seed: an integer seed"), ("episodes: 1.5\n", "episodes"),
                                         ("device: tpu\n", "device: one of"), ("tau: .nan\n", "tau: a finite")])
def test_config_file_run_keys_and_values_are_checked(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                     text: str, words: str) -> None:
    cfg = tmp_path / "c.yaml"
    cfg.write_text(text)
    code, err = run_cli(train.main, ["--algo", "td3", "--config", str(cfg), "--run-dir", str(tmp_path / "r")], capsys)
    assert code == 2 and f"error: {cfg}: {words}" in err and not (tmp_path / "r").exists()


@pytest.mark.parametrize("flags, words", [
    (["--seed", "-5"], "--seed: an integer 0..2**63-1"),
    (["--threat-sweep", "0..1000000000000"], "--threat-sweep: a non-empty range of counts 0..64"),
    (["--n-threats", "65"], "--n-threats: an integer 0..64"),
    (["--r-det-m", "nan"], "--r-det-m: a positive number, got nan"),
])
def test_evaluate_refuses_bad_numbers_at_once(tmp_path: Path, capsys: pytest.CaptureFixture[str], flags: list[str],
                                              words: str) -> None:
    code, err = run_cli(evaluate.main, ["--scenario", str(TINY), "--episodes", "1", "--no-progress", *flags], capsys)
    assert code == 2 and words in err


def test_unwritable_outputs_fail_before_any_simulation(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    before = tree_digest(tmp_path)
    for flags in (["--threat-sweep", "0..1", "--out", str(blocker / "sub")], ["--record", str(blocker)]):
        code, err = run_cli(evaluate.main, ["--scenario", str(TINY), "--episodes", "1", "--no-progress", *flags],
                         capsys)
        assert code == 2 and "error:" in err and "policy" not in capsys.readouterr().out
    assert tree_digest(tmp_path) == before


# -- replay CLI and recordings ------------------------------------------------------------------------------

@pytest.fixture
def recording_file(tmp_path: Path) -> Path:
    return save_recording(synthetic_recording(20), tmp_path / "ep.npz")


@pytest.mark.parametrize("flags", [["--acmi", "{tmp}"], ["--acmi", "{tmp}/ok.acmi", "--csv", "{file}"],
                                   ["--acmi", "{tmp}/ok.acmi", "--plot", "{file}/x.png"],
                                   ["--plot", "{tmp}/p.png", "--speed", "nan"]])
def test_replay_checks_every_output_before_writing_one(recording_file: Path, tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str], flags: list[str]) -> None:
    blocker = tmp_path / "blocker"
    blocker.write_text("x")
    argv = [str(recording_file), *(f.format(tmp=tmp_path, file=blocker) for f in flags)]
    before = tree_digest(tmp_path)
    code, err = run_cli(playback.main, argv, capsys)
    assert code == 2 and one_error_line(err).startswith("error: ")
    assert tree_digest(tmp_path) == before


def tamper(path: Path, edit) -> None:
    with np.load(path, allow_pickle=False) as data:
        contents = {name: data[name] for name in data.files}
    header = json.loads(str(contents["header"]))
    edit(header)
    contents["header"] = np.array(json.dumps(header))
    np.savez(path, **contents)


@pytest.mark.parametrize("edit, field", [
    (lambda h: h.update(extra=1), "header"),
    (lambda h: h["events"].insert(0, {"step": "x"}), "header.events[0]"),
    (lambda h: h.update(events="none"), "header.events"),
    (lambda h: h.update(seed="seven"), "header.seed"),
    (lambda h: h.update(decision_period_s=float("nan")), "header.decision_period_s"),
    (lambda h: h["scenario"].pop("resolved"), "header.scenario"),
])
def test_tampered_recordings_are_one_error(recording_file: Path, capsys: pytest.CaptureFixture[str], edit,
                                           field: str) -> None:
    tamper(recording_file, edit)
    with pytest.raises(ConfigError) as err:
        load_recording(recording_file)
    assert err.value.field == field
    code, text = run_cli(playback.main, [str(recording_file)], capsys)
    assert code == 2 and one_error_line(text).startswith(f"error: {recording_file}: {field}: ")


def test_a_bad_embedded_scenario_under_verify_is_one_error(recording_file: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    tamper(recording_file, lambda h: h["scenario"].update(resolved={"name": "x", "timing": {"physics_hz": "fast"}}))
    code, err = run_cli(playback.main, [str(recording_file), "--verify"], capsys)
    assert code == 2 and one_error_line(err).startswith(f"error: {recording_file}: header.scenario.resolved")


# -- the env API -------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def env():
    e = LRGDEEnv(TINY)
    yield e
    e.close()


@pytest.mark.parametrize("action", [np.zeros(2, np.float32), np.array(["0.5"]), "0.5", np.array([0.5 + 1j]),
                                    np.array([True]), np.array([np.inf]), [float("nan")], 0.5, None,
                                    np.zeros((1, 1), np.float32)],
                         ids=["shape2", "str_array", "str", "complex", "bool", "inf", "nan_list", "scalar", "none",
                              "shape11"])
def test_env_rejects_actions_outside_the_space(env: LRGDEEnv, action: object) -> None:
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be"):
        env.step(action)


@pytest.mark.parametrize("action", [np.array([0.25], np.float32), np.array([0.25]), [0.25], (0.25,),
                                    np.array([0], np.int64)])
def test_env_accepts_real_arrays_of_the_right_shape(env: LRGDEEnv, action: object) -> None:
    env.reset(seed=0)
    *_, info = env.step(action)
    assert info["nz_cmd_g"] == pytest.approx(float(np.asarray(action)[0]) * env.nz_max_g)


@pytest.mark.parametrize("options, field", [("n_threats=3", None), ({"scenario": 5}, "scenario"),
                                            ({"aircraft": ["f16"]}, "aircraft"), ({"n_threats": 2.0}, "n_threats")])
def test_reset_options_of_the_wrong_type(env: LRGDEEnv, options: object, field: str | None) -> None:
    with pytest.raises(ConfigError) as err:
        env.reset(seed=0, options=options)
    assert err.value.source == "reset options" and err.value.field == field


def test_negative_reset_seed_and_use_after_close() -> None:
    e = LRGDEEnv(TINY)
    with pytest.raises(ConfigError, match="seed: None or an integer >= 0"):
        e.reset(seed=-1)
    e.reset(seed=0)
    e.close()
    for call_ in (lambda: e.reset(seed=0), lambda: e.step(np.zeros(1, np.float32))):
        with pytest.raises(ClosedEnvironmentError, match="closed"):
            call_()


# -- defaults do not depend on the working directory ---------------------------------------------------------

def test_default_scenarios_resolve_from_any_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    for default in (train.DEFAULTS["scenario"], evaluate.build_parser().get_default("scenario")):
        assert load_scenario(default).source.is_file()


def test_tiny_run_flags() -> None:  # the flags the resume tests reuse stay valid
    assert train.parse_set(set_flags(SMALL)[1::2])["buffer_size"] == SMALL["buffer_size"]
    assert os.path.isfile(TINY)


def test_evaluate_runs_with_a_damaged_run_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yaml").write_bytes(RANDOM_BYTES)
    code, err = run_cli(evaluate.main, ["--runs", str(run), "--out", str(tmp_path / "out"), "--no-progress"], capsys)
    assert code == 2 and one_error_line(err).startswith(f"error: {run / 'config.yaml'}: a UTF-8 text config file")
    assert not (tmp_path / "out").exists()


def test_policy_export_checks_its_output_first(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from redcrl_jsbsim import policy

    (tmp_path / "file").write_text("x")
    code, err = run_cli(policy.main, [str(tmp_path / "no_run"), str(tmp_path / "file" / "p.pt")], capsys)
    assert code == 2 and "file: out: a directory, but this is an existing file" in err


def test_an_absurd_detection_range_option(env: LRGDEEnv) -> None:
    with pytest.raises(ConfigError, match=r"r_det_m: a distance in \(0, 1e\+06\] m"):
        env.reset(seed=0, options={"r_det_m": 1e12})


def test_a_key_given_twice_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text((SCENARIOS_DIR / "lrgde_quick.yaml").read_text() + "name: again\n")
    with pytest.raises(ConfigError, match=r"each key once; 'name' appears twice at line \d+"):
        load_scenario(path)
