"""Play back a recorded episode: Tacview ACMI / CSV, a trajectory plot, MAVLink to a ground station, re-simulation.

    python -m redcrl_jsbsim.playback runs/eval/episode_00000_seed_0.npz --acmi out/ep0.zip.acmi --plot out/ep0.png
    python -m redcrl_jsbsim.playback EPISODE --mavlink udpout:127.0.0.1:14550 --speed 4
    python -m redcrl_jsbsim.playback EPISODE --verify
    python -m redcrl_jsbsim.playback EPISODE --tacview-live 42674 --speed 2   # to Tacview's real-time telemetry
    redcrl-replay EPISODE --verify          # the same, installed as a console command

Episodes come from ``python evaluate.py ... --record DIR``. Without an action
flag it prints what the file holds. Every argument is checked before
anything is written or sent; bad input prints ``error: ...`` and exits 2.
``--verify`` exits 1 when the re-simulated episode deviates from the file.
"""

from __future__ import annotations

import argparse
import os
import sys

from redcrl_jsbsim import stopping
from redcrl_jsbsim.cli import add_version, bad_input, describe_os_error, process_entry
from redcrl_jsbsim.commands.live_options import add_tacview_arguments, check_tacview_arguments, open_tacview
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.acmi import TEXT_SUFFIX, ZIP_SUFFIX, write_acmi
from redcrl_jsbsim.export.recording import Recording, load_recording
from redcrl_jsbsim.validate import check_output_dir, check_output_file


def build_parser(prog: str | None = None) -> argparse.ArgumentParser:
    """The playback arguments; ``prog`` defaults to the program's name (``redcrl-replay`` once installed)."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("episode", help="episode file (.npz) written by evaluate.py --record")
    parser.add_argument("--acmi", metavar="OUT",
                        help=f"write Tacview ACMI 2.2: OUT ends in {TEXT_SUFFIX} (text) or {ZIP_SUFFIX} (zipped)")
    parser.add_argument("--csv", metavar="OUTDIR", help="write one Tacview CSV per object into OUTDIR")
    parser.add_argument("--plot", metavar="PNG", help="write a top-down trajectory plot")
    parser.add_argument("--mavlink", metavar="ENDPOINT",
                        help="send to a ground station: udpout:HOST:PORT (QGroundControl: udpout:127.0.0.1:14550), "
                             "udpin:HOST:PORT or tcpin:HOST:PORT")
    add_tacview_arguments(parser)
    parser.add_argument("--speed", type=float, default=1.0,
                        help="MAVLink / live Tacview playback speed, x real time (default: 1)")
    parser.add_argument("--verify", action="store_true",
                        help="re-simulate from seed and actions and report the largest deviation (must be 0)")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar of a MAVLink playback")
    return add_version(parser)


def check_arguments(args: argparse.Namespace) -> None:
    """Fail on any bad argument before the first output exists."""
    if args.acmi is not None:
        check_output_file(args.acmi, "--acmi", (TEXT_SUFFIX, ZIP_SUFFIX))
    if args.csv is not None:
        check_output_dir(args.csv, "--csv")
    if args.plot is not None:
        check_output_file(args.plot, "--plot", (".png",))
    live = args.mavlink is not None or args.tacview_live is not None
    if not live and args.speed != 1.0:
        raise ConfigError("--speed", None, "--mavlink or --tacview-live as well (the speed paces a live playback)")
    check_tacview_arguments(args)
    if live:
        from redcrl_jsbsim.export.pacer import check_speed

        check_speed(args.speed)
    if args.mavlink is not None:
        from redcrl_jsbsim.export.mavlink_transport import parse_endpoint

        parse_endpoint(args.mavlink)


def describe(path: str, recording: Recording) -> str:
    h = recording.header
    lines = [
        f"{path}: episode {h.episode_index}, seed {h.seed}, {h.aircraft}, scenario {h.scenario.path or '(in code)'}",
        f"  {recording.n_steps} steps, {recording['t_s'][-1]:.1f} s simulated, {recording.n_threats} threats, "
        f"R_det {h.r_det_m:.0f} m, outcome {h.reason}",
    ]
    lines += [f"  t={e.t_s:7.1f} s  {e.text}" for e in recording.events]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    check_arguments(args)
    recording = load_recording(args.episode)
    status = 0
    if args.verify:
        from redcrl_jsbsim.export.verify import compare, resimulate

        deviation = compare(recording, resimulate(recording, args.episode))
        print(deviation.describe())
        status = 0 if deviation.exact else 1
    if args.acmi is not None:
        print(f"wrote {write_acmi(recording, args.acmi)}")
    if args.csv is not None:
        from redcrl_jsbsim.export.tacview_csv import write_csv

        for path in write_csv(recording, args.csv):
            print(f"wrote {path}")
    if args.plot is not None:
        from redcrl_jsbsim.export.plot_trajectory import plot_trajectory

        print(f"wrote {plot_trajectory(recording, args.plot)}")
    if args.mavlink is not None or args.tacview_live is not None:
        play_live(args, recording)
    if not (args.verify or args.acmi or args.csv or args.plot or args.mavlink or args.tacview_live):
        print(describe(args.episode, recording))
    return status


def play_live(args: argparse.Namespace, recording: Recording) -> None:
    """--mavlink / --tacview-live: the recording paced at --speed to the ground station and the viewers."""
    from redcrl_jsbsim.export.mavlink_link import MavlinkLink
    from redcrl_jsbsim.export.pacer import play_recording

    link = MavlinkLink(args.mavlink) if args.mavlink is not None else None
    server = None
    try:
        server = open_tacview(args)
        if server is not None:
            print("Tacview: {}:{}".format(*server.local_address()), flush=True)
        play_recording(recording, link, args.speed, show_progress=not args.no_progress, tacview=server)
    finally:
        for sink in (link, server):
            if sink is not None:
                sink.close()


def main(argv: list[str] | None = None, prog: str | None = None) -> int:
    args = build_parser(prog).parse_args(argv)
    try:
        return run(args)
    except ConfigError as exc:
        return bad_input(exc)
    except KeyboardInterrupt as exc:
        print("interrupted", file=sys.stderr)
        return stopping.exit_status(exc)
    except BrokenPipeError:  # output piped into `head` & co.: stop quietly (Python docs, signal/SIGPIPE)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except OSError as exc:  # a disk that filled up or a folder removed while writing (checked writable up front)
        print(f"error: {describe_os_error(exc)}", file=sys.stderr)
        return 1


cli = process_entry(main)
"""The ``redcrl-replay`` entry."""

if __name__ == "__main__":
    process_entry(lambda: main(prog="python -m redcrl_jsbsim.playback"))()
