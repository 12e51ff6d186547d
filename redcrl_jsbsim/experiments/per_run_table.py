"""The markdown of the per-run table (:mod:`~redcrl_jsbsim.experiments.per_run`): one row per training run, a row
of the scripted guidance on the same test seeds, and per preset the median and lowest test SR and how many of
its runs reached the CSR."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from redcrl_jsbsim.agent.presets import DISPLAY_NAMES, PRESETS
from redcrl_jsbsim.episodes.evaluation import EvaluationSummary
from redcrl_jsbsim.experiments.comparison import RunRecord
from redcrl_jsbsim.experiments.report import markdown


class ActingPolicy(NamedTuple):
    """The policy a run hands over, and where in the run it was taken."""

    file: Path
    validation: dict[str, Any] | None
    """The record of the validation that made it the best (``sr``, ``sr_low``, ``sr_high``, ``episodes``, ...);
    None: the latest checkpoint of a run without a validated policy."""
    episode: int
    minutes: float
    updates: int


class PerRun(NamedTuple):
    """One row: the run, the policy it hands over and that policy's test summary per test scenario (by name)."""

    run: RunRecord
    policy: ActingPolicy
    tests: dict[str, EvaluationSummary]


def percent(rate: float) -> str:
    """``92 %``: a rate in [0, 1] as a whole percentage."""
    return f"{rate * 100:.0f} %"


def sr_cell(s: EvaluationSummary) -> str:
    """``92 % (threat 8)``: the SR and the failure reasons."""
    reasons = ", ".join(f"{name} {count}" for name, count in s.reasons.items())
    return f"{percent(s.success_rate)} ({reasons})" if reasons else percent(s.success_rate)


def _at(episode: int, minutes: float, updates: int) -> str:
    return f"{episode} ({minutes:.1f} min, {updates:,} updates)"


def _row(r: PerRun, scenarios: Sequence[str]) -> list[str]:
    run, policy, m = r.run, r.policy, r.run.metrics
    lt = (_at(m.lt, m.lt_minutes or 0.0, m.lt_updates or 0) if m.lt is not None
          else f"not reached (peak DSR {m.psr:.2f})")
    taken = _at(policy.episode, policy.minutes, policy.updates)
    v = policy.validation
    return [DISPLAY_NAMES[run.algo], str(run.seed), f"{m.episodes} / {run.minutes:.1f} / {run.updates:,}", lt,
            f"best: {taken}" if v else f"latest checkpoint (no validation): {taken}",
            _validation_cell(v),
            *(sr_cell(r.tests[name]) for name in scenarios)]


def _validation_cell(v: dict[str, Any] | None) -> str:
    """The best policy's validation SR and, when the run re-validated its best snapshots, their result."""
    if not v:
        return "–"
    cell = f"{percent(v['sr'])} [{percent(v['sr_low'])}, {percent(v['sr_high'])}] of {v['episodes']}"
    if "reselection" in v:
        again = v["reselection"]
        cell += f"; re-validated: mean {percent(again['score'])} (" + ", ".join(
            f"{name} {percent(x['sr'])} of {x['episodes']}" for name, x in again["scenarios"].items()) + ")"
    return cell


def ordered(rows: Sequence[PerRun]) -> list[PerRun]:
    """Rows by preset (the paper's order), then seed, then run directory."""
    order = {algo: i for i, algo in enumerate(PRESETS)}
    return sorted(rows, key=lambda r: (order[r.run.algo], r.run.seed, str(r.run.path)))


def per_run_markdown(rows: Sequence[PerRun], scripted: Mapping[str, EvaluationSummary], seeds: range) -> str:
    """The table (rows in :func:`ordered` order, the scripted guidance last), the summary lines and the runs."""
    rows = ordered(rows)
    scenarios = list(scripted)
    span = f"seeds {seeds.start}..{seeds.stop - 1}"
    header = ["preset", "seed", "run: episodes / minutes / updates", "LT: episode (minutes, updates)",
              "policy tested: episode (minutes, updates)", "its validation SR [95 %]",
              *(f"test SR {name} ({span})" for name in scenarios)]
    table = [_row(r, scenarios) for r in rows]
    table.append(["scripted guidance", "–", "–", "–", "–", "–", *(sr_cell(scripted[n]) for n in scenarios)])
    return (f"## Every run: LT, the policy it hands over, its test SR ({len(seeds)} episodes, {span})\n\n"
            + markdown(header, table) + "\n" + "".join(f"{line}\n" for line in summary_lines(rows, scripted))
            + "\nRuns: " + ", ".join(f"`{r.run.path}`" for r in rows) + "\n")


def summary_lines(rows: Sequence[PerRun], scripted: Mapping[str, EvaluationSummary]) -> list[str]:
    """Per preset: the median and lowest test SR on each scenario (the scripted guidance's beside) and how many
    runs reached the CSR."""
    lines = []
    groups: dict[str, list[PerRun]] = {}
    for r in rows:
        groups.setdefault(r.run.algo, []).append(r)
    for algo, members in groups.items():
        figures = []
        for name, s in scripted.items():
            sr = [m.tests[name].success_rate for m in members]
            figures.append(f"{name} median {percent(float(np.median(sr)))}, lowest {percent(min(sr))} "
                           f"(scripted {percent(s.success_rate)})")
        reached = sum(m.run.metrics.lt is not None for m in members)
        runs = f"{len(members)} run" + ("s" if len(members) > 1 else "")
        lines.append(f"- {DISPLAY_NAMES[algo]}, {runs}: test SR " + "; ".join(figures)
                     + f"; {reached}/{len(members)} reached DSR {members[0].run.csr:g}")
    return lines
