"""The paper's evaluation metrics (section 5.1.3), as pure functions of per-episode outcomes.

Inputs are *reported* successes: success against the scenario's own R_det
(an episode under an easier curriculum stage is not a success here; see
:mod:`redcrl_jsbsim.agent.curriculum`). Episodes are numbered from 1.

- DSR_e: successes among episodes max(1, e - N_DSR + 1) .. e, divided by N_DSR
  (the first N_DSR - 1 episodes count the missing ones as failures, as ADT does).
- LT: the first episode e with DSR_e >= CSR; None if never.
- CPP / CPS: mean / population standard deviation of DSR_e over e = LT .. end.
- PSR: max DSR_e over training.
- VSR: min DSR_e over e = LT .. end. Read literally ("the minimum during the whole
  course of training") VSR would be the DSR of the first episodes, 0 or 0.02 for
  every run; the paper compares VSR across settings (its Fig. 10), which only
  makes sense for the valley of the converged policy, so that is what this is.
  None if never converged.
- SR and AIT of test episodes come from :func:`redcrl_jsbsim.episodes.evaluation.summarize`; its 95 % interval
  from :func:`redcrl_jsbsim.episodes.evaluation.wilson_interval`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from redcrl_jsbsim.agent.curriculum import CSR, N_DSR


def dsr_curve(successes: Sequence[bool] | np.ndarray, window: int = N_DSR) -> np.ndarray:
    """DSR after each episode (float64, one per episode)."""
    if window < 1:
        raise ValueError(f"DSR window must be >= 1, got {window}")
    s = np.asarray(successes, dtype=bool).astype(np.int64)
    if s.ndim != 1:
        raise ValueError(f"successes must be one flag per episode, got shape {s.shape}")
    total = np.cumsum(s)
    before = np.concatenate([np.zeros(window, dtype=np.int64), total])[: s.size]
    return (total - before) / window


def learning_time(dsr: np.ndarray, csr: float = CSR) -> int | None:
    """LT: the 1-based episode at which DSR first reaches ``csr``, or None."""
    hits = np.flatnonzero(np.asarray(dsr) >= csr)
    return int(hits[0]) + 1 if hits.size else None


class TrainingMetrics(NamedTuple):
    """One training run's figures (rates in [0, 1]; None where the run never converged)."""

    episodes: int
    lt: int | None
    cpp: float | None
    cps: float | None
    psr: float
    vsr: float | None
    final_dsr: float
    lt_minutes: float | None = None
    """Training wall time at the end of episode LT (when the run's per-episode wall times are given)."""
    lt_updates: int | None = None
    """Learner updates made by the end of episode LT (when the run's per-episode counts are given)."""


def training_metrics(successes: Sequence[bool] | np.ndarray, window: int = N_DSR, csr: float = CSR,
                     wall_s: Sequence[float] | None = None, updates: Sequence[int] | None = None) -> TrainingMetrics:
    """LT, CPP, CPS, PSR, VSR and the last DSR of one run's reported successes; with the per-episode
    cumulative ``wall_s`` and ``updates`` of the run, also the minutes and updates it took to reach LT."""
    dsr = dsr_curve(successes, window)
    if dsr.size == 0:
        raise ValueError("training_metrics needs at least one episode")
    lt = learning_time(dsr, csr)
    converged = dsr[lt - 1 :] if lt is not None else None
    return TrainingMetrics(
        episodes=int(dsr.size),
        lt=lt,
        cpp=float(converged.mean()) if converged is not None else None,
        cps=float(converged.std()) if converged is not None else None,
        psr=float(dsr.max()),
        vsr=float(converged.min()) if converged is not None else None,
        final_dsr=float(dsr[-1]),
        lt_minutes=float(wall_s[lt - 1]) / 60.0 if lt is not None and wall_s is not None else None,
        lt_updates=int(updates[lt - 1]) if lt is not None and updates is not None else None,
    )


class Aggregate(NamedTuple):
    """Mean and population std over seeds of the runs where a figure exists."""

    mean: float | None
    std: float | None
    n: int
    """Runs that have the figure (e.g. reached CSR)."""
    of: int
    """Runs in total."""


def aggregate(values: Sequence[float | None]) -> Aggregate:
    """Mean +- std of the non-None ``values`` (seeds that never converged have no LT)."""
    present = np.array([v for v in values if v is not None], dtype=np.float64)
    if present.size == 0:
        return Aggregate(None, None, 0, len(values))
    return Aggregate(float(present.mean()), float(present.std()), int(present.size), len(values))
