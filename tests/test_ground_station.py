"""The operator in the loop, on real loopback sockets with pymavlink as the ground station: redcrl-fly's fence and
mission, retasking, pause, refusals that change nothing, who may command (address, signing), a recorded operator
episode that re-simulates bit for bit, and clean exits on SIGINT / SIGTERM."""

from __future__ import annotations

import math
import signal
import threading

import numpy as np
import pytest

from gcs_support import LOOPBACK, Fly, Gcs, m
from redcrl_jsbsim import playback
from redcrl_jsbsim.env.make import env_for
from redcrl_jsbsim.export.mavlink_link import MavlinkLink, deg_e7
from redcrl_jsbsim.export.mavlink_security import LinkSecurity
from redcrl_jsbsim.export.operator_link import EnvOperator
from redcrl_jsbsim.export.recording import load_recording
from redcrl_jsbsim.world import LocalFrame

QUICK = ("--scenario", "lrgde_quick", "--mavlink", f"udpin:{LOOPBACK}:0")
FENCE, MISSION = m.MAV_MISSION_TYPE_FENCE, m.MAV_MISSION_TYPE_MISSION
CIRCLE = m.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION


def reset_snapshot(seed: int):
    env = env_for("lrgde_quick")
    try:
        env.reset(seed=seed)
        return env.unwrapped.snapshot()
    finally:
        env.close()


def paused(gcs: Gcs) -> None:
    ack = gcs.command_int(m.MAV_CMD_DO_PAUSE_CONTINUE, p1=0)
    assert ack is not None and ack.result == m.MAV_RESULT_ACCEPTED


def target_of(gcs: Gcs) -> tuple[int, int]:
    (item,) = gcs.download(MISSION)
    return item.x, item.y


def test_fence_and_mission_list_every_threat_and_the_target_with_the_scenarios_coordinates_and_radii():
    expected = reset_snapshot(5)
    with Fly("--policy", "scripted", *QUICK, "--seed", "5") as fly:
        gcs = Gcs(fly.port)
        gcs.hello()
        paused(gcs)
        last = gcs.latest["GLOBAL_POSITION_INT"]  # the last position before the pause took effect
        fence = gcs.download(FENCE)
        (waypoint,) = gcs.download(MISSION)
    assert [(i.command, i.x, i.y) for i in fence] == [
        (CIRCLE, deg_e7(t.lat_deg), deg_e7(t.lon_deg)) for t in expected.threats]
    assert [(i.param1, i.param2) for i in fence] == [
        (float(np.float32(t.cutoff_radius_m)), float(np.float32(t.influence_radius_m))) for t in expected.threats]
    assert waypoint.command == m.MAV_CMD_NAV_WAYPOINT and waypoint.seq == 0
    # the target drives at 5..10 m/s from its start: the waypoint is where it is at the pause
    t_s = last.time_boot_ms / 1000.0
    frame = LocalFrame(expected.ref_lat_deg, expected.ref_lon_deg)
    e, n = frame.to_enu(waypoint.x * 1e-7, waypoint.y * 1e-7)
    assert 5.0 * t_s - 1.0 <= math.hypot(e - expected.target.e_m, n - expected.target.n_m) <= 10.0 * t_s + 1.0


def test_reposition_and_fence_upload_retask_the_shipped_policy_and_the_recording_replays_bit_for_bit(tmp_path):
    new_target = (-6000.0, 3000.0)
    start = reset_snapshot(3)
    frame = LocalFrame(start.ref_lat_deg, start.ref_lon_deg)
    lat, lon = frame.to_latlon(*new_target)
    far_lat, far_lon = frame.to_latlon(8000.0, -8000.0)
    with Fly("--policy", "redcrl_lrgde_quick", *QUICK, "--seed", "3", "--speed", "10", "--episodes", "1",
             "--record", str(tmp_path)) as fly:
        gcs = Gcs(fly.port)
        gcs.hello()
        ack = gcs.command_int(m.MAV_CMD_DO_REPOSITION, lat, lon, p1=-1)
        assert ack is not None and ack.result == m.MAV_RESULT_ACCEPTED
        fence = [(CIRCLE, t.lat_deg, t.lon_deg, t.cutoff_radius_m, t.influence_radius_m) for t in start.threats]
        assert gcs.upload(FENCE, fence + [(CIRCLE, far_lat, far_lon, 500.0, 900.0)]).type == m.MAV_MISSION_ACCEPTED
        assert fly.proc.wait(120) == 0, fly.output()
    (path,) = tmp_path.glob("*.npz")
    rec = load_recording(path)
    assert rec.header.reason == "success"
    assert [e["kind"] for e in rec.header.edits] == ["move_target", "set_threats"]
    assert (rec["target_east_m"][-1], rec["target_north_m"][-1]) == pytest.approx(new_target, abs=0.02)
    assert rec["distance_to_target_m"][-1] <= rec.header.r_det_m
    assert rec.n_threats == 3 and rec["threat_cutoff_m"][2] == 500.0
    assert playback.main([str(path), "--verify"]) == 0


def serve_while(link: MavlinkLink, operate) -> None:
    """Run ``operate()`` (a ground station's side) in a thread while this thread services the link."""
    worker = threading.Thread(target=operate)
    worker.start()
    while worker.is_alive():
        link.service()
        worker.join(0.01)


def test_fence_and_mission_uploads_and_a_fence_clear_reach_the_observation_at_the_next_decision():
    env = env_for("lrgde_quick")
    _, reset_info = env.reset(seed=0)
    operator = EnvOperator()
    operator.attach(env)
    link = MavlinkLink(f"udpin:{LOOPBACK}:0", security=LinkSecurity(LOOPBACK), operator=operator)
    s = env.unwrapped.snapshot()
    frame = LocalFrame(s.ref_lat_deg, s.ref_lon_deg)
    ahead = frame.to_latlon(s.uav_e_m + 3000.0 * math.sin(s.ownship.yaw_rad),
                            s.uav_n_m + 3000.0 * math.cos(s.ownship.yaw_rad))
    goal = frame.to_latlon(-5000.0, 6000.0)
    fence = [(CIRCLE, t.lat_deg, t.lon_deg, t.cutoff_radius_m, t.influence_radius_m) for t in s.threats]
    acks: list = []
    gcs = Gcs(link.local_address()[1])

    def upload() -> None:
        gcs.hello()
        acks.append(gcs.upload(FENCE, fence + [(CIRCLE, *ahead, 600.0, 0.0)]))
        acks.append(gcs.upload(MISSION, [(m.MAV_CMD_NAV_WAYPOINT, *goal, 0.0, 0.0)]))

    def clear() -> None:
        gcs.mav.mission_clear_all_send(1, 1, FENCE)
        acks.append(gcs.recv("MISSION_ACK"))

    try:
        serve_while(link, upload)
        obs, _, _, _, info = env.step(np.zeros(1, np.float32))
        edited = env.unwrapped.snapshot()
        serve_while(link, clear)
        cleared = env.step(np.zeros(1, np.float32))[4]
        left = env.unwrapped.snapshot().threats
    finally:
        link.close()
        gcs.close()
        env.close()
    assert [ack.type for ack in acks] == [m.MAV_MISSION_ACCEPTED] * 3
    assert reset_info["sectors"][1] != 2 and info["sectors"][1] == 2  # the front sector sees the new threat
    assert env.unwrapped.observation_scale.decode(obs).d_front_m == pytest.approx(3000.0, abs=60.0)  # 3 km ahead
    assert len(edited.threats) == 3 and edited.threats[2].cutoff_radius_m == pytest.approx(600.0, abs=1e-3)
    assert edited.threats[2].influence_radius_m > 600.0  # param2 0: the scenario's influence / cutoff ratio
    assert (edited.target.e_m, edited.target.n_m) == pytest.approx((-5000.0, 6000.0), abs=0.02)
    assert cleared["sectors"] == (-1, -1, -1) and left == ()


def test_pause_stops_simulated_time_hold_circles_and_mission_start_begins_the_next_episode():
    with Fly("--policy", "scripted", *QUICK, "--speed", "2") as fly:
        gcs = Gcs(fly.port)
        gcs.hello()
        paused(gcs)
        t_paused = gcs.latest["GLOBAL_POSITION_INT"].time_boot_ms
        later = [gcs.recv("GLOBAL_POSITION_INT", 0.3) for _ in range(5)]
        heartbeat = gcs.recv("HEARTBEAT", 1.5)
        ack = gcs.command_int(m.MAV_CMD_DO_PAUSE_CONTINUE, p1=1)
        resumed = gcs.recv("GLOBAL_POSITION_INT", 2.0, where=lambda msg: msg.time_boot_ms > t_paused)
        gcs.mav.set_mode_send(1, m.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 1)  # HOLD
        hold = gcs.recv("COMMAND_ACK", where=lambda msg: msg.command == m.MAV_CMD_DO_SET_MODE)
        holding = gcs.recv("HEARTBEAT", 2.0, where=lambda msg: msg.custom_mode == 1)
        gcs.recv("ATTITUDE", 3.0, where=lambda msg: msg.roll > 0.8)  # banked into the hold's right turn
        rolls = [gcs.recv("ATTITUDE", 1.0).roll for _ in range(10)]
        restart = gcs.command_int(m.MAV_CMD_MISSION_START)
        fresh = gcs.recv("STATUSTEXT", 3.0, where=lambda msg: "R_det" in msg.text)  # the next episode's start
    assert all(msg is None or msg.time_boot_ms <= t_paused for msg in later)
    assert heartbeat is not None  # the link stays up
    assert ack.result == m.MAV_RESULT_ACCEPTED and resumed is not None
    assert hold.result == m.MAV_RESULT_ACCEPTED and holding is not None
    assert min(rolls) > 0.8  # a steady right turn: 2 g at the f16's 4 g limit is about 60 degrees of bank
    assert restart.result == m.MAV_RESULT_ACCEPTED and fresh is not None
    assert "episode 0: ended by the operator" in fly.output()


@pytest.mark.parametrize("flags, expected", [
    (["--mavlink", "udpin:1.2.3:14550"], "error: --mavlink: host"),
    (["--gcs", "nohost"], "error: --gcs: host"),
    (["--signing-key", "/nonexistent/key"], "error: --signing-key"),
    (["--tacview-live", "70000"], "error: --tacview-live: port"),
    (["--tacview-password", "x"], "error: --tacview-password"),
    (["--policy", "no_such_policy"], "error: "),
])
def test_bad_flags_are_one_error_line_and_status_2(flags, expected, capsys, tmp_path):
    from redcrl_jsbsim.commands import fly

    assert fly.main(["--scenario", "lrgde_quick", "--record", str(tmp_path / "out"), *flags]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(expected) and len(err.splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_bad_commands_are_refused_with_a_reason_and_change_nothing():
    with Fly("--policy", "scripted", *QUICK) as fly:
        gcs = Gcs(fly.port)
        gcs.hello()
        paused(gcs)
        fence, target = gcs.download(FENCE), target_of(gcs)
        position = gcs.latest["GLOBAL_POSITION_INT"]
        outside = gcs.command_int(m.MAV_CMD_DO_REPOSITION, 45.0, 20.0)
        outside_why = gcs.recv("STATUSTEXT", where=lambda msg: "refused" in msg.text)
        keep = [(i.command, i.x * 1e-7, i.y * 1e-7, i.param1, i.param2) for i in fence]
        over_uav = gcs.upload(FENCE, keep + [(CIRCLE, position.lat * 1e-7, position.lon * 1e-7, 800.0, 900.0)])
        over_why = gcs.recv("STATUSTEXT", where=lambda msg: "refused" in msg.text)
        too_many = gcs.upload(FENCE, keep * 33)
        polygon = gcs.upload(FENCE, [(m.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION, *keep[0][1:])] + keep)
        bad_mode = gcs.command_int(m.MAV_CMD_DO_SET_MODE, p1=1, p2=7)
        unknown = gcs.command_int(m.MAV_CMD_COMPONENT_ARM_DISARM, p1=1)
        after_fence, after_target = gcs.download(FENCE), target_of(gcs)
    assert outside.result == m.MAV_RESULT_DENIED and "outside the zone" in outside_why.text
    assert over_uav.type == m.MAV_MISSION_DENIED and "cover the UAV" in over_why.text
    assert too_many.type == m.MAV_MISSION_NO_SPACE and polygon.type == m.MAV_MISSION_UNSUPPORTED
    assert bad_mode.result == m.MAV_RESULT_DENIED and unknown.result == m.MAV_RESULT_UNSUPPORTED
    assert [(i.x, i.y, i.param1) for i in after_fence] == [(i.x, i.y, i.param1) for i in fence]
    assert after_target == target


def test_with_a_signing_key_unsigned_and_wrongly_signed_commands_change_nothing(tmp_path):
    key_file = tmp_path / "gcs.key"
    key_file.write_text("operator passphrase\n")
    from redcrl_jsbsim.export.mavlink_security import read_key

    key = read_key(key_file)
    with Fly("--policy", "scripted", *QUICK, "--signing-key", str(key_file)) as fly:
        signed = Gcs(fly.port, key=key)
        signed.hello()
        paused(signed)
        target = target_of(signed)
        answers = []
        for stranger in (Gcs(fly.port), Gcs(fly.port, key=bytes(32))):
            stranger.hello()  # read-only traffic is answered
            answers.append(stranger.command_int(m.MAV_CMD_DO_REPOSITION, 40.01, 20.01, timeout=0.7))
            answers.append(stranger.command_int(m.MAV_CMD_DO_PAUSE_CONTINUE, p1=1, timeout=0.7))
            assert target_of(stranger) == target
        moved = signed.command_int(m.MAV_CMD_DO_REPOSITION, 40.01, 20.01)
        assert target_of(signed) == (deg_e7(40.01), deg_e7(20.01))
        fly.stop()
    assert answers == [None] * 4
    assert "MAVLink: 4 messages ignored" in fly.output()
    assert moved.result == m.MAV_RESULT_ACCEPTED


def test_without_a_key_a_command_from_another_address_changes_nothing():
    with Fly("--policy", "scripted", *QUICK) as fly:
        gcs = Gcs(fly.port)
        gcs.hello()
        paused(gcs)
        target = target_of(gcs)
        stranger = Gcs(fly.port, source_host="127.0.0.2")
        stranger.mav.heartbeat_send(m.MAV_TYPE_GCS, m.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        ack = stranger.command_int(m.MAV_CMD_DO_REPOSITION, 40.01, 20.01, timeout=0.7)
        heard = stranger.recv("HEARTBEAT", 1.2)  # the vehicle beats once a second
        assert target_of(gcs) == target
        fly.stop()
    assert ack is None and heard is None  # the stranger is not even answered
    assert "MAVLink: 2 messages ignored" in fly.output()  # its heartbeat and its command


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_ends_the_live_run_cleanly_even_with_sigint_inherited_ignored(sig, code):
    fly = Fly("--policy", "scripted", *QUICK, preexec=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    assert fly.stop(sig) == code, fly.output()
    assert "stopped" in fly.output() and "Traceback" not in fly.output()
