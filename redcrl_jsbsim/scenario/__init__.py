"""Scenario files: the pydantic schema, the YAML loader and the cross-field checks."""

from redcrl_jsbsim.scenario.checks import check_aircraft_fit, min_launch_to_target_m
from redcrl_jsbsim.scenario.loader import load_scenario, resolve_scenario_path, validate_scenario
from redcrl_jsbsim.scenario.schema import Scenario

__all__ = [
    "Scenario",
    "check_aircraft_fit",
    "load_scenario",
    "validate_scenario",
    "min_launch_to_target_m",
    "resolve_scenario_path",
]
