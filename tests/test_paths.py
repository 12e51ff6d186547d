"""Data folder lookup in a checkout: explicit path, then environment variable, then the shipped data;
defaults never depend on the current directory."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from agent_support import SMALL, set_flags
from redcrl_jsbsim.paths import PROJECT_ROOT, SCENARIOS_DIR

LOOKUP = ("from redcrl_jsbsim.scenario import load_scenario\n"
          "from redcrl_jsbsim.flight.aircraft import load_aircraft\n"
          "import sys\n"
          "print(load_scenario(sys.argv[1]).source, load_aircraft('f16').source)\n")


def python(args: list[str], cwd: Path, **env: str) -> subprocess.CompletedProcess[str]:
    clean = {k: v for k, v in os.environ.items() if not k.startswith("REDCRL_")}
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True, timeout=240,
                          env={**clean, "PYTHONPATH": str(PROJECT_ROOT), **env})


def test_environment_variables_win_over_the_shipped_data_and_explicit_paths_win_over_both(tmp_path: Path) -> None:
    mine = tmp_path / "my_scenarios"
    mine.mkdir()
    shutil.copy(SCENARIOS_DIR / "lrgde_quick.yaml", mine / "lrgde_quick.yaml")
    aircraft = tmp_path / "my_aircraft"
    shutil.copytree(PROJECT_ROOT / "aircraft", aircraft)
    env = {"REDCRL_SCENARIOS_DIR": str(mine), "REDCRL_AIRCRAFT_DIR": str(aircraft)}
    out = python(["-c", LOOKUP, "lrgde_quick"], tmp_path, **env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == [str(mine / "lrgde_quick.yaml"), str(aircraft / "f16.yaml")]
    explicit = str(SCENARIOS_DIR / "lrgde_quick.yaml")
    assert python(["-c", LOOKUP, explicit], tmp_path, **env).stdout.split()[0] == explicit
    shipped = python(["-c", LOOKUP, "lrgde_quick"], tmp_path)
    assert shipped.stdout.split() == [explicit, str(PROJECT_ROOT / "aircraft" / "f16.yaml")]


def test_train_py_finds_its_default_scenario_and_config_from_another_directory(tmp_path: Path) -> None:
    out = python([str(PROJECT_ROOT / "train.py"), "--algo", "td3", "--config", "paper", "--episodes", "1",
                  "--max-minutes", "0.01", "--device", "cpu", "--no-progress", "--run-dir", "run",
                  *set_flags(SMALL)], tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("td3 on lrgde_quick, seed 0")
    assert (tmp_path / "run" / "ckpt" / "latest.pt").is_file()


def test_a_missing_folder_named_by_a_variable_is_a_one_line_error(tmp_path: Path) -> None:
    out = python([str(PROJECT_ROOT / "evaluate.py"), "--episodes", "1", "--no-progress"], tmp_path,
                 REDCRL_SCENARIOS_DIR=str(tmp_path / "nowhere"))
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.splitlines() == [f"error: {tmp_path / 'nowhere'}: REDCRL_SCENARIOS_DIR: "
                                       "an existing folder of scenario YAML files"]
