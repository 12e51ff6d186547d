"""The ground station's handle on a running episode: what the MAVLink link reads and changes.

The link's mission protocol and commands talk to an :class:`EnvOperator`,
which turns latitude / longitude into the env's operator edits
(:mod:`redcrl_jsbsim.env.operator`) and holds the live run's switches: pause,
the hold mode (the policy is set aside and the autopilot circles), and a
request for the next episode. A read-only operator (``evaluate.py --mavlink``)
answers downloads and refuses every change.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from redcrl_jsbsim.env.contract import adapter_for
from redcrl_jsbsim.env.operator import EditRefused, MoveTarget, SetThreats, ThreatSpec
from redcrl_jsbsim.world import LocalFrame

MODES: dict[int, str] = {0: "POLICY", 1: "HOLD"}
"""Custom modes (HEARTBEAT ``custom_mode``, SET_MODE / MAV_CMD_DO_SET_MODE param 2)."""
HOLD = 1


class FenceCircle(NamedTuple):
    """One threat as a circular exclusion fence: centre (degrees), cutoff and influence radius (metres)."""

    lat_deg: float
    lon_deg: float
    radius_m: float
    influence_m: float


class MissionView(NamedTuple):
    """The target (the mission's one waypoint) and the threats (the fence) as the ground station sees them."""

    target_lat_deg: float
    target_lon_deg: float
    target_alt_m: float
    fence: tuple[FenceCircle, ...]


class EnvOperator:
    """Bridges the link to the env of the current episode (``attach`` at every reset)."""

    def __init__(self, writable: bool = True) -> None:
        self.writable = writable
        self.paused = False
        self.mode = 0
        self.restart_requested = False
        self.changes = 0
        """Edits taken so far (the link announces the new mission / fence when it moves)."""
        self._env: Any = None
        self._frame: LocalFrame | None = None
        self._preview: MissionView | None = None
        self._influence_ratio = 1.0

    @property
    def hold(self) -> bool:
        """Whether the HOLD mode is on (the policy set aside)."""
        return self.mode == HOLD

    def attach(self, env: Any) -> None:
        """Act on ``env``'s current episode (called at every reset)."""
        core = adapter_for(env).world()
        snapshot = core.snapshot()
        self._env, self._frame = core, LocalFrame(snapshot.ref_lat_deg, snapshot.ref_lon_deg)
        threats = core.scenario.threats
        self._influence_ratio = max(sum(threats.influence_radius_m) / sum(threats.cutoff_radius_m), 1.0)
        self._preview = None
        self.restart_requested = False

    def stepped(self) -> None:
        """The env took a decision: pending edits are applied, the world itself is the view again."""
        self._preview = None

    def view(self) -> MissionView | None:
        """Target and fence now, pending edits included (None before the first episode)."""
        if self._preview is not None:
            return self._preview
        if self._env is None:
            return None
        s = self._env.snapshot()
        fence = tuple(FenceCircle(t.lat_deg, t.lon_deg, t.cutoff_radius_m, t.influence_radius_m) for t in s.threats)
        return MissionView(s.target.lat_deg, s.target.lon_deg, s.target.alt_m, fence)

    def move_target(self, lat_deg: float, lon_deg: float) -> None:
        """The operator's new goal; EditRefused (nothing changed) when the episode cannot take it."""
        e, n = self._to_enu(lat_deg, lon_deg)
        self._edit(MoveTarget(e, n), lambda v: v._replace(target_lat_deg=lat_deg, target_lon_deg=lon_deg))

    def set_fence(self, circles: list[FenceCircle]) -> None:
        """The threats become ``circles``; an influence radius below the cutoff gets the scenario's ratio."""
        specs, shown = [], []
        for c in circles:
            influence = c.influence_m if c.influence_m >= c.radius_m else c.radius_m * self._influence_ratio
            specs.append(ThreatSpec(*self._to_enu(c.lat_deg, c.lon_deg), influence, c.radius_m))
            shown.append(c._replace(influence_m=influence))
        self._edit(SetThreats(tuple(specs)), lambda v: v._replace(fence=tuple(shown)))

    def set_paused(self, paused: bool) -> None:
        """Stop (True) or resume simulated time (the live pacing honours it)."""
        self._require_writable()
        self.paused = paused

    def set_mode(self, mode: int) -> None:
        """Custom mode 0 POLICY or 1 HOLD; EditRefused for any other."""
        self._require_writable()
        if mode not in MODES:
            raise EditRefused(f"mode {mode}: 0 POLICY or 1 HOLD")
        self.mode = mode

    def request_restart(self) -> None:
        """End this episode and start the next one (the live pacing raises EpisodeRestart)."""
        self._require_writable()
        self.restart_requested = True

    def _require_writable(self) -> None:
        if not self.writable:
            raise EditRefused("read-only link (evaluation)")
        if self._env is None:
            raise EditRefused("no episode running")

    def _to_enu(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        self._require_writable()
        if not (math.isfinite(lat_deg) and math.isfinite(lon_deg)):
            raise EditRefused("position not finite")
        return self._frame.to_enu(lat_deg, lon_deg)  # type: ignore[union-attr]

    def _edit(self, edit: Any, shown) -> None:
        view = self.view()
        self._env.edit(edit)  # raises EditRefused before anything is queued
        self._preview = shown(view)
        self.changes += 1
