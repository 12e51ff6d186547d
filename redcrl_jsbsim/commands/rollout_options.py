"""The flags of train.py that choose who plays the episodes and who watches them: ``--record-every``,
``--mavlink``, ``--workers``, ``--backend``, ``--ray-address``. Every value is checked before anything is
written or started."""

from __future__ import annotations

import argparse

from redcrl_jsbsim.cli import non_negative_int, positive_int
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.runner.run_dir import RunDir
from redcrl_jsbsim.runner.training import Trainer

RECORDINGS_DIR = "episodes"
"""Where ``--record-every`` puts the training episodes inside the run directory."""


def add_rollout_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--record-every", type=positive_int, metavar="K",
                        help=f"save every K-th training episode to RUN_DIR/{RECORDINGS_DIR}/ (Tacview replay of "
                             "training: python -m redcrl_jsbsim.replay FILE --acmi OUT)")
    parser.add_argument("--mavlink", metavar="ENDPOINT",
                        help="stream training live to a ground station, e.g. udpout:127.0.0.1:14550")


def check_rollout_arguments(args: argparse.Namespace) -> None:
    """ConfigError for a bad value, before the run directory exists."""
    if args.mavlink is not None:
        from redcrl_jsbsim.export.mavlink_transport import parse_endpoint

        parse_endpoint(args.mavlink)


def attach_observers(trainer: Trainer, run_dir: RunDir, args: argparse.Namespace) -> None:
    """The recorder and the MAVLink link of the flags, watching the trainer's episodes (closed with it)."""
    if args.record_every is not None:
        from redcrl_jsbsim.export.observers import EpisodeRecorder

        trainer.observers.append(EpisodeRecorder(run_dir.path / RECORDINGS_DIR, every=args.record_every))
    if args.mavlink is not None:
        from redcrl_jsbsim.export.mavlink_link import MavlinkLink
        from redcrl_jsbsim.export.mavlink_transport import parse_endpoint
        from redcrl_jsbsim.export.observers import MavlinkObserver

        trainer.observers.append(MavlinkObserver(MavlinkLink(parse_endpoint(args.mavlink))))
