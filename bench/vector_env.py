"""Env steps per second of Gymnasium's vector envs against one env, measured in the same run.

    python bench/vector_env.py [--scenario lrgde_quick] [--envs 2] [--rounds 5] [--steps 500]

One env = ``gym.make`` stepped in a loop (reset on episode end). Sync =
``gym.make_vec(..., vectorization_mode="sync")``: the N envs in this process,
one after the other. Async = ``vectorization_mode="async"``: one worker
process per env, stepped in parallel. Rates count env steps (N per vector
step); the three are measured back to back in short rounds and each ratio is
the median of the per-round ratios. Prints ``ratio async:`` and ``ratio sync:``
(vector / one env); async pays when the ratio is above 1.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import redcrl_jsbsim


def one_env_rate(env: gym.Env, actions: np.ndarray) -> float:
    t0 = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a[:1])
        if terminated or truncated:
            env.reset()
    return len(actions) / (time.perf_counter() - t0)


def vector_rate(vec: gym.vector.VectorEnv, actions: np.ndarray) -> float:
    t0 = time.perf_counter()
    for a in actions:
        vec.step(a.reshape(vec.num_envs, 1))  # autoreset: the next step after an episode end resets
    return vec.num_envs * len(actions) / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="lrgde_quick")
    parser.add_argument("--envs", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--steps", type=int, default=500, help="vector steps per round (one env: N x as many)")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    n = args.envs
    vec_actions = rng.uniform(-1, 1, (args.steps, n)).astype(np.float32)
    one_actions = rng.uniform(-1, 1, (args.steps * n, 1)).astype(np.float32)
    env = gym.make(redcrl_jsbsim.ENV_ID, scenario=args.scenario)
    sync = gym.make_vec(redcrl_jsbsim.ENV_ID, num_envs=n, vectorization_mode="sync", scenario=args.scenario)
    workers = gym.make_vec(redcrl_jsbsim.ENV_ID, num_envs=n, vectorization_mode="async", scenario=args.scenario)
    try:
        env.reset(seed=0)
        sync.reset(seed=0)
        workers.reset(seed=0)
        one_env_rate(env, one_actions[:100]), vector_rate(sync, vec_actions[:50]), vector_rate(workers, vec_actions[:50])
        ones, syncs, asyncs = [], [], []
        for _ in range(args.rounds):
            ones.append(one_env_rate(env, one_actions))
            syncs.append(vector_rate(sync, vec_actions))
            asyncs.append(vector_rate(workers, vec_actions))
    finally:
        env.close()
        sync.close()
        workers.close()
    med = statistics.median
    print(f"scenario {args.scenario}, {n} envs, {args.rounds} rounds x {args.steps} vector steps (medians, env steps/s)")
    print(f"one env: {med(ones):,.0f}/s   sync x{n}: {med(syncs):,.0f}/s   async x{n}: {med(asyncs):,.0f}/s")
    print(f"ratio sync: {med([s / o for s, o in zip(syncs, ones)]):.2f}")
    print(f"ratio async: {med([a / o for a, o in zip(asyncs, ones)]):.2f}  (above 1: the worker processes pay)")


if __name__ == "__main__":
    main()
