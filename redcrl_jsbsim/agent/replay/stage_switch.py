"""Stored successes and what an ADT stage switch does with them (``AgentConfig.stage_switch``).

An ADT episode succeeds when the UAV comes within the stage's R_det of the target. After a switch to a
smaller R_det, a stored success that ended farther out than the new R_det is no longer a success of the
task being learned: its last step is still terminal with the success bonus, while the same situation now
continues. Its target contradicts the new stage's until the ring overwrites it, and with n-step returns so
do the targets of the ``n_step - 1`` steps before it, whose sums read that step.

Every buffer keeps a :class:`SuccessLedger` with the absolute position and the final distance of each
stored step that ended an episode in success (recorded by ``add(..., success_distance_m=...)``; it changes
nothing that is sampled). :func:`settle_successes` acts on the ledger's entries farther than the current
R_det:

- ``keep``: nothing (the paper: "the old transitions collected under the previous subtask objective are
  retained in the experience memory"); the ledger is not even read.
- ``relabel``: the success step becomes a cut-off: not terminated but truncated (n-step sums stop there and
  the target bootstraps from its final observation, as after a time limit), its reward less the success
  bonus. The transitions whose returns read it get the new-transition priority (prioritized samplers), so
  they are re-evaluated soon; the rest of the buffer keeps its priorities until the next re-score.
- ``retire``: the success step and the ``n_step - 1`` steps before it can no longer be sampled. The rest of
  the episode stays: its targets bootstrap from states that are valid under the new R_det too.

The trainer calls :func:`settle_successes` after every booked episode, so a success that a rollout worker
played under the old R_det and delivered after the switch is handled too. Buffers restored from a
checkpoint written before the ledger existed start with an empty one: their successes are kept.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np

from redcrl_jsbsim.errors import ConfigError


class SuccessLedger:
    """(absolute position, final distance in m) of every stored step that ended an episode in success, in the
    order they were stored."""

    def __init__(self) -> None:
        self._position: deque[int] = deque()
        self._distance: deque[float] = deque()

    def __len__(self) -> int:
        return len(self._position)

    def record(self, position: int, distance_m: float, oldest: int) -> None:
        """Add one success; entries older than ``oldest`` (overwritten by the ring) are dropped."""
        while self._position and self._position[0] < oldest:
            self._position.popleft()
            self._distance.popleft()
        self._position.append(int(position))
        self._distance.append(float(distance_m))

    def take_beyond(self, r_det_m: float, oldest: int) -> list[int]:
        """Positions of the stored successes farther than ``r_det_m``, removed from the ledger together with
        the entries older than ``oldest`` (overwritten by the ring)."""
        taken, kept = [], []
        for position, distance in zip(self._position, self._distance):
            if position >= oldest:
                (taken if distance > r_det_m else kept).append((position, distance))
        self._position = deque(p for p, _ in kept)
        self._distance = deque(d for _, d in kept)
        return [p for p, _ in taken]

    def state(self, oldest: int) -> dict[str, np.ndarray]:
        """The entries still stored (``oldest`` on), for the replay's checkpoint; changes nothing."""
        live = [i for i, p in enumerate(self._position) if p >= oldest]
        return {"success_position": np.asarray([self._position[i] for i in live], dtype=np.int64),
                "success_distance": np.asarray([self._distance[i] for i in live], dtype=np.float64)}

    def load(self, state: dict[str, Any]) -> None:
        """Restore :meth:`state` from a replay state; one without it (older checkpoints) gives an empty ledger."""
        position = np.asarray(state.get("success_position", ()), dtype=np.int64).ravel()
        distance = np.asarray(state.get("success_distance", ()), dtype=np.float64).ravel()
        if position.shape != distance.shape or not np.isfinite(distance).all():
            raise ConfigError(None, "replay.success_distance", f"one finite distance per success_position "
                              f"({position.size}), got {distance.size} values")
        self._position = deque(position.tolist())
        self._distance = deque(distance.tolist())


class StageSwitchEdits:
    """The edits :func:`settle_successes` makes, mixed into
    :class:`~redcrl_jsbsim.agent.replay.storage.SequenceReplay` (they work on its per-slot arrays)."""

    capacity: int
    n_step: int
    successes: SuccessLedger
    _head: int
    _episode_start: np.ndarray
    _terminated: np.ndarray
    _truncated: np.ndarray
    _reward: np.ndarray
    _sampleable: np.ndarray
    _set_sampleable: Callable[[int, bool], None]

    def _on_edit(self, slot: int) -> None:
        """Hook: what ``slot``'s target is built from changed (:meth:`cut`); samplers re-evaluate it."""

    @property
    def oldest_position(self) -> int:
        """Absolute position of the oldest frame still stored."""
        return max(0, self._head - self.capacity)

    def reaching(self, position: int) -> np.ndarray:
        """Positions of the stored transitions whose n-step returns read the episode's last step ``position``."""
        first = max(position - self.n_step + 1, int(self._episode_start[position % self.capacity]),
                    self.oldest_position)
        return np.arange(first, position + 1, dtype=np.int64)

    def cut(self, position: int, reward_change: float) -> None:
        """Make the terminated step at ``position`` a cut-off (truncated: sums stop, targets bootstrap) and add
        ``reward_change`` to its reward; the transitions whose returns read it are re-evaluated (:meth:`_on_edit`)."""
        slot = position % self.capacity
        if not self._terminated[slot] or not self.oldest_position <= position <= self._head - 2:
            raise ValueError(f"cut(): position {position} is not a stored terminated step")
        self._terminated[slot], self._truncated[slot] = False, True
        self._reward[slot] += np.float32(reward_change)
        for p in self.reaching(position):
            self._on_edit(int(p % self.capacity))

    def retire(self, positions: np.ndarray) -> None:
        """Stop the transitions at ``positions`` from being sampled (their frames stay, for the windows)."""
        for slot in np.asarray(positions, dtype=np.int64) % self.capacity:
            if self._sampleable[slot]:
                self._set_sampleable(int(slot), False)


#: What a stage switch does to one stored success at ``position`` (given the success bonus), by mode;
#: ``keep`` does nothing and leaves the ledger unread.
_SETTLE: dict[str, Callable[[StageSwitchEdits, int, float], None] | None] = {
    "keep": None,
    "relabel": lambda replay, position, bonus: replay.cut(position, -bonus),
    "retire": lambda replay, position, bonus: replay.retire(replay.reaching(position)),
}


def settle_successes(replay: StageSwitchEdits, r_det_m: float, mode: str, bonus: float) -> int:
    """Apply ``mode`` to the stored successes farther than ``r_det_m``; returns how many were handled."""
    if mode not in _SETTLE:
        raise ValueError(f"stage_switch must be keep, relabel or retire, got {mode!r}")
    settle = _SETTLE[mode]
    if settle is None:
        return 0
    positions = replay.successes.take_beyond(r_det_m, replay.oldest_position)
    for position in positions:
        settle(replay, position, bonus)
    return len(positions)
