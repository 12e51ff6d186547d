"""MFTE: multi-feature transition evaluation (REDCRL's replay, spec section 3 "AMFER").

p_i = w_LV f_LV(i) + w_DV f_DV(i) + w_IV f_IV(i) (+ eps so no transition is
starved), sampled with P(i) = p_i^alpha / sum_k p_k^alpha and IS weights
annealed like PER (:class:`PrioritizedReplay` supplies trees, weights, re-scoring).

- f_LV(i) = exp(k1 (delta_i - lambda)) if delta_i <= lambda else exp(k2 (lambda - delta_i)),
  delta_i = |TD error|, lambda = the curriculum factor (settable by the trainer: with
  ``AgentConfig.mfte_lambda_mode: stage`` it follows the ADT stage, see
  :func:`redcrl_jsbsim.agent.parts.curriculum_factor`); it peaks at 1 for delta = lambda.
- f_DV(i) = (N_max - N_i) / N_max, N_i = how often i was drawn (1 when N_max = 0).
- f_IV(i) = (r_i - r_min) / (r_max - r_min) (the authors' code; 1 when r_max = r_min).

A stored transition that was never evaluated is scored as if delta_i = lambda
(f_LV = 1, the peak) with N_i = 0 (f_DV = 1): like PER's max-priority rule, new
experience is drawn soon. That first score is computed when the buffer's
deferred tree writes are applied (before the next draw, see
:mod:`~redcrl_jsbsim.agent.replay.prioritized`).

Where the global quantities come from (they make every priority depend on the
whole buffer, which a sum tree cannot track exactly at O(log N) per update):

- N_max and r_min / r_max are recomputed **exactly** over the stored transitions
  at every full :meth:`rescore`.
- Between re-scores they are maintained **incrementally and only widen**: N_max
  is raised when a draw pushes a count above it, r_min / r_max when a new reward
  falls outside them. Overwritten transitions do not shrink them until the next
  re-score.
- A priority uses the values current when it is evaluated: a new transition's
  first score, after an update for the drawn transitions, or at a re-score for all. So between
  re-scores the priorities of transitions that were not drawn are stale with
  respect to N_max, the reward range and lambda; the trainer's
  ``rescore_every`` bounds that staleness.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from redcrl_jsbsim.agent.replay.prioritized import PrioritizedReplay
from redcrl_jsbsim.errors import ConfigError


def learning_value(delta: np.ndarray, lam: float, k1: float, k2: float) -> np.ndarray:
    """f_LV: rises as exp(k1 (delta - lam)) up to 1 at delta = lam, then falls as exp(k2 (lam - delta))."""
    delta = np.asarray(delta, dtype=np.float64)
    return np.where(delta <= lam, np.exp(k1 * (delta - lam)), np.exp(k2 * (lam - delta)))


def diversity(counts: np.ndarray, n_max: int) -> np.ndarray:
    """f_DV = (N_max - N_i) / N_max: 1 for never-drawn transitions, 0 for the most drawn."""
    counts = np.asarray(counts, dtype=np.float64)
    if n_max <= 0:
        return np.ones_like(counts)
    return (n_max - counts) / n_max


def intrinsic_value(reward: np.ndarray, r_min: float, r_max: float) -> np.ndarray:
    """f_IV = (r - r_min) / (r_max - r_min) in [0, 1]; 1 when all rewards are equal."""
    reward = np.asarray(reward, dtype=np.float64)
    if not r_max > r_min:
        return np.ones_like(reward)
    return np.clip((reward - r_min) / (r_max - r_min), 0.0, 1.0)


def mfte_priority(
    f_lv: np.ndarray, f_dv: np.ndarray, f_iv: np.ndarray, weights: tuple[float, float, float]
) -> np.ndarray:
    """p = w_LV f_LV + w_DV f_DV + w_IV f_IV."""
    w_lv, w_dv, w_iv = weights
    return w_lv * np.asarray(f_lv) + w_dv * np.asarray(f_dv) + w_iv * np.asarray(f_iv)


class MFTEReplay(PrioritizedReplay):
    """Prioritized sequence replay whose priority is the MFTE score (defaults: the authors' values)."""

    kind = "mfte"

    def __init__(
        self,
        *sizes: int,
        alpha: float = 0.3,
        beta0: float = 0.1,
        weights: tuple[float, float, float] = (1 / 3, 1 / 3, 1 / 3),
        k1: float = 1.0,
        k2: float = 1.0,
        curriculum_factor: float = 0.5,
        **prioritized: Any,
    ) -> None:
        """``sizes`` and ``prioritized``: the other arguments of :class:`PrioritizedReplay` (capacity, obs_dim,
        act_dim, history; beta_increment, eps, n_step, gamma), with MFTE's own defaults of alpha and beta0."""
        super().__init__(*sizes, alpha=alpha, beta0=beta0, **prioritized)
        weights = tuple(float(w) for w in weights)
        if len(weights) != 3 or not all(np.isfinite(w) and w >= 0 for w in weights) or sum(weights) <= 0:
            raise ConfigError(None, "weights", f"three finite weights >= 0 with a positive sum, got {weights!r}")
        for name, value in (("k1", k1), ("k2", k2)):
            if not np.isfinite(value) or value < 0:
                raise ConfigError(None, name, f"a finite number >= 0, got {value!r}")
        self.weights: tuple[float, float, float] = weights  # type: ignore[assignment]
        self.k1 = float(k1)
        self.k2 = float(k2)
        self.curriculum_factor = curriculum_factor
        self._counts = np.zeros(self.capacity, dtype=np.int64)
        self._n_max = 0
        self._r_min = np.inf
        self._r_max = -np.inf

    @property
    def curriculum_factor(self) -> float:
        """lambda: the |TD| at which f_LV peaks; applies to priorities evaluated from now on."""
        return self._lambda

    @curriculum_factor.setter
    def curriculum_factor(self, value: float) -> None:
        if not np.isfinite(value) or value < 0:
            raise ConfigError(None, "curriculum_factor", f"a finite number >= 0, got {value!r}")
        self._lambda = float(value)

    @property
    def n_max(self) -> int:
        return self._n_max

    @property
    def reward_range(self) -> tuple[float, float]:
        return self._r_min, self._r_max

    def factors(self, indices: np.ndarray, td_errors: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(f_LV, f_DV, f_IV) of ``indices`` for the given TD errors under the current globals (for logs and tests)."""
        slots = np.asarray(indices, dtype=np.int64)
        return (
            learning_value(np.abs(td_errors), self._lambda, self.k1, self.k2),
            diversity(self._counts[slots], self._n_max),
            intrinsic_value(self._reward[slots], self._r_min, self._r_max),
        )

    # ------------------------------------------------------------- priorities
    def _priorities(self, slots: np.ndarray, abs_td: np.ndarray) -> np.ndarray:
        return mfte_priority(*self.factors(slots, abs_td), self.weights) + self.eps

    def _new_priorities(self, slots: np.ndarray) -> np.ndarray:
        return self._priorities(slots, np.full(slots.shape, self._lambda))

    def _on_activate(self, slot: int) -> None:
        self._counts[slot] = 0
        self._widen(slot)
        super()._on_activate(slot)

    def _on_edit(self, slot: int) -> None:
        self._widen(slot)
        super()._on_edit(slot)

    def _widen(self, slot: int) -> None:
        reward = float(self._reward[slot])
        self._r_min = min(self._r_min, reward)
        self._r_max = max(self._r_max, reward)

    def _refresh_globals(self, live: np.ndarray) -> None:
        self._n_max = int(self._counts[live].max())
        self._r_min = float(self._reward[live].min())
        self._r_max = float(self._reward[live].max())

    def _draw(self, batch_size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        slots, weights = super()._draw(batch_size, rng)
        np.add.at(self._counts, slots, 1)
        self._n_max = max(self._n_max, int(self._counts[slots].max()))
        return slots, weights

    # ------------------------------------------------------------------ sizes
    @property
    def nbytes(self) -> int:
        return super().nbytes + self._counts.nbytes

    # ------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict[str, Any]:
        state = super().state_dict()
        filled = min(self._head, self.capacity)
        state["counts"] = self._counts[:filled].copy()
        state.update(weights=list(self.weights), k1=self.k1, k2=self.k2, curriculum_factor=self._lambda,
                     n_max=self._n_max, r_min=self._r_min, r_max=self._r_max)
        return state

    def _check_state(self, state: dict[str, Any]) -> None:
        super()._check_state(state)
        for key in ("counts", "weights", "k1", "k2", "curriculum_factor", "n_max", "r_min", "r_max"):
            if key not in state:
                raise ConfigError(None, f"replay.{key}", "present in the replay state (not an MFTE checkpoint?)")
        filled = min(int(state["head"]), self.capacity)
        if np.shape(state["counts"]) != (filled,):
            raise ConfigError(None, "replay.counts", f"shape {(filled,)}, got {np.shape(state['counts'])}")

    def _restore(self, state: dict[str, Any]) -> None:
        super()._restore(state)
        filled = min(self._head, self.capacity)
        self._counts[:filled] = np.asarray(state["counts"])
        self._counts[filled:] = 0
        self.weights = tuple(float(w) for w in state["weights"])  # type: ignore[assignment]
        self.k1 = float(state["k1"])
        self.k2 = float(state["k2"])
        self.curriculum_factor = float(state["curriculum_factor"])
        self._n_max = int(state["n_max"])
        self._r_min = float(state["r_min"])
        self._r_max = float(state["r_max"])
