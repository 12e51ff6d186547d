"""Evaluate a policy over seeded episodes (played by :func:`~redcrl_jsbsim.episodes.rollout.run_episode`) and
summarise them.

Episode ``i`` of a run with seed ``s`` is reset with seed ``s + i``, so any
single episode can be re-run on its own. Results come one episode at a time
(:func:`iter_episodes`), so a caller can stop early and still summarise.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from pathlib import Path
from typing import Any, Iterable, Iterator, NamedTuple, Sequence

import gymnasium as gym
import numpy as np
from tqdm import tqdm

from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.csv_log import CsvLog
from redcrl_jsbsim.episodes.rollout import EpisodeObserver, EpisodeResult, EpisodeStart, Policy, run_episode


class EvaluationSummary(NamedTuple):
    episodes: int
    successes: int
    success_rate: float
    reasons: dict[str, int]  #: end reasons other than success, most frequent first
    mean_time_to_success_s: float  #: NaN without any success
    mean_return: float
    ait_ms: float  #: mean wall time of one policy decision (paper metric AIT)


def iter_episodes(
    env: gym.Env,
    policy: Policy,
    n_episodes: int,
    seed: int = 0,
    options: dict[str, Any] | None = None,
    observers: Sequence[EpisodeObserver] = (),
    progress: bool = True,
    desc: str = "evaluate",
    close_observers: bool = True,
) -> Iterator[EpisodeResult]:
    """Run ``n_episodes`` (seeds ``seed .. seed + n - 1``) through :func:`run_episode`, yielding each result
    as it ends; ``options`` are every episode's reset options."""
    try:
        played = (run_episode(env, policy, EpisodeStart(i, seed + i, dict(options or {})), observers)
                  for i in range(n_episodes))
        yield from with_progress(played, n_episodes, progress, desc)
    finally:
        if close_observers:
            for observer in observers:
                observer.close()


def with_progress(results: Iterable[EpisodeResult], n_episodes: int, progress: bool = True,
                  desc: str = "evaluate") -> Iterator[EpisodeResult]:
    """Pass results through, showing the running SR on a progress bar."""
    successes = 0
    with tqdm(total=n_episodes, desc=desc, unit="ep", disable=not progress, dynamic_ncols=True) as bar:
        for done, result in enumerate(results, 1):
            successes += result.success
            bar.update(1)
            bar.set_postfix(SR=f"{successes / done:.0%}", last=result.reason, steps=result.steps)
            yield result


def run_episodes(env: gym.Env, policy: Policy, n_episodes: int, seed: int = 0, **kwargs: Any) -> list[EpisodeResult]:
    """All results of :func:`iter_episodes` as a list."""
    return list(iter_episodes(env, policy, n_episodes, seed, **kwargs))


def summarize(results: Sequence[EpisodeResult]) -> EvaluationSummary:
    n = len(results)
    won = [r for r in results if r.success]
    reasons = Counter(r.reason for r in results if not r.success)
    steps = sum(r.steps for r in results)
    return EvaluationSummary(
        episodes=n,
        successes=len(won),
        success_rate=len(won) / n if n else math.nan,
        reasons=dict(reasons.most_common()),
        mean_time_to_success_s=float(np.mean([r.sim_time_s for r in won])) if won else math.nan,
        mean_return=float(np.mean([r.episode_return for r in results])) if n else math.nan,
        ait_ms=1e3 * sum(r.act_time_s for r in results) / steps if steps else math.nan,
    )


def format_summary(s: EvaluationSummary) -> str:
    """The lines evaluate.py prints."""
    reasons = ", ".join(f"{name} {count}" for name, count in s.reasons.items()) or "none"
    time_to_success = "n/a (no success)" if math.isnan(s.mean_time_to_success_s) else (
        f"{s.mean_time_to_success_s:.1f} s (simulated, over {s.successes} successes)")
    return "\n".join((
        f"SR: {s.success_rate:.1%} ({s.successes}/{s.episodes})",
        f"failure reasons: {reasons}",
        f"mean time to success: {time_to_success}",
        f"mean return: {s.mean_return:.2f}",
        f"AIT: {s.ait_ms:.3f} ms per decision",
    ))


EPISODE_FIELDS = ("episode", "seed", "reason", "success", "threat_index", "steps", "time_s", "return",
                  "final_distance_m", "r_det_m")
"""The columns of an evaluation's episodes.csv (``evaluate.py --out DIR``)."""


def write_evaluation(out: Path, results: Sequence[EpisodeResult], about: dict[str, Any]) -> list[Path]:
    """``out/episodes.csv`` (one row per episode) and ``out/summary.json`` (:func:`summarize` with the SR's 95 %
    Wilson interval, and ``about``: what was evaluated), both written atomically; returns the two paths."""
    rows = [{"episode": r.episode, "seed": r.seed, "reason": r.reason, "success": int(r.success),
             "threat_index": r.threat_index, "steps": r.steps, "time_s": round(r.sim_time_s, 6),
             "return": round(r.episode_return, 6), "final_distance_m": round(r.final_distance_m, 3),
             "r_det_m": r.r_det_m} for r in results]
    episodes = CsvLog(out / "episodes.csv", EPISODE_FIELDS)
    episodes.rewrite(rows)
    s = summarize(results)
    low, high = wilson_interval(s.successes, s.episodes)
    finite = lambda v: v if not isinstance(v, float) or math.isfinite(v) else None  # noqa: E731  (JSON has no NaN)
    summary = {**about, **{k: finite(v) for k, v in s._asdict().items()}, "sr_low": finite(low),
               "sr_high": finite(high)}
    text = json.dumps(summary, indent=2) + "\n"
    return [episodes.path, write_atomically(out / "summary.json", lambda f: f.write(text.encode()))]


Z95 = 1.959963984540054
"""The normal quantile of a two-sided 95 % interval."""


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a success rate ``successes / n`` (95 % by default; NaN for n = 0)."""
    if n == 0:
        return math.nan, math.nan
    p, z2 = successes / n, z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)
