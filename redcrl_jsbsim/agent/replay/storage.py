"""Sequence replay: every step stored once, history windows assembled by index when sampling.

Layout. The buffer is one FIFO ring of *frames*. A frame holds an observation
and, when it is a stored transition, the action taken from it, the reward and
the terminated / truncated flags. Each episode of T steps occupies T + 1
consecutive frames: its T transitions and the final next observation, which is
stored once as a frame that is never sampled. The next observation of every
other transition is simply the following frame. So per step the buffer holds one
observation, not the 2 x N_o observations of a window copy (see
``bench/replay.py`` for the bytes).

Windows. A sampled transition's windows are built by
:func:`redcrl_jsbsim.agent.history.gather_windows`, the same function acting
uses, from the frame positions and the position where its episode started.

Overwriting. The ring overwrites its oldest frame (FIFO). This is a deliberate
deviation from the authors' code, which overwrites the transition that is most
sampled and has the smallest TD error: windows are contiguous runs of frames,
and punching a hole in the middle of an episode would silently corrupt the
histories of the up to N_o - 1 transitions after it. A transition whose window
would reach back into an overwritten frame stops being sampleable at that moment
(it is at most N_o - 2 steps from being overwritten itself).

N-step returns. With ``n_step`` = n > 1 a sampled transition's reward is the
discounted sum over up to n steps of its own episode, read from the following
frames by index (nothing extra is stored; :mod:`~redcrl_jsbsim.agent.replay.returns`).

Stage switches. ``successes`` records where stored episodes ended in success and
how far from the target; :mod:`~redcrl_jsbsim.agent.replay.stage_switch` relabels
or retires the successes an ADT switch made stale.

``capacity`` counts frames, i.e. transitions plus one final observation per
stored episode.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from redcrl_jsbsim.agent.history import gather_windows
from redcrl_jsbsim.agent.replay.batch import SequenceBatch
from redcrl_jsbsim.agent.replay.returns import n_step_returns
from redcrl_jsbsim.agent.replay.stage_switch import StageSwitchEdits, SuccessLedger
from redcrl_jsbsim.errors import ConfigError

#: A TD-error callback for re-scoring: batch -> |TD| (or signed TD) per transition, shape (B,).
TDErrorFn = Callable[[SequenceBatch], np.ndarray]


class SequenceReplay(StageSwitchEdits):
    """Uniform sampling over the stored transitions; the base of the prioritized samplers."""

    kind = "uniform"

    def __init__(self, capacity: int, obs_dim: int, act_dim: int, history: int = 1, *,
                 n_step: int = 1, gamma: float | None = None) -> None:
        for name, value, low in (("obs_dim", obs_dim, 1), ("act_dim", act_dim, 1), ("history", history, 1),
                                 ("n_step", n_step, 1)):
            if not isinstance(value, (int, np.integer)) or value < low:
                raise ConfigError(None, name, f"an integer >= {low}, got {value!r}")
        if n_step > 1 and (gamma is None or not 0.0 < gamma <= 1.0):
            raise ConfigError(None, "gamma", f"a discount in (0, 1] to sum {n_step}-step returns with, got {gamma!r}")
        if not isinstance(capacity, (int, np.integer)) or capacity < history + 2:
            raise ConfigError(None, "capacity", f"an integer >= history + 2 = {history + 2}, got {capacity!r}")
        self.capacity = int(capacity)
        self.obs_dim = int(obs_dim)
        self.act_dim = int(act_dim)
        self.history = int(history)
        self.n_step = int(n_step)
        self.gamma = None if gamma is None else float(gamma)
        c = self.capacity
        self._obs = np.zeros((c, self.obs_dim), dtype=np.float32)
        self._action = np.zeros((c, self.act_dim), dtype=np.float32)
        self._reward = np.zeros(c, dtype=np.float32)
        self._terminated = np.zeros(c, dtype=bool)
        self._truncated = np.zeros(c, dtype=bool)
        self._episode_start = np.zeros(c, dtype=np.int64)
        """Absolute step position of the first frame of the frame's episode."""
        self._sampleable = np.zeros(c, dtype=bool)
        self._head = 0
        """Absolute position of the next frame to write (= frames written so far)."""
        self._open = False
        """True while the last frame written is the next observation of an unfinished episode."""
        self._episode_first = 0
        self._count = 0
        self.successes = SuccessLedger()
        """Where stored episodes ended in success, and at what distance (for ADT stage switches)."""

    # ------------------------------------------------------------------ writing
    def add(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
        *,
        success_distance_m: float | None = None,
    ) -> None:
        """Store one step. Call in episode order; a step after a terminated/truncated one starts a new episode.
        ``success_distance_m``: the final distance to the target of a step that ended the episode in success."""
        obs = self._vector(obs, self.obs_dim, "obs")
        action = self._vector(action, self.act_dim, "action")
        next_obs = self._vector(next_obs, self.obs_dim, "next_obs")
        if not (math.isfinite(reward) and np.isfinite(obs).all() and np.isfinite(action).all()
                and np.isfinite(next_obs).all()):
            raise ValueError(f"add(): obs, action, reward and next_obs must be finite, got {obs}, {action}, "
                             f"{reward!r}, {next_obs}")
        if success_distance_m is not None and not (math.isfinite(success_distance_m) and success_distance_m >= 0):
            raise ValueError(f"add(): success_distance_m must be a distance >= 0 (m), got {success_distance_m!r}")
        if self._open:
            if not (obs == self._obs[(self._head - 1) % self.capacity]).all():
                raise ValueError(
                    "add(): obs does not continue the episode: the previous step was neither terminated nor "
                    "truncated, so obs must equal that step's next_obs"
                )
        else:
            self._episode_first = self._head
            self._write_frame(obs)
        slot = (self._head - 1) % self.capacity
        self._action[slot] = action
        self._reward[slot] = reward
        self._terminated[slot] = terminated
        self._truncated[slot] = truncated
        self._write_frame(next_obs)
        self._open = not (terminated or truncated)
        if terminated and success_distance_m is not None:
            self.successes.record(self._head - 2, success_distance_m, self.oldest_position)
        self._set_sampleable(slot, True)

    def add_episode(self, obs: np.ndarray, actions: np.ndarray, rewards: np.ndarray, terminated: bool,
                    truncated: bool, *, success_distance_m: float | None = None) -> None:
        """Store a whole episode played elsewhere (a rollout worker): ``obs`` (T + 1, obs_dim) with the final
        next observation, ``actions`` (T, act_dim), ``rewards`` (T,), the last step's flags and, for a success,
        the final distance. Episodes from many sources arrive whole, so none is ever interleaved with another;
        an open episode is an error."""
        if self._open:
            raise ValueError("add_episode(): the last episode added step by step is still open")
        if not (len(obs) == len(actions) + 1 == len(rewards) + 1 >= 2) or not (terminated or truncated):
            raise ValueError(f"add_episode(): T + 1 observations for T >= 1 actions and rewards of an ended "
                             f"episode, got {len(obs)}, {len(actions)}, {len(rewards)}, {terminated=}, {truncated=}")
        last = len(actions) - 1
        for t in range(len(actions)):
            self.add(obs[t], actions[t], float(rewards[t]), obs[t + 1], terminated and t == last,
                     truncated and t == last, success_distance_m=success_distance_m if t == last else None)

    @staticmethod
    def _vector(value: np.ndarray, dim: int, name: str) -> np.ndarray:
        array = np.asarray(value, dtype=np.float32)
        if array.shape != (dim,):
            raise ValueError(f"add(): {name} must have shape ({dim},), got {array.shape}")
        return array

    def _write_frame(self, obs: np.ndarray) -> None:
        """Append one frame at ``_head``, retiring what the overwritten frame leaves without history."""
        c = self.capacity
        slot = self._head % c
        lost_was_episode_start = self._head >= c and self._episode_start[slot] == self._head - c
        if self._sampleable[slot]:
            self._set_sampleable(slot, False)
        self._obs[slot] = obs
        self._episode_start[slot] = self._episode_first
        self._head += 1
        if self._head > c and self.history > 1:
            oldest = self._head - c
            # Windows that started exactly at the lost frame now reach outside the ring. They are the step
            # whose window's first step was the lost frame and, if the lost frame began an episode, the
            # first history - 1 steps of that episode.
            first_candidate = oldest if lost_was_episode_start else oldest + self.history - 2
            for position in range(first_candidate, oldest + self.history - 1):
                s = position % c
                if self._sampleable[s] and self._episode_start[s] < oldest:
                    self._set_sampleable(s, False)

    def _set_sampleable(self, slot: int, value: bool) -> None:
        self._sampleable[slot] = value
        self._count += 1 if value else -1
        if value:
            self._on_activate(slot)
        else:
            self._on_deactivate(slot)

    def _on_activate(self, slot: int) -> None:
        """Hook: ``slot`` just became a sampleable transition."""

    def _on_deactivate(self, slot: int) -> None:
        """Hook: ``slot`` can no longer be sampled."""

    # ----------------------------------------------------------------- sampling
    def __len__(self) -> int:
        """Sampleable transitions stored."""
        return self._count

    def sample(self, batch_size: int, rng: np.random.Generator) -> SequenceBatch:
        """``batch_size`` transitions (with replacement) and their windows."""
        if batch_size < 1:
            raise ValueError(f"sample(): batch_size must be >= 1, got {batch_size}")
        if self._count == 0:
            raise ValueError("sample(): the replay buffer holds no transitions yet")
        slots, weights = self._draw(int(batch_size), rng)
        return self._assemble(slots, weights)

    def _draw(self, batch_size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """Uniform over sampleable slots by rejection: exact, and final frames are a small fraction."""
        filled = min(self._head, self.capacity)
        slots = rng.integers(0, filled, size=batch_size, dtype=np.int64)
        redraw = ~self._sampleable[slots]
        while redraw.any():
            slots[redraw] = rng.integers(0, filled, size=int(redraw.sum()), dtype=np.int64)
            redraw = ~self._sampleable[slots]
        return slots, np.ones(batch_size, dtype=np.float32)

    def _positions(self, slots: np.ndarray) -> np.ndarray:
        """Absolute step position of the frame in each slot."""
        newest = self._head - 1
        return newest - (newest - slots) % self.capacity

    def _assemble(self, slots: np.ndarray, weights: np.ndarray) -> SequenceBatch:
        position = self._positions(slots)
        first = self._episode_start[slots]
        now = gather_windows(self._obs, self._action, position, first, self.history)
        reward, steps, last = n_step_returns(self._reward, self._terminated, self._truncated, position, self.n_step,
                                             self.gamma, self._head)
        end = last % self.capacity
        nxt = gather_windows(self._obs, self._action, last + 1, first, self.history)
        return SequenceBatch(
            obs_hist=now.obs,
            act_hist=now.act,
            mask=now.mask,
            action=self._action[slots],
            reward=reward,
            n_steps=steps,
            next_obs_hist=nxt.obs,
            next_act_hist=nxt.act,
            next_mask=nxt.mask,
            terminated=self._terminated[end],
            truncated=self._truncated[end],
            weights=weights,
            indices=slots,
        )

    def _live_slots(self) -> np.ndarray:
        return np.flatnonzero(self._sampleable)

    # ------------------------------------------------------- priorities (no-ops)
    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        """Uniform sampling keeps no priorities; accepted so every sampler is driven the same way."""

    def rescore(self, td_error_fn: TDErrorFn, chunk_size: int = 4096) -> int:
        """Uniform sampling has nothing to re-score: returns 0 without calling ``td_error_fn``."""
        return 0

    # ----------------------------------------------------------------- sizes
    @property
    def nbytes(self) -> int:
        """Bytes held by the per-slot arrays."""
        return sum(a.nbytes for a in (self._obs, self._action, self._reward, self._terminated, self._truncated,
                                      self._episode_start, self._sampleable))

    @property
    def bytes_per_slot(self) -> float:
        """Stored bytes per frame (a transition, or an episode's final observation)."""
        return self.nbytes / self.capacity

    # ------------------------------------------------------------ checkpoints
    _ARRAYS = ("obs", "action", "reward", "terminated", "truncated", "episode_start", "sampleable")

    def state_dict(self) -> dict[str, Any]:
        """numpy arrays (filled part only) and plain scalars; the caller keeps the RNG state."""
        filled = min(self._head, self.capacity)
        state: dict[str, Any] = {
            "kind": self.kind,
            "capacity": self.capacity,
            "obs_dim": self.obs_dim,
            "act_dim": self.act_dim,
            "history": self.history,
            "head": self._head,
            "open": self._open,
            "episode_first": self._episode_first,
        }
        for name in self._ARRAYS:
            state[name] = getattr(self, f"_{name}")[:filled].copy()
        state.update(self.successes.state(self.oldest_position))
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore :meth:`state_dict`; refuses (changing nothing) one made for another sampler, size or history."""
        self._check_state(state)
        self._restore(state)

    def _check_state(self, state: dict[str, Any]) -> None:
        """Raise ConfigError unless ``state`` fits this buffer; runs before anything is changed."""
        required = ("kind", "capacity", "obs_dim", "act_dim", "history", "head", "open", "episode_first")
        for key in (*required, *self._ARRAYS):
            if key not in state:
                raise ConfigError(None, f"replay.{key}", "present in the replay state (not a replay checkpoint?)")
        for key in ("kind", "capacity", "obs_dim", "act_dim", "history"):
            if state[key] != getattr(self, key):
                raise ConfigError(None, f"replay.{key}", f"{getattr(self, key)!r} for this buffer, got {state[key]!r}")
        filled = min(int(state["head"]), self.capacity)
        for name in self._ARRAYS:
            expected = (filled,) + getattr(self, f"_{name}").shape[1:]
            if np.shape(state[name]) != expected:
                raise ConfigError(None, f"replay.{name}", f"shape {expected}, got {np.shape(state[name])}")

    def _restore(self, state: dict[str, Any]) -> None:
        self.successes.load(state)  # first: it is the one part that can still refuse the state
        filled = min(int(state["head"]), self.capacity)
        for name in self._ARRAYS:
            target = getattr(self, f"_{name}")
            target[:filled] = np.asarray(state[name])
            target[filled:] = 0
        self._head = int(state["head"])
        self._open = bool(state["open"])
        self._episode_first = int(state["episode_first"])
        self._count = int(self._sampleable.sum())
