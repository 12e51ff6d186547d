"""A pymavlink ground station on a raw loopback UDP socket, and redcrl-fly as a child process, for the tests.

The ground station encodes and parses with pymavlink's MAVLink 2 dialect
module directly (``pymavlink.dialects.v20.common``), so it speaks MAVLink 2
whatever ``MAVLINK20`` said when ``mavutil`` was first imported, and it can
bind to any loopback address (127.0.0.2 plays a stranger) and sign with any key.
"""

from __future__ import annotations

import re
import socket
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from pymavlink.dialects.v20 import common as m

LOOPBACK = "127.0.0.1"
ROOT = Path(__file__).resolve().parents[1]


class Gcs:
    """Sends to the vehicle at (LOOPBACK, port) from ``source_host``; ``key`` signs what it sends."""

    def __init__(self, port: int, source_host: str = LOOPBACK, key: bytes | None = None) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind((source_host, 0))
        self.sock.settimeout(0.05)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
        self.address = (LOOPBACK, port)
        self.mav = m.MAVLink(self, srcSystem=255, srcComponent=190)
        self.mav.robust_parsing = True
        if key is not None:
            self.mav.signing.secret_key = key
            self.mav.signing.sign_outgoing = True
            self.mav.signing.link_id = 1
            self.mav.signing.timestamp = int((time.time() - 1420070400) * 100_000)
            self.mav.signing.allow_unsigned_callback = lambda mav, msg_id: True  # read whatever comes back
        self.inbox: list = []
        self.latest: dict = {}
        """The last message of each kind ever received."""

    def write(self, data: bytes) -> None:
        self.sock.sendto(data, self.address)

    def close(self) -> None:
        self.sock.close()

    def poll(self) -> None:
        try:
            data = self.sock.recv(65535)
        except (socket.timeout, BlockingIOError):
            return
        for msg in self.mav.parse_buffer(data) or ():
            if msg.get_type() != "BAD_DATA":
                self.inbox.append(msg)
                self.latest[msg.get_type()] = msg

    def recv(self, kind: str, timeout: float = 5.0, where=lambda msg: True):
        """The first message of ``kind`` (satisfying ``where``) that arrives, or None after ``timeout``."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for i, msg in enumerate(self.inbox):
                if msg.get_type() == kind and where(msg):
                    del self.inbox[: i + 1]
                    return msg
            self.inbox.clear()
            self.poll()
        return None

    def hello(self) -> None:
        """Announce ourselves (udpin vehicles send to whoever spoke last) and wait for a heartbeat."""
        for _ in range(20):
            self.mav.heartbeat_send(m.MAV_TYPE_GCS, m.MAV_AUTOPILOT_INVALID, 0, 0, 0)
            if self.recv("HEARTBEAT", 0.5) is not None:
                return
        raise AssertionError("no heartbeat from the vehicle")

    def download(self, mission_type: int) -> list:
        """Every item of ``mission_type`` through the mission protocol."""
        self.mav.mission_request_list_send(1, 1, mission_type)
        count = self.recv("MISSION_COUNT", where=lambda msg: msg.mission_type == mission_type)
        assert count is not None, "no MISSION_COUNT"
        items = []
        for seq in range(count.count):
            self.mav.mission_request_int_send(1, 1, seq, mission_type)
            item = self.recv("MISSION_ITEM_INT", where=lambda msg: msg.seq == seq)
            assert item is not None, f"no item {seq}"
            items.append(item)
        self.mav.mission_ack_send(1, 1, m.MAV_MISSION_ACCEPTED, mission_type)
        return items

    def upload(self, mission_type: int, items: list[tuple]) -> object:
        """Upload ``items`` (command, lat_deg, lon_deg, param1, param2) each; returns the MISSION_ACK."""
        self.mav.mission_count_send(1, 1, len(items), mission_type)
        end = time.monotonic() + 10
        while time.monotonic() < end:
            self.poll()
            for msg in self.inbox:
                if msg.get_type() == "MISSION_ACK":
                    self.inbox.clear()
                    return msg
                if msg.get_type() == "MISSION_REQUEST_INT" and msg.mission_type == mission_type:
                    command, lat, lon, p1, p2 = items[msg.seq]
                    self.mav.mission_item_int_send(1, 1, msg.seq, m.MAV_FRAME_GLOBAL, command, 0, 1, p1, p2, 0, 0,
                                                   round(lat * 1e7), round(lon * 1e7), 0.0, mission_type)
            self.inbox.clear()
        raise AssertionError("no MISSION_ACK")

    def command_int(self, command: int, lat: float = 0.0, lon: float = 0.0, p1: float = 0.0, p2: float = 0.0,
                    timeout: float = 1.5):
        """Send a COMMAND_INT; returns its COMMAND_ACK (None: no answer within ``timeout``)."""
        self.mav.command_int_send(1, 1, m.MAV_FRAME_GLOBAL, command, 0, 0, p1, p2, 0, 0,
                                  round(lat * 1e7), round(lon * 1e7), 0.0)
        return self.recv("COMMAND_ACK", timeout, where=lambda msg: msg.command == command)


class Fly:
    """``redcrl-fly ARGS`` as a child process; the bound MAVLink / Tacview ports are read from its output."""

    def __init__(self, *args: str, preexec=None) -> None:
        self.proc = subprocess.Popen([sys.executable, "-m", "redcrl_jsbsim.commands.fly", *args],
                                     cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     preexec_fn=preexec)
        self.lines: list[str] = []
        self._ready = threading.Event()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        if not self._ready.wait(60):
            self.stop()
            raise AssertionError("redcrl-fly did not start:\n" + "".join(self.lines))
        text = "".join(self.lines)
        self.port = int(re.search(r"bound [\d.]+:(\d+)", text).group(1))
        tacview = re.search(r"Tacview: [\d.]+:(\d+)", text)
        self.tacview_port = int(tacview.group(1)) if tacview else None

    def _read(self) -> None:
        wanted = ("MAVLink:", "Tacview:") if "--tacview-live" in self.proc.args else ("MAVLink:",)  # type: ignore
        for line in self.proc.stdout:  # type: ignore[union-attr]
            self.lines.append(line)
            if all(any(seen.startswith(w) for seen in self.lines) for w in wanted):
                self._ready.set()
        self._ready.set()  # it ended: the caller reads why

    def output(self) -> str:
        return "".join(self.lines)

    def stop(self, sig: int | None = None) -> int:
        """Signal it (default SIGTERM) and wait; killed if it does not end in 20 s."""
        if self.proc.poll() is None:
            self.proc.send_signal(sig or signal.SIGTERM)
        try:
            code = self.proc.wait(20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            code = self.proc.wait()
        self._reader.join(5)  # every line it printed is in self.lines
        return code

    def __enter__(self) -> Fly:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()
