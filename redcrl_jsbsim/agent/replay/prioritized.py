"""Proportional prioritized replay (PER, Schaul et al. 2016) over the sequence storage.

P(i) = p_i^alpha / sum_k p_k^alpha with p_i = |delta_i| + eps, drawn by a batched
sum-tree descent (independent draws, so the IS correction is exact); new
transitions get the largest priority seen so far. IS weights
w_j = (N P(j))^-beta / max_k w_k, the max over every stored transition (a min
tree holds the smallest P), so weights are <= 1 and do not depend on what else
was drawn. beta grows by ``beta_increment`` per ``sample()`` call up to 1.

Subclasses change what a priority is (:meth:`_priorities`, :meth:`_new_priorities`)
and keep the trees, the sampling and the re-scoring.

Tree writes from ``add()`` are deferred: ``add()`` only marks the slot dirty
(a scalar tree write would cost ~40 numpy calls per step) and before the next
read every dirty slot gets, in one vectorised batch, its new-transition priority
if it is sampleable and 0 otherwise. When that happens is fixed by the call
sequence (next draw / update / re-score, or every ``_MAX_DIRTY`` slots);
``state_dict()`` saves the dirty slots instead of applying them, so saving a
checkpoint cannot change what a run samples afterwards.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from redcrl_jsbsim.agent.replay.storage import SequenceReplay, TDErrorFn
from redcrl_jsbsim.agent.replay.sumtree import MinTree, SumTree
from redcrl_jsbsim.errors import ConfigError

#: Dirty slots kept before their leaves are written anyway (bounds memory between samples).
_MAX_DIRTY = 1024


class PrioritizedReplay(SequenceReplay):
    """Sum-tree sampling proportional to p_i^alpha with annealed importance-sampling weights."""

    kind = "prioritized"

    def __init__(
        self,
        capacity: int,
        obs_dim: int,
        act_dim: int,
        history: int = 1,
        *,
        alpha: float = 0.6,
        beta0: float = 0.4,
        beta_increment: float = 1e-4,
        eps: float = 1e-6,
        n_step: int = 1,
        gamma: float | None = None,
    ) -> None:
        super().__init__(capacity, obs_dim, act_dim, history, n_step=n_step, gamma=gamma)
        for name, value in (("alpha", alpha), ("beta0", beta0), ("beta_increment", beta_increment)):
            if not np.isfinite(value) or value < 0:
                raise ConfigError(None, name, f"a finite number >= 0, got {value!r}")
        if not np.isfinite(eps) or eps <= 0:
            raise ConfigError(None, "eps", f"a finite number > 0, got {eps!r}")
        self.alpha = float(alpha)
        self.beta = min(1.0, float(beta0))
        self.beta_increment = float(beta_increment)
        self.eps = float(eps)
        self._max_priority = 1.0
        self._sum = SumTree(self.capacity)
        self._min = MinTree(self.capacity)
        self._dirty: list[int] = []

    # ------------------------------------------------------------- priorities
    def _priorities(self, slots: np.ndarray, abs_td: np.ndarray) -> np.ndarray:
        """p_i (before alpha) of ``slots`` given their |TD| under the current networks."""
        return abs_td + self.eps

    def _new_priorities(self, slots: np.ndarray) -> np.ndarray:
        """p_i of transitions nobody has evaluated yet: the largest priority seen, so they are drawn soon."""
        return np.full(slots.shape, self._max_priority)

    def _refresh_globals(self, live: np.ndarray) -> None:
        """Hook run at the start of a full re-score with every live slot."""

    def _on_activate(self, slot: int) -> None:
        self._mark_dirty(slot)

    def _on_deactivate(self, slot: int) -> None:
        self._mark_dirty(slot)

    def _on_edit(self, slot: int) -> None:
        self._mark_dirty(slot)  # its target changed: scored again as a new transition

    def _mark_dirty(self, slot: int) -> None:
        self._dirty.append(slot)
        if len(self._dirty) >= _MAX_DIRTY:
            self._apply_dirty()

    def _apply_dirty(self) -> None:
        if self._dirty:
            slots = np.unique(np.asarray(self._dirty, dtype=np.int64))
            self._dirty = []
            live = self._sampleable[slots]
            leaves = np.zeros(slots.shape, dtype=np.float64)
            leaves[live] = self._new_priorities(slots[live]) ** self.alpha
            self._write_leaves(slots, leaves)

    def _write_leaves(self, slots: np.ndarray, leaves: np.ndarray) -> None:
        self._sum.update(slots, leaves)
        self._min.update(slots, np.where(leaves > 0.0, leaves, np.inf))

    def _rebuild_trees(self, leaves: np.ndarray) -> None:
        self._sum.rebuild(leaves)
        self._min.rebuild(np.where(leaves > 0.0, leaves, np.inf))

    def probabilities(self, indices: np.ndarray) -> np.ndarray:
        """P(i) of the given slots under the current priorities."""
        self._apply_dirty()
        return self._sum.leaves[np.asarray(indices, dtype=np.int64)] / self._sum.total

    # ---------------------------------------------------------------- sampling
    def _draw(self, batch_size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        self._apply_dirty()
        slots = self._sum.find(rng.random(batch_size) * self._sum.total)
        # (N P_j)^-beta / (N P_min)^-beta = (p_j^alpha / p_min^alpha)^-beta
        weights = (self._sum.leaves[slots] / self._min.min) ** (-self.beta)
        self.beta = min(1.0, self.beta + self.beta_increment)
        return slots, weights.astype(np.float32)

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        """Re-evaluate the priorities of just-trained transitions (Algorithm 2).

        Slots that stopped being sampleable since they were drawn are skipped. On
        duplicate indices the last value wins.
        """
        slots = np.asarray(indices, dtype=np.int64).ravel()
        abs_td = self._checked_td(td_errors, slots.size)
        live = self._sampleable[slots]
        slots, abs_td = slots[live], abs_td[live]
        if slots.size == 0:
            return
        self._apply_dirty()
        priorities = self._priorities(slots, abs_td)
        self._max_priority = max(self._max_priority, float(priorities.max()))
        self._write_leaves(slots, priorities**self.alpha)

    def rescore(self, td_error_fn: TDErrorFn, chunk_size: int = 4096) -> int:
        """Re-evaluate every stored transition with ``td_error_fn`` (batches of ``chunk_size``); returns the count.

        ``td_error_fn`` gets a :class:`SequenceBatch` (weights all ones) and
        returns the TD error per transition under the current networks. Sample
        counts are not changed: re-scoring is not sampling.
        """
        if chunk_size < 1:
            raise ValueError(f"rescore(): chunk_size must be >= 1, got {chunk_size}")
        self._apply_dirty()
        live = self._live_slots()
        if live.size == 0:
            return 0
        self._refresh_globals(live)
        leaves = np.zeros(self.capacity, dtype=np.float64)
        ones = np.ones(min(chunk_size, live.size), dtype=np.float32)
        for start in range(0, live.size, chunk_size):
            chunk = live[start : start + chunk_size]
            abs_td = self._checked_td(td_error_fn(self._assemble(chunk, ones[: chunk.size])), chunk.size)
            priorities = self._priorities(chunk, abs_td)
            self._max_priority = max(self._max_priority, float(priorities.max()))
            leaves[chunk] = priorities**self.alpha
        self._rebuild_trees(leaves)
        return int(live.size)

    @staticmethod
    def _checked_td(td_errors: np.ndarray, size: int) -> np.ndarray:
        td = np.abs(np.asarray(td_errors, dtype=np.float64).ravel())
        if td.size != size:
            raise ValueError(f"expected {size} TD errors, got {td.size}")
        if not np.isfinite(td).all():
            raise ValueError("TD errors must be finite (a diverged critic?)")
        return td

    # ------------------------------------------------------------------ sizes
    @property
    def nbytes(self) -> int:
        return super().nbytes + self._sum._tree.nbytes + self._min._tree.nbytes

    # ------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict[str, Any]:
        state = super().state_dict()
        filled = min(self._head, self.capacity)
        state["leaves"] = np.array(self._sum.leaves[:filled])
        state["dirty"] = np.asarray(self._dirty, dtype=np.int64)
        state.update(alpha=self.alpha, beta=self.beta, beta_increment=self.beta_increment, eps=self.eps,
                     max_priority=self._max_priority)
        return state

    _SCALARS = ("alpha", "beta", "beta_increment", "eps", "max_priority")

    def _check_state(self, state: dict[str, Any]) -> None:
        super()._check_state(state)
        for key in ("leaves", "dirty", *self._SCALARS):
            if key not in state:
                raise ConfigError(None, f"replay.{key}", "present in the replay state (not a prioritized checkpoint?)")
        filled = min(int(state["head"]), self.capacity)
        leaves = np.asarray(state["leaves"], dtype=np.float64)
        dirty = np.asarray(state["dirty"], dtype=np.int64)
        if dirty.ndim != 1 or (dirty.size and (dirty.min() < 0 or dirty.max() >= filled)):
            raise ConfigError(None, "replay.dirty", f"slot indices in [0, {filled})")
        if leaves.shape != (filled,) or not np.isfinite(leaves).all():
            raise ConfigError(None, "replay.leaves", f"{filled} finite priorities")
        settled = np.ones(filled, dtype=bool)
        settled[dirty] = False
        if not np.array_equal((leaves > 0)[settled], np.asarray(state["sampleable"], dtype=bool)[settled]):
            raise ConfigError(None, "replay.leaves", "a positive priority exactly for the stored transitions")

    def _restore(self, state: dict[str, Any]) -> None:
        super()._restore(state)
        filled = min(self._head, self.capacity)
        leaves = np.zeros(self.capacity, dtype=np.float64)
        leaves[:filled] = np.asarray(state["leaves"], dtype=np.float64)
        self.alpha = float(state["alpha"])
        self.beta = float(state["beta"])
        self.beta_increment = float(state["beta_increment"])
        self.eps = float(state["eps"])
        self._max_priority = float(state["max_priority"])
        self._dirty = [int(slot) for slot in state["dirty"]]
        self._rebuild_trees(leaves)
