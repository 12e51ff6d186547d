"""Test a policy along one axis: the number of threats (paper Table 4) or any one scenario key.

Every point of the axis flies the same seeded episodes; only the axis value
changes. ``--threat-sweep 5..10`` steps the ``n_threats`` reset option;
``--sweep atmosphere.wind.speed_mps=0,10,20`` loads the scenario once per value
with that key overridden (validated like the file itself, so a bad value is the
usual ConfigError naming the file and the field) and resets with it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.episodes.evaluation import EvaluationSummary, summarize
from redcrl_jsbsim.episodes.rollout import EpisodeResult
from redcrl_jsbsim.scenario import load_scenario
from redcrl_jsbsim.scenario.schema import MAX_THREATS


def parse_range(text: str) -> list[int]:
    """``5..10`` -> [5, 6, ..., 10]; a single number is one count."""
    low, sep, high = text.partition("..")
    try:
        low_n, high_n = (int(low), int(high)) if sep else (int(low), int(low))
        counts = list(range(low_n, min(high_n, MAX_THREATS + 1) + 1))
    except ValueError:
        raise ConfigError(None, "--threat-sweep", f"a range such as 5..10, got {text!r}") from None
    if not counts or counts[0] < 0 or counts[-1] > MAX_THREATS:
        raise ConfigError(None, "--threat-sweep", f"a non-empty range of counts 0..{MAX_THREATS} (low..high), "
                                                  f"got {text!r}")
    return counts


def parse_axis(text: str) -> tuple[str, list[Any]]:
    """``KEY=v1,v2,...`` -> (dotted scenario key, the values read as YAML scalars: numbers or names)."""
    key, sep, values = text.partition("=")
    items = [v.strip() for v in values.split(",")] if sep else []
    if not key.strip() or not items or any(not v for v in items) or any(not part for part in key.split(".")):
        raise ConfigError(None, "--sweep", f"KEY=v1,v2,... such as atmosphere.wind.speed_mps=0,5,10, got {text!r}")
    return key.strip(), [yaml.safe_load(v) for v in items]


Play = Callable[[dict[str, Any], str], Iterable[EpisodeResult]]
"""(reset options, progress label) -> the evaluation's episodes (serial or on worker processes)."""


def play_points(play: Play, points: Mapping[Any, tuple[dict[str, Any], str]], options: dict[str, Any] | None = None
          ) -> dict[Any, EvaluationSummary]:
    """The same seeded episodes at every point; ``points`` maps a value to (its reset options, its label)."""
    return {value: summarize(list(play({**(options or {}), **point}, label)))
            for value, (point, label) in points.items()}


def threat_axis(play: Play, counts: Sequence[int], options: dict[str, Any] | None = None
                 ) -> dict[int, EvaluationSummary]:
    """One point per number of threats (only ``n_threats`` changes between rows)."""
    return play_points(play, {n: ({"n_threats": n}, f"{n} threats") for n in counts}, options)


def scenario_axis(play: Play, scenario: str | Path, key: str, values: Sequence[Any],
                   options: dict[str, Any] | None = None) -> dict[Any, EvaluationSummary]:
    """One point per value of the scenario ``key``; every variant is loaded (and checked) before any flight."""
    variants = {value: ({"scenario": load_scenario(scenario, overrides={key: value})}, f"{key}={value}")
                for value in values}
    return play_points(play, variants, options)


def axis_table(summaries: Mapping[Any, EvaluationSummary], axis: str = "threats") -> str:
    """Markdown shaped like paper Table 4: one column per point, rows SR, the failure reasons and episodes."""
    labels = list(summaries)
    header = f"| {axis} | " + " | ".join(str(v) for v in labels) + " |"
    rule = "|---|" + "---|" * len(labels)
    sr = "| SR | " + " | ".join(f"{summaries[v].success_rate:.0%}" for v in labels) + " |"
    reasons = "| failures | " + " | ".join(
        ", ".join(f"{k} {n}" for k, n in summaries[v].reasons.items()) or "none" for v in labels) + " |"
    eps = "| episodes | " + " | ".join(str(summaries[v].episodes) for v in labels) + " |"
    return "\n".join((header, rule, sr, reasons, eps)) + "\n"


def axis_json(summaries: Mapping[Any, EvaluationSummary], axis: str) -> str:
    """The axis as JSON (its name, then one row per point: value, SR, successes, episodes, failure reasons)."""
    rows = [{"value": v, "success_rate": s.success_rate, "successes": s.successes, "episodes": s.episodes,
             "reasons": s.reasons, "mean_time_to_success_s": None if math.isnan(s.mean_time_to_success_s)
             else s.mean_time_to_success_s} for v, s in summaries.items()]
    return json.dumps({"axis": axis, "points": rows}, indent=1) + "\n"
