"""Compare finished training runs: paper Tables 2, 3 and 5 and the DSR plot (Fig. 11) from run directories.

Runs are grouped by their preset (``config.yaml``'s ``algo``); seeds of one
preset are aggregated (mean +- std). Training figures come from each run's
``episodes.csv`` (reported successes: against the scenario's own R_det); the
test SR and AIT of Table 3 come from evaluating each run's checkpoint on the
run's scenario (optional, it takes a while).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np
import torch

from redcrl_jsbsim.agent.agent import Agent, set_cpu_threads
from redcrl_jsbsim.agent.presets import ABLATION_CASES, DISPLAY_NAMES, PRESETS
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.env.make import env_for
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.episodes.evaluation import iter_episodes, summarize
from redcrl_jsbsim.experiments.metrics import TrainingMetrics, dsr_curve, training_metrics
from redcrl_jsbsim.experiments.plots import plot_dsr_curves
from redcrl_jsbsim.experiments.report import AblationCase, ablation_table, sr_table, training_table
from redcrl_jsbsim.training.run_dir import RunDir

#: First env seed of the test episodes of Table 3 (training seeds come from episode_seed, a different stream).
TEST_SEED = 1_000_000


class RunRecord(NamedTuple):
    """One training run as the comparison reads it."""

    path: Path
    algo: str
    seed: int
    scenario: str
    successes: np.ndarray
    """Reported success per episode (bool)."""
    stage_dsr: np.ndarray
    """DSR of the curriculum stage the episode ran under (what drives ADT), per episode."""
    stages: np.ndarray
    """0-based curriculum stage per episode."""
    metrics: TrainingMetrics
    window: int
    csr: float
    minutes: float
    """Training wall time at the end of the last episode."""
    updates: int
    """Learner updates by the end of the last episode."""


def read_run(path: str | Path) -> RunRecord:
    """A run directory's config and CSV; ConfigError naming the file if either is missing or malformed."""
    run = RunDir(path)
    if not run.config_file.is_file():
        raise ConfigError(run.path, None, f"a run directory made by train.py (with {run.config_file.name})")
    config = run.read_config()
    if not isinstance(config, dict) or config.get("algo") not in PRESETS:
        raise ConfigError(run.config_file, "algo", f"one of {', '.join(PRESETS)}")
    rows = run.read_csv()
    if not rows:
        raise ConfigError(run.csv_file, None, "at least one finished episode")
    try:
        successes = np.array([int(r["success_reported"]) == 1 for r in rows], dtype=bool)
        stage_dsr = np.array([float(r["dsr_stage"]) for r in rows])
        stages = np.array([int(r["stage"]) for r in rows])
        wall_s = [float(r["wall_s"]) for r in rows]
        updates = [int(r["updates"]) for r in rows]
    except (KeyError, TypeError, ValueError):
        raise ConfigError(run.csv_file, "success_reported, dsr_stage, stage, wall_s, updates",
                          "a number in every row") from None
    window, csr = int(config.get("dsr_window", 50)), float(config.get("csr", 0.8))
    metrics = training_metrics(successes, window, csr, wall_s, updates)
    return RunRecord(run.path, config["algo"], int(config.get("seed", 0)), str(config.get("scenario", "")),
                     successes, stage_dsr, stages, metrics, window, csr, wall_s[-1] / 60.0, updates[-1])


def group_by_algo(runs: Sequence[RunRecord]) -> dict[str, list[RunRecord]]:
    """Runs per preset, presets in the paper's order."""
    groups: dict[str, list[RunRecord]] = {}
    for algo in PRESETS:
        members = [r for r in runs if r.algo == algo]
        if members:
            groups[algo] = members
    return groups


class HeldOutFigures(NamedTuple):
    """Table 3 figures of one run's checkpoint."""

    success_rate: float
    ait_ms: float


def evaluate_run(run: RunRecord, episodes: int, device: torch.device, progress: bool = True) -> HeldOutFigures:
    """SR and AIT of a run's checkpoint over ``episodes`` seeded test episodes on its scenario's own R_det."""
    env = env_for(run.scenario)
    try:
        agent = Agent.from_checkpoint(run.path, device, obs_dim=env.observation_space.shape[0],
                                      act_dim=env.action_space.shape[0])
        set_cpu_threads(agent.config, device)
        results = list(iter_episodes(env, agent, episodes, TEST_SEED, progress=progress,
                                     desc=f"test {run.path.name}"))
    finally:
        env.close()
    s = summarize(results)
    return HeldOutFigures(s.success_rate, s.ait_ms)


def comparison_markdown(groups: dict[str, list[RunRecord]], tests: dict[str, list[HeldOutFigures]] | None,
                        test_episodes: int = 0) -> str:
    """Tables 2, 3 (when tested) and 5 (for the ablation presets present), with the runs behind them."""
    label = {algo: DISPLAY_NAMES[algo] for algo in groups}
    ait = {label[a]: [t.ait_ms for t in tests[a]] for a in groups} if tests else None
    parts = ["## Training (paper Table 2)\n",
             training_table({label[a]: [r.metrics for r in runs] for a, runs in groups.items()}, ait)]
    if tests:
        parts += ["\n## Test success rate (paper Table 3)\n",
                  sr_table({label[a]: [t.success_rate for t in tests[a]] for a in groups}, test_episodes)]
    cases = [AblationCase(label[a], blpn, amfer, [r.metrics for r in groups[a]])
             for a, blpn, amfer in ABLATION_CASES if a in groups]
    if len(cases) >= 2:
        parts += ["\n## Ablation (paper Table 5)\n", ablation_table(cases)]
    parts += ["\n## Curriculum progress (stage DSR, which drives ADT)\n", curriculum_table(groups)]
    parts.append("\nRuns: " + ", ".join(f"`{r.path}`" for runs in groups.values() for r in runs) + "\n")
    return "".join(parts)


def curriculum_table(groups: dict[str, list[RunRecord]]) -> str:
    """Per preset and seed: the last stage reached and the peak DSR within a stage.

    The reported figures count only successes against the final R_det, so a
    curriculum run that never reaches its last stage reads 0 there; this table
    shows how far it got.
    """
    lines = ["| preset | seed | episodes | highest stage reached | peak stage DSR | stage DSR at the end |", "|---|---|---|---|---|---|"]
    for algo, runs in groups.items():
        for r in runs:
            lines.append(f"| {DISPLAY_NAMES[algo]} | {r.seed} | {r.successes.size} | {int(r.stages.max()) + 1} "
                         f"| {r.stage_dsr.max():.0%} | {r.stage_dsr[-1]:.0%} |")
    return "\n".join(lines) + "\n"


def write_comparison(run_paths: Sequence[str | Path], out_dir: Path, test_episodes: int = 0,
                     device: torch.device | None = None, progress: bool = True) -> tuple[str, Path, Path]:
    """Read (and optionally test) the runs; write ``comparison.md``, ``dsr.png`` and ``dsr_stage.png`` into ``out_dir``."""
    runs = [read_run(p) for p in run_paths]
    groups = group_by_algo(runs)
    tests = None
    if test_episodes > 0:
        device = device or torch.device("cpu")
        tests = {a: [evaluate_run(r, test_episodes, device, progress) for r in rs] for a, rs in groups.items()}
    text = comparison_markdown(groups, tests, test_episodes)
    curves = {DISPLAY_NAMES[a]: [dsr_curve(r.successes, r.window) for r in rs] for a, rs in groups.items()}
    png = plot_dsr_curves(curves, out_dir / "dsr.png", csr=runs[0].csr)
    stage_curves = {DISPLAY_NAMES[a]: [r.stage_dsr for r in rs] for a, rs in groups.items()}
    plot_dsr_curves(stage_curves, out_dir / "dsr_stage.png", csr=runs[0].csr,
                    ylabel="stage DSR (success against the episode's R_det)")
    try:
        md = write_atomically(out_dir / "comparison.md", lambda f: f.write(text.encode()))
    except OSError as exc:
        raise ConfigError(out_dir, "--out", f"a writable directory ({exc.strerror or exc})") from None
    return text, md, png
