"""Replay speed and memory figures, shared by ``bench/replay.py`` and ``bench/agent.py`` (a helper, not a benchmark).

Times one training-loop iteration of the replay: ``sample(batch_size)`` (draw,
IS weights, both history windows) followed by ``update_priorities`` with fresh TD
errors, on a buffer filled through ``add()`` with episodes of synthetic steps.
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numpy as np
from tqdm import tqdm

from redcrl_jsbsim.agent.replay import REPLAY_KINDS, SequenceReplay


class ReplayBench(NamedTuple):
    kind: str
    capacity: int
    transitions: int
    """Sampleable transitions in the buffer when timed."""
    add_us: float
    """Mean microseconds per ``add()`` while filling."""
    sample_update_ms: float
    """Mean milliseconds of sample + update_priorities."""
    sample_update_median_ms: float
    """Median: robust to other processes stealing the CPU for a few iterations."""
    sample_update_p95_ms: float
    bytes_per_slot: float


def window_copy_bytes(history: int, obs_dim: int, act_dim: int) -> int:
    """Bytes per transition of a buffer that stores both windows as copies (float32 values, bool masks/flags)."""
    windows = 2 * history * ((obs_dim + act_dim) * 4 + 1)
    return windows + act_dim * 4 + 4 + 2


def fill(
    buffer: SequenceReplay, steps: int, episode_len: int, rng: np.random.Generator, progress: bool = False
) -> float:
    """Add ``steps`` synthetic steps in episodes of ``episode_len``; returns the seconds spent inside ``add()``."""
    chunk = 4096
    spent = 0.0
    obs = rng.standard_normal(buffer.obs_dim).astype(np.float32)
    t = 0
    bar = tqdm(total=steps, desc=f"filling {buffer.kind}", unit="step", unit_scale=True, disable=not progress,
               leave=False)
    while t < steps:
        n = min(chunk, steps - t)
        next_obs = rng.standard_normal((n, buffer.obs_dim)).astype(np.float32)
        actions = rng.uniform(-1, 1, (n, buffer.act_dim)).astype(np.float32)
        rewards = rng.normal(0.0, 0.1, n)
        for i in range(n):
            end = (t + i + 1) % episode_len == 0
            start = time.perf_counter()
            buffer.add(obs, actions[i], rewards[i] + (10.0 if end else 0.0), next_obs[i], end, False)
            spent += time.perf_counter() - start
            obs = rng.standard_normal(buffer.obs_dim).astype(np.float32) if end else next_obs[i]
        t += n
        bar.update(n)
    bar.close()
    return spent


def measure(
    kind: str = "mfte",
    capacity: int = 1_000_000,
    batch_size: int = 512,
    history: int = 15,
    obs_dim: int = 11,
    act_dim: int = 1,
    episode_len: int = 1000,
    iterations: int = 200,
    seed: int = 0,
    progress: bool = False,
    n_step: int = 1,
    gamma: float | None = None,
) -> ReplayBench:
    """Fill a ``kind`` buffer to capacity (it wraps once) and time sample (with ``n_step`` returns) + priority update."""
    rng = np.random.default_rng(seed)
    buffer = REPLAY_KINDS[kind](capacity, obs_dim, act_dim, history, n_step=n_step, gamma=gamma)
    add_s = fill(buffer, capacity, episode_len, rng, progress)
    for _ in range(5):  # warm caches and allocator
        batch = buffer.sample(batch_size, rng)
        buffer.update_priorities(batch.indices, rng.standard_normal(batch_size))
    times = np.empty(iterations)
    for i in range(iterations):
        td = rng.standard_normal(batch_size)
        start = time.perf_counter()
        batch = buffer.sample(batch_size, rng)
        buffer.update_priorities(batch.indices, td)
        times[i] = time.perf_counter() - start
    return ReplayBench(
        kind=kind,
        capacity=capacity,
        transitions=len(buffer),
        add_us=add_s / capacity * 1e6,
        sample_update_ms=float(times.mean() * 1e3),
        sample_update_median_ms=float(np.median(times) * 1e3),
        sample_update_p95_ms=float(np.percentile(times, 95) * 1e3),
        bytes_per_slot=buffer.bytes_per_slot,
    )
