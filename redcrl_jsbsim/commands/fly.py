"""Fly a policy live for a ground station and Tacview, until stopped: the operator in the loop.

    redcrl-fly --policy redcrl_lrgde_default --scenario lrgde_default --mavlink udpin:0.0.0.0:14550 --gcs 192.168.1.20
    redcrl-fly --policy scripted --scenario lrgde_quick --speed 4 --tacview-live 42674
    redcrl-fly --policy runs/redcrl_lrgde_quick_seed0 --signing-key gcs.key --record flown/

The UAV flies in real time (``--speed X``: X times faster) one episode after
the other (episode i: seed ``--seed + i``) until Ctrl-C / SIGTERM (exit 130 /
143) or ``--episodes N``. A ground station retasks it through the MAVLink
mission protocol and commands (docs/guide/ground-station.md); with
``--record`` every episode that ends is saved with the operator's edits, so
``redcrl-replay FILE --verify`` plays it again bit for bit. Bad input prints
``error: ...`` and exits 2.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from redcrl_jsbsim import stopping
from redcrl_jsbsim.cli import add_version, bad_input, non_negative_int, positive_float, process_entry, seed
from redcrl_jsbsim.commands.live_options import (add_security_arguments, add_tacview_arguments,
                                                 check_tacview_arguments, link_security, open_tacview)
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.validate import check_output_dir

SCRIPTED = ("scripted", "pursuit")
DEFAULT_ENDPOINT = "udpin:127.0.0.1:14550"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="redcrl-fly", description=__doc__.split("\n\n")[0])
    parser.add_argument("--policy", default="redcrl_lrgde_default",
                        help="a shipped policy by name, a policy file, a run directory, or scripted / pursuit "
                             "(default: %(default)s)")
    parser.add_argument("--scenario", default="lrgde_default", help="scenario file or name (default: %(default)s)")
    parser.add_argument("--aircraft", default=None, help="override the scenario's aircraft")
    parser.add_argument("--seed", type=seed, default=0, help="seed of the first episode (default: 0)")
    parser.add_argument("--episodes", type=non_negative_int, default=0,
                        help="stop after N episodes (default: 0 = until stopped)")
    parser.add_argument("--mavlink", metavar="ENDPOINT", default=DEFAULT_ENDPOINT,
                        help="the vehicle's MAVLink endpoint (default: %(default)s, loopback only; "
                             "udpin:0.0.0.0:14550 to listen on every interface)")
    add_security_arguments(parser)
    pace = parser.add_mutually_exclusive_group()
    pace.add_argument("--realtime", action="store_true", help="fly in real time (the default)")
    pace.add_argument("--speed", type=positive_float, default=None, help="fly at X times real time")
    pace.add_argument("--fast", action="store_true", help="fly as fast as the simulation runs")
    add_tacview_arguments(parser)
    parser.add_argument("--record", metavar="DIR", default=None, help="save every finished episode to DIR")
    return add_version(parser)


def policy_arguments(args: argparse.Namespace) -> argparse.Namespace:
    """The evaluate.py arguments that load the same policy (one loader for both commands)."""
    scripted = args.policy in SCRIPTED
    return argparse.Namespace(policy=args.policy if scripted else "checkpoint",
                              checkpoint=None if scripted else args.policy, device="cpu", seed=args.seed)


def open_observers(args: argparse.Namespace, operator: Any, security: Any) -> tuple[list[Any], Any]:
    """(observers, the MAVLink link): the recorder, the link, Tacview and the live pacing, in that order."""
    from redcrl_jsbsim.export.live import LiveControl
    from redcrl_jsbsim.export.mavlink_link import MavlinkLink
    from redcrl_jsbsim.export.observers import EpisodeRecorder, MavlinkObserver, TacviewObserver

    observers: list[Any] = []
    if args.record is not None:
        observers.append(EpisodeRecorder(args.record))
    link = MavlinkLink(args.mavlink, security=security, operator=operator)
    observers.append(MavlinkObserver(link))
    print(f"MAVLink: {args.mavlink} (bound {link.local_address()[0]}:{link.local_address()[1]}), "
          f"ground station {security.gcs_host}, signing {'on' if args.signing_key else 'off'}", flush=True)
    services = [link.service]
    server = open_tacview(args)
    if server is not None:
        observers.append(TacviewObserver(server))
        services.append(server.service)
        print("Tacview: {}:{}".format(*server.local_address()), flush=True)
    speed = None if args.fast else (args.speed or 1.0)
    observers.append(LiveControl(operator, services, speed))
    return observers, link


def fly(args: argparse.Namespace) -> int:
    # the heavy imports (torch, JSBSim) come after the signal handlers are in place
    from redcrl_jsbsim.commands import evaluate
    from redcrl_jsbsim.export.live import EpisodeRestart, OperatorPolicy
    from redcrl_jsbsim.episodes.rollout import EpisodeStart, env_for, run_episode
    from redcrl_jsbsim.export.mavlink_transport import parse_endpoint
    from redcrl_jsbsim.export.operator_link import EnvOperator

    parse_endpoint(args.mavlink)
    check_tacview_arguments(args)
    security = link_security(args)
    if args.record is not None:
        check_output_dir(args.record, "--record")
    env = env_for(args.scenario, aircraft=args.aircraft)
    observers: list[Any] = []
    link = None
    try:
        operator = EnvOperator()
        policy = OperatorPolicy(evaluate.make_policy(policy_arguments(args), env), operator)
        observers, link = open_observers(args, operator, security)
        episode = 0
        while args.episodes == 0 or episode < args.episodes:
            try:
                result = run_episode(env, policy, EpisodeStart(episode, args.seed + episode, {}), observers)
                print(f"episode {episode} (seed {result.seed}): {result.reason} after {result.sim_time_s:.1f} s, "
                      f"{result.final_distance_m:.0f} m from the target", flush=True)
            except EpisodeRestart:
                print(f"episode {episode}: ended by the operator", flush=True)
            episode += 1
    finally:
        previous = stopping.ignore_stops()  # a second signal must not cut the clean-up
        try:
            for observer in observers:
                observer.close()
            env.close()
            if link is not None:
                print(f"MAVLink: {link.ignored} messages ignored (other addresses, missing or bad signatures)",
                      flush=True)
        finally:
            stopping.restore(previous)
    return 0


def main(argv: list[str] | None = None) -> int:
    """SIGINT and SIGTERM (handlers installed by the process entry, before torch and JSBSim are imported, also
    when SIGINT came in ignored) stop the flight: status 130 / 143."""
    try:
        args = build_parser().parse_args(argv)
        return fly(args)
    except ConfigError as exc:
        return bad_input(exc)
    except KeyboardInterrupt as exc:
        print("stopped", file=sys.stderr)
        return stopping.exit_status(exc)


cli = process_entry(main)
"""The ``redcrl-fly`` entry."""

if __name__ == "__main__":
    cli()
