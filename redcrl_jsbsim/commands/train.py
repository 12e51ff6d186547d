"""Train an agent (REDCRL or a baseline) on a scenario; every run gets its own directory.

    python train.py --algo redcrl --scenario scenarios/lrgde_quick.yaml --episodes 300 --seed 0
    python train.py --config paper --algo redcrl --scenario lrgde_paper --seed 1  # configs/paper.yaml; flags override it
    python train.py --resume runs/redcrl_lrgde_quick_seed0 --episodes 600    # continue where it stopped
    python train.py --algo td3 --episodes 1000 --max-minutes 15              # a wall-time budget

A config file (YAML or JSON) holds run keys (algo, scenario, episodes, seed,
device) and any hyper-parameter of redcrl_jsbsim/agent/config.py; flags
override it, ``--set NAME=VALUE`` overrides one hyper-parameter. The run
directory gets config.yaml (resolved: rerun with ``--config RUN_DIR/config.yaml``),
episodes.csv, tb/ (TensorBoard) and ckpt/latest.pt. Bad input prints
``error: ...`` and exits with status 2 before anything is written.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import yaml

from redcrl_jsbsim.agent.agent import resolve_device, set_cpu_threads
from redcrl_jsbsim.agent.checkpoint import resolve
from redcrl_jsbsim.agent.config import apply_overrides
from redcrl_jsbsim.agent.presets import PRESETS, make_config
from redcrl_jsbsim.cli import add_version, positive_float, positive_int
from redcrl_jsbsim.commands.rollout_options import add_rollout_arguments, attach_observers, check_rollout_arguments
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.paths import CONFIGS_DIR, RUNS_DIR, named_file
from redcrl_jsbsim.runner.metrics import training_metrics
from redcrl_jsbsim.runner.run_dir import RunDir, check_new_run_dir, default_run_dir
from redcrl_jsbsim.runner.training import Trainer, train

RUN_KEYS = ("algo", "scenario", "episodes", "seed", "device")
DEFAULTS: dict[str, Any] = {"scenario": "lrgde_quick", "episodes": 500, "seed": 0, "device": "auto"}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--algo", choices=list(PRESETS), help="preset to train (required unless in --config)")
    parser.add_argument("--scenario", help=f"scenario YAML file or name (default: {DEFAULTS['scenario']})")
    parser.add_argument("--episodes", type=positive_int, help="total episodes of the run (default: 500)")
    parser.add_argument("--seed", type=int, help="seed of everything in the run (default: 0)")
    parser.add_argument("--max-minutes", type=positive_float, metavar="M",
                        help="also stop once the run has trained M minutes of wall time (summed over resumes)")
    parser.add_argument("--config", type=Path,
                        help="YAML/JSON file of run keys and hyper-parameters, or a shipped one by name (paper)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                        help="override one hyper-parameter (repeatable), e.g. --set batch_size=64")
    parser.add_argument("--resume", type=Path, metavar="RUN_DIR", help="continue the run in RUN_DIR from its checkpoint")
    parser.add_argument("--run-dir", type=Path, help="directory of a new run (default: runs/<algo>_<scenario>_seed<S>)")
    parser.add_argument("--device", choices=("auto", "cpu", "cuda"), help="auto = CUDA when present (default)")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    add_rollout_arguments(parser)
    return add_version(parser)



def read_config_file(path: Path) -> dict[str, Any]:
    """A mapping from a YAML or JSON file (ConfigError naming the file otherwise)."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(path, None, f"a readable config file ({exc.strerror})") from None
    try:
        data = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
    except (yaml.YAMLError, json.JSONDecodeError) as exc:
        raise ConfigError(path, None, f"valid {'JSON' if path.suffix == '.json' else 'YAML'} ({exc})") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(path, None, "a mapping of run keys and hyper-parameters")
    return data


def parse_set(items: list[str]) -> dict[str, Any]:
    """--set NAME=VALUE pairs; VALUE is read as YAML (numbers, lists, true/false), '1e-3' as a number."""
    out: dict[str, Any] = {}
    for item in items:
        name, sep, raw = item.partition("=")
        if not sep or not name:
            raise ConfigError(None, "--set", f"NAME=VALUE, got {item!r}")
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError:
            value = raw
        if isinstance(value, str):
            try:
                value = float(value)
            except ValueError:
                pass
        out[name.strip()] = value
    return out


def _new_run(args: argparse.Namespace) -> tuple[Trainer, RunDir, int]:
    if args.config:
        args.config = named_file(args.config, CONFIGS_DIR, "config files", (".yaml", ".yml", ".json"))
    file = read_config_file(args.config) if args.config else {}
    run = {**DEFAULTS, **{k: file[k] for k in RUN_KEYS if k in file}}
    run.update({k: getattr(args, k) for k in RUN_KEYS if getattr(args, k) is not None})
    if "algo" not in run:
        raise ConfigError(args.config, "algo", f"an algorithm: pass --algo ({', '.join(PRESETS)})")
    for key, kind in (("episodes", int), ("seed", int), ("scenario", str)):
        if not isinstance(run[key], kind) or isinstance(run[key], bool):
            raise ConfigError(args.config, key, f"a {kind.__name__}, got {run[key]!r}")
    config = make_config(run["algo"], {k: v for k, v in file.items() if k not in RUN_KEYS}, args.config)
    sets = parse_set(args.overrides)
    if "algo" in sets:
        raise ConfigError("--set", "algo", "chosen with --algo, not --set")
    config = apply_overrides(config, sets, "--set")
    device = resolve_device(str(run["device"]))
    trainer = Trainer(config, run["scenario"], run["seed"], device)
    try:
        path = args.run_dir or default_run_dir(RUNS_DIR, config.algo, trainer.env.unwrapped.scenario.name,
                                               run["seed"])
        check_new_run_dir(path)
        run_dir = RunDir(path)
        resolved = {"algo": config.algo, "scenario": str(run["scenario"]), "episodes": run["episodes"],
                    "seed": run["seed"], "device": str(run["device"]), **trainer.config.to_dict()}
        run_dir.create(resolved)
    except BaseException:
        trainer.close()
        raise
    return trainer, run_dir, int(run["episodes"])


def _resumed_run(args: argparse.Namespace) -> tuple[Trainer, RunDir, int]:
    changed = [f"--{k.replace('_', '-')}" for k in ("config", "scenario", "seed", "run_dir") if getattr(args, k)]
    if args.overrides:
        changed.append("--set")
    if changed:
        raise ConfigError(args.resume, ", ".join(changed), "left out with --resume: a resumed run keeps its "
                                                           "configuration, scenario and seed")
    run_dir = RunDir(args.resume)
    if not run_dir.config_file.is_file():
        raise ConfigError(args.resume, "--resume", f"a run directory made by train.py (no {run_dir.config_file.name})")
    episodes = args.episodes or int(run_dir.read_config().get("episodes", DEFAULTS["episodes"]))
    device = resolve_device(args.device or "auto")
    trainer = Trainer.from_checkpoint(resolve(run_dir.path), device, algo=args.algo)
    try:
        rows = run_dir.read_csv()
        if len(rows) < trainer.episode:
            raise ConfigError(run_dir.csv_file, None, f"at least {trainer.episode} episode rows (the checkpoint's "
                                                      f"count), found {len(rows)}")
        if args.episodes:
            run_dir.write_config({**run_dir.read_config(), "episodes": episodes})
        run_dir.rewrite_csv(rows[: trainer.episode])  # rows after the checkpoint are replayed
    except BaseException:
        trainer.close()
        raise
    return trainer, run_dir, episodes


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        check_rollout_arguments(args)
        trainer, run_dir, episodes = _resumed_run(args) if args.resume else _new_run(args)
        try:
            attach_observers(trainer, run_dir, args)
        except BaseException:
            trainer.close()
            raise
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        set_cpu_threads(trainer.config, trainer.agent.device)
        print(f"{trainer.config.algo} on {trainer.env.unwrapped.scenario.name}, seed {trainer.seed}, device "
              f"{trainer.agent.device}, episodes {trainer.episode} -> {episodes}, run dir {run_dir.path}", flush=True)
        max_wall_s = None if args.max_minutes is None else 60.0 * args.max_minutes
        status = train(trainer, run_dir, episodes, progress=not args.no_progress, max_wall_s=max_wall_s)
    except KeyboardInterrupt:
        print(f"aborted; the last checkpoint is {run_dir.checkpoint_file}", file=sys.stderr)
        return 130
    finally:
        trainer.close()
    rows = run_dir.read_csv()
    m = training_metrics([r["success_reported"] == "1" for r in rows], trainer.config.dsr_window, trainer.config.csr)
    print(f"{status}: {m.episodes} episodes, {trainer.updates} updates, {trainer.wall_s / 60:.1f} min; "
          f"DSR {m.final_dsr:.2f}, PSR {m.psr:.2f}, LT {m.lt if m.lt is not None else 'not reached'}")
    print(f"checkpoint: {run_dir.checkpoint_file}")
    return 130 if status == "interrupted" else 0


if __name__ == "__main__":
    sys.exit(main())
