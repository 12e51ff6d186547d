"""COMMAND_LONG / COMMAND_INT and SET_MODE: what each ground-station command does, and its MAV_RESULT.

====================================  ==========================================  =========================
command                               effect                                      MAV_RESULT
====================================  ==========================================  =========================
MAV_CMD_DO_REPOSITION                 the target moves to (lat, lon)              ACCEPTED / DENIED (why)
MAV_CMD_DO_PAUSE_CONTINUE             param1 0: pause simulated time, 1: resume   ACCEPTED / DENIED
MAV_CMD_DO_SET_MODE, SET_MODE         custom mode 0 POLICY, 1 HOLD (circle)       ACCEPTED / DENIED
MAV_CMD_MISSION_START                 end this episode, start the next one        ACCEPTED / DENIED
MAV_CMD_REQUEST_MESSAGE (148),        AUTOPILOT_VERSION                           ACCEPTED
MAV_CMD_REQUEST_AUTOPILOT_CAPABIL.
anything else                         nothing                                     UNSUPPORTED
====================================  ==========================================  =========================

DENIED comes with a STATUSTEXT naming the reason (outside the zone, a
read-only link, ...). With a signing key, a command that changes something
and is not validly signed gets no answer at all (it is counted).
"""

from __future__ import annotations

import math
from typing import Any, Callable, NamedTuple

from redcrl_jsbsim.env.operator import EditRefused


class Command(NamedTuple):
    """A handler ``(link, message, lat, lon)`` and whether it changes anything (then it needs a signature)."""

    run: Callable[[Any, Any, float, float], str | None]
    changes: bool


def _position(message, is_int: bool) -> tuple[float, float]:
    """COMMAND_INT carries degE7 integers in x / y, COMMAND_LONG degrees in param5 / param6."""
    if is_int:
        return message.x * 1e-7, message.y * 1e-7
    return float(message.param5), float(message.param6)


def _reposition(link, message, lat: float, lon: float) -> str:
    link.operator_or_refuse().move_target(lat, lon)
    return "target moved"


def _pause_continue(link, message, lat: float, lon: float) -> str:
    pause = int(message.param1) == 0
    link.operator_or_refuse().set_paused(pause)
    return "paused" if pause else "resumed"


def _set_mode(link, message, lat: float, lon: float) -> str:
    mode = float(message.param2)
    if not math.isfinite(mode):
        raise EditRefused("mode not finite")
    link.operator_or_refuse().set_mode(int(mode))
    return f"mode {link.mode_name()}"


def _mission_start(link, message, lat: float, lon: float) -> str:
    link.operator_or_refuse().request_restart()
    return "next episode"


def _autopilot_version(link, message, lat: float, lon: float) -> None:
    link.send_autopilot_version()
    return None


def _request_message(link, message, lat: float, lon: float) -> None:
    if message.param1 != link.dialect.MAVLINK_MSG_ID_AUTOPILOT_VERSION:  # float compare: NaN = unset
        raise NotImplementedError
    return _autopilot_version(link, message, lat, lon)


def command_table(m) -> dict[int, Command]:
    """The commands this vehicle takes, by MAV_CMD id (``m``: the pymavlink dialect)."""
    return {
        m.MAV_CMD_DO_REPOSITION: Command(_reposition, True),
        m.MAV_CMD_DO_PAUSE_CONTINUE: Command(_pause_continue, True),
        m.MAV_CMD_DO_SET_MODE: Command(_set_mode, True),
        m.MAV_CMD_MISSION_START: Command(_mission_start, True),
        m.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: Command(_autopilot_version, False),
        m.MAV_CMD_REQUEST_MESSAGE: Command(_request_message, False),
    }


def answer_command(link, message, is_int: bool) -> None:
    """Run one COMMAND_LONG / COMMAND_INT and acknowledge it (nothing for an unauthorised change)."""
    m = link.dialect
    command = link.commands.get(message.command)
    if command is not None and not link.security.allows(message, command.changes):
        return
    result, note = m.MAV_RESULT_UNSUPPORTED, None
    if command is not None:
        try:
            note = command.run(link, message, *_position(message, is_int))
            result = m.MAV_RESULT_ACCEPTED
        except EditRefused as exc:
            result, note = m.MAV_RESULT_DENIED, f"refused: {exc}"
        except NotImplementedError:
            pass
    link.mav.send(link.mav.command_ack_encode(message.command, result, 0, 0, message.get_srcSystem(),
                                              message.get_srcComponent()))
    if note is not None:
        link.say(note, warning=result != m.MAV_RESULT_ACCEPTED)
    if result == m.MAV_RESULT_ACCEPTED and command is not None and command.changes:
        link.send_mission_current()


def answer_set_mode(link, message) -> None:
    """SET_MODE (the message): like MAV_CMD_DO_SET_MODE, acknowledged as that command."""
    as_command = _ModeCommand(link.dialect.MAV_CMD_DO_SET_MODE, float(message.base_mode),
                              float(message.custom_mode), message)
    answer_command(link, as_command, False)


class _ModeCommand:
    """SET_MODE seen as a COMMAND_LONG (param1 base mode, param2 custom mode)."""

    def __init__(self, command: int, param1: float, param2: float, message) -> None:
        self.command, self.param1, self.param2 = command, param1, param2
        self.param5 = self.param6 = 0.0
        self._message = message

    def get_srcSystem(self) -> int:
        return self._message.get_srcSystem()

    def get_srcComponent(self) -> int:
        return self._message.get_srcComponent()

    def get_signed(self) -> bool:
        return self._message.get_signed()
