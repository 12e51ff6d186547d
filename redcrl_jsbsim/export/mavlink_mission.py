"""The MAVLink mission protocol for the mission (the target) and the fence (the threats).

Download: MISSION_REQUEST_LIST -> MISSION_COUNT; MISSION_REQUEST_INT (or the
old MISSION_REQUEST) -> MISSION_ITEM_INT; the list is taken when the count is
sent, so every item of one download is from the same instant.

- mission: one MAV_CMD_NAV_WAYPOINT, the target (MAV_FRAME_GLOBAL, degE7);
- fence: one MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION per threat, param1 = the
  cutoff radius (entering it fails the mission), param2 = the influence
  radius (this project's use of a reserved parameter; 0 on upload takes the
  scenario's influence / cutoff ratio).

Upload: MISSION_COUNT -> MISSION_REQUEST_INT for every item (asked again
after 0.5 s, given up after 5 tries) -> MISSION_ACK. A mission moves the
target to its last waypoint; a fence replaces the threats. An upload the
episode cannot take (target outside the zone, a fence over the UAV, more
than the scenario schema's 64 threats, a fence shape other than an exclusion
circle) is answered with a refusing MISSION_ACK and a STATUSTEXT saying why,
and nothing changes. MISSION_CLEAR_ALL of the fence removes every threat; a
MISSION_ITEM_INT with ``current = 2`` outside an upload (ArduPilot's guided
"fly to") moves the target. Downloads of any other mission type are empty.
"""

from __future__ import annotations

import time
from typing import Any, Callable

from redcrl_jsbsim.env.operator import EditRefused
from redcrl_jsbsim.export.operator_link import FenceCircle
from redcrl_jsbsim.scenario.fields import MAX_THREATS

RETRY_S = 0.5
MAX_TRIES = 5
_WAYPOINT_COMMANDS = frozenset({16, 17, 18, 19, 21, 31, 82})  # NAV_WAYPOINT, LOITER_*, LAND, SPLINE_WAYPOINT


class MissionProtocol:
    """Download and upload state of one link; ``mav`` is its pymavlink MAVLink object, ``m`` its dialect."""

    def __init__(self, link: Any) -> None:
        self._link = link
        self._m = link.dialect
        self._downloads: dict[int, list[tuple]] = {}
        self._upload: dict[str, Any] | None = None

    # -- items ---------------------------------------------------------------------------------------------------
    def items(self, mission_type: int) -> list[tuple]:
        """The items of ``mission_type`` now: (command, lat, lon, alt, param1, param2) each."""
        m, view = self._m, self._link.operator_view()
        if view is None:
            return []
        if mission_type == m.MAV_MISSION_TYPE_MISSION:
            return [(m.MAV_CMD_NAV_WAYPOINT, view.target_lat_deg, view.target_lon_deg, view.target_alt_m, 0.0, 0.0)]
        if mission_type == m.MAV_MISSION_TYPE_FENCE:
            return [(m.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION, c.lat_deg, c.lon_deg, 0.0, c.radius_m, c.influence_m)
                    for c in view.fence]
        return []

    # -- download ------------------------------------------------------------------------------------------------
    def on_request_list(self, msg) -> None:
        """MISSION_REQUEST_LIST: the count, the items fixed for this download."""
        items = self._downloads[msg.mission_type] = self.items(msg.mission_type)
        self._link.mav.send(self._link.mav.mission_count_encode(msg.get_srcSystem(), msg.get_srcComponent(),
                                                                len(items), msg.mission_type))

    def on_request_item(self, msg) -> None:
        """MISSION_REQUEST_INT / MISSION_REQUEST: one item of the current download."""
        items = self._downloads.get(msg.mission_type)
        if items is None:
            items = self._downloads[msg.mission_type] = self.items(msg.mission_type)
        if not 0 <= msg.seq < len(items):
            self._ack(msg, self._m.MAV_MISSION_INVALID_SEQUENCE)
            return
        command, lat, lon, alt, p1, p2 = items[msg.seq]
        mav, m = self._link.mav, self._m
        mav.send(mav.mission_item_int_encode(
            msg.get_srcSystem(), msg.get_srcComponent(), msg.seq, m.MAV_FRAME_GLOBAL, command,
            int(msg.seq == 0 and msg.mission_type == m.MAV_MISSION_TYPE_MISSION), 1, p1, p2, 0.0, 0.0,
            self._link.deg_e7(lat), self._link.deg_e7(lon), alt, msg.mission_type))

    def on_ack(self, msg) -> None:
        """MISSION_ACK of a download: it is over."""
        self._downloads.pop(msg.mission_type, None)

    # -- upload --------------------------------------------------------------------------------------------------
    def on_count(self, msg) -> None:
        """MISSION_COUNT: an upload begins (refused at once when too long or of another type)."""
        m = self._m
        limits = {m.MAV_MISSION_TYPE_MISSION: (1, 1000), m.MAV_MISSION_TYPE_FENCE: (0, MAX_THREATS)}
        if msg.mission_type not in limits:
            self._refuse(msg, m.MAV_MISSION_UNSUPPORTED, "only mission and fence uploads")
            return
        low, high = limits[msg.mission_type]
        if not low <= msg.count <= high:
            self._refuse(msg, m.MAV_MISSION_NO_SPACE, f"{msg.count} items: {low}..{high} allowed")
            return
        if msg.count == 0:
            self._finish(msg, [])
            return
        self._upload = {"type": msg.mission_type, "count": msg.count, "items": [], "sys": msg.get_srcSystem(),
                        "comp": msg.get_srcComponent(), "asked": 0.0, "tries": 0}
        self._ask()

    def on_item(self, msg) -> None:
        """MISSION_ITEM_INT: the next item of an upload, or a guided 'fly to' (current = 2)."""
        up = self._upload
        if up is None:
            if msg.current == 2:  # guided "fly to" (MAVProxy's `guided LAT LON ALT` without reposition)
                self._apply(msg, lambda: self._link.operator.move_target(msg.x * 1e-7, msg.y * 1e-7))
            return
        if msg.mission_type != up["type"] or msg.seq != len(up["items"]):
            return  # a duplicate or out of order: the next request asks again
        up["items"].append(msg)
        up["tries"] = 0
        if len(up["items"]) == up["count"]:
            self._upload = None
            self._finish(msg, up["items"])
        else:
            self._ask()

    def on_clear_all(self, msg) -> None:
        """MISSION_CLEAR_ALL: the fence may be emptied, the mission may not."""
        m = self._m
        if msg.mission_type != m.MAV_MISSION_TYPE_FENCE:
            self._refuse(msg, m.MAV_MISSION_DENIED, "the episode needs its target")
            return
        self._finish(msg, [])

    def service(self) -> None:
        """Ask again for an item that did not come; give the upload up after MAX_TRIES."""
        up = self._upload
        if up is None or time.monotonic() - up["asked"] < RETRY_S:
            return
        if up["tries"] >= MAX_TRIES:
            self._upload = None
            self._link.say("upload timed out: nothing changed")
            return
        self._ask()

    def _ask(self) -> None:
        up, mav = self._upload, self._link.mav
        up["asked"], up["tries"] = time.monotonic(), up["tries"] + 1  # type: ignore[index]
        mav.send(mav.mission_request_int_encode(up["sys"], up["comp"], len(up["items"]), up["type"]))  # type: ignore[index]

    def _finish(self, msg, items: list) -> None:
        m = self._m
        operator = self._link.operator
        if msg.mission_type == m.MAV_MISSION_TYPE_FENCE:
            if any(i.command != m.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION for i in items):
                self._refuse(msg, m.MAV_MISSION_UNSUPPORTED, "fence: exclusion circles only")
                return
            circles = [FenceCircle(i.x * 1e-7, i.y * 1e-7, float(i.param1), float(i.param2)) for i in items]
            self._apply(msg, lambda: operator.set_fence(circles), f"fence: {len(circles)} threats")
            return
        points = [i for i in items if i.command in _WAYPOINT_COMMANDS]
        if not points:
            self._refuse(msg, m.MAV_MISSION_DENIED, "mission: no waypoint for the target")
            return
        last = points[-1]
        self._apply(msg, lambda: operator.move_target(last.x * 1e-7, last.y * 1e-7), "mission: target moved")

    def _apply(self, msg, change: Callable[[], None], note: str = "target moved") -> None:
        if self._link.operator is None:
            self._refuse(msg, self._m.MAV_MISSION_DENIED, "read-only link (playback)")
            return
        try:
            change()
        except EditRefused as exc:
            self._refuse(msg, self._m.MAV_MISSION_DENIED, str(exc))
            return
        self._ack(msg, self._m.MAV_MISSION_ACCEPTED)
        self._link.say(note)
        self._link.send_mission_current()

    def _refuse(self, msg, result: int, reason: str) -> None:
        self._ack(msg, result)
        self._link.say(f"refused: {reason}", warning=True)

    def _ack(self, msg, result: int) -> None:
        mav = self._link.mav
        mav.send(mav.mission_ack_encode(msg.get_srcSystem(), msg.get_srcComponent(), result,
                                        getattr(msg, "mission_type", 0)))
