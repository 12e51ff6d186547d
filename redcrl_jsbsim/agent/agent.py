"""The agent: a learner (:class:`~redcrl_jsbsim.agent.learner.Learner`, the one ``config.learner`` names) +
acting history + exploration noise, usable as an evaluation Policy.

Acting builds its window with :class:`~redcrl_jsbsim.agent.history.ActingHistory`,
the same code replay sampling uses, so the policy learns from exactly the
windows it acted on, padding included. ``explore`` switches the exploration
noise on (training) or off (evaluation, the default).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from redcrl_jsbsim.agent.checkpoint import POLICY_FORMAT, load_checkpoint
from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides
from redcrl_jsbsim.agent.history import ActingHistory
from redcrl_jsbsim.agent.learners import LEARNERS
from redcrl_jsbsim.agent.parts import build_noise
from redcrl_jsbsim.errors import ConfigError


def _cuda() -> torch.device:
    if not torch.cuda.is_available():
        raise ConfigError(None, "--device", "cpu or auto: CUDA is not available on this machine")
    return torch.device("cuda")


_DEVICES = {"auto": lambda: torch.device("cuda" if torch.cuda.is_available() else "cpu"),
            "cpu": lambda: torch.device("cpu"), "cuda": _cuda}


def resolve_device(name: str) -> torch.device:
    """``auto`` = CUDA when present, else CPU; ``cuda`` without a GPU is a ConfigError."""
    if name not in _DEVICES:
        raise ConfigError(None, "--device", f"auto, cpu or cuda, got {name!r}")
    return _DEVICES[name]()


def set_cpu_threads(config: AgentConfig, device: torch.device) -> None:
    """Apply ``config.torch_threads`` on CPU (process-wide): batch-1 decisions and small updates are fastest
    single-threaded on this machine (AIT 0.85 ms with 1 thread vs 7.9 ms with 2 under load)."""
    if device.type == "cpu":
        torch.set_num_threads(config.torch_threads)


class Agent:
    """Acts on observations one step at a time and owns the networks it learns with."""

    def __init__(self, config: AgentConfig, obs_dim: int, act_dim: int, device: torch.device,
                 seed: int | np.random.SeedSequence) -> None:
        """``seed``: an int (taken as ``SeedSequence(seed)``) or the SeedSequence the noise, learner and network
        init seeds are drawn from (a training run passes its own child, :mod:`redcrl_jsbsim.episodes.seeding`)."""
        self.config = config
        self.obs_dim, self.act_dim = int(obs_dim), int(act_dim)
        self.device = device
        seeds = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        noise_seed, learner_seed, init_seed = seeds.generate_state(3)
        # Network init draws from torch's global RNG: fork it so building an agent neither depends on nor
        # disturbs whatever else seeded torch.
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(int(init_seed))
            self.learner = LEARNERS.get(config.learner).build(config, obs_dim, act_dim, device, int(learner_seed))
        self.history = ActingHistory(config.window, obs_dim, act_dim)
        self.noise = build_noise(config, act_dim)
        self.noise_rng = np.random.default_rng(int(noise_seed))
        self.explore = False
        self._started = False
        self._last_action = np.zeros(act_dim, dtype=np.float32)

    # -- the Policy protocol ------------------------------------------------------
    def reset(self) -> None:
        """A new episode starts: the next observation is its first (everything before it is padding)."""
        self._started = False
        self.noise.reset()

    def act(self, obs: np.ndarray, info: dict[str, Any] | None = None) -> np.ndarray:
        """Action (act_dim,) float32 in [-1, 1] for ``obs``, the observation the last action led to."""
        obs = np.asarray(obs, dtype=np.float32)
        if self._started:
            self.history.push(self._last_action, obs)
        else:
            self.history.reset(obs)
            self._started = True
        if self.explore:
            action = self.learner.act(*self.history.window(), self.noise, self.noise_rng)
        else:
            action = self.policy_action(*self.history.window())
        self._last_action = action
        return action

    def policy_action(self, obs_hist: np.ndarray, act_hist: np.ndarray, mask: np.ndarray) -> np.ndarray:
        """The actor's deterministic action for one window (L, .) -- the decision AIT measures (the learner's
        ``eval_actor``: the EMA actor when ``actor_ema_tau`` > 0)."""
        return self.learner.act(obs_hist, act_hist, mask)

    # -- persistence ----------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        return {"learner": self.learner.state_dict(), "noise": self.noise.state_dict(),
                "noise_rng": self.noise_rng.bit_generator.state}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.learner.load_state_dict(state["learner"])
        self.noise.load_state_dict(state["noise"])
        self.noise_rng.bit_generator.state = state["noise_rng"]

    @classmethod
    def from_checkpoint(cls, path: str | Path, device: torch.device, obs_dim: int | None = None,
                        act_dim: int | None = None) -> Agent:
        """The trained agent of a checkpoint or a policy file (acting deterministically), checked against the
        env's sizes. A policy file restores the actor only: enough to act, not to go on learning."""
        state = load_checkpoint(path, obs_dim=obs_dim, act_dim=act_dim, policy_ok=True)
        config = apply_overrides(AgentConfig(), state["config"], f"{path} (config)")
        agent = cls(config, state["obs_dim"], state["act_dim"], device, seed=0)
        policy_file = state["format"] == POLICY_FORMAT
        try:
            if policy_file:
                agent.learner.load_actor(state["actor"])
            else:
                agent.load_state_dict(state["agent"])
        except (KeyError, RuntimeError, ValueError, TypeError) as exc:
            field = "actor" if policy_file else "agent"
            raise ConfigError(path, field, f"network weights matching the file's config ({exc})") from None
        return agent
