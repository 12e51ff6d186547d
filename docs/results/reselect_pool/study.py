"""How large a pool should the re-validation choose from? A paired study on runs trained with ``reselect_top=10``.

Training does not depend on the re-validation, and the candidates are kept best first by a stable sort, so the
first k rows of such a run's ``reselection.csv`` are exactly the candidates that a run with ``reselect_top=k``
would have re-validated, on the same seeds. For each run and each k in 1, 3, 6, 10 this takes the candidate the
re-validation would choose among the first k (k = 1: the best first-stage validation, no re-validation), tests
its snapshot with ``evaluate.py`` on 100 episodes (seeds 1000..1099) of ``lrgde_quick`` and ``lrgde_default``
(kept in RUN_DIR/pool_tests/ and reused), prints the table and writes ``pool.png`` beside this file.

    python docs/results/reselect_pool/study.py runs/sel_s3 runs/sel_s7
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from redcrl_jsbsim.episodes.evaluation import EvaluationSummary  # noqa: E402
from redcrl_jsbsim.experiments.per_run import TEST_SCENARIOS, TEST_SEED  # noqa: E402
from redcrl_jsbsim.experiments.per_run_table import sr_cell  # noqa: E402
from redcrl_jsbsim.training.validation import CANDIDATES_DIR  # noqa: E402

POOLS = (1, 3, 6, 10)
HERE = Path(__file__).parent


def candidates(run: Path) -> tuple[list[int], dict[int, float]]:
    """The candidates' episodes, best first, and their re-validation scores."""
    order, score = [], {}
    with open(run / "reselection.csv", newline="") as f:
        for row in csv.DictReader(f):
            episode = int(row["candidate_episode"])
            if episode not in score:
                order.append(episode)
                score[episode] = float(row["score"])
    return order, score


def chosen(order: list[int], score: dict[int, float], k: int) -> int:
    """What the re-validation chooses among the first k: the highest score, the first of equals."""
    return max(order[:k], key=score.__getitem__)  # max keeps the first of equals


def test(run: Path, episode: int, scenario: str) -> EvaluationSummary:
    """The snapshot's test summary (evaluated once, then read back)."""
    out = run / "pool_tests" / f"episode_{episode:06d}_{scenario}"
    if not (out / "summary.json").is_file():
        subprocess.run([sys.executable, "evaluate.py", "--checkpoint", str(run / "ckpt" / CANDIDATES_DIR
                        / f"episode_{episode:06d}.pt"), "--scenario", scenario, "--episodes", "100", "--seed",
                        str(TEST_SEED), "--workers", "2", "--no-progress", "--out", str(out)], check=True,
                       stdout=subprocess.DEVNULL)
    kept = json.loads((out / "summary.json").read_text())
    return EvaluationSummary(**{k: kept[k] for k in EvaluationSummary._fields})


def main(runs: list[str]) -> None:
    lines = ["| run | pool (`reselect_top`) | chosen snapshot (episode) | its re-validation score | "
             "test `lrgde_quick` | test `lrgde_default` |", "|---|---|---|---|---|---|"]
    fig, axes = plt.subplots(1, len(TEST_SCENARIOS), figsize=(9, 3.6), sharey=True)
    for run in map(Path, runs):
        order, score = candidates(run)
        rates = {s: [] for s in TEST_SCENARIOS}
        for k in POOLS:
            episode = chosen(order, score, k)
            sums = [test(run, episode, s) for s in TEST_SCENARIOS]
            for s, summary in zip(TEST_SCENARIOS, sums):
                rates[s].append(100 * summary.success_rate)
            cells = [sr_cell(t) for t in sums]
            lines.append(f"| {run.name} | {k} | {episode} | {100 * score[episode]:.1f} % | " + " | ".join(cells) + " |")
        for ax, s in zip(axes, TEST_SCENARIOS):
            ax.plot(POOLS, rates[s], marker="o", label=run.name)
    for ax, s, target in zip(axes, TEST_SCENARIOS, (91, 95)):
        ax.axhline(target, color="grey", ls="--", lw=1)
        ax.set(title=f"test {s} (100 episodes)", xlabel="candidates re-validated (reselect_top)", xticks=POOLS)
    axes[0].set_ylabel("success rate (%)")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(HERE / "pool.png", dpi=110)
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])
