"""Where MAVLink bytes go: endpoint parsing and non-blocking sockets that never stall the simulation.

Endpoints (the pymavlink/MAVProxy spelling):

- ``udpout:HOST:PORT`` send to a ground station listening on HOST:PORT (QGroundControl
  and Mission Planner listen on UDP 14550); replies come back on the same socket.
- ``udpin:HOST:PORT`` listen on HOST:PORT and send to whoever spoke last.
- ``tcpin:HOST:PORT`` a TCP server a ground station connects to (like SITL's 5760).

HOST is an IPv4 address or ``localhost``; names are not resolved, so a typo
cannot turn into a DNS query or a hang. Every send is non-blocking: a full
buffer, nobody listening (ICMP port unreachable, seen as
ConnectionRefusedError on a connected UDP socket) or a vanished TCP client
drops the bytes and counts them, it never raises into the caller.

``open_transport(endpoint, allowed_host)``: with an ``allowed_host`` a
``udpin`` socket drops datagrams from any other address and a ``tcpin``
server closes connections from one (counted in ``foreign_packets``), so a
stranger never reaches the parser nor becomes the peer telemetry goes to.
A ``udpout`` socket is connected: the kernel only delivers its destination's replies.
"""

from __future__ import annotations

import ipaddress
import socket
from typing import NamedTuple, Protocol

from redcrl_jsbsim.errors import ConfigError

ENDPOINT_KINDS: tuple[str, ...] = ("udpout", "udpin", "tcpin")
_EXPECTED = "an endpoint KIND:HOST:PORT with KIND one of udpout, udpin, tcpin, e.g. udpout:127.0.0.1:14550"
_TCP_BACKLOG_BYTES = 1 << 18
_RECV_BYTES = 65535


class Endpoint(NamedTuple):
    kind: str
    host: str
    port: int

    def __str__(self) -> str:
        return f"{self.kind}:{self.host}:{self.port}"


def parse_endpoint(text: str, source: str = "--mavlink") -> Endpoint:
    """Validate an endpoint string before anything runs; ConfigError names what is wrong."""
    parts = str(text).split(":")
    if len(parts) != 3:
        raise ConfigError(source, None, f"{_EXPECTED}; got {text!r}")
    kind, host, port_text = parts
    if kind not in ENDPOINT_KINDS:
        raise ConfigError(source, "kind", f"one of {', '.join(ENDPOINT_KINDS)}; got {kind!r} in {text!r}")
    if host == "localhost":
        host = "127.0.0.1"
    try:
        address = ipaddress.IPv4Address(host)
    except ValueError:
        raise ConfigError(source, "host", f"an IPv4 address or 'localhost'; got {host!r} in {text!r}") from None
    if kind == "udpout" and (address.is_unspecified or address.is_multicast):
        raise ConfigError(source, "host", f"the address of a ground station to send to; got {host!r} in {text!r}")
    try:
        port = int(port_text)
    except ValueError:
        port = -1
    lowest = 1 if kind == "udpout" else 0
    if not lowest <= port <= 65535:
        raise ConfigError(source, "port", f"an integer port {lowest}..65535; got {port_text!r} in {text!r}")
    return Endpoint(kind, host, port)


class Transport(Protocol):
    """A byte pipe to a ground station; ``write`` is what pymavlink's encoder calls."""

    dropped_bytes: int
    foreign_packets: int

    def write(self, data: bytes) -> None: ...

    def read(self) -> bytes: ...

    def local_address(self) -> tuple[str, int]: ...

    def close(self) -> None: ...


def _bind(sock: socket.socket, endpoint: Endpoint) -> None:
    """A port in use or an address this machine does not have is bad input, reported before anything runs."""
    try:
        sock.bind((endpoint.host, endpoint.port))
    except OSError as exc:
        sock.close()
        raise ConfigError("--mavlink", None, f"a free local address to listen on; {endpoint} failed: {exc}") from None


def open_transport(endpoint: Endpoint, allowed_host: str | None = None) -> Transport:
    """The socket of ``endpoint``; ``allowed_host``: the only address packets are taken from (None: any)."""
    return _TRANSPORTS[endpoint.kind](endpoint, allowed_host)


class _Udp:
    def __init__(self, allowed_host: str | None) -> None:
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.setblocking(False)
        self.dropped_bytes = 0
        self.foreign_packets = 0
        self._allowed = allowed_host

    def local_address(self) -> tuple[str, int]:
        return self._sock.getsockname()

    def close(self) -> None:
        self._sock.close()

    def _drain(self) -> tuple[bytes, tuple[str, int] | None]:
        chunks: list[bytes] = []
        peer = None
        while True:
            try:
                data, sender = self._sock.recvfrom(_RECV_BYTES)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:  # a queued ICMP error (nobody listening): nothing to read
                continue
            if self._allowed is not None and sender[0] != self._allowed:
                self.foreign_packets += 1
                continue
            chunks.append(data)
            peer = sender
        return b"".join(chunks), peer


class UdpOut(_Udp):
    """Connected UDP socket: fixed destination, replies accepted only from it."""

    def __init__(self, endpoint: Endpoint, allowed_host: str | None = None) -> None:
        super().__init__(None)
        self._sock.connect((endpoint.host, endpoint.port))

    def write(self, data: bytes) -> None:
        try:
            self._sock.send(data)
        except OSError:  # ConnectionRefusedError when nobody listens, BlockingIOError when full
            self.dropped_bytes += len(data)

    def read(self) -> bytes:
        return self._drain()[0]


class UdpIn(_Udp):
    """Bound UDP socket; sends go to the last peer that sent us something."""

    def __init__(self, endpoint: Endpoint, allowed_host: str | None = None) -> None:
        super().__init__(allowed_host)
        _bind(self._sock, endpoint)
        self._peer: tuple[str, int] | None = None

    def write(self, data: bytes) -> None:
        if self._peer is None:
            self.dropped_bytes += len(data)
            return
        try:
            self._sock.sendto(data, self._peer)
        except OSError:
            self.dropped_bytes += len(data)

    def read(self) -> bytes:
        data, sender = self._drain()
        if sender is not None:
            self._peer = sender
        return data


class TcpIn:
    """Non-blocking TCP server holding one ground-station client; a newer client replaces an older one.

    Output is queued up to a bound and flushed as the socket accepts it; a
    message that does not fit is dropped whole, so the stream never carries a
    cut-off MAVLink frame.
    """

    def __init__(self, endpoint: Endpoint, allowed_host: str | None = None) -> None:
        self._allowed = allowed_host
        self.foreign_packets = 0
        self._server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        _bind(self._server, endpoint)
        self._server.listen(1)
        self._server.setblocking(False)
        self._client: socket.socket | None = None
        self._pending = bytearray()
        self.dropped_bytes = 0

    def local_address(self) -> tuple[str, int]:
        return self._server.getsockname()

    def write(self, data: bytes) -> None:
        self._accept()
        if self._client is None or len(self._pending) + len(data) > _TCP_BACKLOG_BYTES:
            self.dropped_bytes += len(data)
            return
        self._pending += data
        self._flush()

    def read(self) -> bytes:
        self._accept()
        chunks: list[bytes] = []
        while self._client is not None:
            try:
                data = self._client.recv(_RECV_BYTES)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                self._drop_client()
                break
            if not data:
                self._drop_client()
                break
            chunks.append(data)
        self._flush()
        return b"".join(chunks)

    def close(self) -> None:
        self._drop_client()
        self._server.close()

    def _accept(self) -> None:
        try:
            client, address = self._server.accept()
        except OSError:  # BlockingIOError: nobody waiting
            return
        if self._allowed is not None and address[0] != self._allowed:
            self.foreign_packets += 1
            client.close()
            return
        self._drop_client()
        client.setblocking(False)
        client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._client = client

    def _flush(self) -> None:
        while self._client is not None and self._pending:
            try:
                sent = self._client.send(self._pending)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                self._drop_client()
                return
            del self._pending[:sent]

    def _drop_client(self) -> None:
        if self._client is not None:
            self._client.close()
        self._client = None
        self.dropped_bytes += len(self._pending)
        self._pending.clear()


_TRANSPORTS: dict[str, type] = {"udpout": UdpOut, "udpin": UdpIn, "tcpin": TcpIn}
