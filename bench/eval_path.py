"""The evaluation path against a baseline checkout: the same results bit for bit, and no slower.

    git worktree add /tmp/baseline <commit before the change>
    python bench/eval_path.py --baseline /tmp/baseline [--scenario lrgde_quick] [--episodes 5] [--repeats 6]

Plays the same seeded evaluation (scripted policy, no observers: what
``evaluate.py`` does without --record / --mavlink / --tacview-live) in a child
process on this checkout and on the baseline, alternating which goes first in
each repeat, and compares every episode's (reason, steps, return, final
distance) exactly and the steps per CPU second of the child (what other
processes on a shared machine cannot inflate). Prints ``identical: yes/no``
and ``this / baseline: X.XXX`` (the median over repeats of the per-repeat
ratio) and the ratio of the fastest repeats; target >= 0.98 (a shared
machine's noise is larger than that: use many repeats).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
CHILD = """
import json, sys, time
from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.episodes import run_episodes
env = LRGDEEnv(sys.argv[1])
policy = ScriptedGuidance.for_env(env)
start = time.process_time()
results = run_episodes(env, policy, int(sys.argv[2]), seed=0, progress=False)
elapsed = time.process_time() - start
print(json.dumps({"rate": sum(r.steps for r in results) / elapsed,
                  "results": [[r.reason, r.steps, r.episode_return.hex(), r.final_distance_m.hex()] for r in results]}))
"""


def play(root: Path, scenario: str, episodes: int) -> dict:
    env = {**os.environ, "PYTHONPATH": str(root), "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", CHILD, scenario, str(episodes)], cwd=root, env=env, check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline", required=True, type=Path, help="a checkout of the code before the change")
    parser.add_argument("--scenario", default="lrgde_quick")
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=6)
    args = parser.parse_args()
    ratios, identical, fastest = [], True, {HERE: 0.0, args.baseline: 0.0}
    for repeat in range(args.repeats):
        order = [HERE, args.baseline] if repeat % 2 == 0 else [args.baseline, HERE]
        runs = {root: play(root, args.scenario, args.episodes) for root in order}
        mine, base = runs[HERE], runs[args.baseline]
        identical &= mine["results"] == base["results"]
        ratios.append(mine["rate"] / base["rate"])
        for root, run in runs.items():
            fastest[root] = max(fastest[root], run["rate"])
        print(f"repeat {repeat}: this {mine['rate']:.0f}, baseline {base['rate']:.0f} steps per CPU second")
    ratio = statistics.median(ratios)
    print(f"identical: {'yes' if identical else 'NO'}")
    print(f"fastest repeat: this {fastest[HERE]:.0f}, baseline {fastest[args.baseline]:.0f} steps per CPU second, "
          f"ratio {fastest[HERE] / fastest[args.baseline]:.3f}")
    print(f"this / baseline: {ratio:.3f} (median of {args.repeats}; target >= 0.98): "
          f"{'OK' if ratio >= 0.98 and identical else 'MISSED'}")


if __name__ == "__main__":
    main()
