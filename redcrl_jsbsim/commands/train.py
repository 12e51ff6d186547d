"""Train an agent (REDCRL or a baseline) on a scenario; every run gets its own directory.

    python train.py --algo redcrl --scenario scenarios/lrgde_quick.yaml --episodes 300 --seed 0
    python train.py --config paper --algo redcrl --scenario lrgde_paper --seed 1  # configs/paper.yaml; flags override it
    python train.py --resume runs/redcrl_lrgde_quick_seed0 --episodes 600    # continue where it stopped
    python train.py --algo td3 --episodes 1000 --max-minutes 15              # a wall-time budget
    python train.py --algo redcrl --init-from runs/redcrl_lrgde_quick_seed0 --set lr_actor=3e-5  # fine-tune

A config file (YAML or JSON) holds run keys (algo, scenario, episodes, seed,
device) and any hyper-parameter of redcrl_jsbsim/agent/config.py; flags
override it, ``--set NAME=VALUE`` overrides one hyper-parameter. The run
directory gets config.yaml (resolved: rerun with ``--config RUN_DIR/config.yaml``),
episodes.csv, tb/ (TensorBoard) and ckpt/latest.pt. Bad input prints
``error: ...`` and exits with status 2 before anything is written; a run that
fails before its first checkpoint removes its directory again.
"""

from __future__ import annotations

import argparse
import contextlib
import shutil
import sys
from pathlib import Path
from typing import Any

from redcrl_jsbsim import stopping
from redcrl_jsbsim.agent.agent import resolve_device, set_cpu_threads
from redcrl_jsbsim.agent.checkpoint import BEST_FILE, load_checkpoint
from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides, fill_absent
from redcrl_jsbsim.agent.presets import PRESETS, make_config
from redcrl_jsbsim.atomic import remove_stale_temps
from redcrl_jsbsim.cli import (add_version, bad_input, describe_os_error, non_negative_int, positive_float,
                              positive_int, process_entry, seed)
from redcrl_jsbsim.commands.rollout_options import (
    add_rollout_arguments, attach_observers, backend_session, check_rollout_arguments, open_feed, open_reselector,
    open_validator,
)
from redcrl_jsbsim.env.make import env_for
from redcrl_jsbsim.errors import ConfigError, WorkerFailure
from redcrl_jsbsim.paths import CONFIGS_DIR, RUNS_DIR, named_file
from redcrl_jsbsim.experiments.metrics import training_metrics
from redcrl_jsbsim.training.resume import Position, check_matches, check_run_fields, read_episode_rows, read_run_config
from redcrl_jsbsim.training.run_dir import RunDir, check_new_run_dir, default_run_dir
from redcrl_jsbsim.training.tb_events import trim_events
from redcrl_jsbsim.training.training import Trainer, train
from redcrl_jsbsim.training.validation import BEST_POLICY_FILE
from redcrl_jsbsim.safe_yaml import parse_yaml, read_mapping
from redcrl_jsbsim.validate import check_seed

RUN_KEYS = ("algo", "scenario", "episodes", "seed", "device", "init_from", "init_replay")
DEVICES = ("auto", "cpu", "cuda")
MAX_EPISODES = 10**9
DEFAULTS: dict[str, Any] = {"scenario": "lrgde_quick", "episodes": 500, "seed": 0, "device": "auto"}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--algo", choices=list(PRESETS), help="preset to train (required unless in --config)")
    parser.add_argument("--scenario", help=f"scenario YAML file or name (default: {DEFAULTS['scenario']})")
    parser.add_argument("--episodes", type=positive_int, help="total episodes of the run (default: 500)")
    parser.add_argument("--seed", type=seed, help="seed of everything in the run, 0..2**63-1 (default: 0)")
    parser.add_argument("--max-minutes", type=positive_float, metavar="M",
                        help="also stop once the run has trained M minutes of wall time (summed over resumes)")
    parser.add_argument("--config", type=Path,
                        help="YAML/JSON file of run keys and hyper-parameters, or a shipped one by name (paper)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                        help="override one hyper-parameter (repeatable), e.g. --set batch_size=64")
    parser.add_argument("--resume", type=Path, metavar="RUN_DIR", help="continue the run in RUN_DIR from its checkpoint")
    parser.add_argument("--run-dir", type=Path, help="directory of a new run (default: runs/<algo>_<scenario>_seed<S>)")
    parser.add_argument("--init-from", metavar="SRC",
                        help="start the new run's networks from SRC: a run directory or checkpoint (actor, critics, "
                             "targets) or a policy file (actor only); replay, optimisers, curriculum and noise start "
                             "fresh (fine-tuning, transfer)")
    parser.add_argument("--init-replay", action="store_true", default=None,
                        help="with --init-from a run's checkpoint: also start from its replay buffer and priorities")
    parser.add_argument("--device", choices=DEVICES, help="auto = CUDA when present (default)")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    add_validation_arguments(parser)
    add_rollout_arguments(parser)
    return add_version(parser)


VALIDATION_FLAGS = {"validate_every": "--validate-every", "validation_episodes": "--validation-episodes",
                    "early_stop_sr": "--early-stop-sr", "patience": "--patience"}
"""Hyper-parameters of validation and early stopping that have their own flag (docs/guide/validation.md)."""


def add_validation_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--validate-every", type=non_negative_int, metavar="K",
                        help="validate the policy every K episodes, 0 = never (default: validate_every, 20)")
    parser.add_argument("--validation-episodes", type=positive_int, metavar="N",
                        help="episodes per validation, seeds 3000.. (default: validation_episodes, 50)")
    parser.add_argument("--early-stop-sr", type=float, metavar="SR",
                        help="stop once a validation's success rate reaches SR, 0 < SR <= 1 (default: never)")
    parser.add_argument("--patience", type=non_negative_int, metavar="P",
                        help="stop after P validations in a row without a new best (default: 0 = never)")


def apply_validation_flags(config: AgentConfig, args: argparse.Namespace) -> AgentConfig:
    """The validation flags given, each checked as the hyper-parameter it sets (a ConfigError names the flag)."""
    for name, flag in VALIDATION_FLAGS.items():
        value = getattr(args, name)
        if value is not None:
            config = apply_overrides(config, {name: value}, flag)
    return config


def read_config_file(path: Path) -> dict[str, Any]:
    """A mapping from a YAML or JSON file (ConfigError naming the file otherwise)."""
    return read_mapping(path, "config", allow_empty=True)


def parse_set(items: list[str]) -> dict[str, Any]:
    """--set NAME=VALUE pairs; VALUE is read as YAML (numbers, lists, true/false), '1e-3' as a number."""
    out: dict[str, Any] = {}
    for item in items:
        name, sep, raw = item.partition("=")
        if not sep or not name.strip():
            raise ConfigError(None, "--set", f"NAME=VALUE, got {item!r}")
        try:
            value = parse_yaml(raw, "--set")
        except ConfigError:
            value = raw
        if isinstance(value, str):
            try:
                value = float(value)
            except ValueError:
                pass
        out[name.strip()] = value
    return out


def check_run_keys(run: dict[str, Any], source: Path | None) -> None:
    """algo, scenario, episodes, seed and device of a run, from a config file or the flags."""
    if "algo" not in run:
        raise ConfigError(source, "algo", f"an algorithm: pass --algo ({', '.join(PRESETS)})")
    episodes = run["episodes"]
    if isinstance(episodes, bool) or not isinstance(episodes, int) or not 1 <= episodes <= MAX_EPISODES:
        raise ConfigError(source, "episodes", f"an integer 1..{MAX_EPISODES}, got {episodes!r}")
    check_seed(run["seed"], source)
    if not isinstance(run["scenario"], str) or not run["scenario"]:
        raise ConfigError(source, "scenario", f"a scenario file or name, got {run['scenario']!r}")
    if not isinstance(run.get("init_from", ""), str):
        raise ConfigError(source, "init_from", f"a checkpoint or policy file, got {run['init_from']!r}")
    replay = run.get("init_replay")
    if not (replay is None or isinstance(replay, bool)) or (replay and not run.get("init_from")):
        raise ConfigError(source, "init_replay", f"true or false, and true only with init_from (--init-from), "
                                                 f"got {run.get('init_replay')!r}")
    if run["device"] not in DEVICES:
        raise ConfigError(source, "device", f"one of {', '.join(DEVICES)}, got {run['device']!r}")


def _hyper_parameters(mapping: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in mapping.items() if k not in RUN_KEYS}


def _new_run(args: argparse.Namespace, held: contextlib.ExitStack) -> tuple[Trainer, RunDir, int]:
    if args.config:
        args.config = named_file(args.config, CONFIGS_DIR, "config files", (".yaml", ".yml", ".json"))
    file = read_config_file(args.config) if args.config else {}
    run = {**DEFAULTS, **{k: file[k] for k in RUN_KEYS if k in file}}
    run.update({k: getattr(args, k) for k in RUN_KEYS if getattr(args, k) is not None})
    check_run_keys(run, args.config)
    config = make_config(run["algo"], _hyper_parameters(file), args.config)
    sets = parse_set(args.overrides)
    if "algo" in sets:
        raise ConfigError("--set", "algo", "chosen with --algo, not --set")
    config = apply_validation_flags(apply_overrides(config, sets, "--set"), args)
    device = resolve_device(str(run["device"]))
    path = args.run_dir
    if path is not None:
        check_new_run_dir(path)  # before the env is built: a bad --run-dir costs nothing
    trainer = Trainer(config, run["scenario"], run["seed"], device)
    try:
        check_reselect_scenarios(trainer.config, trainer.agent.obs_dim, args.config)
        _warm_start(trainer, run)
        path = path or default_run_dir(RUNS_DIR, config.algo, trainer.adapter.name, run["seed"])
        check_new_run_dir(path)
        run_dir = RunDir(path)
        held.callback(run_dir.lock.release)
        resolved = {"algo": config.algo, "scenario": trainer.scenario, "episodes": run["episodes"],
                    "seed": run["seed"], "device": str(run["device"]),
                    **_warm_start_keys(trainer, run), **trainer.config.to_dict()}
        run_dir.create(resolved, lock=True)
    except BaseException:
        trainer.close()
        raise
    return trainer, run_dir, int(run["episodes"])


def check_reselect_scenarios(config: AgentConfig, obs_dim: int, source: Path | None) -> None:
    """Each of ``reselect_scenarios`` loads and observes what the run's agent reads (ConfigError otherwise)."""
    if not (config.validate_every and config.reselect_top):
        return
    for name in config.reselect_scenarios:
        try:
            env = env_for(name)
        except ConfigError as exc:
            raise ConfigError(source, "reselect_scenarios", f"scenario names or files, got {name!r} ({exc})") from None
        shape = env.observation_space.shape
        env.close()
        if shape != (obs_dim,):
            raise ConfigError(source, "reselect_scenarios", f"scenarios with the training scenario's {obs_dim} "
                              f"observations, got {name!r} with {shape}")


def _warm_start(trainer: Trainer, run: dict[str, Any]) -> None:
    """``--init-from`` (and ``--init-replay``): the new run starts from another run's networks and buffer
    (:mod:`~redcrl_jsbsim.training.warm_start`)."""
    if run.get("init_from"):
        trainer.warm_start_from(run["init_from"], bool(run.get("init_replay")))


def _warm_start_keys(trainer: Trainer, run: dict[str, Any]) -> dict[str, Any]:
    """What config.yaml records of a warm start (the resolved source file)."""
    if not trainer.init_from:
        return {}
    return {"init_from": trainer.init_from, "init_replay": bool(run.get("init_replay"))}


def _resumed_run(args: argparse.Namespace, held: contextlib.ExitStack) -> tuple[Trainer, RunDir, int]:
    changed = [f"--{k.replace('_', '-')}" for k in ("config", "scenario", "seed", "run_dir", "init_from",
                                                    "init_replay", *VALIDATION_FLAGS) if getattr(args, k) is not None]
    if args.overrides:
        changed.append("--set")
    if changed:
        raise ConfigError(args.resume, ", ".join(changed), "left out with --resume: a resumed run keeps its "
                                                           "configuration, scenario and seed")
    run_dir = RunDir(args.resume)
    stored = read_run_config(run_dir)
    config = fill_absent(stored)  # a run from before validation: it continues without
    held.enter_context(run_dir.lock)  # one process per run directory, until this command ends
    if args.algo is not None and args.algo != config["algo"]:
        raise ConfigError(run_dir.config_file, "algo", f"{args.algo!r} as --algo says, but the run is {config['algo']!r}")
    episodes = args.episodes or config["episodes"]
    device = resolve_device(args.device or "auto")
    for folder in (run_dir.path, run_dir.checkpoint_file.parent):
        remove_stale_temps(folder)  # left by a killed process
    ckpt = run_dir.checkpoint_file
    if ckpt.is_file():
        state = load_checkpoint(ckpt, algo=config["algo"])
        check_run_fields(state, ckpt)
        check_matches(config, run_dir.config_file, state, ckpt)
        rows = read_episode_rows(run_dir, Position.of_checkpoint(state).episode)
        trainer = Trainer.from_state(state, ckpt, device)
    else:  # killed during its first episode: nothing to continue, start it again as configured
        rows = read_episode_rows(run_dir, 0)
        if rows:
            raise ConfigError(ckpt, None, f"the checkpoint of the {len(rows)} episodes in {run_dir.csv_file} (missing)")
        hyper = apply_overrides(AgentConfig(), _hyper_parameters(config), run_dir.config_file)
        trainer = Trainer(hyper, config["scenario"], config["seed"], device)
        try:
            _warm_start(trainer, config)
        except BaseException:
            trainer.close()
            raise
    try:
        if args.episodes or config != stored:
            run_dir.write_config({**config, "episodes": episodes})
        run_dir.rewrite_csv(rows[: trainer.episode])  # rows after the checkpoint are re-run
        trim_events(run_dir.tb_dir, trainer.env_steps)  # and so are their TensorBoard points
    except BaseException:
        trainer.close()
        raise
    return trainer, run_dir, episodes


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        check_rollout_arguments(args)
        session = backend_session(args)
    except ConfigError as exc:
        return bad_input(exc)
    with session, contextlib.ExitStack() as held:
        return _train(args, held)


def _train(args: argparse.Namespace, held: contextlib.ExitStack) -> int:
    try:
        trainer, run_dir, episodes = _resumed_run(args, held) if args.resume else _new_run(args, held)
    except ConfigError as exc:
        return bad_input(exc)
    except OSError as exc:  # writing config.yaml, episodes.csv or the TensorBoard log failed
        print(f"error: {describe_os_error(exc)}", file=sys.stderr)
        return 1
    finished, previous = False, None
    try:
        attach_observers(trainer, run_dir, args)
        set_cpu_threads(trainer.config, trainer.agent.device)
        print(f"{trainer.config.algo} on {trainer.adapter.name}, seed {trainer.seed}, device "
              f"{trainer.agent.device}, episodes {trainer.episode} -> {episodes}, run dir {run_dir.path}", flush=True)
        max_wall_s = None if args.max_minutes is None else 60.0 * args.max_minutes
        with open_feed(trainer, run_dir, args) as feed:
            status = train(trainer, run_dir, episodes, progress=not args.no_progress, max_wall_s=max_wall_s,
                           feed=feed, validator=open_validator(trainer, args),
                           reselector=open_reselector(trainer, args))
        finished = True
    except ConfigError as exc:
        return bad_input(exc)
    except (WorkerFailure, OSError) as exc:  # workers that kept dying; a write that failed (a full disk, ...)
        kept = run_dir.checkpoint_file.exists() or args.resume
        what = describe_os_error(exc) if isinstance(exc, OSError) else exc
        print(f"error: {what}; " + (f"the last checkpoint is {run_dir.checkpoint_file} (--resume {run_dir.path})"
                                     if kept else f"no checkpoint yet, {run_dir.path} is removed"), file=sys.stderr)
        return 1
    except KeyboardInterrupt as exc:
        previous = stopping.ignore_stops()  # a further signal must not cut the clean-up
        kept = run_dir.checkpoint_file.exists() or args.resume
        print(f"aborted; the last checkpoint is {run_dir.checkpoint_file}" if kept else
              f"aborted before the first checkpoint; {run_dir.path} is removed", file=sys.stderr)
        return stopping.exit_status(exc)
    finally:
        trainer.close()
        if not finished and not args.resume and not run_dir.checkpoint_file.exists():
            shutil.rmtree(run_dir.path, ignore_errors=True)  # a new run that failed before its first checkpoint
        if previous is not None:
            stopping.restore(previous)
    rows = run_dir.read_csv()
    m = training_metrics([r["success_reported"] == "1" for r in rows], trainer.config.dsr_window, trainer.config.csr)
    print(f"{status}: {m.episodes} episodes, {trainer.updates} updates, {trainer.wall_s / 60:.1f} min; "
          f"DSR {m.final_dsr:.2f}, PSR {m.psr:.2f}, LT {m.lt if m.lt is not None else 'not reached'}")
    print(f"checkpoint: {run_dir.checkpoint_file}")
    best_file = run_dir.checkpoint_file.with_name(BEST_FILE)
    if trainer.validation.best is not None and best_file.is_file():
        best = load_checkpoint(best_file)["validation"]  # the re-validation's choice, once it has been made
        again = best.get("reselection")
        print(f"best policy: {best_file} and {run_dir.path / BEST_POLICY_FILE} "
              f"(episode {best['episode']}, validation SR {best['sr']:.1%} [{best['sr_low']:.1%}, "
              f"{best['sr_high']:.1%}]" + (f", mean re-validation SR {again['score']:.1%}" if again else "") + ")"
              + (f"; stopped early: {trainer.validation.stopped}" if trainer.validation.stopped else ""))
    return stopping.exit_status() if status == "interrupted" else 0


cli = process_entry(main)
"""The ``redcrl-train`` / ``train.py`` entry."""

if __name__ == "__main__":
    cli()
