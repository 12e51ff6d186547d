"""ADT: the adaptive dynamic termination curriculum over the detection range R_det (spec section 3).

Subtasks g_1..g_n use R_det from ``r_det_start`` (largest, easiest) down to
``r_det_final`` (the scenario's own), evenly spaced; difficulty
f(g_i) = (R_det_max - R_det_i) / (R_det_max - R_det_min). The stage DSR is the
number of successes among the last N_DSR episodes of the current stage divided
by N_DSR (missing episodes count as failures, so a stage can never be passed on
fewer than CSR * N_DSR successes). When it reaches CSR the curriculum moves to
the next stage and the window restarts, so a stage is never passed on the
previous stage's successes.

Reported figures (spec section 4) count success against the final R_det only:
an episode run under an easier stage is *not* a reported success. The reported
window never restarts. With one stage (:meth:`DetectionCurriculum.fixed`, for
presets without a curriculum) both figures coincide except for the restart.
"""

from __future__ import annotations

from collections import deque
from typing import Any, NamedTuple

import numpy as np

from redcrl_jsbsim.errors import ConfigError

#: Episodes in the DSR window (N_DSR) and the converged success rate (CSR), paper values.
N_DSR = 50
CSR = 0.8


class SuccessWindow:
    """Successes among the last ``size`` episodes, as a rate over ``size`` (not over the episodes seen)."""

    def __init__(self, size: int = N_DSR) -> None:
        if size < 1:
            raise ConfigError(None, "dsr_window", f"an integer >= 1, got {size}")
        self.size = int(size)
        self._outcomes: deque[bool] = deque(maxlen=self.size)
        self._successes = 0

    def record(self, success: bool) -> None:
        if len(self._outcomes) == self.size:
            self._successes -= self._outcomes[0]
        self._outcomes.append(bool(success))
        self._successes += bool(success)

    def clear(self) -> None:
        self._outcomes.clear()
        self._successes = 0

    @property
    def rate(self) -> float:
        return self._successes / self.size

    def state(self) -> list[bool]:
        return list(self._outcomes)

    def load(self, outcomes: list[bool]) -> None:
        self.clear()
        for outcome in outcomes:
            self.record(bool(outcome))


class EpisodeRecord(NamedTuple):
    """What recording one episode's outcome produced."""

    reported_success: bool
    """Success against the final R_det (counts towards the reported DSR, LT, CPP...)."""
    switched: bool
    """The curriculum moved to the next stage after this episode."""


class DetectionCurriculum:
    """R_det stages from ``r_det_start`` down to ``r_det_final``, advanced by the stage DSR."""

    def __init__(
        self,
        r_det_final: float,
        r_det_start: float | None = None,
        n_stages: int = 1,
        window: int = N_DSR,
        csr: float = CSR,
    ) -> None:
        if not np.isfinite(r_det_final) or r_det_final <= 0:
            raise ConfigError(None, "r_det_final", f"a detection range > 0 m, got {r_det_final!r}")
        r_det_start = r_det_final if r_det_start is None else r_det_start
        if not np.isfinite(r_det_start) or r_det_start < r_det_final:
            raise ConfigError(None, "r_det_start", f"a range >= the final R_det {r_det_final} m, got {r_det_start!r}")
        if n_stages < 1 or (n_stages > 1 and r_det_start == r_det_final):
            raise ConfigError(None, "n_stages", f"1, or >= 2 with r_det_start > r_det_final; got {n_stages}")
        if not 0.0 < csr <= 1.0:
            raise ConfigError(None, "csr", f"a number in (0, 1], got {csr!r}")
        self.stages: tuple[float, ...] = tuple(float(r) for r in np.linspace(r_det_start, r_det_final, n_stages))
        self.csr = float(csr)
        self._stage_window = SuccessWindow(window)
        self._reported_window = SuccessWindow(window)
        self._stage = 0
        self._episodes = 0

    @classmethod
    def fixed(cls, r_det: float, window: int = N_DSR, csr: float = CSR) -> DetectionCurriculum:
        """No curriculum: every episode uses ``r_det``; same figures and logs as ADT."""
        return cls(r_det, None, 1, window, csr)

    @property
    def n_stages(self) -> int:
        return len(self.stages)

    @property
    def stage(self) -> int:
        """Index of the current subtask (0 = easiest)."""
        return self._stage

    @property
    def r_det(self) -> float:
        """Detection range the next episode must use."""
        return self.stages[self._stage]

    @property
    def at_final_stage(self) -> bool:
        return self._stage == self.n_stages - 1

    @property
    def difficulty(self) -> float:
        """f(g_i) = (R_det_max - R_det_i) / (R_det_max - R_det_min) in [0, 1]; 1 for a single stage."""
        if self.n_stages == 1:
            return 1.0
        return (self.stages[0] - self.r_det) / (self.stages[0] - self.stages[-1])

    @property
    def stage_dsr(self) -> float:
        """DSR of the current stage's window (drives the switch)."""
        return self._stage_window.rate

    @property
    def reported_dsr(self) -> float:
        """DSR of success against the final R_det over the last N_DSR episodes (never restarts)."""
        return self._reported_window.rate

    @property
    def task_learned(self) -> bool:
        """At the final stage with :attr:`reported_dsr` >= CSR (LT is the first episode where it holds)."""
        return self.at_final_stage and self.reported_dsr >= self.csr

    @property
    def episodes(self) -> int:
        return self._episodes

    def record(self, success: bool) -> EpisodeRecord:
        """Record the outcome of an episode run at :attr:`r_det`; may move to the next stage."""
        reported = bool(success) and self.at_final_stage
        self._episodes += 1
        self._reported_window.record(reported)
        self._stage_window.record(bool(success))
        switched = not self.at_final_stage and self._stage_window.rate >= self.csr
        if switched:
            self._stage += 1
            self._stage_window.clear()
        return EpisodeRecord(reported, switched)

    def state_dict(self) -> dict[str, Any]:
        return {
            "stages": list(self.stages),
            "csr": self.csr,
            "window": self._stage_window.size,
            "stage": self._stage,
            "episodes": self._episodes,
            "stage_window": self._stage_window.state(),
            "reported_window": self._reported_window.state(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore :meth:`state_dict`; refuses one made for other stages, window or CSR."""
        for key, mine in (("stages", list(self.stages)), ("csr", self.csr), ("window", self._stage_window.size)):
            if key not in state:
                raise ConfigError(None, f"curriculum.{key}", "present in the curriculum state")
            if state[key] != mine:
                raise ConfigError(None, f"curriculum.{key}", f"{mine!r} for this run, got {state[key]!r}")
        stage = int(state["stage"])
        if not 0 <= stage < self.n_stages:
            raise ConfigError(None, "curriculum.stage", f"a stage in [0, {self.n_stages}), got {stage}")
        for key in ("stage_window", "reported_window"):
            if len(state[key]) > self._stage_window.size:
                raise ConfigError(None, f"curriculum.{key}", f"at most {self._stage_window.size} outcomes")
        self._stage_window.load(list(state["stage_window"]))
        self._reported_window.load(list(state["reported_window"]))
        self._stage = stage
        self._episodes = int(state["episodes"])
