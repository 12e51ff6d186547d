"""Helpers shared by the LRGDE tests: scenario variants written to real files, episode rollouts, Phi(s)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

import numpy as np
import yaml

from redcrl_jsbsim.env.reward import closeness, potential
from redcrl_jsbsim.paths import SCENARIOS_DIR
from redcrl_jsbsim.scenario.loader import deep_merge


def scenario_dict(name: str = "lrgde_quick") -> dict[str, Any]:
    return yaml.safe_load((SCENARIOS_DIR / f"{name}.yaml").read_text())


def write_scenario(tmp_path: Path, override: dict[str, Any], base: str = "lrgde_quick",
                   filename: str = "variant.yaml") -> Path:
    """``base`` with ``override`` merged in, written to ``tmp_path/filename``."""
    path = tmp_path / filename
    path.write_text(yaml.safe_dump(deep_merge(scenario_dict(base), override)))
    return path


Step = tuple[np.ndarray, float, bool, bool, dict]


def rollout(env: Any, act: Callable[[np.ndarray, dict], np.ndarray], seed: int,
            options: dict | None = None, max_steps: int = 100_000) -> tuple[tuple[np.ndarray, dict], list[Step]]:
    """Reset with ``seed`` and step with ``act(obs, info)`` until the episode ends."""
    obs, info = env.reset(seed=seed, options=options)
    first = (obs, info)
    steps: list[Step] = []
    for _ in range(max_steps):
        obs, reward, terminated, truncated, info = env.step(act(obs, info))
        steps.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            break
    return first, steps


def potential_of(env: Any, info: dict) -> float:
    """Phi(s) recomputed from ``info["state"]`` and ``info["sectors"]`` of ``env``'s current episode."""
    s, scale = info["state"], env.potential_scale
    radii = [(t.cutoff_radius_m, t.influence_radius_m) for t in env.snapshot().threats]
    near = tuple(0.0 if i < 0 else closeness(d, scale.threat_bounds(*radii[i]))  # state order: front, left, right
                 for i, d in zip(info["sectors"], (s[11], s[7], s[15])))  # sectors: left, front, right
    return potential(s[3], s[4], near, scale)
