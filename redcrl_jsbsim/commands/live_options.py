"""The live-viewer flags shared by redcrl-fly, evaluate.py and the replay command: ``--tacview-live``,
``--tacview-password``; and the ground-station security flags of redcrl-fly (``--gcs``, ``--signing-key``)."""

from __future__ import annotations

import argparse
from typing import Any

from redcrl_jsbsim.errors import ConfigError


def add_tacview_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tacview-live", metavar="[HOST:]PORT", default=None,
                        help="serve Tacview real-time telemetry on HOST:PORT (default host 127.0.0.1; Tacview's "
                             "port is 42674); several viewers at once, late ones get the current state")
    parser.add_argument("--tacview-password", metavar="TEXT", default=None,
                        help="with --tacview-live: the password viewers must give")


def check_tacview_arguments(args: argparse.Namespace) -> None:
    if args.tacview_password is not None and args.tacview_live is None:
        raise ConfigError(None, "--tacview-password", "--tacview-live as well")
    if args.tacview_live is not None:
        from redcrl_jsbsim.export.tacview_live import parse_tacview_address

        parse_tacview_address(args.tacview_live)


def open_tacview(args: argparse.Namespace) -> Any:
    """The TacviewServer of the flags (bound now: a busy port is a ConfigError), or None."""
    if args.tacview_live is None:
        return None
    from redcrl_jsbsim.export.tacview_live import TacviewServer, parse_tacview_address

    return TacviewServer(parse_tacview_address(args.tacview_live), args.tacview_password)


def add_security_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--gcs", metavar="HOST", default="127.0.0.1",
                        help="the ground station's IPv4 address: packets from any other are ignored and counted "
                             "(default: %(default)s)")
    parser.add_argument("--signing-key", metavar="FILE", default=None,
                        help="MAVLink 2 signing: commands must be signed with this key (64 hex digits or a "
                             "passphrase, as MAVProxy's `signing setup`); the vehicle signs what it sends")


def link_security(args: argparse.Namespace) -> Any:
    """The LinkSecurity of the flags (the key file read now); a ``udpout`` link's ground station is its
    destination (the connected socket hears nobody else)."""
    from redcrl_jsbsim.export.mavlink_security import LinkSecurity, read_key
    from redcrl_jsbsim.export.mavlink_transport import parse_endpoint

    endpoint = parse_endpoint(args.mavlink)
    host = endpoint.host if endpoint.kind == "udpout" else parse_endpoint(f"udpout:{args.gcs}:1", "--gcs").host
    return LinkSecurity(host, None if args.signing_key is None else read_key(args.signing_key))
