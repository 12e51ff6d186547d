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

POOLS = (1, 3, 6, 10)
SCENARIOS = ("lrgde_quick", "lrgde_default")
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
    return max(order[:k], key=lambda e: (score[e], -order.index(e)))


def test(run: Path, episode: int, scenario: str) -> dict:
    """The snapshot's test summary (evaluated once, then read back)."""
    out = run / "pool_tests" / f"episode_{episode:06d}_{scenario}"
    if not (out / "summary.json").is_file():
        subprocess.run([sys.executable, "evaluate.py", "--checkpoint", str(run / "ckpt" / "candidates"
                        / f"episode_{episode:06d}.pt"), "--scenario", scenario, "--episodes", "100", "--seed",
                        "1000", "--workers", "2", "--no-progress", "--out", str(out)], check=True,
                       stdout=subprocess.DEVNULL)
    return json.loads((out / "summary.json").read_text())


def reasons(summary: dict) -> str:
    return ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in sorted(summary["reasons"].items())) or "none"


def main(runs: list[str]) -> None:
    lines = ["| run | pool (`reselect_top`) | chosen snapshot (episode) | its re-validation score | "
             "test `lrgde_quick` | test `lrgde_default` |", "|---|---|---|---|---|---|"]
    fig, axes = plt.subplots(1, len(SCENARIOS), figsize=(9, 3.6), sharey=True)
    for run in map(Path, runs):
        order, score = candidates(run)
        rates = {s: [] for s in SCENARIOS}
        for k in POOLS:
            episode = chosen(order, score, k)
            sums = [test(run, episode, s) for s in SCENARIOS]
            for s, summary in zip(SCENARIOS, sums):
                rates[s].append(100 * summary["success_rate"])
            cells = [f"{100 * t['success_rate']:.0f} % ({reasons(t)})" for t in sums]
            lines.append(f"| {run.name} | {k} | {episode} | {100 * score[episode]:.1f} % | " + " | ".join(cells) + " |")
        for ax, s in zip(axes, SCENARIOS):
            ax.plot(POOLS, rates[s], marker="o", label=run.name)
    for ax, s, target in zip(axes, SCENARIOS, (91, 95)):
        ax.axhline(target, color="grey", ls="--", lw=1)
        ax.set(title=f"test {s} (100 episodes)", xlabel="candidates re-validated (reselect_top)", xticks=POOLS)
    axes[0].set_ylabel("success rate (%)")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(HERE / "pool.png", dpi=110)
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])
