"""Tacview real-time telemetry on loopback: a test viewer speaking the protocol receives a strictly valid ACMI 2.2
stream from a live run, two at once (one joining late), the password is checked, and a stalled viewer is dropped
without holding the run back (its speed: bench/tacview_stall.py)."""

from __future__ import annotations

import socket
import threading
import time

import pytest

from acmi_strict import read_acmi
from gcs_support import LOOPBACK, Fly
from redcrl_jsbsim.env.make import env_for
from redcrl_jsbsim.export.acmi import TARGET_ID, THREAT_ID0, UAV_ID
from redcrl_jsbsim.export.observers import TacviewObserver
from redcrl_jsbsim.export.tacview_live import MAGIC, TacviewAddress, TacviewServer, password_hash
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.episodes.rollout import EpisodeStart, run_episode


def connect(port: int, password_hash_text: str = "0") -> tuple[socket.socket, bytes]:
    """A viewer past the handshake: (socket, the host's handshake)."""
    sock = socket.create_connection((LOOPBACK, port), timeout=10)
    hello = b""
    while not hello.endswith(b"\0"):
        chunk = sock.recv(1)
        assert chunk, "the host closed during its handshake"
        hello += chunk
    sock.sendall(MAGIC + b"test viewer\n" + password_hash_text.encode() + b"\0")
    return sock, hello


def read_for(sock: socket.socket, seconds: float) -> bytes:
    data, end = b"", time.monotonic() + seconds
    sock.settimeout(0.1)
    while time.monotonic() < end:
        try:
            chunk = sock.recv(65536)
        except socket.timeout:
            continue
        if not chunk:
            break
        data += chunk
    return data


def complete_lines(data: bytes) -> str:
    text = data.decode("utf-8")
    return text[: text.rfind("\n") + 1]


def test_two_viewers_one_late_receive_a_valid_acmi_stream_from_a_live_run():
    with Fly("--policy", "scripted", "--scenario", "lrgde_quick", "--mavlink", f"udpin:{LOOPBACK}:0",
             "--speed", "10", "--tacview-live", f"{LOOPBACK}:0") as fly:
        early, hello = connect(fly.tacview_port)
        first = read_for(early, 1.0)
        late, _ = connect(fly.tacview_port)
        both = [first + read_for(early, 1.5), read_for(late, 1.5)]
        early.close()  # a viewer that leaves: the run and the other viewer go on
        after = read_for(late, 1.0)
        late.close()
        assert fly.proc.poll() is None
    assert hello.startswith(MAGIC) and hello.endswith(b"\n\0")
    streams = [read_acmi(complete_lines(data)) for data in both]
    for acmi in streams:
        assert {UAV_ID, TARGET_ID, THREAT_ID0, THREAT_ID0 + 1} <= set(acmi.objects)
        assert acmi.objects[UAV_ID].properties["Type"] == "Air+FixedWing"
        assert acmi.objects[THREAT_ID0].properties["Type"].endswith("AntiAircraft")
        assert len(acmi.frame_times) > 20 and acmi.frame_times == sorted(acmi.frame_times)
        assert acmi.globals["ReferenceLatitude"] == "40.0000000"
    assert streams[1].frame_times[0] > streams[0].frame_times[0] + 0.5  # joined late: the state of then
    assert b"\n#" in after


def test_the_password_is_checked():
    with Fly("--policy", "scripted", "--scenario", "lrgde_quick", "--mavlink", f"udpin:{LOOPBACK}:0",
             "--tacview-live", f"{LOOPBACK}:0", "--tacview-password", "s3cret") as fly:
        wrong, _ = connect(fly.tacview_port, password_hash("guess"))
        right, _ = connect(fly.tacview_port, password_hash("s3cret"))
        refused, accepted = read_for(wrong, 1.0), read_for(right, 1.0)
        wrong.close()
        right.close()
    assert refused == b""
    assert accepted.startswith(b"FileType=text/acmi/tacview\nFileVersion=2.2\n")


def test_a_stalled_viewer_is_dropped_and_the_run_goes_on():
    server = TacviewServer(TacviewAddress(LOOPBACK, 0), max_buffer_bytes=1 << 16)
    stalled = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    stalled.connect(server.local_address())
    stalled.sendall(MAGIC + b"stalled\n0\0")  # and never reads
    env = env_for("lrgde_quick")
    try:
        for _ in range(20):
            server.service()
            if server.viewers:
                break
            time.sleep(0.05)
        assert server.viewers == 1
        observer, policy = TacviewObserver(server), ScriptedGuidance.for_env(env)
        episodes = 0
        while server.viewers and episodes < 40:  # until the kernel's and the server's buffers are full
            run_episode(env, policy, EpisodeStart(episodes, episodes, {}), [observer])
            episodes += 1
    finally:
        env.close()
        server.close()
        stalled.close()
    assert server.dropped == 1 and server.viewers == 0
    assert episodes >= 2  # it took more than the buffers' worth of data, and the episodes went on


@pytest.mark.parametrize("text, expected", [("42674", (LOOPBACK, 42674)), ("0.0.0.0:5000", ("0.0.0.0", 5000)),
                                            ("localhost:7", (LOOPBACK, 7))])
def test_tacview_addresses(text, expected):
    from redcrl_jsbsim.export.tacview_live import parse_tacview_address

    assert tuple(parse_tacview_address(text)) == expected


def test_a_replay_streams_the_recording_to_a_viewer(tmp_path):
    from export_support import record_episodes
    from redcrl_jsbsim.export.pacer import play_recording
    from redcrl_jsbsim.export.recording import load_recording

    recording = load_recording(record_episodes(tmp_path, 1, seed=2)[0])
    server = TacviewServer(TacviewAddress(LOOPBACK, 0))
    received: list[bytes] = []

    def watch() -> None:
        sock, _ = connect(server.local_address()[1])
        received.append(read_for(sock, 30.0))  # until the host closes
        sock.close()

    viewer = threading.Thread(target=watch)
    viewer.start()
    try:
        while not server.viewers:  # play once the viewer is in
            server.service()
            time.sleep(0.01)
        play_recording(recording, None, speed=50.0, show_progress=False, tacview=server)
    finally:
        server.close()
    viewer.join(30)
    acmi = read_acmi(complete_lines(received[0]))
    assert acmi.frame_times[-1] == pytest.approx(recording["t_s"][-1], abs=5e-4)
    assert len(acmi.frame_times) >= recording.n_steps
    assert {UAV_ID, TARGET_ID} <= set(acmi.objects)


def test_evaluate_streams_to_tacview(capsys):
    from redcrl_jsbsim.commands import evaluate

    assert evaluate.main(["--scenario", "lrgde_quick", "--episodes", "1", "--no-progress",
                          "--tacview-live", f"{LOOPBACK}:0"]) == 0
    assert "SR" in capsys.readouterr().out
