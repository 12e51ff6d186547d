"""Run a whole comparison: every algorithm x seed as its own train.py run, then the paper's tables and plots.

    python -m redcrl_jsbsim.sweep --algos redcrl td3 td3_blpn td3_amfer --seeds 0..2 \\
        --scenario scenarios/lrgde_quick.yaml --max-minutes 15 --out runs/compare

Runs go to OUT/<algo>_seed<S> and run as separate train.py processes, as many at once as ``--parallel``
(default: the cores this process may use), or with ``--runs-on ray`` as Ray tasks of 1 + ``--workers`` CPUs
each, on a local Ray or the cluster of ``--ray-address`` (experiments.sweep_ray; every node must see OUT).
A finished run (its checkpoint has the episodes, or the minutes) is skipped, an interrupted one is resumed
(``--resume``), so the same command continues a stopped sweep.
Each run's output goes to OUT/<algo>_seed<S>.log. At the end OUT gets what ``evaluate.py --runs`` writes
(comparison.md with Tables 2, 3 and 5, dsr.png). Ctrl-C or SIGTERM stops every run with a checkpoint.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import ContextManager, NamedTuple

from redcrl_jsbsim import stopping
from redcrl_jsbsim.agent.agent import resolve_device
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.agent.config import apply_overrides
from redcrl_jsbsim.agent.presets import PRESETS, make_config
from redcrl_jsbsim.cli import add_version, bad_input, non_negative_int, positive_float, positive_int, process_entry
from redcrl_jsbsim.commands.rollout_options import (
    BACKENDS, add_worker_arguments, backend_session, check_worker_arguments)
from redcrl_jsbsim.commands.train import parse_set
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.locking import FolderLock
from redcrl_jsbsim.episodes import ray_pool
from redcrl_jsbsim.episodes.pool import import_path
from redcrl_jsbsim.experiments.comparison import write_comparison
from redcrl_jsbsim.training.resume import Position
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.experiments.run_process import start_train
from redcrl_jsbsim.experiments.sweep_ray import check_fits, run_on_ray
from redcrl_jsbsim.scenario import load_scenario
from redcrl_jsbsim.validate import MAX_SEED


CORES = len(os.sched_getaffinity(0))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m redcrl_jsbsim.sweep", description=__doc__.split("\n\n")[0])
    parser.add_argument("--algos", nargs="+", required=True, choices=list(PRESETS), metavar="ALGO",
                        help=f"presets to train ({', '.join(PRESETS)})")
    parser.add_argument("--seeds", default="0", metavar="LOW..HIGH", help="seeds, e.g. 0..2 (default: 0)")
    parser.add_argument("--scenario", default="lrgde_quick", help="scenario of every run (default: %(default)s)")
    parser.add_argument("--episodes", type=positive_int, default=300, help="episodes per run (default: 300)")
    parser.add_argument("--max-minutes", type=positive_float, metavar="M", help="wall-time budget per run")
    parser.add_argument("--out", type=Path, required=True, help="directory of the runs and the tables")
    parser.add_argument("--parallel", type=positive_int, metavar="N",
                        help=f"runs at once (default: the {CORES} cores this process may use, divided by 1 + "
                             "--workers with local workers; with --runs-on ray all, queued by Ray until a node has "
                             "1 + --workers CPUs free)")
    parser.add_argument("--test-episodes", type=non_negative_int, default=0, metavar="N",
                        help="test each checkpoint on N episodes for Table 3 (default: 0)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                        help="hyper-parameter override for every run (repeatable)")
    parser.add_argument("--device", choices=("auto", "cpu", "cuda"), default="cpu",
                        help="passed on to every run's train.py --device (default: %(default)s)")
    parser.add_argument("--runs-on", choices=tuple(LAUNCHERS), default="local",
                        help="where the runs execute: processes on this machine (default) or Ray tasks of 1 + "
                             "--workers CPUs each (their workers: processes on the same node), on a local Ray or "
                             "the cluster of --ray-address; OUT must be on a file system every node sees")
    add_worker_arguments(parser)  # passed on to every run; with --backend ray all runs' workers share one session
    return add_version(parser)


def run_status(path: Path, episodes: int, max_minutes: float | None) -> str:
    """"new", "finished" or "interrupted" (a run directory without a checkpoint starts again)."""
    run = RunDir(path)
    if not run.checkpoint_file.is_file():
        return "new"
    spent = Position.of_checkpoint(load_checkpoint(path)).spent(episodes, None if max_minutes is None
                                                                 else 60.0 * max_minutes)
    return "interrupted" if spent is None else "finished"


def train_argv(args: argparse.Namespace, algo: str, seed: int, path: Path, status: str) -> list[str]:
    """train.py's argv for one run: ``--resume`` for an interrupted one (wherever it runs)."""
    budget = ["--episodes", str(args.episodes), "--no-progress", "--device", args.device]
    if args.max_minutes is not None:
        budget += ["--max-minutes", str(args.max_minutes)]
    if args.workers:
        budget += ["--workers", str(args.workers), "--backend", args.backend, *BACKENDS[args.backend].run_flags(args)]
    if status == "interrupted":
        return ["--resume", str(path), *budget]
    sets = [flag for item in args.overrides for flag in ("--set", item)]
    return ["--algo", algo, "--seed", str(seed), "--scenario", args.scenario, "--run-dir", str(path), *budget, *sets]


def child_environment() -> dict[str, str]:
    """The runs import this very package (a checkout first on PYTHONPATH, as here)."""
    return {**os.environ, "PYTHONPATH": import_path(os.environ.get("PYTHONPATH", ""))}


def run_all(jobs: list[tuple[str, list[str]]], parallel: int, out: Path) -> list[str]:
    """Run ``(name, train.py argv)`` jobs here, ``parallel`` at a time; the names of those that failed."""
    waiting, running, failed = list(jobs), {}, []
    environment = child_environment()
    try:
        while waiting or running:
            while waiting and len(running) < parallel:
                name, argv = waiting.pop(0)
                log = open(out / f"{name}.log", "a", encoding="utf-8")
                running[name] = (start_train(argv, log, env=environment), log)  # a Ctrl-C reaches the sweep only
                print(f"started {name} (log {log.name})", flush=True)
            for name, (proc, log) in list(running.items()):
                if proc.poll() is not None:
                    log.close()
                    del running[name]
                    print(f"{name}: {'done' if proc.returncode == 0 else f'exit {proc.returncode}'}", flush=True)
                    if proc.returncode != 0:
                        failed.append(name)
            time.sleep(0.5)
    finally:  # interrupted: each run gets the signal, writes its checkpoint and ends
        stop_runs([proc for proc, _ in running.values()])
        for _, log in running.values():
            log.close()
    return failed


def stop_runs(procs: list[subprocess.Popen]) -> None:
    """Pass the stop signal this process got (SIGINT or SIGTERM; SIGINT if none) to every run and wait for them;
    a further signal meanwhile is passed on as well (the runs then abort, keeping their last checkpoint)."""
    signum = stopping.received() or signal.SIGINT
    while True:
        try:
            for proc in procs:
                if proc.poll() is None:
                    proc.send_signal(signum)
            for proc in procs:
                proc.wait()
            return
        except stopping.Stopped as again:
            signum = again.signum


MAX_SEEDS = 1000


def parse_seeds(text: str) -> list[int]:
    """``0..2`` -> [0, 1, 2]; a single number is one seed."""
    low, sep, high = text.partition("..")
    try:
        first, last = int(low), int(high if sep else low)
    except ValueError:
        raise ConfigError(None, "--seeds", f"a range such as 0..2, got {text!r}") from None
    if not 0 <= first <= last <= MAX_SEED or last - first >= MAX_SEEDS:
        raise ConfigError(None, "--seeds", f"LOW..HIGH with 0 <= LOW <= HIGH <= {MAX_SEED}, at most {MAX_SEEDS} "
                                           f"seeds, got {text!r}")
    return list(range(first, last + 1))


def _check_here(args: argparse.Namespace) -> None:
    if args.ray_address is not None and BACKENDS[args.backend].local:
        raise ConfigError(None, "--ray-address", "given with --backend ray or --runs-on ray only")
    check_worker_arguments(args)


def _run_here(jobs: list[tuple[str, list[str]]], args: argparse.Namespace) -> list[str]:
    local_workers = args.workers if BACKENDS[args.backend].local else 0
    return run_all(jobs, args.parallel or max(1, CORES // (1 + local_workers)), args.out)


def _check_on_ray(args: argparse.Namespace) -> None:
    if not BACKENDS[args.backend].local:
        raise ConfigError(None, "--runs-on", "local with --backend ray (with --runs-on ray a run's workers are "
                                             "processes on its node: --backend process)")
    ray_pool.check_address(args.ray_address)


class Launcher(NamedTuple):
    """Where ``--runs-on NAME`` runs the train.py argvs: its flag checks, the Ray session the runs or their workers
    use (joined now), the check that the session can hold a run, and how the runs are started (the names of
    those that failed)."""

    check: Callable[[argparse.Namespace], None]
    session: Callable[[argparse.Namespace], ContextManager[object]]
    fits: Callable[[argparse.Namespace], None]
    run: Callable[[list[tuple[str, list[str]]], argparse.Namespace], list[str]]


LAUNCHERS = {
    "local": Launcher(_check_here, backend_session, lambda args: None, _run_here),
    "ray": Launcher(_check_on_ray, lambda args: ray_pool.session(args.ray_address),
                    lambda args: check_fits(1 + args.workers),
                    lambda jobs, args: run_on_ray(jobs, args.out, cpus=1 + args.workers, parallel=args.parallel)),
}
"""``--runs-on`` names -> launchers."""


def check(args: argparse.Namespace) -> list[int]:
    """The seeds; ConfigError for a bad scenario, seed range, override, worker or placement flag, before any run
    starts."""
    LAUNCHERS[args.runs_on].check(args)
    seeds = parse_seeds(args.seeds)
    load_scenario(args.scenario)
    for algo in args.algos:
        apply_overrides(make_config(algo), parse_set(args.overrides), "--set")
    return seeds


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        seeds = check(args)
        launcher = LAUNCHERS[args.runs_on]
        with launcher.session(args):  # with --backend ray every run joins the one session
            launcher.fits(args)
            text = sweep(args, seeds)
    except ConfigError as exc:
        return bad_input(exc)
    except KeyboardInterrupt as exc:
        print(f"interrupted; run the same command again to resume the sweep in {args.out}", file=sys.stderr)
        return stopping.exit_status(exc)
    if text is None:
        return 1
    print(text)
    return 0


def sweep(args: argparse.Namespace, seeds: list[int]) -> str | None:
    """Run what is left of the sweep (OUT locked: one sweep per folder); the comparison's text, None when a run
    failed."""
    args.out.mkdir(parents=True, exist_ok=True)
    with FolderLock(args.out, "sweep"):
        return _sweep(args, seeds)


def _sweep(args: argparse.Namespace, seeds: list[int]) -> str | None:
    jobs = []
    for algo in args.algos:
        for seed in seeds:
            path = args.out / f"{algo}_seed{seed}"
            status = run_status(path, args.episodes, args.max_minutes)
            print(f"{path.name}: {status}{' (skipped)' if status == 'finished' else ''}")
            if path.exists() and status != "finished":
                with RunDir(path).lock:  # a train.py of its own on it: refused before any run starts
                    if status == "new":
                        shutil.rmtree(path)  # started, but never reached a checkpoint: nothing to resume
            if status != "finished":
                jobs.append((path.name, train_argv(args, algo, seed, path, status)))
    failed = LAUNCHERS[args.runs_on].run(jobs, args)
    if failed:
        print(f"error: {', '.join(failed)}: runs that failed (see their .log files)", file=sys.stderr)
        return None
    runs = [args.out / f"{algo}_seed{seed}" for algo in args.algos for seed in seeds]
    text, md, png = write_comparison(runs, args.out, args.test_episodes, resolve_device(args.device), progress=False)
    return f"{text}\nwrote {md} and {png}"


cli = process_entry(main)
"""The ``python -m redcrl_jsbsim.sweep`` entry."""

if __name__ == "__main__":
    cli()
