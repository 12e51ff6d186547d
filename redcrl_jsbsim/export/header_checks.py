"""Type checks of a recording's JSON header: a tampered or foreign file fails on load, naming the field,
not later inside an exporter."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from redcrl_jsbsim.env.operator import edit_from_json
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.events import EpisodeEvent


def parse_events(path: Path, raw: Any) -> list[EpisodeEvent]:
    if not isinstance(raw, list):
        raise ConfigError(path, "header.events", f"a list of events, got {type(raw).__name__}")
    events = []
    for i, item in enumerate(raw):
        try:
            if not isinstance(item, dict):
                raise TypeError
            events.append(EpisodeEvent.from_json(item))
        except (KeyError, TypeError, ValueError):
            raise ConfigError(path, f"header.events[{i}]", f"an event with step, t_s, kind and text, got "
                                                          f"{str(item)[:80]}") from None
    return events


#: Header fields and the types they must have (a tampered or foreign file fails here, not in an exporter).
_HEADER_TYPES: dict[str, tuple[type, ...]] = {
    "seed": (int, type(None)), "episode_index": (int,), "env_id": (str,), "options": (dict,), "scenario": (dict,),
    "aircraft": (str,), "ref_lat_deg": (int, float), "ref_lon_deg": (int, float), "decision_period_s": (int, float),
    "r_det_m": (int, float), "stage": (int, type(None)), "reason": (str, type(None)), "threat_index": (int,),
    "software": (dict,), "n_steps": (int,),
}
_SCENARIO_TYPES: dict[str, type] = {"path": str, "sha256": str, "text": str, "resolved": dict}


def check_header_types(path: Path, header: dict[str, Any]) -> None:
    for key, kinds in _HEADER_TYPES.items():
        value = header[key]
        if isinstance(value, bool) or not isinstance(value, kinds) or (
                isinstance(value, float) and not math.isfinite(value)):
            names = " or ".join("null" if k is type(None) else k.__name__ for k in kinds)
            raise ConfigError(path, f"header.{key}", f"{names}, got {str(value)[:80]}")
    scenario = header["scenario"]
    if set(scenario) != set(_SCENARIO_TYPES) or any(not isinstance(scenario[k], t) for k, t in _SCENARIO_TYPES.items()):
        raise ConfigError(path, "header.scenario", f"the keys {sorted(_SCENARIO_TYPES)} (path, hash, text, resolved)")


def check_edits(path: Path, raw: Any) -> None:
    """Every stored operator edit parses and has a decision index >= 0."""
    if not isinstance(raw, list):
        raise ConfigError(path, "header.edits", f"a list of edits, got {type(raw).__name__}")
    for i, item in enumerate(raw):
        try:
            step = item["step"]
            if type(step) is not int or step < 0:
                raise ValueError
            edit_from_json(item)
        except (KeyError, TypeError, ValueError):
            raise ConfigError(path, f"header.edits[{i}]", "an edit with step and kind (move_target: e_m, n_m; "
                                                         f"set_threats: threats), got {str(item)[:80]}") from None
