"""The UAV as a MAVLink 2 vehicle, so QGroundControl, Mission Planner or MAVProxy can watch it fly.

What a ground station gets (system id 1, component MAV_COMP_ID_AUTOPILOT1):

- HEARTBEAT (MAV_TYPE_FIXED_WING, MAV_AUTOPILOT_GENERIC, armed, active) and
  SYS_STATUS once per second of simulated time, and at least once per wall
  second (a slow playback must not look like a lost link);
- GLOBAL_POSITION_INT, ATTITUDE, VFR_HUD (true airspeed and ground speed, apart:
  they differ in wind), GPS_RAW_INT and WIND_COV (the wind at the UAV, north /
  east / down, the velocity of the air) every decision step (10 Hz of simulated
  time at the default 0.1 s period);
- the target and every threat as ADSB_VEHICLE traffic once per simulated
  second (ICAO addresses 0x200 and 0x300 + i, the ACMI object ids), so the
  map draws them;
- episode events (sector changes, outcome) as STATUSTEXT.

- MISSION_CURRENT once per simulated second and after every accepted change.

It answers PARAM_REQUEST_LIST / PARAM_REQUEST_READ / PARAM_SET with
PARAM_VALUE (a few read-only parameters), the mission protocol for the target
and the threats (:mod:`~redcrl_jsbsim.export.mavlink_mission`), and
COMMAND_LONG / COMMAND_INT / SET_MODE with COMMAND_ACK
(:mod:`~redcrl_jsbsim.export.mavlink_commands`). Changes go to an
:class:`~redcrl_jsbsim.export.operator_link.EnvOperator` (none: a playback,
every change refused); who may make them is
:mod:`~redcrl_jsbsim.export.mavlink_security`'s business. Incoming messages
are dispatched through one table by message name. Positions are exact to the
wire format: degE7 integers rounded to nearest, so within 0.5e-7 degrees of
the simulation.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Mapping, Sequence

from redcrl_jsbsim.env.operator import EditRefused
from redcrl_jsbsim.export.events import EpisodeEvent
from redcrl_jsbsim.export.mavlink_security import LinkSecurity
from redcrl_jsbsim.export.mavlink_transport import Endpoint, Transport, open_transport, parse_endpoint
from redcrl_jsbsim.export.columns import Frame
from redcrl_jsbsim.export.operator_link import MODES, EnvOperator, MissionView

# The one place that selects MAVLink 2 for pymavlink (mavutil reads it at import);
# the dialect imported below is MAVLink 2 either way.
os.environ["MAVLINK20"] = "1"
from pymavlink.dialects.v20 import common as mavlink2  # noqa: E402

from redcrl_jsbsim.export.mavlink_commands import answer_command, answer_set_mode, command_table  # noqa: E402
from redcrl_jsbsim.export.mavlink_mission import MissionProtocol  # noqa: E402
from redcrl_jsbsim.export.mavlink_params import ParamTable, episode_params  # noqa: E402,F401  (re-exported)

TARGET_ICAO = 0x200
THREAT_ICAO0 = 0x300
SLOW_PERIOD_S = 1.0
"""Heartbeat, SYS_STATUS and traffic period, in simulated and (at most) in wall seconds."""

_SEVERITY = {
    "failure": mavlink2.MAV_SEVERITY_CRITICAL,
    "takeover": mavlink2.MAV_SEVERITY_WARNING,
    "success": mavlink2.MAV_SEVERITY_NOTICE,
}
_ADSB_FLAGS = (mavlink2.ADSB_FLAGS_VALID_COORDS | mavlink2.ADSB_FLAGS_VALID_ALTITUDE
               | mavlink2.ADSB_FLAGS_VALID_HEADING | mavlink2.ADSB_FLAGS_VALID_VELOCITY
               | mavlink2.ADSB_FLAGS_VALID_CALLSIGN | mavlink2.ADSB_FLAGS_SIMULATED)
_SENSORS = (mavlink2.MAV_SYS_STATUS_SENSOR_3D_GYRO | mavlink2.MAV_SYS_STATUS_SENSOR_3D_ACCEL
            | mavlink2.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE | mavlink2.MAV_SYS_STATUS_SENSOR_GPS
            | mavlink2.MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL
            | mavlink2.MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
            | mavlink2.MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL)
_BASE_MODE = (mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mavlink2.MAV_MODE_FLAG_GUIDED_ENABLED
              | mavlink2.MAV_MODE_FLAG_AUTO_ENABLED | mavlink2.MAV_MODE_FLAG_SAFETY_ARMED)


def deg_e7(value_deg: float) -> int:
    """Degrees to the wire's degE7 integer, rounded to nearest (truncation would cost up to 1e-7 deg)."""
    return _int(value_deg * 1e7, -(2**31), 2**31 - 1)


def _int(value: float, low: int, high: int) -> int:
    """Clamp to the field's range; NaN (a diverged simulation) becomes 0 instead of an exception."""
    if not math.isfinite(value):
        return 0
    return int(min(max(round(value), low), high))


class MavlinkLink:
    """One simulated vehicle on one endpoint; feed it frames, call :meth:`service` while idle."""

    dialect = mavlink2
    deg_e7 = staticmethod(deg_e7)

    def __init__(self, endpoint: str | Endpoint, system_id: int = 1, security: LinkSecurity | None = None,
                 operator: EnvOperator | None = None) -> None:
        """Open the endpoint's socket now (a busy udpin/tcpin port is a ConfigError before anything runs);
        ``security``: who may command (default: anyone who reaches the port, no signing); ``operator``: what
        the commands act on (None: downloads are empty and every change is refused)."""
        self.endpoint = endpoint if isinstance(endpoint, Endpoint) else parse_endpoint(endpoint)
        self.security = security or LinkSecurity()
        self.operator = operator
        self._transport: Transport = open_transport(self.endpoint, self.security.gcs_host)
        self._mav = mavlink2.MAVLink(self._transport, srcSystem=system_id,
                                     srcComponent=mavlink2.MAV_COMP_ID_AUTOPILOT1)
        self._mav.robust_parsing = True
        self.security.setup(self._mav)
        self.mission = MissionProtocol(self)
        self.commands = command_table(mavlink2)
        self.bad_data = 0
        self._system_id = system_id
        self.params = ParamTable(self._mav, system_id)
        self._boot_offset_s = 0.0
        self._episode_t0: float | None = None
        self._boot_s = 0.0
        self._last_slow_boot_s = -math.inf
        self._last_slow_wall_s = -math.inf
        self._previous: Frame | None = None

    @property
    def dropped_bytes(self) -> int:
        """Bytes the link could not deliver (nobody listening, full buffers)."""
        return self._transport.dropped_bytes

    @property
    def ignored(self) -> int:
        """What was not taken: packets from other addresses, unsigned or wrongly signed changes."""
        return self._transport.foreign_packets + self.security.ignored

    @property
    def mav(self):
        """The pymavlink MAVLink object (the handler modules send through it)."""
        return self._mav

    def local_address(self) -> tuple[str, int]:
        return self._transport.local_address()

    def set_params(self, params: Mapping[str, float]) -> None:
        """Publish read-only parameters (names of at most 16 characters) for PARAM_REQUEST_LIST."""
        self.params.update(params)

    def begin_episode(self) -> None:
        """Keep time_boot_ms increasing across episodes (ground stations drop samples that go back in
        time); a new episode starts one second after the previous one ended."""
        self._boot_offset_s = self._boot_s + (SLOW_PERIOD_S if self._episode_t0 is not None else 0.0)
        self._episode_t0 = None
        self._previous = None
        self._last_slow_boot_s = -math.inf

    def send_frame(self, frame: Frame, events: Sequence[EpisodeEvent] = ()) -> None:
        if self._episode_t0 is None:
            self._episode_t0 = frame.t_s
        self._boot_s = self._boot_offset_s + max(frame.t_s - self._episode_t0, 0.0)
        if self._boot_s - self._last_slow_boot_s >= SLOW_PERIOD_S - 1e-9:
            self._send_slow(frame)
        self._send_fast(frame)
        for event in events:
            self._send_statustext(event)
        self._previous = frame
        self.service()

    def service(self) -> None:
        """Answer the ground station and keep the heartbeat going in wall time; never blocks."""
        data = self._transport.read()
        if data:
            for message in self._mav.parse_buffer(data) or ():
                self._answer(message)
        self.mission.service()
        if time.monotonic() - self._last_slow_wall_s >= SLOW_PERIOD_S:
            self._send_heartbeat()

    def close(self) -> None:
        self._transport.close()

    # -- outgoing -----------------------------------------------------------------------------
    def _boot_ms(self) -> int:
        return _int(self._boot_s * 1000.0, 0, 2**32 - 1)

    def _send_heartbeat(self) -> None:
        self._last_slow_wall_s = time.monotonic()
        mode = self.operator.mode if self.operator is not None else 0
        self._mav.send(self._mav.heartbeat_encode(
            mavlink2.MAV_TYPE_FIXED_WING, mavlink2.MAV_AUTOPILOT_GENERIC, _BASE_MODE, mode,
            mavlink2.MAV_STATE_ACTIVE))
        self._mav.send(self._mav.sys_status_encode(
            _SENSORS, _SENSORS, _SENSORS, 0, 65535, -1, -1, 0, 0, 0, 0, 0, 0))

    def _send_slow(self, frame: Frame) -> None:
        self._last_slow_boot_s = self._boot_s
        self._send_heartbeat()
        self._send_traffic(frame)
        self.send_mission_current()

    def _send_fast(self, f: Frame) -> None:
        mav = self._mav
        ms = self._boot_ms()
        lat, lon, alt_mm = deg_e7(f.lat_deg), deg_e7(f.lon_deg), _int(f.alt_m * 1000.0, -(2**31), 2**31 - 1)
        heading_deg = math.degrees(f.yaw_rad) % 360.0 if math.isfinite(f.yaw_rad) else 0.0
        ground_speed = math.hypot(f.v_north_mps, f.v_east_mps)
        course_deg = math.degrees(math.atan2(f.v_east_mps, f.v_north_mps)) % 360.0 if ground_speed > 0 else heading_deg
        mav.send(mav.global_position_int_encode(
            ms, lat, lon, alt_mm, alt_mm,
            _int(f.v_north_mps * 100, -32768, 32767), _int(f.v_east_mps * 100, -32768, 32767),
            _int(f.v_down_mps * 100, -32768, 32767), _int(heading_deg * 100, 0, 35999)))
        rates = self._euler_rates(f)
        mav.send(mav.attitude_encode(ms, f.roll_rad, f.pitch_rad, _wrap_pi(f.yaw_rad), *rates))
        mav.send(mav.vfr_hud_encode(
            f.tas_mps, ground_speed, _int(heading_deg, 0, 359), _int(f.throttle * 100, 0, 100),
            f.alt_m, -f.v_down_mps))
        mav.send(mav.gps_raw_int_encode(
            ms * 1000, mavlink2.GPS_FIX_TYPE_3D_FIX, lat, lon, alt_mm, 100, 100,
            _int(ground_speed * 100, 0, 65534), _int(course_deg * 100, 0, 35999), 12))
        mav.send(mav.wind_cov_encode(ms * 1000, f.wind_north_mps, f.wind_east_mps, f.wind_down_mps,
                                     0.0, 0.0, f.alt_m, 0.0, 0.0))

    def _euler_rates(self, f: Frame) -> tuple[float, float, float]:
        """Finite-difference Euler angle rates: the frame carries angles only."""
        p = self._previous
        dt = f.t_s - p.t_s if p is not None else 0.0
        if p is None or dt <= 0:
            return 0.0, 0.0, 0.0
        return ((f.roll_rad - p.roll_rad) / dt, (f.pitch_rad - p.pitch_rad) / dt,
                _wrap_pi(f.yaw_rad - p.yaw_rad) / dt)

    def _send_traffic(self, f: Frame) -> None:
        """Target and threats as ADS-B traffic (ICAO address = ACMI object id)."""
        entities = [(TARGET_ICAO, b"TARGET", mavlink2.ADSB_EMITTER_TYPE_SERVICE_SURFACE, f.target_lat_deg,
                     f.target_lon_deg, f.target_alt_m, f.target_heading_rad, f.target_speed_mps)]
        for k in range(len(f.threat_lat_deg)):
            entities.append((THREAT_ICAO0 + k, f"THREAT{k + 1}".encode(), mavlink2.ADSB_EMITTER_TYPE_POINT_OBSTACLE,
                             f.threat_lat_deg[k], f.threat_lon_deg[k], f.threat_alt_m[k],
                             f.threat_heading_rad[k], f.threat_speed_mps[k]))
        for icao, callsign, emitter, lat, lon, alt, heading, speed in entities:
            if not math.isfinite(lat):  # a threat slot the operator emptied
                continue
            self._mav.send(self._mav.adsb_vehicle_encode(
                icao, deg_e7(lat), deg_e7(lon), mavlink2.ADSB_ALTITUDE_TYPE_GEOMETRIC,
                _int(alt * 1000.0, -(2**31), 2**31 - 1), _int(math.degrees(heading) % 360.0 * 100, 0, 35999),
                _int(speed * 100, 0, 65535), 0, callsign, emitter, 0, _ADSB_FLAGS, 0))

    def _send_statustext(self, event: EpisodeEvent) -> None:
        severity = _SEVERITY.get(event.kind, mavlink2.MAV_SEVERITY_INFO)
        self._mav.send(self._mav.statustext_encode(severity, event.text.encode("ascii", "replace")[:50]))

    # -- for the handler modules -----------------------------------------------------------------
    def say(self, text: str, warning: bool = False) -> None:
        """A STATUSTEXT to the ground station (50 characters)."""
        severity = mavlink2.MAV_SEVERITY_WARNING if warning else mavlink2.MAV_SEVERITY_INFO
        self._mav.send(self._mav.statustext_encode(severity, text.encode("ascii", "replace")[:50]))

    def operator_view(self) -> MissionView | None:
        return self.operator.view() if self.operator is not None else None

    def operator_or_refuse(self) -> EnvOperator:
        if self.operator is None:
            raise EditRefused("read-only link (playback)")
        return self.operator

    def mode_name(self) -> str:
        return MODES[self.operator.mode if self.operator is not None else 0]

    def send_mission_current(self) -> None:
        """MISSION_CURRENT: item 0 (the target) of a one-item mission; sent again after every change."""
        view = self.operator_view()
        self._mav.send(self._mav.mission_current_encode(0, int(view is not None)))

    def send_autopilot_version(self) -> None:
        caps = (mavlink2.MAV_PROTOCOL_CAPABILITY_MAVLINK2 | mavlink2.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
                | mavlink2.MAV_PROTOCOL_CAPABILITY_MISSION_INT | mavlink2.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                | mavlink2.MAV_PROTOCOL_CAPABILITY_MISSION_FENCE)
        self._mav.send(self._mav.autopilot_version_encode(caps, 0, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0, 0, 0))

    # -- incoming -----------------------------------------------------------------------------
    def _answer(self, message) -> None:
        if message.get_type() == "BAD_DATA":
            self.bad_data += 1
            return
        handler = _HANDLERS.get(message.get_type())
        if handler is None or getattr(message, "target_system", 0) not in (0, self._system_id):
            return
        run, changes = handler
        if self.security.allows(message, changes):
            run(self, message)


_HANDLERS: dict[str, tuple] = {
    # message name: (handler(link, message), whether it changes something: then signing applies)
    "PARAM_REQUEST_LIST": (lambda link, m: link.params.send_all(), False),
    "PARAM_REQUEST_READ": (lambda link, m: link.params.on_read(m), False),
    "PARAM_SET": (lambda link, m: link.params.on_set(m), False),  # read-only: the unchanged value
    "MISSION_REQUEST_LIST": (lambda link, m: link.mission.on_request_list(m), False),
    "MISSION_REQUEST_INT": (lambda link, m: link.mission.on_request_item(m), False),
    "MISSION_REQUEST": (lambda link, m: link.mission.on_request_item(m), False),
    "MISSION_ACK": (lambda link, m: link.mission.on_ack(m), False),
    "MISSION_COUNT": (lambda link, m: link.mission.on_count(m), True),
    "MISSION_ITEM_INT": (lambda link, m: link.mission.on_item(m), True),
    "MISSION_CLEAR_ALL": (lambda link, m: link.mission.on_clear_all(m), True),
    "COMMAND_LONG": (lambda link, m: answer_command(link, m, False), False),  # signing: per command
    "COMMAND_INT": (lambda link, m: answer_command(link, m, True), False),
    "SET_MODE": (answer_set_mode, False),
}


def _wrap_pi(angle_rad: float) -> float:
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi
