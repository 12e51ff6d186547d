"""Replay benchmark: sample + priority update time and bytes stored per transition.

    python bench/replay.py                    # 1,000,000 transitions, batch 512, N_o = 15
    python bench/replay.py --capacity 100000  # quicker

Baselines measured in the same run: uniform sampling on the same storage (the
cost of assembling the two history windows alone) and, for memory, a buffer
that stores both windows of every transition as copies.
"""

from __future__ import annotations

import argparse
import platform

import numpy as np

from redcrl_jsbsim.agent.config import AgentConfig
from replay_measure import measure, window_copy_bytes

TARGET_MS = 5.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--capacity", type=int, default=1_000_000)
    parser.add_argument("--batch", type=int, default=512)
    parser.add_argument("--history", type=int, default=15, help="N_o, steps per window")
    parser.add_argument("--obs-dim", type=int, default=11)
    parser.add_argument("--act-dim", type=int, default=1)
    parser.add_argument("--iterations", type=int, default=200)
    parser.add_argument("--n-step", type=int, default=AgentConfig.n_step, help="steps per return (agent default)")
    args = parser.parse_args()

    machine = platform.processor() or platform.machine()
    print(f"replay bench: capacity {args.capacity:,}, batch {args.batch}, history {args.history}, "
          f"obs {args.obs_dim}, act {args.act_dim}, {args.n_step}-step returns (numpy {np.__version__}, {machine})")
    results = {}
    for kind in ("uniform", "prioritized", "mfte"):
        results[kind] = measure(kind, args.capacity, args.batch, args.history, args.obs_dim, args.act_dim,
                                iterations=args.iterations, progress=True, n_step=args.n_step, gamma=AgentConfig.gamma)
    print(f"{'sampler':<12} {'transitions':>11} {'add (us/step)':>14} {'sample+update mean (ms)':>24} "
          f"{'median':>7} {'p95':>7} {'bytes/slot':>11}")
    for r in results.values():
        print(f"{r.kind:<12} {r.transitions:>11,} {r.add_us:>14.2f} {r.sample_update_ms:>24.3f} "
              f"{r.sample_update_median_ms:>7.3f} {r.sample_update_p95_ms:>7.3f} {r.bytes_per_slot:>11.1f}")
    mfte, uniform = results["mfte"], results["uniform"]
    verdict = "meets" if mfte.sample_update_ms <= TARGET_MS else "MISSES"
    print(f"MFTE sample + priority update (batch {args.batch}, {mfte.transitions:,} transitions): "
          f"{mfte.sample_update_ms:.2f} ms mean, {mfte.sample_update_median_ms:.2f} ms median ({verdict} the "
          f"<= {TARGET_MS:.0f} ms target; median {mfte.sample_update_median_ms / uniform.sample_update_median_ms:.2f}x "
          f"uniform sampling)")
    copies = window_copy_bytes(args.history, args.obs_dim, args.act_dim)
    print(f"bytes stored per transition: {mfte.bytes_per_slot:.1f} (MFTE), {uniform.bytes_per_slot:.1f} (uniform); "
          f"window copies would take {copies} ({copies / mfte.bytes_per_slot:.1f}x MFTE)")


if __name__ == "__main__":
    main()
