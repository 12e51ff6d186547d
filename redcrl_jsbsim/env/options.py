"""Checks of what a caller hands the env: reset options and actions (bad ones change nothing)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.scenario import Scenario
from redcrl_jsbsim.scenario.schema import MAX_DISTANCE_M, MAX_THREATS

RESET_OPTIONS = ("scenario", "n_threats", "r_det_m", "aircraft")
_OPTIONS_SOURCE = "reset options"


class ResetOptions(NamedTuple):
    n_threats: int | None
    r_det_m: float | None
    scenario: str | Path | Scenario | None
    aircraft: str | None


def check_reset_options(options: dict[str, Any] | None) -> ResetOptions:
    """Every option checked; ConfigError("reset options", field, expected) for the first bad one."""
    if options is not None and not isinstance(options, dict):
        raise ConfigError(_OPTIONS_SOURCE, None, f"a dict of options (or None), got {type(options).__name__}")
    options = dict(options or {})
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        raise ConfigError(_OPTIONS_SOURCE, unknown[0], f"one of {', '.join(RESET_OPTIONS)}; unknown option")
    n_threats = options.get("n_threats")
    if n_threats is not None and (isinstance(n_threats, bool) or not isinstance(n_threats, (int, np.integer))
                                  or not 0 <= n_threats <= MAX_THREATS):
        raise ConfigError(_OPTIONS_SOURCE, "n_threats", f"an integer 0..{MAX_THREATS}, got {n_threats!r}")
    r_det = options.get("r_det_m")
    if r_det is not None and (isinstance(r_det, bool) or not isinstance(r_det, (int, float, np.floating, np.integer))
                              or not 0.0 < float(r_det) <= MAX_DISTANCE_M):
        raise ConfigError(_OPTIONS_SOURCE, "r_det_m", f"a distance in (0, {MAX_DISTANCE_M:g}] m, got {r_det!r}")
    scenario = options.get("scenario")
    if scenario is not None and not isinstance(scenario, (str, Path, Scenario)):
        raise ConfigError(_OPTIONS_SOURCE, "scenario", f"a scenario file, name or Scenario, got {scenario!r}")
    if options.get("aircraft") is not None and not isinstance(options["aircraft"], str):
        raise ConfigError(_OPTIONS_SOURCE, "aircraft", f"an aircraft name, got {options['aircraft']!r}")
    return ResetOptions(None if n_threats is None else int(n_threats), None if r_det is None else float(r_det),
                        scenario, options.get("aircraft"))


def action_value(action: Any) -> float:
    """The one n_z value of an action: a real (int or float) array-like of shape (1,), finite; ValueError else."""
    array = action if isinstance(action, np.ndarray) else np.asarray(action)
    if array.shape != (1,) or array.dtype.kind not in "fiu":
        kind = "strings" if array.dtype.kind in "USO" else array.dtype.name
        raise ValueError(f"action must be a real array of shape (1,) (the action space), got {kind} of shape "
                         f"{array.shape}: {action!r}"[:200])
    value = float(array[0])
    if not math.isfinite(value):
        raise ValueError(f"action must be finite, got {value}")
    return value
