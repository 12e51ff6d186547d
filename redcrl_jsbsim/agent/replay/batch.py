"""The typed batch every replay buffer returns (contract in docs/ARCHITECTURE.md)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class SequenceBatch(NamedTuple):
    """B transitions, each with the history windows of its observation and next observation.

    Windows are left-padded; ``act_hist[:, j]`` is the action that led to
    ``obs_hist[:, j]`` (zero at window position 0, at an episode's first
    observation and in padding; see :mod:`redcrl_jsbsim.agent.history`).
    """

    obs_hist: np.ndarray
    """(B, L, obs_dim) float32."""
    act_hist: np.ndarray
    """(B, L, act_dim) float32."""
    mask: np.ndarray
    """(B, L) bool, True = real step."""
    action: np.ndarray
    """(B, act_dim) float32, the action taken at the window's last step."""
    reward: np.ndarray
    """(B,) float32: r_t, or with n-step returns sum_k gamma^k r_t+k over the ``n_steps`` steps."""
    n_steps: np.ndarray
    """(B,) int64, steps in ``reward`` (1 for one-step transitions): the target bootstraps with gamma ** n_steps."""
    next_obs_hist: np.ndarray
    """(B, L, obs_dim) float32, the window ``n_steps`` steps later (ends at the observation bootstrapped from)."""
    next_act_hist: np.ndarray
    """(B, L, act_dim) float32; its last entry is ``action``."""
    next_mask: np.ndarray
    """(B, L) bool."""
    terminated: np.ndarray
    """(B,) bool: the MDP ended at the last step summed (no bootstrap)."""
    truncated: np.ndarray
    """(B,) bool: cut off by a time limit at the last step summed (bootstrap)."""
    weights: np.ndarray
    """(B,) float32 importance-sampling weights, ones for uniform sampling."""
    indices: np.ndarray
    """(B,) int64 buffer slots, for ``update_priorities``."""
