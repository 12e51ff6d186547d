"""Cost of recording (and of a live MAVLink link) on the wall time of an evaluation.

    python bench/recording.py [--scenario lrgde_quick] [--episodes 10] [--repeats 3]

Runs the same seeded evaluation (scripted policy) without observers, with the
episode recorder (writing .npz files to a temporary directory) and with a
MAVLink link to a loopback port nobody listens on, interleaved in every
repeat so that machine load hits all variants alike; reports the fastest
repeat of each, in wall time and in CPU time of this process (the latter is
what other processes on a shared machine cannot inflate), and the median over
repeats of the overhead within each repeat (robust to load that changes
between repeats). Target: recording adds at most 10 % wall time.
"""

from __future__ import annotations

import argparse
import socket
import statistics
import sys
import tempfile
import time
from pathlib import Path

from tqdm import tqdm

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from redcrl_jsbsim.env import LRGDEEnv  # noqa: E402
from redcrl_jsbsim.export.mavlink_link import MavlinkLink  # noqa: E402
from redcrl_jsbsim.export.observers import EpisodeRecorder, MavlinkObserver  # noqa: E402
from redcrl_jsbsim.guidance import ScriptedGuidance  # noqa: E402
from redcrl_jsbsim.episodes import run_episodes  # noqa: E402

TARGET_OVERHEAD = 0.10


def closed_loopback_port() -> int:
    """A loopback UDP port that was free a moment ago: nobody listens there."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def timed_run(env: LRGDEEnv, episodes: int, seed: int, observers: list) -> tuple[float, float, int]:
    """(wall s, CPU s, steps) of one evaluation."""
    policy = ScriptedGuidance.for_env(env)
    wall, cpu = time.perf_counter(), time.process_time()
    results = run_episodes(env, policy, episodes, seed, observers=observers, progress=False)
    return time.perf_counter() - wall, time.process_time() - cpu, sum(r.steps for r in results)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="lrgde_quick")
    parser.add_argument("--episodes", type=int, default=6)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    env = LRGDEEnv(args.scenario)
    variants = ("baseline", "recording", "mavlink")
    best = {name: float("inf") for name in variants}
    best_cpu = dict(best)
    paired: dict[str, list[float]] = {name: [] for name in variants[1:]}
    steps = 0
    with tempfile.TemporaryDirectory() as tmp:
        timed_run(env, 1, args.seed, [])  # warm up JSBSim and imports
        bar = tqdm(total=args.repeats * len(variants), desc="bench recording", unit="run")
        for repeat in range(args.repeats):
            order = variants[repeat % 3:] + variants[:repeat % 3]
            walls: dict[str, float] = {}
            for name in order:
                if name == "baseline":
                    observers = []
                elif name == "recording":
                    observers = [EpisodeRecorder(Path(tmp) / f"r{repeat}")]
                else:
                    observers = [MavlinkObserver(MavlinkLink(f"udpout:127.0.0.1:{closed_loopback_port()}"))]
                wall, cpu, steps = timed_run(env, args.episodes, args.seed, observers)
                best[name] = min(best[name], wall)
                best_cpu[name] = min(best_cpu[name], cpu)
                walls[name] = wall
                bar.update(1)
                bar.set_postfix({k: f"{v:.2f}s" for k, v in best.items() if v < float("inf")})
            for name in paired:
                paired[name].append(walls[name] / walls["baseline"] - 1)
        bar.close()
        files = sorted(Path(tmp).glob("r0/*.npz"))
        size_kib = sum(f.stat().st_size for f in files) / 1024 / max(len(files), 1)
    env.close()

    base = best["baseline"]
    print(f"scenario {args.scenario}, scripted policy, {args.episodes} episodes ({steps} steps), "
          f"best of {args.repeats} interleaved repeats")
    print(f"{'variant':<12}{'wall s':>9}{'us/step':>9}{'overhead':>10}{'CPU s':>9}{'overhead':>10}"
          f"{'median paired':>15}")
    for name in variants:
        median = f"{statistics.median(paired[name]):.1%}" if name in paired else "-"
        print(f"{name:<12}{best[name]:>9.3f}{1e6 * best[name] / steps:>9.1f}{best[name] / base - 1:>10.1%}"
              f"{best_cpu[name]:>9.3f}{best_cpu[name] / best_cpu['baseline'] - 1:>10.1%}{median:>15}")
    overhead = best["recording"] / base - 1
    print(f"recording file size: {size_kib:.1f} KiB per episode")
    print(f"recording overhead: {overhead:.1%} (target <= {TARGET_OVERHEAD:.0%}: "
          f"{'met' if overhead <= TARGET_OVERHEAD else 'NOT met'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
