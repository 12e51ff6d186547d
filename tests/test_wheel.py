"""The wheel, installed outside the checkout: data inside, gym.make, scenarios by name, the console commands.

The wheel is built from a copy of the checkout (nothing is written into the
repository), installed with ``--no-deps`` into a fresh virtual environment whose
heavy dependencies (JSBSim, torch, ...) come from the running interpreter's
site-packages through a ``.pth`` line, and every command runs from an empty
temporary directory, so nothing can be found through the checkout or the
current directory.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

from agent_support import SMALL, set_flags
from redcrl_jsbsim import __version__
from redcrl_jsbsim.paths import PROJECT_ROOT

DATA = ("aircraft", "scenarios", "configs")
NOT_SOURCES = shutil.ignore_patterns(".git", ".venv", "runs", "out", "build", "dist", "tests", "__pycache__",
                                     "*.egg-info", ".pytest_cache")


def run(cmd: list[str], cwd: Path, env: dict[str, str], timeout: float = 240) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, dict[str, str]]:
    """(wheel, venv bin folder, environment) of a fresh install of the wheel."""
    root = tmp_path_factory.mktemp("wheel")
    source, wheels, venv = root / "src", root / "wheels", root / "venv"
    shutil.copytree(PROJECT_ROOT, source, ignore=NOT_SOURCES)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH" and not k.startswith("REDCRL_")}
    built = run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index", "-q",
                 "-w", str(wheels), str(source)], root, env)
    assert built.returncode == 0, built.stderr
    (wheel,) = wheels.glob("redcrl_jsbsim-*.whl")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=60)
    python = venv / "bin" / "python"
    site = Path(run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                    root, env).stdout.strip())
    parents = dict.fromkeys(sysconfig.get_paths()[k] for k in ("purelib", "platlib"))
    (site / "dependencies_from_parent.pth").write_text("".join(f"{p}\n" for p in parents))
    done = run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index", "-q",
                str(wheel)], root, env)
    assert done.returncode == 0, done.stderr
    return wheel, venv / "bin", env


def test_the_wheel_carries_every_data_file(installed: tuple[Path, Path, dict[str, str]]) -> None:
    wheel, _, _ = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {f"redcrl_jsbsim/data/{p.relative_to(PROJECT_ROOT).as_posix()}"
               for folder in DATA for p in (PROJECT_ROOT / folder).rglob("*") if p.is_file() and "__pycache__" not in p.parts}
    assert "redcrl_jsbsim/data/aircraft/models/c172x/c172x.xml" in shipped and "redcrl_jsbsim/data/configs/paper.yaml" in shipped
    assert shipped <= names, sorted(shipped - names)
    modules = {p.relative_to(PROJECT_ROOT).as_posix() for p in (PROJECT_ROOT / "redcrl_jsbsim").rglob("*.py")
               if "__pycache__" not in p.parts}
    assert "redcrl_jsbsim/episodes/rollout.py" in modules and modules <= names, sorted(modules - names)
    assert not any(n.startswith(("aircraft/", "scenarios/", "configs/", "tests/")) for n in names)


def test_gym_make_and_scenarios_by_name_from_anywhere(installed: tuple[Path, Path, dict[str, str]],
                                                       tmp_path: Path) -> None:
    _, bin_dir, env = installed
    code = ("import gymnasium as gym, redcrl_jsbsim\n"
            "from redcrl_jsbsim.flight import FlightCore\n"
            "from redcrl_jsbsim.flight.aircraft import model_dir\n"
            "e = gym.make('redcrl_jsbsim/LRGDE-v0', scenario='lrgde_moving_threats')\n"
            "obs, info = e.reset(seed=0)\n"
            "c172x = FlightCore('c172x', physics_hz=120.0, decision_period_s=0.1)\n"
            "c172x.reset()\n"
            "print(redcrl_jsbsim.__file__, e.unwrapped.scenario.source, e.unwrapped.flight.spec.source,\n"
            "      model_dir(c172x.spec), obs.shape)\n")
    out = run([str(bin_dir / "python"), "-c", code], tmp_path, env)
    assert out.returncode == 0, out.stderr
    package, scenario, f16, c172x_model, shape = out.stdout.split(maxsplit=4)
    data = Path(package).parent / "data"
    assert Path(package).is_relative_to(bin_dir.parent) and not Path(package).is_relative_to(PROJECT_ROOT)
    assert Path(scenario) == data / "scenarios" / "lrgde_moving_threats.yaml"
    assert Path(f16) == data / "aircraft" / "f16.yaml"
    assert Path(c172x_model) == data / "aircraft" / "models" / "c172x"  # the project's copy, not JSBSim's
    assert shape.strip() == "(11,)"


@pytest.mark.parametrize("command", ["redcrl-train", "redcrl-evaluate", "redcrl-replay", "redcrl-fly"])
def test_console_commands_print_their_version(installed: tuple[Path, Path, dict[str, str]], tmp_path: Path,
                                              command: str) -> None:
    _, bin_dir, env = installed
    out = run([str(bin_dir / command), "--version"], tmp_path, env)
    assert (out.returncode, out.stdout.strip()) == (0, f"{command} {__version__}")


def test_console_commands_evaluate_record_replay_and_train(installed: tuple[Path, Path, dict[str, str]],
                                                          tmp_path: Path) -> None:
    _, bin_dir, env = installed
    evaluated = run([str(bin_dir / "redcrl-evaluate"), "--scenario", "lrgde_quick", "--episodes", "1",
                     "--no-progress", "--record", "rec"], tmp_path, env)
    assert evaluated.returncode == 0, evaluated.stderr
    assert "SR: 100.0% (1/1)" in evaluated.stdout
    (episode,) = (tmp_path / "rec").glob("*.npz")
    replayed = run([str(bin_dir / "redcrl-replay"), str(episode), "--verify"], tmp_path, env)
    assert replayed.returncode == 0, replayed.stdout + replayed.stderr
    trained = run([str(bin_dir / "redcrl-train"), "--algo", "td3", "--episodes", "1", "--device", "cpu",
                   "--no-progress", "--max-minutes", "0.05", *set_flags(SMALL)], tmp_path, env)
    assert trained.returncode == 0, trained.stderr
    assert "td3 on lrgde_quick" in trained.stdout  # the default scenario, from the installed data
    assert (tmp_path / "runs" / "td3_lrgde_quick_seed0" / "ckpt" / "latest.pt").is_file()


@pytest.mark.parametrize("variable", ["REDCRL_SCENARIOS_DIR", "REDCRL_AIRCRAFT_DIR", "REDCRL_CONFIGS_DIR"])
def test_a_data_folder_that_does_not_exist_is_a_one_line_error(installed: tuple[Path, Path, dict[str, str]],
                                                              tmp_path: Path, variable: str) -> None:
    _, bin_dir, env = installed
    missing = tmp_path / "nowhere"
    out = run([str(bin_dir / "redcrl-train"), "--algo", "td3", "--config", "paper", "--episodes", "1",
               "--no-progress"], tmp_path, {**env, variable: str(missing)})
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.splitlines() == [f"error: {missing}: {variable}: an existing folder of "
                                       + {"REDCRL_SCENARIOS_DIR": "scenario YAML files",
                                          "REDCRL_AIRCRAFT_DIR": "aircraft YAML files",
                                          "REDCRL_CONFIGS_DIR": "config files"}[variable]]
    assert list(tmp_path.iterdir()) == []
