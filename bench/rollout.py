"""Rollout-worker benchmark: env steps/s collected by 1 and 2 workers, and what a collecting worker costs the learner.

    python bench/rollout.py                   # local processes, then Ray actors (when ray is installed)
    python bench/rollout.py --backend process --seconds 20

Collection: N workers (learner idle) play whole lrgde_quick episodes with the REDCRL acting policy and
exploration; env steps per second over the measured window (each worker's first episode, which includes its
start, is not counted), in alternating 1-worker / 2-worker rounds. ``scaling`` = 2 workers / 1 worker, the
median of the per-round ratios (target >= 1.8 on 2 cores).

Learner: TD3 updates/s of the redcrl preset from a filled replay with no worker, then with 1 worker
collecting (its episodes are received and dropped). ``learner kept`` = with / without (target >= 0.9).
Both baselines are measured in the same run, on the same machine.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from typing import Any

import torch

from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.episodes.pool import LocalPool
from redcrl_jsbsim.training.training import Trainer
from redcrl_jsbsim.training.worker_feed import WorkerFeed

SCALING_TARGET, KEPT_TARGET = 1.8, 0.9


def make_trainer() -> Trainer:
    """The redcrl preset on lrgde_quick; it never learns by itself (the benchmark calls update())."""
    trainer = Trainer(make_config("redcrl", {"learning_starts": 10**9}), "lrgde_quick", seed=0,
                      device=torch.device("cpu"))
    torch.set_num_threads(trainer.config.torch_threads)
    return trainer


def collect_rate(trainer: Trainer, n: int, make_pool: Any, seconds: float) -> float:
    """Env steps/s that ``n`` workers deliver while the learner only receives."""
    with WorkerFeed(trainer, n, make_pool, report=print) as feed:
        seen: set[int] = set()
        while len(seen) < n:  # every worker has finished its first episode (start-up included)
            seen.update(d.slot for d in feed.pool.poll(1.0))
        steps, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            steps += sum(d.result.steps for d in feed.pool.poll(0.5))
        return steps / (time.perf_counter() - start)


def update_rate(trainer: Trainer, seconds: float) -> float:
    done, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        trainer.update()
        done += 1
    return done / (time.perf_counter() - start)


def update_rate_with_worker(trainer: Trainer, make_pool: Any, seconds: float) -> float:
    with WorkerFeed(trainer, 1, make_pool, report=print) as feed:
        while not feed.pool.poll(1.0):  # the worker is up and collecting
            pass
        done, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            feed.pool.poll(0.0)
            trainer.update()
            done += 1
        return done / (time.perf_counter() - start)


def fill_replay(trainer: Trainer, episodes: int) -> None:
    for _ in range(episodes):
        trainer.run_episode()


def bench(backend: str, seconds: float, rounds: int) -> None:
    if backend == "ray":
        from redcrl_jsbsim.episodes.ray_pool import RayPool, connect, shutdown

        connect(num_cpus=os.cpu_count())
        make_pool: Any = RayPool
    else:
        make_pool = LocalPool
    trainer = make_trainer()
    try:
        # Alternating rounds: this machine's single-core speed drifts by +-10 % from one window to the next
        # (a plain JSBSim loop: 5,750 and 6,670 decisions/s a minute apart), more than the effect measured.
        ones, twos = [], []
        for _ in range(rounds):
            ones.append(collect_rate(trainer, 1, make_pool, seconds))
            twos.append(collect_rate(trainer, 2, make_pool, seconds))
        one, two = statistics.median(ones), statistics.median(twos)
        per_round = ", ".join(f"{b / a:.2f}" for a, b in zip(ones, twos))
        print(f"[{backend}] env steps/s collected (median of {rounds} alternating rounds): 1 worker {one:.0f}, "
              f"2 workers {two:.0f}")
        print(f"[{backend}] scaling: {statistics.median(b / a for a, b in zip(ones, twos)):.2f} "
              f"(median of per-round ratios {per_round}; target >= {SCALING_TARGET})")
        fill_replay(trainer, 3)
        alone = update_rate(trainer, seconds)
        shared = update_rate_with_worker(trainer, make_pool, seconds)
        print(f"[{backend}] learner TD3 updates/s (redcrl): alone {alone:.1f}, with 1 worker collecting {shared:.1f}")
        print(f"[{backend}] learner kept: {shared / alone:.2f} (target >= {KEPT_TARGET})")
    finally:
        trainer.close()
        if backend == "ray":
            shutdown()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--backend", choices=("process", "ray", "both"), default="both")
    parser.add_argument("--seconds", type=float, default=8.0, help="length of each measured window")
    parser.add_argument("--rounds", type=int, default=5, help="alternating 1-worker / 2-worker collection rounds")
    args = parser.parse_args()
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, torch {torch.__version__}")
    for backend in ("process", "ray") if args.backend == "both" else (args.backend,):
        bench(backend, args.seconds, args.rounds)


if __name__ == "__main__":
    main()
