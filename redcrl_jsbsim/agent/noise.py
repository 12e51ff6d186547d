"""Exploration noise added to the actor's (normalised, [-1, 1]) action while training.

Every process draws only from the ``np.random.Generator`` it is handed, so the
caller's single seeded stream decides every draw, and checkpoints the generator
with the run; the processes' own state (OU's value, the decayed sigma) is in
their ``state_dict``. Call ``reset()`` at every episode start and
``end_episode()`` after every episode.
"""

from __future__ import annotations

import math

from typing import Any

import numpy as np

from redcrl_jsbsim.errors import ConfigError


def _non_negative(name: str, value: float) -> float:
    if not np.isfinite(value) or value < 0:
        raise ConfigError(None, name, f"a finite number >= 0, got {value!r}")
    return float(value)


class ExplorationNoise:
    """Shared parts: a sigma, the per-episode hooks and a checked state_dict."""

    kind = ""
    _STATE: tuple[str, ...] = ("sigma",)

    def __init__(self, act_dim: int, sigma: float) -> None:
        if act_dim < 1:
            raise ConfigError(None, "act_dim", f"an integer >= 1, got {act_dim!r}")
        self.act_dim = int(act_dim)
        self._sigma = _non_negative("noise_sigma", sigma)

    @property
    def sigma(self) -> float:
        """Standard deviation of the next draw's random part."""
        return self._sigma

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        """Noise for one step, shape (act_dim,)."""
        raise NotImplementedError

    def reset(self) -> None:
        """Episode start."""

    def end_episode(self) -> None:
        """Episode end."""

    def state_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "sigma": self._sigma}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        if state.get("kind") != self.kind:
            raise ConfigError(None, "noise.kind", f"{self.kind!r} for this run, got {state.get('kind')!r}")
        for key in self._STATE:
            if key not in state:
                raise ConfigError(None, f"noise.{key}", "present in the noise state")
        sigma = state["sigma"]
        if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or not 0.0 <= sigma < math.inf:
            raise ConfigError(None, "noise.sigma", f"a finite number >= 0, got {sigma!r}")
        self._sigma = float(sigma)


class GaussianNoise(ExplorationNoise):
    """Independent N(0, sigma^2) per step and action dimension."""

    kind = "gaussian"

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return rng.normal(0.0, self._sigma, self.act_dim)


class OrnsteinUhlenbeckNoise(ExplorationNoise):
    """Temporally correlated noise x += -theta x + sigma N(0, 1) per step (unit time step), x = 0 at reset.

    The stationary standard deviation is sigma / sqrt(theta (2 - theta)).
    """

    kind = "ou"
    _STATE = ("sigma", "x")

    def __init__(self, act_dim: int, sigma: float = 0.2, theta: float = 0.15) -> None:
        super().__init__(act_dim, sigma)
        if not np.isfinite(theta) or not 0.0 < theta <= 1.0:
            raise ConfigError(None, "ou_theta", f"a mean-reversion rate in (0, 1] per step, got {theta!r}")
        self.theta = float(theta)
        self._x = np.zeros(self.act_dim)

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        self._x = self._x - self.theta * self._x + rng.normal(0.0, self._sigma, self.act_dim)
        return self._x.copy()

    def reset(self) -> None:
        self._x = np.zeros(self.act_dim)

    def state_dict(self) -> dict[str, Any]:
        return {**super().state_dict(), "x": self._x.copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        if np.shape(state.get("x")) != (self.act_dim,):
            raise ConfigError(None, "noise.x", f"shape ({self.act_dim},), got {np.shape(state.get('x'))}")
        super().load_state_dict(state)
        self._x = np.array(state["x"], dtype=np.float64)


class SigmaDecay:
    """Mixin for a noise class: sigma is divided by ``decay`` after every episode, down to ``sigma_min``.

    The authors' adaptive schedule (1.0 -> 0.01, / 1.001 per episode), restarted from the initial sigma every
    ``reset_every`` episodes when that is > 0 (the authors' code: every 200). Put it first in the bases so its
    ``end_episode`` and state hooks wrap the noise's own.
    """

    _DECAY_STATE = ("sigma_start", "episodes")

    def _init_decay(self, sigma_min: float, decay: float, reset_every: int) -> None:
        self.sigma_min = _non_negative("noise_sigma_min", sigma_min)
        if not np.isfinite(decay) or decay < 1.0:
            raise ConfigError(None, "noise_decay", f"a factor >= 1 (sigma is divided by it), got {decay!r}")
        if isinstance(reset_every, bool) or not isinstance(reset_every, int) or reset_every < 0:
            raise ConfigError(None, "noise_reset_every", f"an integer >= 0 (0 = never), got {reset_every!r}")
        self.decay = float(decay)
        self.reset_every = reset_every
        self._sigma_start = self._sigma  # type: ignore[attr-defined]
        self._episodes = 0

    def end_episode(self) -> None:
        super().end_episode()  # type: ignore[misc]
        self._episodes += 1
        # Closed form rather than repeated division: sigma depends on the episode count only.
        since_reset = self._episodes % self.reset_every if self.reset_every else self._episodes
        self._sigma = max(self.sigma_min, self._sigma_start / self.decay**since_reset)

    def state_dict(self) -> dict[str, Any]:
        return {**super().state_dict(), "sigma_start": self._sigma_start, "episodes": self._episodes}  # type: ignore[misc]

    def load_state_dict(self, state: dict[str, Any]) -> None:
        super().load_state_dict(state)  # type: ignore[misc]
        self._sigma_start = float(state["sigma_start"])
        self._episodes = int(state["episodes"])


class DecayingGaussianNoise(SigmaDecay, GaussianNoise):
    """Gaussian with the adaptive sigma schedule: the authors' exploration."""

    kind = "adaptive_gaussian"
    _STATE = ("sigma", *SigmaDecay._DECAY_STATE)

    def __init__(self, act_dim: int, sigma: float = 1.0, sigma_min: float = 0.01, decay: float = 1.001,
                 reset_every: int = 0) -> None:
        super().__init__(act_dim, sigma)
        self._init_decay(sigma_min, decay, reset_every)


class DecayingOUNoise(SigmaDecay, OrnsteinUhlenbeckNoise):
    """OU with the adaptive sigma schedule: correlated exploration that fades like the authors' Gaussian.

    The n_z autopilot low-passes its command (rise time about 2.5 s on the f16), so independent per-step
    noise hardly changes the flown path; OU noise with a correlation time of seconds does.
    """

    kind = "adaptive_ou"
    _STATE = ("sigma", "x", *SigmaDecay._DECAY_STATE)

    def __init__(self, act_dim: int, sigma: float = 0.2, theta: float = 0.15, sigma_min: float = 0.01,
                 decay: float = 1.001, reset_every: int = 0) -> None:
        super().__init__(act_dim, sigma, theta)
        self._init_decay(sigma_min, decay, reset_every)


#: Noise class by the name used in configs (``AgentConfig.noise``).
NOISE_KINDS: dict[str, type[ExplorationNoise]] = {
    GaussianNoise.kind: GaussianNoise,
    DecayingGaussianNoise.kind: DecayingGaussianNoise,
    OrnsteinUhlenbeckNoise.kind: OrnsteinUhlenbeckNoise,
    DecayingOUNoise.kind: DecayingOUNoise,
}
