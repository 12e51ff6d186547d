"""Test a policy against a growing number of threats (paper Table 4)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.runner.evaluation import EvaluationSummary, summarize
from redcrl_jsbsim.runner.rollout import EpisodeResult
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


Play = Callable[[dict[str, Any], str], Iterable[EpisodeResult]]
"""(reset options, progress label) -> the evaluation's episodes (serial or on worker processes)."""


def threat_sweep(play: Play, counts: Sequence[int], options: dict[str, Any] | None = None
                 ) -> dict[int, EvaluationSummary]:
    """The same seeded episodes for every threat count (only ``n_threats`` changes between rows)."""
    return {n: summarize(list(play({**(options or {}), "n_threats": n}, f"{n} threats"))) for n in counts}


def sweep_table(summaries: dict[int, EvaluationSummary]) -> str:
    """Markdown shaped like paper Table 4: one column per threat count, rows SR and episodes."""
    counts = list(summaries)
    header = "| threats | " + " | ".join(str(n) for n in counts) + " |"
    rule = "|---|" + "---|" * len(counts)
    sr = "| SR | " + " | ".join(f"{summaries[n].success_rate:.0%}" for n in counts) + " |"
    eps = "| episodes | " + " | ".join(str(summaries[n].episodes) for n in counts) + " |"
    return "\n".join((header, rule, sr, eps)) + "\n"
