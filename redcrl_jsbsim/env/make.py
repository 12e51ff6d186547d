"""The one env factory: every env of the project is built through ``gymnasium.make`` from here."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym

from redcrl_jsbsim import ENV_ID


def make_env(env_id: str = ENV_ID, seed: int | None = None, idx: int = 0, **kwargs: Any) -> Callable[[], gym.Env]:
    """CleanRL's env thunk: ``make_env(env_id, seed, idx, scenario=...)()`` builds the env through
    ``gymnasium.make`` (so any registered wrapper applies) and seeds its action space with ``seed + idx``.

    Episode seeds are passed to every ``reset``, so the env's own RNG is never relied on."""

    def thunk() -> gym.Env:
        env = gym.make(env_id, **kwargs)
        if seed is not None:
            env.action_space.seed(seed + idx)
        return env

    return thunk


def env_for(scenario: str | Path | Any, aircraft: str | None = None) -> gym.Env:
    """The project env on ``scenario`` (a path, a name in scenarios/ or a Scenario), through :func:`make_env`."""
    return make_env(scenario=scenario, aircraft=aircraft)()
