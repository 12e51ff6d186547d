"""Markdown tables shaped like the paper's Tables 2 (training), 3 (test SR) and 5 (ablation).

Table 2 also carries VSR and the seeds and episodes behind each column; Table 5
numbers its cases like the paper and names them.

Every cell is the mean +- population std over seeds. A figure that only exists
for converged runs (LT, CPP, CPS) is averaged over those runs and says how many
of all runs converged, e.g. ``212 ± 30 (1/2 reached CSR)``; never a silent zero.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import NamedTuple

from redcrl_jsbsim.experiments.metrics import Aggregate, TrainingMetrics, aggregate


def _rate(a: Aggregate) -> str:
    return f"{a.mean:.0%} ± {a.std:.0%}"


def _number(digits: int, unit: str = "") -> Callable[[Aggregate], str]:
    def fmt(a: Aggregate) -> str:
        return f"{a.mean:.{digits}f} ± {a.std:.{digits}f}{unit}"

    return fmt


def _cell(a: Aggregate, fmt: Callable[[Aggregate], str], converged_only: bool = False, reached: int = 0) -> str:
    """A formatted aggregate; runs without the figure are "not reached" (converged-only, and none of the
    ``reached`` runs that reached CSR has it) or "–" (the figure was not recorded)."""
    if a.n == 0:
        return "not reached" if converged_only and reached == 0 else "–"
    text = fmt(a)
    return f"{text} ({a.n}/{a.of} reached CSR)" if converged_only and a.n < a.of else text


#: (row title, metric field, formatter, only defined for converged runs)
_TRAINING_ROWS: tuple[tuple[str, str, Callable[[Aggregate], str], bool], ...] = (
    ("LT (episodes)", "lt", _number(0), True),
    ("minutes to LT", "lt_minutes", _number(1), True),
    ("updates to LT", "lt_updates", _number(0), True),
    ("CPP", "cpp", _rate, True),
    ("CPS", "cps", _number(4), True),
    ("PSR", "psr", _rate, False),
    ("VSR", "vsr", _rate, True),
)


def _metric(runs: Sequence[TrainingMetrics], field: str) -> Aggregate:
    return aggregate([getattr(r, field) for r in runs])


def markdown(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A markdown table of ``header`` and ``rows`` (cells as given)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def _require(runs: Mapping[str, Sequence[object]], what: str) -> None:
    if not runs or any(len(v) == 0 for v in runs.values()):
        raise ValueError(f"{what} needs at least one run per label")


def training_table(
    runs: Mapping[str, Sequence[TrainingMetrics]], ait_ms: Mapping[str, Sequence[float]] | None = None
) -> str:
    """Table 2: one column per algorithm; rows LT, CPP, CPS, PSR, VSR, AIT, seeds and episodes."""
    _require(runs, "training_table")
    labels = list(runs)
    reached = {label: _metric(runs[label], "lt").n for label in labels}
    rows = [
        [title] + [_cell(_metric(runs[label], field), fmt, converged, reached[label]) for label in labels]
        for title, field, fmt, converged in _TRAINING_ROWS
    ]
    if ait_ms is not None:
        ait = _number(2, " ms")
        rows.append(["AIT"] + [_cell(aggregate(list(ait_ms.get(label, []))), ait) for label in labels])
    rows.append(["seeds"] + [str(len(runs[label])) for label in labels])
    rows.append(["episodes"] + [_cell(_metric(runs[label], "episodes"), _number(0)) for label in labels])
    return markdown(["", *labels], rows)


def sr_table(success_rates: Mapping[str, Sequence[float]], episodes: int | None = None) -> str:
    """Table 3: test SR per algorithm (``success_rates[label]`` = one SR per seed, in [0, 1])."""
    _require(success_rates, "sr_table")
    labels = list(success_rates)
    title = f"SR ({episodes} test episodes)" if episodes else "SR"
    return markdown(["", *labels], [[title] + [_cell(aggregate(list(success_rates[k])), _rate) for k in labels]])


class AblationCase(NamedTuple):
    """One row of Table 5: which modules the configuration has, and its training runs."""

    label: str
    blpn: bool
    amfer: bool
    runs: Sequence[TrainingMetrics]


def ablation_table(cases: Sequence[AblationCase]) -> str:
    """Table 5: NO., configuration, BLPN / AMFER yes or no, LT, CPP, CPS, PSR."""
    _require({c.label: c.runs for c in cases}, "ablation_table")
    columns = [row for row in _TRAINING_ROWS if row[1] in ("lt", "cpp", "cps", "psr")]
    rows = []
    for number, case in enumerate(cases, start=1):
        cells = [_cell(_metric(case.runs, field), fmt, converged) for _, field, fmt, converged in columns]
        rows.append([str(number), case.label, "✓" if case.blpn else "×", "✓" if case.amfer else "×", *cells])
    return markdown(["NO.", "configuration", "BLPN", "AMFER", *(title for title, *_ in columns)], rows)
