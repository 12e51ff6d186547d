"""Where the project's data folders live: aircraft/, scenarios/, configs/ and policies/.

Lookup order for each folder: an explicit path (a function argument or a file
path on the command line) wins, then the environment variable
(``REDCRL_AIRCRAFT_DIR``, ``REDCRL_SCENARIOS_DIR``, ``REDCRL_CONFIGS_DIR``, ``REDCRL_POLICIES_DIR``),
then the data installed with the package (``redcrl_jsbsim/data/<folder>``,
put there by setup.py when a wheel is built), then the checkout's top-level
folder (editable install or running from the repository). The folders are
looked up once, at import; :func:`check_data_dir` turns a missing one into the
project's one-line ConfigError.
"""

from __future__ import annotations

import os
from pathlib import Path

from redcrl_jsbsim.errors import ConfigError

PACKAGE_DIR = Path(__file__).resolve().parent
PROJECT_ROOT = PACKAGE_DIR.parent
"""The checkout's root when running from the repository (site-packages once installed)."""
INSTALLED_DATA = PACKAGE_DIR / "data"
IN_CHECKOUT = (PROJECT_ROOT / "pyproject.toml").is_file()

_ENV_VARS = {"aircraft": "REDCRL_AIRCRAFT_DIR", "scenarios": "REDCRL_SCENARIOS_DIR", "configs": "REDCRL_CONFIGS_DIR",
             "policies": "REDCRL_POLICIES_DIR"}


def data_dir(name: str) -> Path:
    """The folder ``name`` (a key of the environment variables above): variable, installed data, checkout."""
    override = os.environ.get(_ENV_VARS[name])
    if override:
        return Path(override)
    installed = INSTALLED_DATA / name
    return installed if installed.is_dir() else PROJECT_ROOT / name


AIRCRAFT_DIR = data_dir("aircraft")
SCENARIOS_DIR = data_dir("scenarios")
CONFIGS_DIR = data_dir("configs")
POLICIES_DIR = data_dir("policies")
"""The shipped trained policies (policies/*.pt, model cards in policies/README.md)."""
RUNS_DIR = PROJECT_ROOT / "runs" if IN_CHECKOUT else Path("runs")
"""Default parent of run directories: the checkout's runs/, or runs/ in the current directory once installed."""


def check_data_dir(folder: Path, what: str) -> Path:
    """``folder`` if it is a directory, else ConfigError naming it (and the variable that chose it)."""
    folder = Path(folder)
    if folder.is_dir():
        return folder
    variable = next((v for v in _ENV_VARS.values() if os.environ.get(v) and Path(os.environ[v]) == folder), None)
    raise ConfigError(folder, variable, f"an existing folder of {what}")


def named_file(name_or_path: str | Path, folder: Path, what: str, suffixes: tuple[str, ...] = (".yaml", ".yml")) -> Path:
    """A path as given, or a bare name such as ``lrgde_quick`` looked up as ``<folder>/<name>.yaml``."""
    path = Path(name_or_path)
    if path.exists() or path.suffix in suffixes or len(path.parts) > 1:
        return path
    return check_data_dir(folder, what) / f"{path.name}{suffixes[0]}"
