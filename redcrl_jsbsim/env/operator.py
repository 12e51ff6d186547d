"""Operator edits: what a ground station may change in a running episode (the target, the threats).

An edit is checked against the episode when it is handed to
:meth:`~redcrl_jsbsim.env.lrgde.LRGDEEnv.edit` (a refusal raises
:class:`EditRefused` with a reason and changes nothing) and applied at the
next decision, before the aircraft moves, so the observation returned by
that ``step`` already sees it. The env logs every applied edit with the
decision it was applied at (``env.edits``); recordings store that log, and
re-simulation hands the same edits in at the same decisions, so an edited
episode replays bit for bit. Edits are plain values (:func:`edit_to_json` /
:func:`edit_from_json`), positions in the scenario's local ENU frame, metres.

- :class:`MoveTarget`: the target jumps to ``(e_m, n_m)`` and stays there
  (its own motion ends): the operator's new goal.
- :class:`SetThreats`: the threats become exactly ``threats`` (added, moved or
  removed at once; each stationary): the ground station's fence.

Pausing is not an edit: simulated time stands still while nobody calls
``step`` (the live command's pacer does that).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from redcrl_jsbsim.env.snapshot import SnapshotBuilder
from redcrl_jsbsim.scenario.fields import MAX_THREATS
from redcrl_jsbsim.world import Threat, World
from redcrl_jsbsim.world.motion import Stationary


class EditRefused(ValueError):
    """The episode cannot take an edit; ``str()`` is the reason (at most a STATUSTEXT's 50 characters)."""


class ThreatSpec(NamedTuple):
    """One threat as an operator sets it: centre (ENU metres), influence and cutoff radius (metres)."""

    e_m: float
    n_m: float
    influence_radius_m: float
    cutoff_radius_m: float


class MoveTarget(NamedTuple):
    """Move the target to ``(e_m, n_m)``; it stays there."""

    e_m: float
    n_m: float


class SetThreats(NamedTuple):
    """Replace every threat by ``threats`` (stationary)."""

    threats: tuple[ThreatSpec, ...]


EDIT_KINDS: dict[str, type] = {"move_target": MoveTarget, "set_threats": SetThreats}
_KIND_OF = {cls: name for name, cls in EDIT_KINDS.items()}


class Bounds(NamedTuple):
    """What an episode allows: the zone's half extents and where the UAV is now."""

    half_e_m: float
    half_n_m: float
    uav_e_m: float
    uav_n_m: float


def _check_point(e: float, n: float, bounds: Bounds, what: str) -> None:
    if not (math.isfinite(e) and math.isfinite(n)):
        raise EditRefused(f"{what}: position not finite")
    if abs(e) > bounds.half_e_m or abs(n) > bounds.half_n_m:
        raise EditRefused(f"{what} outside the zone")


def _check_move_target(edit: MoveTarget, bounds: Bounds) -> None:
    _check_point(edit.e_m, edit.n_m, bounds, "target")


def _check_set_threats(edit: SetThreats, bounds: Bounds) -> None:
    if len(edit.threats) > MAX_THREATS:
        raise EditRefused(f"{len(edit.threats)} threats: at most {MAX_THREATS}")
    for k, t in enumerate(edit.threats, 1):
        _check_point(t.e_m, t.n_m, bounds, f"threat {k}")
        if not (math.isfinite(t.cutoff_radius_m) and 0.0 < t.cutoff_radius_m <= t.influence_radius_m
                and math.isfinite(t.influence_radius_m)):
            raise EditRefused(f"threat {k}: need 0 < cutoff <= influence")
        if math.hypot(t.e_m - bounds.uav_e_m, t.n_m - bounds.uav_n_m) <= t.cutoff_radius_m:
            raise EditRefused(f"threat {k} would cover the UAV")


_CHECKS = {MoveTarget: _check_move_target, SetThreats: _check_set_threats}


def check_edit(edit: Any, bounds: Bounds) -> None:
    """EditRefused unless ``edit`` is a known edit the episode can take as a whole."""
    check = _CHECKS.get(type(edit))
    if check is None:
        raise EditRefused(f"unknown edit {type(edit).__name__}")
    check(edit, bounds)


def edited_world(world: World, edit: Any) -> World:
    """The world after ``edit`` (a new object: the env rebuilds what depends on it)."""
    if isinstance(edit, MoveTarget):
        return World(Stationary(edit.e_m, edit.n_m), world.threats)
    threats = [Threat(Stationary(t.e_m, t.n_m), t.influence_radius_m, t.cutoff_radius_m) for t in edit.threats]
    return World(world.target, threats)


def edit_to_json(edit: Any) -> dict[str, Any]:
    """A JSON object: ``{"kind": "move_target", "e_m": ..., "n_m": ...}`` or ``{"kind": "set_threats",
    "threats": [[e, n, influence, cutoff], ...]}``."""
    if isinstance(edit, SetThreats):
        return {"kind": "set_threats", "threats": [list(t) for t in edit.threats]}
    return {"kind": _KIND_OF[type(edit)], **edit._asdict()}


def edit_from_json(data: dict[str, Any]) -> Any:
    """The inverse of :func:`edit_to_json`; ValueError / KeyError / TypeError on anything else."""
    fields = {key: value for key, value in data.items() if key != "kind"}
    cls = EDIT_KINDS[data["kind"]]
    if cls is SetThreats:
        return SetThreats(tuple(ThreatSpec(*map(float, t)) for t in fields["threats"]))
    return cls(**{name: float(fields[name]) for name in cls._fields})


class OperatorEdits:
    """The env's side of operator edits (mixed into :class:`~redcrl_jsbsim.env.lrgde.LRGDEEnv`); ``edits`` is
    the episode's log of applied edits, ``(decision index, edit)``."""

    def _set_world(self, world: World) -> None:
        self._world = world
        self._threat_bounds = [self.potential_scale.threat_bounds(t.cutoff_radius_m, t.influence_radius_m)
                               for t in world.threats]
        self._snapshots = SnapshotBuilder(self._frame, world)

    def edit(self, edit: Any) -> None:
        """Hand in an operator edit (:mod:`redcrl_jsbsim.env.operator`: ``MoveTarget``, ``SetThreats``), applied
        at the next ``step`` before the aircraft moves. An edit the episode cannot take (outside the zone, a
        threat over the UAV, too many threats) raises ``EditRefused`` with the reason and changes nothing."""
        if self._state is None or self._world is None:
            raise RuntimeError("edit() before reset()")
        ue, un = self._frame.to_enu(self._state.lat_deg, self._state.lon_deg)
        half_e, half_n = (size / 2 for size in self._scenario.zone.size_m)
        check_edit(edit, Bounds(half_e, half_n, ue, un))
        self._pending.append(edit)

    def _apply_edits(self) -> None:
        world = self._world
        for edit in self._pending:
            world = edited_world(world, edit)  # type: ignore[arg-type]
            self.edits.append((self._steps, edit))
        self._pending = []
        self._set_world(world)  # type: ignore[arg-type]
