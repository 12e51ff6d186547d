"""MAVLink link on real loopback sockets: endpoints, what a ground station receives, handshake answers,
and that nobody listening never disturbs an evaluation."""

from __future__ import annotations

import socket
import threading
import time

import numpy as np
import pytest

from redcrl_jsbsim.export.mavlink_link import TARGET_ICAO, THREAT_ICAO0, MavlinkLink  # sets MAVLINK20 first
from pymavlink import mavutil  # noqa: E402  (after the link module: MAVLink 2 for mavutil too)

from agent_support import load_script
from export_support import SHORT_SCENARIO, record_episodes
from redcrl_jsbsim import playback
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.mavlink_transport import Endpoint, parse_endpoint
from redcrl_jsbsim.export.recording import load_recording

LOOPBACK = "127.0.0.1"
GCS_SYSTEM, GCS_COMPONENT = 255, 190
evaluate = load_script("evaluate")


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    return load_recording(record_episodes(tmp_path_factory.mktemp("rec"), 1, seed=6)[0])


def closed_port() -> int:
    """A loopback UDP port nobody listens on (free a moment ago)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind((LOOPBACK, 0))
        return probe.getsockname()[1]


RECEIVE_BUFFER_BYTES = 8 << 20


def ground_station():
    """A pymavlink ground station on a free loopback port. Its receive buffer is enlarged (the kernel caps
    it at net.core.rmem_max) so that datagrams wait while the parser, sharing the GIL with the sender,
    falls behind: a sender is never paced, so a default buffer on a busy machine would overflow."""
    gcs = mavutil.mavlink_connection(f"udpin:{LOOPBACK}:0", source_system=GCS_SYSTEM,
                                     source_component=GCS_COMPONENT)
    gcs.port.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECEIVE_BUFFER_BYTES)
    return gcs, gcs.port.getsockname()[1]


def collect(gcs, until, handshake: bool = False) -> dict[str, list]:
    """Everything the ground station decodes until ``until()`` is true (and the link went quiet)."""
    got: dict[str, list] = {}
    asked = False
    quiet_since = None
    while True:
        message = gcs.recv_match(blocking=True, timeout=0.05)
        if message is None:
            quiet_since = quiet_since or time.monotonic()
            if until() and time.monotonic() - quiet_since > 0.3:
                return got
            continue
        quiet_since = None
        got.setdefault(message.get_type(), []).append(message)
        if handshake and not asked and message.get_type() == "HEARTBEAT":
            gcs.mav.param_request_list_send(1, 1)
            gcs.mav.param_request_read_send(1, 1, b"RCRL_RDET_M", -1)
            gcs.mav.mission_request_list_send(1, 1)
            gcs.mav.command_long_send(1, 1, mavutil.mavlink.MAV_CMD_REQUEST_MESSAGE, 0,
                                      mavutil.mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION, 0, 0, 0, 0, 0, 0)
            gcs.mav.command_long_send(1, 1, mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
            asked = True


def run_with_ground_station(command) -> tuple[int, dict[str, list]]:
    """Run ``command(port)`` in a thread while a ground station on ``port`` collects; its result and the messages."""
    gcs, port = ground_station()
    result: list[int] = []
    runner = threading.Thread(target=lambda: result.append(command(port)))
    runner.start()
    try:
        got = collect(gcs, until=lambda: not runner.is_alive())
    finally:
        runner.join()
        gcs.close()
    return result[0] if result else -1, got


@pytest.mark.parametrize("text, expected", [
    ("udpout:127.0.0.1:14550", Endpoint("udpout", LOOPBACK, 14550)),
    ("udpout:localhost:14550", Endpoint("udpout", LOOPBACK, 14550)),
    ("udpin:0.0.0.0:14550", Endpoint("udpin", "0.0.0.0", 14550)),
    ("tcpin:127.0.0.1:5760", Endpoint("tcpin", LOOPBACK, 5760)),
])
def test_valid_endpoints(text, expected):
    assert parse_endpoint(text) == expected and str(parse_endpoint(text)) == str(expected)


@pytest.mark.parametrize("text, field", [
    ("udp:127.0.0.1:14550", "kind"), ("serial:/dev/ttyUSB0:57600", "kind"), ("udpout:127.0.0.1", None),
    ("udpout:127.0.0.1:14550:1", None), ("udpout:groundstation:14550", "host"), ("udpout:300.1.1.1:14550", "host"),
    ("udpout:0.0.0.0:14550", "host"), ("udpout:127.0.0.1:0", "port"), ("udpout:127.0.0.1:70000", "port"),
    ("udpout:127.0.0.1:abc", "port"), ("", None),
])
def test_malformed_endpoints_are_config_errors(text, field):
    with pytest.raises(ConfigError) as info:
        parse_endpoint(text)
    assert info.value.source == "--mavlink" and info.value.field == field
    assert "udpout" in str(info.value) or repr(text) in str(info.value)


def test_replay_reaches_a_ground_station_exactly(recording, tmp_path):
    from redcrl_jsbsim.export.recording import save_recording

    path = save_recording(recording, tmp_path / "ep.npz")
    gcs, port = ground_station()
    result: list[int] = []
    speed = 8.0
    player = threading.Thread(target=lambda: result.append(playback.main(
        [str(path), "--mavlink", f"udpout:{LOOPBACK}:{port}", "--speed", str(speed), "--no-progress"])))
    player.start()
    try:
        got = collect(gcs, until=lambda: not player.is_alive(), handshake=True)
    finally:
        player.join()
        gcs.close()
    assert result == [0]

    heartbeat = got["HEARTBEAT"][0]
    assert heartbeat.type == mavutil.mavlink.MAV_TYPE_FIXED_WING
    assert heartbeat.autopilot == mavutil.mavlink.MAV_AUTOPILOT_GENERIC
    assert heartbeat.get_msgbuf()[0] == 0xFD  # MAVLink 2 frame
    duration = recording["t_s"][-1]
    assert len(got["HEARTBEAT"]) >= int(duration)  # 1 Hz of simulated time (plus wall-clock beats)

    dt = recording.header.decision_period_s
    positions = got["GLOBAL_POSITION_INT"]
    assert len(positions) >= 0.95 * recording.n_steps >= 10 * duration * 0.95  # >= 10 Hz simulated
    for message in positions:
        row = round(message.time_boot_ms / 1000.0 / dt)
        assert abs(message.lat * 1e-7 - recording["lat_deg"][row]) <= 1e-7
        assert abs(message.lon * 1e-7 - recording["lon_deg"][row]) <= 1e-7
        assert message.alt == round(recording["alt_m"][row] * 1000)
    attitudes = {round(m.time_boot_ms / 1000.0 / dt): m for m in got["ATTITUDE"]}
    for row, message in attitudes.items():
        assert message.roll == pytest.approx(recording["roll_rad"][row], abs=1e-6)
    assert len(got["VFR_HUD"]) == len(positions) and len(got["GPS_RAW_INT"]) == len(positions)
    assert got["VFR_HUD"][-1].airspeed == pytest.approx(recording["tas_mps"][-1], rel=1e-6)
    assert got["SYS_STATUS"]

    traffic = got["ADSB_VEHICLE"]
    assert {m.ICAO_address for m in traffic} == {TARGET_ICAO, THREAT_ICAO0, THREAT_ICAO0 + 1}
    assert {m.callsign for m in traffic} == {"TARGET", "THREAT1", "THREAT2"}
    for message in traffic:
        if message.ICAO_address == TARGET_ICAO:
            lat, lon = recording["target_lat_deg"], recording["target_lon_deg"]
        else:
            k = message.ICAO_address - THREAT_ICAO0
            lat, lon = recording["threat_lat_deg"][:, k], recording["threat_lon_deg"][:, k]
        row = int(np.argmin(np.abs(lat - message.lat * 1e-7) + np.abs(lon - message.lon * 1e-7)))
        assert abs(message.lat * 1e-7 - lat[row]) <= 1e-7 and abs(message.lon * 1e-7 - lon[row]) <= 1e-7

    params = {m.param_id: m for m in got["PARAM_VALUE"]}
    assert params["RCRL_RDET_M"].param_value == recording.header.r_det_m
    assert all(m.param_count == len(params) for m in got["PARAM_VALUE"]) and "SYSID_THISMAV" in params
    assert [m.count for m in got["MISSION_COUNT"]] == [0]
    acks = {m.command: m.result for m in got["COMMAND_ACK"]}
    assert acks == {mavutil.mavlink.MAV_CMD_REQUEST_MESSAGE: mavutil.mavlink.MAV_RESULT_ACCEPTED,
                    mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM: mavutil.mavlink.MAV_RESULT_UNSUPPORTED}
    assert got["AUTOPILOT_VERSION"][0].capabilities & mavutil.mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    texts = [m.text for m in got["STATUSTEXT"]]
    assert texts == [e.text[:50] for e in recording.events]


def test_live_evaluation_streams_with_increasing_boot_time(tmp_path, capsys):
    code, got = run_with_ground_station(lambda port: evaluate.main(
        ["--scenario", str(SHORT_SCENARIO), "--episodes", "2", "--seed", "6", "--no-progress",
         "--mavlink", f"udpout:{LOOPBACK}:{port}", "--record", str(tmp_path / "rec")]))
    assert code == 0
    recordings = [load_recording(p) for p in sorted((tmp_path / "rec").iterdir())]
    boot = [m.time_boot_ms for m in got["GLOBAL_POSITION_INT"]]
    assert boot == sorted(boot)  # time goes on across episodes
    received = {(m.lat, m.lon) for m in got["GLOBAL_POSITION_INT"]}
    sent = {(round(lat * 1e7), round(lon * 1e7)) for r in recordings for lat, lon in zip(r["lat_deg"], r["lon_deg"])}
    assert received <= sent and len(received) >= 0.9 * len(sent)


def test_nobody_listening_drops_quietly(recording):
    link = MavlinkLink(f"udpout:{LOOPBACK}:{closed_port()}")
    try:
        for i in range(recording.n_steps):
            link.send_frame(recording.frame(i))
    finally:
        link.close()
    assert link.dropped_bytes > 0  # ICMP port unreachable came back as ConnectionRefusedError, swallowed


def test_twenty_episode_evaluation_with_nobody_listening(capsys):
    code = evaluate.main(["--scenario", str(SHORT_SCENARIO), "--episodes", "20", "--no-progress",
                          "--mavlink", f"udpout:{LOOPBACK}:{closed_port()}"])
    out = capsys.readouterr().out
    assert code == 0 and "SR: " in out and "/20)" in out


def test_malformed_endpoint_fails_before_anything_runs(tmp_path, capsys):
    record_dir = tmp_path / "rec"
    code = evaluate.main(["--scenario", str(SHORT_SCENARIO), "--episodes", "2", "--no-progress",
                          "--record", str(record_dir), "--mavlink", "udpout:groundstation:14550"])
    captured = capsys.readouterr()
    assert code == 2 and captured.err.startswith("error: --mavlink: host:")
    assert "SR:" not in captured.out and not record_dir.exists()


def test_udpin_answers_the_peer_that_spoke(recording):
    link = MavlinkLink(f"udpin:{LOOPBACK}:0")
    gcs = mavutil.mavlink_connection(f"udpout:{LOOPBACK}:{link.local_address()[1]}", source_system=GCS_SYSTEM)
    try:
        link.send_frame(recording.frame(0))  # nobody known yet: dropped
        assert link.dropped_bytes > 0
        gcs.mav.param_request_list_send(1, 1)
        deadline = time.monotonic() + 2.0
        got: dict[str, int] = {}
        i = 1
        while time.monotonic() < deadline and not {"PARAM_VALUE", "GLOBAL_POSITION_INT"} <= got.keys():
            link.send_frame(recording.frame(i % recording.n_steps))
            i += 1
            message = gcs.recv_match(blocking=True, timeout=0.02)
            if message is not None:
                got[message.get_type()] = got.get(message.get_type(), 0) + 1
        assert {"PARAM_VALUE", "GLOBAL_POSITION_INT"} <= got.keys()
    finally:
        gcs.close()
        link.close()


def test_tcpin_serves_a_connecting_ground_station(recording):
    link = MavlinkLink(f"tcpin:{LOOPBACK}:0")
    client = socket.create_connection(link.local_address(), timeout=2.0)
    parser = mavutil.mavlink.MAVLink(None)
    try:
        types: set[str] = set()
        deadline = time.monotonic() + 2.0
        i = 0
        while time.monotonic() < deadline and not {"HEARTBEAT", "GLOBAL_POSITION_INT", "ADSB_VEHICLE"} <= types:
            link.send_frame(recording.frame(i % recording.n_steps))
            i += 1
            client.settimeout(0.02)
            try:
                data = client.recv(65535)
            except TimeoutError:
                continue
            types |= {m.get_type() for m in parser.parse_buffer(data) or ()}
        assert {"HEARTBEAT", "GLOBAL_POSITION_INT", "ADSB_VEHICLE"} <= types
        client.close()
        for j in range(20):  # the client vanished: the link carries on
            link.send_frame(recording.frame(j))
    finally:
        link.close()


@pytest.mark.parametrize("kind", ["udpin", "tcpin"])
def test_a_busy_listening_port_is_a_config_error(kind):
    first = MavlinkLink(f"{kind}:{LOOPBACK}:0")
    try:
        with pytest.raises(ConfigError, match="a free local address to listen on"):
            MavlinkLink(f"{kind}:{LOOPBACK}:{first.local_address()[1]}")
    finally:
        first.close()
