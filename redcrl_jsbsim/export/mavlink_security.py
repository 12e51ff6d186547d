"""Who may command the vehicle: the configured ground station's address and, with a key, MAVLink 2 signing.

Two gates, both counted in :attr:`LinkSecurity.ignored`:

- the address: the transport drops every packet (UDP) or connection (TCP)
  that does not come from ``gcs_host`` (see :mod:`~redcrl_jsbsim.export.mavlink_transport`);
- the signature: with a key, a message that changes anything (a command, a
  mission or fence upload, a mode change) must carry a valid MAVLink 2
  signature (pymavlink checks it: SHA-256 over the key and the frame, time
  stamps that only go forward); an unsigned or wrongly signed one is ignored.
  Read-only requests (parameters, mission downloads) are answered either way,
  and everything the vehicle sends is signed.

The key file holds the 32-byte secret as 64 hexadecimal digits, or any other
text, whose SHA-256 is the key (MAVProxy's ``signing setup PASSPHRASE``
derives its key the same way).
"""

from __future__ import annotations

import hashlib
import string
import time
from pathlib import Path

from redcrl_jsbsim.errors import ConfigError

_SIGNING_EPOCH_S = 1420070400  # 2015-01-01T00:00:00Z: MAVLink signing time stamps count 10 us from here
MAX_KEY_FILE_BYTES = 4096


def read_key(path: str | Path) -> bytes:
    """The 32-byte signing key of a key file; ConfigError for a missing, empty or oversized file."""
    path = Path(path)
    try:
        data = path.read_bytes()[:MAX_KEY_FILE_BYTES + 1]
    except OSError as exc:
        raise ConfigError("--signing-key", None, f"a readable key file; {path}: {exc.strerror or exc}") from None
    text = data.decode("utf-8", "replace").strip()
    if not text or len(data) > MAX_KEY_FILE_BYTES:
        raise ConfigError("--signing-key", None, f"a key file of 1..{MAX_KEY_FILE_BYTES} bytes (64 hex digits "
                                                 f"or a passphrase); {path} has {len(data)}")
    if len(text) == 64 and all(c in string.hexdigits for c in text):
        return bytes.fromhex(text)
    return hashlib.sha256(text.encode("utf-8")).digest()


def _signature_first(key: bytes, check):
    """pymavlink's check records a stream's time stamp before it compares the signature, so one wrongly signed
    message with a late time stamp would lock the real ground station out; compare first."""
    def checked(msgbuf, src_system: int, src_component: int) -> bool:
        if hashlib.sha256(key + bytes(msgbuf[:-6])).digest()[:6] != bytes(msgbuf[-6:]):
            return False
        return check(msgbuf, src_system, src_component)
    return checked


class LinkSecurity:
    """The link's gates: ``gcs_host`` (None = any address) and an optional signing ``key``."""

    def __init__(self, gcs_host: str | None = None, key: bytes | None = None) -> None:
        self.gcs_host = gcs_host
        self.key = key
        self.ignored = 0
        """Messages refused for a missing or bad signature (the transport counts foreign packets)."""

    def setup(self, mav) -> None:
        """Sign outgoing messages and accept unsigned incoming ones (the per-message gate is :meth:`allows`)."""
        if self.key is None:
            return
        mav.signing.secret_key = self.key
        mav.signing.sign_outgoing = True
        mav.signing.link_id = 0
        mav.signing.timestamp = int((time.time() - _SIGNING_EPOCH_S) * 100_000)
        mav.signing.allow_unsigned_callback = lambda _mav, _msg_id: True
        mav.check_signature = _signature_first(self.key, mav.check_signature)

    def allows(self, message, changes: bool) -> bool:
        """Whether ``message`` may take effect; a refused one is counted."""
        if not changes or self.key is None or message.get_signed():
            return True
        self.ignored += 1
        return False
