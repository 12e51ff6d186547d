"""DSR against training episode for several runs (the paper's Fig. 11), SR along one evaluation axis, and the
test SR of every run beside the scripted guidance's.

Drawn with matplotlib's object API on an Agg canvas (headless, leaves pyplot's
global state alone) and written atomically.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from redcrl_jsbsim.agent.curriculum import CSR
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.episodes.evaluation import EvaluationSummary, wilson_interval
from redcrl_jsbsim.errors import ConfigError

DSRRuns = Mapping[str, np.ndarray | Sequence[np.ndarray]]


def _seed_matrix(label: str, curves: np.ndarray | Sequence[np.ndarray]) -> np.ndarray:
    """(seeds, episodes) from one curve or several seeds' curves, cut to the shortest."""
    if isinstance(curves, np.ndarray) and curves.ndim == 1:
        curves = [curves]
    rows = [np.asarray(c, dtype=np.float64).ravel() for c in curves]
    if not rows or min(r.size for r in rows) == 0:
        raise ConfigError(None, f"runs[{label!r}]", "at least one non-empty DSR curve")
    length = min(r.size for r in rows)
    return np.stack([r[:length] for r in rows])


def plot_dsr_curves(runs: DSRRuns, path: str | Path, csr: float = CSR, title: str | None = None,
                    ylabel: str = "DSR (success against the final R_det)") -> Path:
    """One line per label (the mean over seeds, with a min-max band when there are several); CSR dashed.

    ``runs`` maps a label (e.g. "REDCRL") to one DSR curve or a list of
    curves, one per seed. Returns the written PNG's path.
    """
    if not runs:
        raise ConfigError(None, "runs", "at least one labelled DSR curve")
    matrices = {label: _seed_matrix(label, curves) for label, curves in runs.items()}
    fig = Figure(figsize=(8.0, 4.8), dpi=120, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    for label, m in matrices.items():
        episodes = np.arange(1, m.shape[1] + 1)
        seeds = f" ({m.shape[0]} seeds)" if m.shape[0] > 1 else ""
        (line,) = ax.plot(episodes, m.mean(axis=0), linewidth=1.6, label=f"{label}{seeds}")
        if m.shape[0] > 1:
            ax.fill_between(episodes, m.min(axis=0), m.max(axis=0), color=line.get_color(), alpha=0.2, linewidth=0)
    ax.axhline(csr, color="black", linestyle="--", linewidth=1.0, label=f"CSR = {csr:.0%}")
    ax.set_xlabel("training episode")
    ax.set_ylabel(ylabel)
    ax.set_ylim(0.0, 1.02)
    ax.set_xlim(left=1)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    if title:
        ax.set_title(title)
    return _write_png(fig, path)


def plot_axis(series: Mapping[str, Mapping[Any, Any]], axis: str, path: str | Path) -> Path:
    """SR against the axis value, one line per label; ``series`` maps label -> {value: EvaluationSummary}.

    Numeric values are placed on a numeric axis, anything else (names) at equal spacing."""
    fig = Figure(figsize=(6.4, 4.0), dpi=120, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    for label, summaries in series.items():
        values = list(summaries)
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
        x = values if numeric else list(range(len(values)))
        episodes = max(s.episodes for s in summaries.values())
        ax.plot(x, [summaries[v].success_rate for v in values], marker="o", linewidth=1.6,
                label=f"{label} ({episodes} episodes per point)")
        if not numeric:
            ax.set_xticks(x, [str(v) for v in values])
    ax.set_xlabel(axis)
    ax.set_ylabel("SR")
    ax.set_ylim(0.0, 1.02)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    return _write_png(fig, path)


def plot_per_run(runs: Sequence[tuple[str, str]], tests: Mapping[str, Sequence[EvaluationSummary]],
                 scripted: Mapping[str, EvaluationSummary], path: str | Path) -> Path:
    """Test SR per run as bars with their 95 % intervals, one group per test scenario, a colour per preset, the
    scripted guidance on the same seeds a dashed line across its group.

    ``runs``: (preset, run label) per run; ``tests`` maps a scenario to the runs' summaries in that order,
    ``scripted`` to the scripted guidance's."""
    fig = Figure(figsize=(max(6.4, 1.5 + 0.4 * len(runs) * len(tests)), 4.4), dpi=120, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    colours = {preset: f"C{i}" for i, preset in enumerate(dict.fromkeys(p for p, _ in runs))}
    width = 0.8 / len(runs)
    ticks: list[float] = []
    for group, (scenario, summaries) in enumerate(tests.items()):
        x = group + (np.arange(len(runs)) - (len(runs) - 1) / 2) * width
        sr = np.array([s.success_rate for s in summaries])
        low, high = np.array([wilson_interval(s.successes, s.episodes) for s in summaries]).T
        ax.bar(x, sr, width * 0.85, yerr=[sr - low, high - sr], capsize=2, ecolor="0.3",
               color=[colours[p] for p, _ in runs])
        for xi, rate, top in zip(x, sr, high):
            ax.text(xi, top + 0.01, f"{rate:.0%}", ha="center", va="bottom", fontsize=7)
        line = scripted[scenario].success_rate
        ax.hlines(line, x[0] - width / 2, x[-1] + width / 2, colors="black", linestyles="--", linewidth=1.2)
        ticks += list(x)
    ax.set_xticks(ticks, [label for _ in tests for _, label in runs], fontsize=7)
    groups = ax.secondary_xaxis("bottom")
    groups.set_xticks(range(len(tests)), [f"\n\n{name}, {s[0].episodes} episodes\nscripted guidance "
                                             f"{scripted[name].success_rate:.0%}" for name, s in tests.items()])
    groups.tick_params(length=0)
    ax.set_ylabel("test SR (95 % interval)")
    ax.set_ylim(0.0, 1.1)
    ax.grid(True, axis="y", alpha=0.3)
    handles = [Patch(color=c, label=p) for p, c in colours.items()]
    fig.legend(handles=[*handles, Line2D([], [], color="black", linestyle="--", label="scripted guidance")],
               loc="outside upper center", fontsize=8, ncols=len(handles) + 1)
    return _write_png(fig, path)


def _write_png(fig: Figure, path: str | Path) -> Path:
    def write(handle: BinaryIO) -> None:
        fig.savefig(handle, format="png")

    try:
        return write_atomically(path, write)
    except OSError as error:
        raise ConfigError(path, None, f"a writable place for the PNG ({error.strerror or error})") from None
