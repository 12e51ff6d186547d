"""Tacview real-time telemetry: a TCP host that streams ACMI 2.2 to any number of Tacview viewers.

The protocol (Tacview's "Real-time Telemetry" reference): the host sends
``XtraLib.Stream.0\\nTacview.RealTimeTelemetry.0\\n<host name>\\n\\0``; the
viewer answers ``XtraLib.Stream.0\\nTacview.RealTimeTelemetry.0\\n<user
name>\\n<password hash>\\0``; then the host sends plain ACMI text. With a
password set, the hash must be the CRC-32 (zlib's) of the password's UTF-16LE
bytes in lower-case hexadecimal, as the open-source viewers send it; a viewer
with a wrong or missing hash is disconnected. Without a password any hash is
taken.

A viewer that joins late gets the header and a frame with every object as it
is now, then the live lines. Nothing here ever waits: sockets are
non-blocking, each viewer has its own output buffer of at most
``max_buffer_bytes``, and a viewer whose buffer overflows (it stalled) or whose
socket fails (it left) is dropped, so the simulation runs at its own pace.
"""

from __future__ import annotations

import socket
import time
import zlib
from typing import Callable, NamedTuple

from redcrl_jsbsim.errors import ConfigError

MAGIC = b"XtraLib.Stream.0\nTacview.RealTimeTelemetry.0\n"
MAX_HANDSHAKE_BYTES = 4096
MAX_BUFFER_BYTES = 1 << 20
POLL_S = 0.05
"""How often (wall seconds) the server looks for new viewers and for viewers that left."""
KERNEL_BUFFER_BYTES = 1 << 17
"""Each viewer's socket send buffer: fixed, so a stalled viewer is noticed after a bounded amount of data."""
_EXPECTED = "[HOST:]PORT with HOST an IPv4 address or localhost (default 127.0.0.1) and PORT 0..65535"


class TacviewAddress(NamedTuple):
    host: str
    port: int


def parse_tacview_address(text: str) -> TacviewAddress:
    """``[HOST:]PORT`` (host defaults to loopback); ConfigError naming the flag otherwise."""
    from redcrl_jsbsim.export.mavlink_transport import parse_endpoint

    host, _, port = str(text).rpartition(":")
    endpoint = parse_endpoint(f"tcpin:{host or '127.0.0.1'}:{port}", "--tacview-live")
    return TacviewAddress(endpoint.host, endpoint.port)


def password_hash(password: str) -> str:
    """What a viewer sends for ``password``: CRC-32 of its UTF-16LE bytes, lower-case hexadecimal."""
    return format(zlib.crc32(password.encode("utf-16-le")), "x")


class _Viewer:
    __slots__ = ("sock", "inbox", "outbox", "ready", "joined", "blocked")

    def __init__(self, sock: socket.socket) -> None:
        self.sock, self.inbox, self.outbox = sock, bytearray(), bytearray()
        self.ready = self.joined = False  # past the handshake; sent the header and the state
        self.blocked = False  # its socket was full: try again at the next poll only


class TacviewServer:
    """Host of a real-time session on ``address``; feed it with :meth:`send` and call :meth:`service` often."""

    def __init__(self, address: TacviewAddress, password: str | None = None,
                 max_buffer_bytes: int = MAX_BUFFER_BYTES) -> None:
        self._server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self._server.bind(tuple(address))
        except OSError as exc:
            self._server.close()
            raise ConfigError("--tacview-live", None, f"a free local address; {address.host}:{address.port} "
                                                      f"failed: {exc}") from None
        self._server.listen(8)
        self._server.setblocking(False)
        self._hello = MAGIC + b"redcrl-jsbsim\n\0"
        self._hash = None if password is None else password_hash(password)
        self._max = max_buffer_bytes
        self._viewers: list[_Viewer] = []
        self._joining: Callable[[], list[str]] = list
        self._polled = -POLL_S
        self.dropped = 0
        """Viewers dropped: stalled, gone, or a wrong handshake or password."""

    def local_address(self) -> tuple[str, int]:
        return self._server.getsockname()

    @property
    def viewers(self) -> int:
        """Viewers past the handshake."""
        return sum(v.ready for v in self._viewers)

    def set_join_lines(self, lines: Callable[[], list[str]]) -> None:
        """What a viewer that joins is sent first (the header and the current state), asked when it joins."""
        self._joining = lines

    def send(self, lines: list[str]) -> None:
        """Queue ``lines`` for every viewer past its handshake; never blocks."""
        if lines and self._viewers:
            data = ("\n".join(lines) + "\n").encode("utf-8")
            for viewer in list(self._viewers):
                if viewer.joined:
                    self._queue(viewer, data)
                elif viewer.ready:
                    self._join(viewer)  # the state it gets includes these lines
        self.service()

    def service(self) -> None:
        """Flush buffers; every POLL_S also accept viewers, read handshakes and notice viewers that left."""
        now = time.monotonic()
        poll = now - self._polled >= POLL_S
        if poll:
            self._polled = now
            self._accept()
        for viewer in list(self._viewers):
            if not viewer.ready and poll:
                self._read_handshake(viewer)
            if viewer in self._viewers:
                self._flush(viewer, poll)

    def close(self) -> None:
        for viewer in list(self._viewers):
            self._drop(viewer, counted=False)
        self._server.close()

    def _accept(self) -> None:
        while True:
            try:
                sock, _ = self._server.accept()
            except OSError:  # BlockingIOError: nobody waiting
                return
            sock.setblocking(False)
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, KERNEL_BUFFER_BYTES)
            viewer = _Viewer(sock)
            self._viewers.append(viewer)
            viewer.outbox += self._hello

    def _read_handshake(self, viewer: _Viewer) -> None:
        try:
            data = viewer.sock.recv(MAX_HANDSHAKE_BYTES)
        except (BlockingIOError, InterruptedError):
            return
        except OSError:
            self._drop(viewer)
            return
        if not data:
            self._drop(viewer)
            return
        viewer.inbox += data
        if b"\0" not in viewer.inbox:
            if len(viewer.inbox) > MAX_HANDSHAKE_BYTES:
                self._drop(viewer)
            return
        lines = bytes(viewer.inbox.split(b"\0", 1)[0]).decode("utf-8", "replace").split("\n")
        if "\n".join(lines[:2]).encode() + b"\n" != MAGIC or len(lines) < 3:
            self._drop(viewer)
            return
        given = lines[3].strip().lower() if len(lines) > 3 else ""
        if self._hash is not None and given != self._hash:
            self._drop(viewer)
            return
        viewer.ready = True
        viewer.inbox.clear()
        self._join(viewer)

    def _join(self, viewer: _Viewer) -> None:
        """Send the header and the current state, once there are any (a viewer may come before the run)."""
        lines = self._joining()
        if lines:
            viewer.joined = True
            self._queue(viewer, ("\n".join(lines) + "\n").encode("utf-8"))

    def _queue(self, viewer: _Viewer, data: bytes) -> None:
        if len(viewer.outbox) + len(data) > self._max:
            self._drop(viewer)  # stalled: it would hold the whole run back
            return
        viewer.outbox += data

    def _flush(self, viewer: _Viewer, poll: bool) -> None:
        if viewer.blocked and not poll:
            return
        viewer.blocked = False
        while viewer.outbox:
            try:
                sent = viewer.sock.send(viewer.outbox)
            except (BlockingIOError, InterruptedError):
                viewer.blocked = True
                return
            except OSError:
                self._drop(viewer)
                return
            del viewer.outbox[:sent]
        if viewer.ready and poll:  # a viewer says nothing after its handshake: anything readable is its leaving
            try:
                if viewer.sock.recv(4096) == b"":
                    self._drop(viewer)
            except (BlockingIOError, InterruptedError):
                pass
            except OSError:
                self._drop(viewer)

    def _drop(self, viewer: _Viewer, counted: bool = True) -> None:
        viewer.sock.close()
        self._viewers.remove(viewer)
        self.dropped += counted
