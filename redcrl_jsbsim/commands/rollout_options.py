"""The flags of train.py that choose who plays the episodes and who watches them: ``--record-every``,
``--mavlink``, ``--workers``, ``--backend``, ``--ray-address``; and where validations are played (beside the
workers, on the same backend). Every value is checked before anything is written or started."""

from __future__ import annotations

import argparse
import contextlib
import functools
from collections.abc import Callable
from pathlib import Path
from typing import ContextManager, NamedTuple

from tqdm import tqdm

from redcrl_jsbsim.cli import non_negative_int, positive_int
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.episodes import ray_pool
from redcrl_jsbsim.episodes.pool import LocalPool
from redcrl_jsbsim.episodes.rollout import EpisodeObserver
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.training import Trainer
from redcrl_jsbsim.episodes.validators import Validator, local_validator
from redcrl_jsbsim.training.worker_feed import PoolFactory, WorkerFeed

RECORDINGS_DIR = "episodes"
"""Where ``--record-every`` puts the training episodes inside the run directory."""


def add_rollout_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--record-every", type=positive_int, metavar="K",
                        help=f"save every K-th training episode to RUN_DIR/{RECORDINGS_DIR}/ (Tacview playback of "
                             "training: python -m redcrl_jsbsim.playback FILE --acmi OUT); with workers every K-th "
                             f"of each worker, in RUN_DIR/{RECORDINGS_DIR}/worker<N>/")
    parser.add_argument("--mavlink", metavar="ENDPOINT",
                        help="stream training live to a ground station, e.g. udpout:127.0.0.1:14550")
    add_worker_arguments(parser)


def add_worker_arguments(parser: argparse.ArgumentParser) -> None:
    """--workers, --backend, --ray-address (train.py and the sweep)."""
    parser.add_argument("--workers", type=non_negative_int, default=0, metavar="N",
                        help="rollout workers playing whole episodes while the learner trains (default: 0 = in "
                             "this process, bit for bit reproducible); weights go out every sync_every updates")
    parser.add_argument("--backend", choices=tuple(BACKENDS), default="process",
                        help="where the workers run: local processes (default) or Ray actors")
    parser.add_argument("--ray-address", metavar="ADDR",
                        help="with --backend ray: join this cluster (auto, HOST:PORT, ray://HOST:PORT) instead of "
                             "starting a local Ray")


def check_rollout_arguments(args: argparse.Namespace) -> None:
    """ConfigError for a bad value, before the run directory exists."""
    if args.workers and args.mavlink is not None:
        raise ConfigError(None, "--mavlink", "--workers 0: one live link shows one episode at a time")
    check_worker_arguments(args)
    if args.mavlink is not None:
        from redcrl_jsbsim.export.mavlink_transport import parse_endpoint

        parse_endpoint(args.mavlink)


def check_worker_arguments(args: argparse.Namespace) -> None:
    """ConfigError for a bad --workers / --backend / --ray-address combination (the address's form only)."""
    BACKENDS[args.backend].check(args)


def attach_observers(trainer: Trainer, run_dir: RunDir, args: argparse.Namespace) -> None:
    """The recorder and the MAVLink link of the flags, watching the trainer's episodes (closed with it); with
    workers the recorders are theirs (:func:`open_feed`)."""
    if args.record_every is not None and not args.workers:
        from redcrl_jsbsim.export.observers import EpisodeRecorder

        trainer.add_observer(EpisodeRecorder(run_dir.path / RECORDINGS_DIR, every=args.record_every))
    if args.mavlink is not None:
        from redcrl_jsbsim.export.mavlink_link import MavlinkLink
        from redcrl_jsbsim.export.mavlink_transport import parse_endpoint
        from redcrl_jsbsim.export.observers import MavlinkObserver

        trainer.add_observer(MavlinkObserver(MavlinkLink(parse_endpoint(args.mavlink))))


def backend_session(args: argparse.Namespace) -> ContextManager[object]:
    """The Ray session of ``--backend ray``, joined (or started) now: an unreachable address is a ConfigError
    before anything is written; leaving the context shuts down what was started here."""
    return BACKENDS[args.backend].session(args)


def worker_recorders(directory: str, every: int, start: int) -> list[EpisodeObserver]:
    """The recorder of worker start ``start``: every ``every``-th of its episodes, in its own folder."""
    from redcrl_jsbsim.export.observers import EpisodeRecorder

    return [EpisodeRecorder(Path(directory) / f"worker{start:03d}", every=every)]


def open_feed(trainer: Trainer, run_dir: RunDir, args: argparse.Namespace) -> ContextManager[WorkerFeed | None]:
    """The worker feed of ``--workers N`` (None in-process); closing it ends every worker."""
    if not args.workers:
        return contextlib.nullcontext()
    observers = None if args.record_every is None else functools.partial(
        worker_recorders, str(run_dir.path / RECORDINGS_DIR), args.record_every)
    return WorkerFeed(trainer, args.workers, BACKENDS[args.backend].pool(args), observers=observers)


def open_validator(trainer: Trainer, args: argparse.Namespace) -> Validator | None:
    """Where the run's validations play: Ray actors with ``--backend ray``, else evaluation processes on this
    machine's spare cores; the learner's process where nothing is spare (None: validation is off)."""
    if not trainer.config.validate_every:
        return None
    return BACKENDS[args.backend].validator(trainer.config, args.workers, tqdm.write)


def open_reselector(trainer: Trainer, args: argparse.Namespace) -> Validator | None:
    """Where the run's re-validation at its end plays: as :func:`open_validator`, with the learner's core free."""
    if not (trainer.config.validate_every and trainer.config.reselect_top):
        return None
    return BACKENDS[args.backend].validator(trainer.config, args.workers, tqdm.write, True)


def _check_local(args: argparse.Namespace) -> None:
    if args.ray_address is not None:
        raise ConfigError(None, "--ray-address", "given with --backend ray only")


def _check_ray(args: argparse.Namespace) -> None:
    if not args.workers:
        raise ConfigError(None, "--workers", "at least 1 with --backend ray")
    ray_pool.check_address(args.ray_address)


class Backend(NamedTuple):
    """Where ``--backend NAME`` plays the episodes: its checks, session, pool and validator; whether its workers
    are processes on the run's own machine, and the flags a run started by the sweep needs to join it."""

    check: Callable[[argparse.Namespace], None]
    session: Callable[[argparse.Namespace], ContextManager[object]]
    pool: Callable[[argparse.Namespace], PoolFactory]
    validator: Callable[..., Validator]
    """(config, rollout workers, report, learner_idle=False): where validations play."""
    local: bool
    run_flags: Callable[[argparse.Namespace], list[str]]


BACKENDS = {
    "process": Backend(_check_local, lambda args: contextlib.nullcontext(), lambda args: LocalPool, local_validator,
                       True, lambda args: []),
    "ray": Backend(_check_ray, lambda args: ray_pool.session(args.ray_address),
                   lambda args: functools.partial(ray_pool.RayPool, address=args.ray_address), ray_pool.ray_validator,
                   False, lambda args: ["--ray-address", args.ray_address or ray_pool.session_address()]),
}
"""``--backend`` names -> backends."""
