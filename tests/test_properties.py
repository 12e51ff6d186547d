"""Property-based hostile input (Hypothesis): generated scenario, aircraft and config files (valid and broken,
non-finite), CLI argument lists and env actions. Every case either works -- with finite, in-range results --
or ends in one ``error: ...`` line with exit status 2 and no file written; never a traceback (issue 14).

The default profile runs a few fixed examples per property; ``HYPOTHESIS_PROFILE=slow`` runs many random ones.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import example, given, settings
from hypothesis import strategies as st

from redcrl_jsbsim import playback
from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.recording import save_recording
from redcrl_jsbsim.flight import load_aircraft
from redcrl_jsbsim.paths import AIRCRAFT_DIR, SCENARIOS_DIR
from redcrl_jsbsim.scenario import load_scenario
from agent_support import SMALL, TINY, load_script, run_cli, set_flags, tree_digest
from export_support import synthetic_recording

train = load_script("train")
evaluate = load_script("evaluate")
SLOW = os.environ.get("HYPOTHESIS_PROFILE") == "slow"

#: Values a hostile file puts where a number, a list or a name belongs.
HOSTILE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12), st.booleans(), st.none(),
    st.text(max_size=8), st.lists(st.floats(-1e7, 1e7), max_size=3), st.just(float("nan")), st.just(float("inf")),
)


def leaves(data: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path to a non-mapping value."""
    if isinstance(data, dict):
        return [p for k, v in data.items() for p in leaves(v, (*prefix, k))] or [prefix]
    return [prefix]


def set_path(data: dict, path: tuple, value: Any) -> None:
    for key in path[:-1]:
        data = data[key]
    data[path[-1]] = value


def mutated(base: dict) -> st.SearchStrategy[dict]:
    """``base`` with 0..3 leaves replaced by hostile values (0: the valid file itself)."""
    paths = leaves(base)

    @st.composite
    def build(draw: st.DrawFn) -> dict:
        data = yaml.safe_load(yaml.safe_dump(base))
        for path in draw(st.lists(st.sampled_from(paths), max_size=3, unique=True)):
            set_path(data, path, draw(HOSTILE))
        return data

    return build()


def all_finite(model: Any) -> bool:
    values = model.model_dump()
    stack = [values]
    while stack:
        v = stack.pop()
        if isinstance(v, dict):
            stack.extend(v.values())
        elif isinstance(v, (list, tuple)):
            stack.extend(v)
        elif isinstance(v, float) and not math.isfinite(v):
            return False
    return True


def one_line(exc: ConfigError, source: Path) -> None:
    assert exc.source == str(source) and "\n" not in str(exc), str(exc)


QUICK = yaml.safe_load((SCENARIOS_DIR / "lrgde_quick.yaml").read_text())
F16 = yaml.safe_load((AIRCRAFT_DIR / "f16.yaml").read_text())


@given(mutated(QUICK))
def test_generated_scenario_files_load_finite_or_fail_in_one_line(data: dict) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "s.yaml"
        path.write_text(yaml.safe_dump(data))
        try:
            scenario = load_scenario(path)
        except ConfigError as exc:
            one_line(exc, path)
            return
    assert all_finite(scenario)


@settings(max_examples=40 if SLOW else 4)
@given(mutated(QUICK))
@example(data=QUICK)  # the shipped file itself: it must fly
def test_a_loaded_generated_scenario_flies_with_finite_observations(data: dict) -> None:
    """What loads also runs: a reset and a few steps stay finite and inside the observation space."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "s.yaml"
        path.write_text(yaml.safe_dump(data))
        try:
            env = LRGDEEnv(path)
        except ConfigError as exc:
            assert data != QUICK, exc
            one_line(exc, path)
            return
        try:
            obs, _ = env.reset(seed=0)
            for _ in range(5):
                assert np.isfinite(obs).all() and env.observation_space.contains(obs)
                obs, reward, terminated, truncated, _ = env.step(np.array([0.3], np.float32))
                assert math.isfinite(reward)
                if terminated or truncated:
                    break
        finally:
            env.close()


@given(st.one_of(st.binary(max_size=300), st.text(max_size=200).map(str.encode)))
def test_arbitrary_bytes_as_a_scenario_or_aircraft_file(content: bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "x.yaml"
        path.write_bytes(content)
        for load in (lambda: load_scenario(path), lambda: load_aircraft("x", Path(tmp))):
            with pytest.raises(ConfigError) as err:
                load()
            assert "\n" not in str(err.value)


@given(mutated(F16))
def test_generated_aircraft_files_load_finite_or_fail_in_one_line(data: dict) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "plane.yaml"
        path.write_text(yaml.safe_dump(data))
        try:
            spec = load_aircraft("plane", Path(tmp))
        except ConfigError as exc:
            one_line(exc, path)
            return
    assert all_finite(spec)


#: Hyper-parameters whose valid values all train fast on the tiny scenario (no network or buffer sizes).
CHEAP = ("gamma", "tau", "lr_actor", "lr_critic", "max_grad_norm", "noise_sigma", "ou_theta", "target_noise",
         "batch_size", "n_step", "learning_starts", "policy_delay", "seed", "episodes", "device", "loss",
         "no_such_parameter")


def check_outcome(code: int, err: str, before: dict, after: dict) -> None:
    """0 (it ran) or 2 with one error line and the folder as it was."""
    assert code in (0, 2), (code, err)
    if code == 2:
        assert err.strip().splitlines()[-1].startswith(("error:", "train", "evaluate", "usage:")) or \
            ": error: " in err.strip().splitlines()[-1], err
        assert after == before, err


@settings(max_examples=30 if SLOW else 5)
@given(st.dictionaries(st.sampled_from(CHEAP), HOSTILE, max_size=3))
@example(config={"gamma": 0.95, "batch_size": 8})  # a valid file: it must train
def test_generated_config_files_train_or_fail_cleanly(capsys: pytest.CaptureFixture[str], config: dict) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        cfg = Path(tmp) / "c.yaml"
        cfg.write_text(yaml.safe_dump({**SMALL, **config, "episodes": 1} if "episodes" not in config else
                                      {**SMALL, **config}))
        before = tree_digest(Path(tmp))
        code, err = run_cli(train.main, ["--algo", "td3", "--config", str(cfg), "--scenario", str(TINY),
                                         "--run-dir", str(Path(tmp) / "run"), "--no-progress", "--episodes", "1",
                                         "--device", "cpu"], capsys)
        check_outcome(code, err, before, tree_digest(Path(tmp)))
        assert code == 0 or config != {"gamma": 0.95, "batch_size": 8}, err


TOKENS = st.one_of(st.sampled_from(["-1", "0", "1", "nan", "inf", "-inf", "1e400", "x", "", "2.5", "true",
                                    "[1, 2]", "9" * 30, "0..3", "5..2", "-1..2", "0..99999999999"]),
                   st.integers(-10**20, 10**20).map(str), st.floats().map(str))


@st.composite
def train_argv(draw: st.DrawFn) -> list[str]:
    argv = []
    for _ in range(draw(st.integers(0, 3))):
        flag = draw(st.sampled_from(["--seed", "--max-minutes", "--set", "--set", "--algo"]))
        value = draw(TOKENS)
        if flag == "--set":
            value = f"{draw(st.sampled_from(CHEAP[:-4]))}={value}"
        argv += [flag, value]
    return argv


@settings(max_examples=30 if SLOW else 5)
@given(train_argv())
@example(argv=[])  # the plain command: it must run
def test_generated_train_arguments_run_or_fail_cleanly(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        before = tree_digest(Path(tmp))
        code, err = run_cli(train.main, ["--algo", "td3", "--scenario", str(TINY), *set_flags(SMALL), *argv,
                                         "--episodes", "1", "--run-dir", str(Path(tmp) / "run"), "--no-progress",
                                         "--device", "cpu"], capsys)
        check_outcome(code, err, before, tree_digest(Path(tmp)))
        assert code == 0 or argv, err


@st.composite
def evaluate_argv(draw: st.DrawFn) -> list[str]:
    argv = []
    for _ in range(draw(st.integers(0, 3))):
        flag = draw(st.sampled_from(["--seed", "--n-threats", "--r-det-m", "--threat-sweep", "--aircraft",
                                     "--policy", "--test-episodes"]))
        argv += [flag, draw(st.sampled_from(["random", "scripted", "c172x", "f16"]) if flag in ("--policy",
                                            "--aircraft") else TOKENS)]
    if draw(st.booleans()):
        argv += [draw(st.sampled_from(["--record", "--out"])), "{tmp}/" + draw(st.sampled_from(["a", "file/x", "file"]))]
    return argv


@settings(max_examples=30 if SLOW else 6)
@given(evaluate_argv())
@example(argv=[])  # the plain command: it must run
def test_generated_evaluate_arguments_run_or_fail_cleanly(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "file").write_text("x")
        argv = [a.replace("{tmp}", tmp) for a in argv]
        before = tree_digest(Path(tmp))
        code, err = run_cli(evaluate.main, [*argv, "--scenario", str(TINY), "--episodes", "1", "--no-progress"],
                            capsys)
        check_outcome(code, err, before, tree_digest(Path(tmp)))
        assert code == 0 or argv, err


@st.composite
def replay_argv(draw: st.DrawFn) -> list[str]:
    argv = []
    for _ in range(draw(st.integers(0, 3))):
        flag = draw(st.sampled_from(["--acmi", "--csv", "--plot", "--speed", "--verify"]))
        if flag == "--verify":
            argv.append(flag)
        elif flag == "--speed":
            argv += [flag, draw(TOKENS)]
        else:
            name = draw(st.sampled_from(["out.acmi", "out.zip.acmi", "out.png", "dir", "file", "file/x.png",
                                         ".acmi", "out.txt"]))
            argv += [flag, "{tmp}/" + name]
    return argv


@settings(max_examples=40 if SLOW else 8)
@given(replay_argv())
@example(argv=[])  # the plain command: it must run
def test_generated_replay_arguments_run_or_fail_cleanly(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "file").write_text("x")
        episode = save_recording(synthetic_recording(15), Path(tmp) / "ep.npz")
        argv = [a.replace("{tmp}", tmp) for a in argv]
        before = tree_digest(Path(tmp))
        code, err = run_cli(playback.main, [str(episode), *argv], capsys)
        check_outcome(code, err, before, tree_digest(Path(tmp)))
        assert code == 0 or argv, err


ACTIONS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=32).map(lambda x: np.array([x], np.float32)),
    st.floats(allow_nan=True, allow_infinity=True).map(lambda x: np.array([x])),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=3),
    st.integers(-5, 5).map(lambda x: np.array([x])),
    st.text(max_size=4), st.booleans().map(lambda b: np.array([b])), st.complex_numbers().map(lambda c: np.array([c])),
    st.floats(-2, 2), st.none(),
)


@pytest.fixture(scope="module")
def env():
    e = LRGDEEnv(TINY)
    yield e
    e.close()


@given(st.lists(ACTIONS, min_size=1, max_size=6))
def test_generated_actions_step_finitely_or_raise_value_error(env: LRGDEEnv, actions: list) -> None:
    obs, _ = env.reset(seed=1)
    for action in actions:
        try:
            obs, reward, terminated, truncated, info = env.step(action)
        except ValueError as exc:
            assert "action must be" in str(exc)
            continue
        value = float(np.asarray(action, dtype=np.float64).reshape(-1)[0])
        assert math.isfinite(value) and np.asarray(action).shape == (1,)
        assert np.isfinite(obs).all() and math.isfinite(reward) and abs(info["nz_cmd_g"]) <= env.nz_max_g
        if terminated or truncated:
            obs, _ = env.reset(seed=1)
