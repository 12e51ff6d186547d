"""What happened during an episode, as discrete events a person can read on a timeline.

The recorder stores these events, the ACMI writer turns them into Tacview
events and the MAVLink link into STATUSTEXT messages, so they are derived in
exactly one place: :class:`EventTracker`, from the env's ``info`` read through
the env contract (:mod:`~redcrl_jsbsim.env.contract`: its keys, the adapter's sectors).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

from redcrl_jsbsim.env import contract
from redcrl_jsbsim.env.sensing import SECTOR_NAMES
from redcrl_jsbsim.env.snapshot import threat_label

_TAKEOVER_TEXT: Mapping[str, str] = {
    "left_zone": "left the mission zone",
    "altitude": "left the altitude band",
    "diverged": "the simulation diverged",
    "time_limit": "time limit reached",
}


class EpisodeEvent(NamedTuple):
    """One event. ``kind``: stage, sector_enter, sector_leave, success, failure or takeover;
    ``threat``: a 0-based threat index or -1; ``sector``: a name from SECTOR_NAMES or ""."""

    step: int
    t_s: float
    kind: str
    text: str
    threat: int = -1
    sector: str = ""

    def to_json(self) -> dict[str, Any]:
        return self._asdict()

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> EpisodeEvent:
        return cls(
            step=int(data["step"]),
            t_s=float(data["t_s"]),
            kind=str(data["kind"]),
            text=str(data["text"]),
            threat=int(data.get("threat", -1)),
            sector=str(data.get("sector", "")),
        )


def stage_text(r_det_m: float, stage: int | None) -> str:
    prefix = f"Curriculum stage {stage}" if stage is not None else "Detection range"
    return f"{prefix}: R_det = {r_det_m:.0f} m"


class EventTracker:
    """Diff successive ``info`` dicts into events (sector membership, outcome).

    A threat moving from the front to the left sector yields two events (left
    front, entered left); the threats already in view at reset count as
    entering at step 0, so playing the events back rebuilds the sector contents.
    """

    def __init__(self) -> None:
        self._sectors = contract.NO_SECTORS
        self._adapter: contract.EnvAdapter | None = None

    def reset(self, adapter: contract.EnvAdapter, t_s: float, info: dict[str, Any],
              stage: int | None = None) -> list[EpisodeEvent]:
        """The events at reset of the env behind ``adapter`` (its sectors are read each step)."""
        self._sectors, self._adapter = contract.NO_SECTORS, adapter
        events = [EpisodeEvent(0, t_s, "stage", stage_text(contract.r_det_m(info), stage))]
        events += self._sector_events(0, t_s, adapter.sectors(info))
        return events

    def step(self, step: int, t_s: float, info: dict[str, Any]) -> list[EpisodeEvent]:
        events = self._sector_events(step, t_s, self._adapter.sectors(info))  # type: ignore[union-attr]
        reason = info.get(contract.REASON)
        if reason is not None:
            events.append(outcome_event(step, t_s, reason, contract.threat_index(info), info))
        return events

    def _sector_events(self, step: int, t_s: float, sectors: Sequence[int]) -> list[EpisodeEvent]:
        if sectors == self._sectors:  # the common case, checked first: this runs every step
            return []
        now = tuple(int(s) for s in sectors)
        left: list[EpisodeEvent] = []
        entered: list[EpisodeEvent] = []
        for name, before, after in zip(SECTOR_NAMES, self._sectors, now):
            if before == after:
                continue
            if before >= 0:
                text = f"{threat_label(before)} left the {name} sector"
                left.append(EpisodeEvent(step, t_s, "sector_leave", text, before, name))
            if after >= 0:
                text = f"{threat_label(after)} entered the {name} sector"
                entered.append(EpisodeEvent(step, t_s, "sector_enter", text, after, name))
        self._sectors = now  # type: ignore[assignment]
        return left + entered  # a threat moving between sectors leaves one before it enters the next


def outcome_event(step: int, t_s: float, reason: str, threat_index: int, info: dict[str, Any]) -> EpisodeEvent:
    """The closing event: success, failure (a threat's cutoff radius) or takeover (anything else)."""
    if reason == contract.SUCCESS:
        text = f"Success: target at {contract.distance_m(info):.0f} m, within R_det = {contract.r_det_m(info):.0f} m"
        return EpisodeEvent(step, t_s, "success", text)
    if reason == "threat":
        text = f"Failure: inside the cutoff radius of {threat_label(threat_index)}"
        return EpisodeEvent(step, t_s, "failure", text, threat_index)
    return EpisodeEvent(step, t_s, "takeover", f"Takeover: {_TAKEOVER_TEXT.get(reason, reason)}")
