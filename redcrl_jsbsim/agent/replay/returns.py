"""N-step returns read from the stored steps by index (nothing extra is stored).

With ``n_step`` = n > 1 a sampled transition's reward is the discounted sum
r_t + gamma r_t+1 + ... over up to n steps of its own episode, read from the
frames that follow it in the ring. The sum stops early at the episode's end (a
terminated or truncated step; a stage-switch relabel makes a success step
truncated, see :mod:`~redcrl_jsbsim.agent.replay.stage_switch`) or at the newest
stored step of an unfinished one; ``n_steps`` says how many steps it holds, the
next windows end after the last of them, and ``terminated`` / ``truncated`` are
that last step's flags, so the learner bootstraps with gamma ** n_steps unless
the episode terminated inside the sum. n = 1 is the plain one-step transition.
"""

from __future__ import annotations

import numpy as np


def n_step_returns(reward: np.ndarray, terminated: np.ndarray, truncated: np.ndarray, position: np.ndarray,
                   n_step: int, gamma: float | None, head: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(discounted reward over up to ``n_step`` steps, steps summed, position of the last step summed) of the
    transitions at absolute ``position`` in a ring of per-slot arrays; ``head`` is the next position to write.

    The sum stops after a terminated or truncated step (the episode's end, or a cut-off that bootstraps) and
    before the newest frame (always an observation, never a transition). n = 1 gives the stored reward itself
    (float32 -> float64 -> float32 is exact).
    """
    c = reward.shape[0]
    slots = position % c
    total = reward[slots].astype(np.float64)
    last = position.copy()
    steps = np.ones(position.shape, dtype=np.int64)
    going = ~(terminated[slots] | truncated[slots])
    scale = 1.0
    for k in range(1, n_step):
        scale *= gamma  # type: ignore[operator]
        step = position + k
        going &= step <= head - 2
        s = step[going] % c
        total[going] += scale * reward[s]
        last[going] = step[going]
        steps[going] += 1
        going[going] = ~(terminated[s] | truncated[s])
    return total.astype(np.float32), steps, last
