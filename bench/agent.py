"""Agent benchmark: decision time (AIT), the REDCRL/TD3 update ratio, TD3 updates per second per preset, the
paper-size BLPN's updates per second, MFTE replay cost, bytes per transition.

    python bench/agent.py                  # full: 1,000,000-transition buffers (~1 min to fill)
    python bench/agent.py --quick          # 100,000 transitions, fewer repetitions
    python bench/agent.py --device cuda    # networks on the GPU (the replay stays on the CPU)

Baselines measured in the same run: TD3 (MLP) updates for the REDCRL update ratio,
timed in alternating blocks so that other processes on a shared machine slow both
alike; the paper-size networks (configs/paper.yaml: Bi-LSTM 128 units, 2 actor /
4 critic layers, 4 x 256 middle block, N_o = 15) for AIT and updates/s, with the
bound that the machine's measured matrix-product rate puts on them; uniform
sampling for the replay cost, window copies for the bytes. On CPU with
``torch_threads`` threads (default config: 1).
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np
import torch
import yaml

from redcrl_jsbsim.agent.agent import Agent, resolve_device, set_cpu_threads
from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides
from redcrl_jsbsim.agent.parts import build_replay
from redcrl_jsbsim.agent.presets import PRESETS, make_config
from replay_measure import fill, measure, window_copy_bytes
from redcrl_jsbsim.paths import PROJECT_ROOT

OBS, ACT = 11, 1
AIT_TARGET_MS = 1.0
REPLAY_TARGET_MS = 5.0
RATIO_TARGET = 0.35
PAPER_TARGET = 3.0


def paper_config(algo: str) -> AgentConfig:
    file = yaml.safe_load((PROJECT_ROOT / "configs" / "paper.yaml").read_text())
    return make_config(algo, {k: v for k, v in file.items() if k != "episodes"}, "configs/paper.yaml")  # gamma 0.9


def ait_ms(config: AgentConfig, decisions: int, device: torch.device) -> float:
    """Mean wall time of Agent.act (history window + actor forward) over ``decisions`` batch-1 decisions."""
    agent = Agent(config, OBS, ACT, device, seed=0)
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


class UpdateTimer:
    """One learner and a few batches of synthetic episodes; ``run(n)`` times n updates (sampling excluded)."""

    def __init__(self, config: AgentConfig, device: torch.device) -> None:
        self.agent = Agent(config, OBS, ACT, device, seed=0)
        replay = build_replay(apply_overrides(config, {"buffer_size": 20_000, "replay": "uniform"}), OBS, ACT)
        rng = np.random.default_rng(0)
        fill(replay, 10_000, 500, rng)
        self.batches = [replay.sample(config.batch_size, rng) for _ in range(8)]
        self.agent.learner.update(self.batches[0])  # warm-up
        self.times: list[float] = []

    def run(self, updates: int) -> None:
        for i in range(updates):
            start = time.perf_counter()
            self.agent.learner.update(self.batches[i % len(self.batches)])  # ends with its one read-back
            self.times.append(time.perf_counter() - start)

    @property
    def rate(self) -> float:
        return 1.0 / float(np.median(self.times))  # median: robust to other processes taking the CPU for a while


def interleaved_rates(timers: dict[str, tuple[UpdateTimer, int]], rounds: int) -> dict[str, float]:
    """Updates/s of each timer, measured in alternating blocks (name -> (timer, updates per block))."""
    for _ in range(rounds):
        for timer, block in timers.values():
            timer.run(block)
    return {name: timer.rate for name, (timer, _) in timers.items()}


def lstm_macs_per_update(config: AgentConfig) -> float:
    """Multiply-adds of the LSTM layers in one BLPN TD3 update at ``config``'s sizes: forward passes of the target
    actor, both target critics and both critics, the actor and critic 1 every ``policy_delay``-th update, and
    backward passes (2x their forward) through both critics and the actor."""
    h, steps, batch = config.lstm_hidden, config.history_len, config.batch_size
    first = OBS - config.o1_dim + ACT + 1  # the pad channel included

    def network(layers: int) -> float:  # both directions of every layer
        return 2 * sum(4 * h * ((first if d == 0 else 2 * h) + h) for d in range(layers)) * steps * batch

    actor, critic = network(config.actor_lstm_layers), network(config.critic_lstm_layers)
    forward = actor + 4 * critic + (actor + critic) / config.policy_delay
    backward = 2 * (2 * critic + actor / config.policy_delay)
    return forward + backward


def matmul_macs_per_s(config: AgentConfig, device: torch.device) -> float:
    """Measured rate of one LSTM layer's input-and-recurrent product at ``config``'s sizes (B*L x 3H) @ (3H x 4H)."""
    h = config.lstm_hidden
    a = torch.randn(config.batch_size * config.history_len, 3 * h, device=device)
    w = torch.randn(3 * h, 4 * h, device=device)
    times = []
    for _ in range(20):
        start = time.perf_counter()
        float((a @ w)[0, 0])
        times.append(time.perf_counter() - start)
    return a.shape[0] * a.shape[1] * w.shape[1] / float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="100,000-transition buffers, fewer repetitions")
    parser.add_argument("--device", choices=["cpu", "cuda"], default="cpu", help="where the networks run")
    args = parser.parse_args()
    device = resolve_device(args.device)
    capacity = 100_000 if args.quick else 1_000_000
    default = make_config("redcrl")
    set_cpu_threads(default, device)
    where = torch.cuda.get_device_name(device) if device.type == "cuda" else platform.processor() or platform.machine()
    print(f"agent bench: torch {torch.__version__}, {torch.get_num_threads()} CPU thread(s), {device.type}: {where}")

    decisions = 500 if args.quick else 2000
    ours, paper = ait_ms(default, decisions, device), ait_ms(paper_config("redcrl"), decisions // 10, device)
    verdict = "meets" if ours <= AIT_TARGET_MS else "MISSES"
    print(f"AIT: {ours:.2f} ms  (default redcrl network, batch-1 decision on {device.type}, {decisions} decisions; "
          f"{verdict} the <= {AIT_TARGET_MS:.0f} ms target; paper-size BLPN in this run: {paper:.2f} ms = "
          f"{paper / ours:.1f}x; the paper reports 20.2 ms)")

    rounds = 3 if args.quick else 8
    pair = {"redcrl": (UpdateTimer(default, device), 10), "td3": (UpdateTimer(make_config("td3"), device), 60)}
    rates = interleaved_rates(pair, rounds)
    ratio = rates["redcrl"] / rates["td3"]
    print(f"update ratio redcrl/td3: {ratio:.2f}  (batch {default.batch_size}: redcrl {rates['redcrl']:.1f}, td3 "
          f"{rates['td3']:.1f} updates/s, {rounds} alternating rounds; "
          f"{'meets' if ratio >= RATIO_TARGET else 'MISSES'} the >= {RATIO_TARGET} target)")

    paper_config_256 = apply_overrides(paper_config("redcrl"), {"batch_size": 256})
    paper_timer = UpdateTimer(paper_config_256, device)
    paper_timer.run(2 if args.quick else 4)
    bound = matmul_macs_per_s(paper_config_256, device) / lstm_macs_per_update(paper_config_256)
    print(f"paper-size BLPN updates/s at batch 256: {paper_timer.rate:.2f}  "
          f"({'meets' if paper_timer.rate >= PAPER_TARGET else 'MISSES'} the >= {PAPER_TARGET:.0f} target; "
          f"{lstm_macs_per_update(paper_config_256) / 1e9:.0f} G multiply-adds in its LSTM layers per update, so "
          f"this machine's measured matrix-product rate bounds it at {bound:.2f} updates/s)")

    n = 20 if args.quick else 60
    print(f"TD3 updates per second at batch 256 (default sizes, {n} updates each):")
    for algo in PRESETS:
        config = make_config(algo, {"batch_size": 256})
        timer = UpdateTimer(config, device)
        timer.run(n)
        print(f"  {algo:<10} {timer.rate:8.1f} updates/s  ({config.network}, window {config.window})")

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
