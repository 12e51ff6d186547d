"""Agent benchmark: decision time (AIT), TD3 updates per second per preset, MFTE replay cost, bytes per transition.

    python bench/agent.py            # full: 1,000,000-transition buffers (~1 min to fill)
    python bench/agent.py --quick    # 100,000 transitions, fewer repetitions

Baselines measured in the same run: the paper-size networks (configs/paper.yaml:
Bi-LSTM 128 units, 2 actor / 4 critic layers, 4 x 256 middle block, N_o = 15)
for AIT and updates/s, uniform sampling for the replay cost, window copies for
the bytes. Everything on CPU with ``torch_threads`` threads (default config: 1).
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np
import torch
import yaml

from redcrl_jsbsim.agent.agent import Agent, set_cpu_threads
from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides
from redcrl_jsbsim.agent.parts import build_replay
from redcrl_jsbsim.agent.presets import PRESETS, make_config
from redcrl_jsbsim.agent.replay.benchmark import fill, measure, window_copy_bytes
from redcrl_jsbsim.paths import PROJECT_ROOT

CPU = torch.device("cpu")
OBS, ACT = 11, 1
AIT_TARGET_MS = 1.0
REPLAY_TARGET_MS = 5.0


def paper_config(algo: str) -> AgentConfig:
    file = yaml.safe_load((PROJECT_ROOT / "configs" / "paper.yaml").read_text())
    return make_config(algo, {k: v for k, v in file.items() if k != "episodes"}, "configs/paper.yaml")  # gamma 0.9


def ait_ms(config: AgentConfig, decisions: int) -> float:
    """Mean wall time of Agent.act (history window + actor forward) over ``decisions`` batch-1 decisions."""
    agent = Agent(config, OBS, ACT, CPU, seed=0)
    obs = np.random.default_rng(0).standard_normal((decisions + 50, OBS)).astype(np.float32)
    agent.reset()
    for o in obs[:50]:  # warm-up, and a full window
        agent.act(o, {})
    times = np.empty(decisions)
    for i, o in enumerate(obs[50:]):
        start = time.perf_counter()
        agent.act(o, {})
        times[i] = time.perf_counter() - start
    return float(times.mean() * 1e3)


def updates_per_s(config: AgentConfig, updates: int) -> float:
    """TD3 updates per second (1 / median update time; sampling excluded) on batches of synthetic episodes."""
    agent = Agent(config, OBS, ACT, CPU, seed=0)
    replay = build_replay(apply_overrides(config, {"buffer_size": 20_000, "replay": "uniform"}), OBS, ACT)
    rng = np.random.default_rng(0)
    fill(replay, 10_000, 500, rng)
    batches = [replay.sample(config.batch_size, rng) for _ in range(min(updates, 8))]
    agent.learner.update(batches[0])  # warm-up
    times = []
    for i in range(updates):
        start = time.perf_counter()
        agent.learner.update(batches[i % len(batches)])
        times.append(time.perf_counter() - start)
    return 1.0 / float(np.median(times))  # median: robust to other processes taking the CPU for a while


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="100,000-transition buffers, fewer repetitions")
    args = parser.parse_args()
    capacity = 100_000 if args.quick else 1_000_000
    default = make_config("redcrl")
    set_cpu_threads(default, CPU)
    print(f"agent bench: torch {torch.__version__}, {torch.get_num_threads()} thread(s), "
          f"{platform.processor() or platform.machine()}")

    decisions = 500 if args.quick else 2000
    ours, paper = ait_ms(default, decisions), ait_ms(paper_config("redcrl"), decisions // 10)
    verdict = "meets" if ours <= AIT_TARGET_MS else "MISSES"
    print(f"AIT: {ours:.2f} ms  (default redcrl network, batch-1 decision on CPU, {decisions} decisions; {verdict} "
          f"the <= {AIT_TARGET_MS:.0f} ms target; paper-size BLPN in this run: {paper:.2f} ms = {paper / ours:.1f}x; "
          f"the paper reports 20.2 ms)")

    n = 20 if args.quick else 60
    print(f"TD3 updates per second at batch 256 (default sizes, {n} updates each):")
    rates = {}
    for algo in PRESETS:
        config = make_config(algo, {"batch_size": 256})
        rates[algo] = updates_per_s(config, n)
        print(f"  {algo:<10} {rates[algo]:8.1f} updates/s  ({config.network}, window {config.window})")
    paper_rate = updates_per_s(apply_overrides(paper_config("redcrl"), {"batch_size": 256}), 3)
    print(f"  {'redcrl at paper size':<21}{paper_rate:6.2f} updates/s  (default redcrl is "
          f"{rates['redcrl'] / paper_rate:.0f}x faster)")

    history = default.window
    iterations = 50 if args.quick else 200
    returns = {"n_step": default.n_step, "gamma": default.gamma}
    mfte = measure("mfte", capacity, 512, history, OBS, ACT, iterations=iterations, progress=True, **returns)
    uniform = measure("uniform", capacity, 512, history, OBS, ACT, iterations=iterations, progress=True, **returns)
    verdict = "meets" if mfte.sample_update_ms <= REPLAY_TARGET_MS else "MISSES"
    print(f"MFTE sample + priority update: {mfte.sample_update_ms:.2f} ms mean, {mfte.sample_update_median_ms:.2f} ms "
          f"median (batch 512, {mfte.transitions:,} transitions, N_o = {history}, {default.n_step}-step returns; {verdict} the <= "
          f"{REPLAY_TARGET_MS:.0f} ms target; uniform sampling in this run: {uniform.sample_update_median_ms:.2f} ms median)")
    copies = window_copy_bytes(history, OBS, ACT)
    print(f"bytes stored per transition: {mfte.bytes_per_slot:.1f} (MFTE), {uniform.bytes_per_slot:.1f} (uniform); "
          f"storing both windows as copies would take {copies} ({copies / mfte.bytes_per_slot:.1f}x)")


if __name__ == "__main__":
    main()
