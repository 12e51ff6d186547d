"""Evaluate a policy on a scenario: success rate, failure reasons, mean time to success.

    python evaluate.py --policy scripted --scenario scenarios/lrgde_default.yaml --episodes 100 --seed 0
    python evaluate.py --checkpoint runs/redcrl_lrgde_quick_seed0 --scenario lrgde_quick --episodes 100
    python evaluate.py --checkpoint RUN_DIR --scenario lrgde_default --threat-sweep 5..10   # paper Table 4
    python evaluate.py --scenario lrgde_quick --sweep atmosphere.wind.speed_mps=0,10,20,30   # one scenario key
    python evaluate.py --runs runs/redcrl_* runs/td3_* --test-episodes 100   # Tables 2, 3, 5 + DSR plot
    python evaluate.py --runs runs/redcrl_* --per-run --workers 2 --out DIR  # every run's LT, best policy, test SR

Episode i uses seed ``--seed + i``. Bad input (a broken scenario file, an
unknown aircraft, ...) prints ``error: <file>: <field>: <expected>`` and exits
with status 2. Extend it through :func:`build_parser` (new flags),
:func:`make_policy` (new policy kinds) and :func:`make_observers` (recorders,
links).
"""

from __future__ import annotations

import argparse
import functools
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym

from redcrl_jsbsim import stopping
from redcrl_jsbsim.agent.agent import Agent, resolve_device, set_cpu_threads
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.cli import (add_version, bad_input, non_negative_int, positive_float, positive_int, process_entry,
                              seed)
from redcrl_jsbsim.commands.live_options import add_tacview_arguments, check_tacview_arguments, open_tacview
from redcrl_jsbsim.env import contract
from redcrl_jsbsim.errors import ConfigError, WorkerFailure
from redcrl_jsbsim.guidance import RandomPolicy, ScriptedGuidance
from redcrl_jsbsim.paths import RUNS_DIR
from redcrl_jsbsim.policy import acting_file
from redcrl_jsbsim.episodes import EpisodeObserver, EpisodeResult, Policy, format_summary, iter_episodes, summarize
from redcrl_jsbsim.episodes.evaluation import with_progress, write_evaluation
from redcrl_jsbsim.episodes.parallel_eval import iter_parallel_episodes
from redcrl_jsbsim.episodes.rollout import env_for
from redcrl_jsbsim.experiments.axis import axis_json, axis_table, parse_axis, parse_range, scenario_axis, threat_axis
from redcrl_jsbsim.experiments.comparison import write_comparison
from redcrl_jsbsim.experiments.per_run import TEST_SCENARIOS, HeldOutPlay, write_per_run
from redcrl_jsbsim.experiments.plots import plot_axis
from redcrl_jsbsim.scenario.schema import MAX_THREATS
from redcrl_jsbsim.validate import MAX_SEED, check_output_dir


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--policy", choices=POLICIES, default=None,
                        help="which policy acts: scripted guidance, pursuit (the scripted law without threat avoidance), "
                             "random, or a checkpoint (default: checkpoint with --checkpoint, else scripted)")
    parser.add_argument("--checkpoint", metavar="PATH", default=None,
                        help="trained agent: a run directory (its best validated policy, ckpt/best.pt, when it has "
                             "one; RUN_DIR/ckpt/latest.pt for the latest), RUN_DIR/ckpt, a .pt file or a shipped "
                             "policy by name, e.g. redcrl_lrgde_quick (implies --policy checkpoint)")
    parser.add_argument("--device", choices=("cpu", "auto", "cuda"), default="cpu",
                        help="where a checkpoint policy runs (default: cpu, where AIT is reported)")
    parser.add_argument("--threat-sweep", metavar="LOW..HIGH", default=None,
                        help="repeat the evaluation for each number of threats, e.g. 5..10 (paper Table 4)")
    parser.add_argument("--sweep", metavar="KEY=V1,V2,...", default=None,
                        help="repeat the evaluation for each value of one scenario key, e.g. "
                             "atmosphere.wind.speed_mps=0,10,20 (with --out: sweep_KEY.md / .json / .png)")
    parser.add_argument("--runs", nargs="+", metavar="RUN_DIR", default=None,
                        help="compare training runs instead: Tables 2 and 5, DSR plot (and Table 3 with --test-episodes)")
    parser.add_argument("--per-run", action="store_true",
                        help="with --runs: one row per run instead (DIR/per_run.md and per_run.png): its LT, the "
                             "policy it hands over (its best validated one, else its latest checkpoint) and that "
                             "policy's test SR on each --test-scenarios scenario, seeds 1000.., beside the scripted "
                             "guidance on the same seeds; evaluations are kept in RUN_DIR/tests/ and reused")
    parser.add_argument("--test-episodes", type=non_negative_int, default=None, metavar="N",
                        help="with --runs: test each run's checkpoint on N episodes for Table 3 and AIT (default: "
                             "0); with --per-run: the test episodes per policy and scenario, N >= 1 (default: 100)")
    parser.add_argument("--test-scenarios", nargs="+", metavar="SCENARIO", default=None,
                        help="with --per-run: the scenarios the policies are tested on (default: "
                             f"{' '.join(TEST_SCENARIOS)})")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="where --runs writes its tables and plot (default: runs/comparison; with --per-run "
                             "also the scripted guidance's evaluations, in DIR/tests/), "
                             "--threat-sweep / --sweep their tables and a plain evaluation its episodes.csv and "
                             "summary.json (only when given)")
    parser.add_argument("--scenario", default="lrgde_default",
                        help="scenario YAML file or a name in scenarios/ (default: %(default)s)")
    parser.add_argument("--episodes", type=positive_int, default=100, help="number of episodes (default: 100)")
    parser.add_argument("--seed", type=seed, default=0, help="seed of the first episode, 0..2**63-1 (default: 0)")
    parser.add_argument("--aircraft", default=None, help="override the scenario's aircraft")
    parser.add_argument("--n-threats", type=non_negative_int, default=None, help="override the scenario's number of threats")
    parser.add_argument("--r-det-m", type=positive_float, default=None, help="override the detection range R_det (m)")
    parser.add_argument("--record", metavar="DIR", default=None,
                        help="save every episode to DIR/episode_<i>_seed_<s>.npz (play back: python -m redcrl_jsbsim.playback); "
                             "with --workers each process records the episodes it plays, the same files")
    parser.add_argument("--mavlink", metavar="ENDPOINT", default=None,
                        help="stream live to a ground station, e.g. udpout:127.0.0.1:14550 (QGroundControl)")
    add_tacview_arguments(parser)
    parser.add_argument("--workers", type=non_negative_int, default=0, metavar="N",
                        help="play the episodes on N processes (same seeds, same results, same order as 0, the "
                             "default: in this process); with --per-run each test evaluation's")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    return add_version(parser)



def env_from_args(args: argparse.Namespace) -> gym.Env:
    """The env of ``--scenario`` and ``--aircraft``, built now (:func:`~redcrl_jsbsim.env.make.make_env` is the thunk)."""
    return env_for(args.scenario, aircraft=args.aircraft)


def reset_options(args: argparse.Namespace) -> dict[str, Any]:
    options: dict[str, Any] = {}
    if args.n_threats is not None:
        options["n_threats"] = args.n_threats
    if args.r_det_m is not None:
        options[contract.R_DET] = args.r_det_m
    return options


def _checkpoint_policy(args: argparse.Namespace, env: gym.Env) -> Policy:
    if args.checkpoint is None:
        raise ConfigError(None, "--checkpoint", "a checkpoint path for --policy checkpoint")
    agent = Agent.from_checkpoint(args.checkpoint, resolve_device(args.device),
                                  obs_dim=env.observation_space.shape[0], act_dim=env.action_space.shape[0])
    set_cpu_threads(agent.config, agent.device)
    return agent


#: ``--policy`` name -> ``(args, env) -> policy``.
POLICIES: dict[str, Callable[[argparse.Namespace, gym.Env], Policy]] = {
    "scripted": lambda args, env: ScriptedGuidance.for_env(env),
    "pursuit": lambda args, env: ScriptedGuidance.pursuit_for_env(env),
    "random": lambda args, env: RandomPolicy(env.action_space, seed=args.seed),
    "checkpoint": _checkpoint_policy,
}


def make_policy(args: argparse.Namespace, env: gym.Env) -> Policy:
    """The policy ``--policy`` names, for ``env``."""
    return POLICIES[args.policy](args, env)


def recorders(directory: str) -> list[EpisodeObserver]:
    """The recorder of ``--record DIR`` (in an evaluation process too: picklable through functools.partial)."""
    from redcrl_jsbsim.export.observers import EpisodeRecorder

    return [EpisodeRecorder(directory)]


def make_observers(args: argparse.Namespace, env: gym.Env) -> list[EpisodeObserver]:
    """The observers of this process's episodes (with --workers the recorders are the workers')."""
    observers: list[EpisodeObserver] = []
    if args.record is None and args.mavlink is None and args.tacview_live is None:
        return observers
    from redcrl_jsbsim.export.mavlink_transport import parse_endpoint
    from redcrl_jsbsim.export.observers import MavlinkObserver, TacviewObserver

    endpoint = parse_endpoint(args.mavlink) if args.mavlink is not None else None  # fail before creating anything
    if args.record is not None and not args.workers:
        observers.extend(recorders(args.record))
    if endpoint is not None:
        from redcrl_jsbsim.export.mavlink_link import MavlinkLink
        from redcrl_jsbsim.export.operator_link import EnvOperator

        observers.append(MavlinkObserver(MavlinkLink(endpoint, operator=EnvOperator(writable=False))))
    server = open_tacview(args)
    if server is not None:
        observers.append(TacviewObserver(server))
    return observers


def describe(args: argparse.Namespace, env: gym.Env) -> str:
    env_of = contract.adapter_for(env)
    return (f"policy {args.policy} on {env_of.name} ({env_of.source}), aircraft {env_of.aircraft}, "
            f"{args.episodes} episodes, seeds {args.seed}..{args.seed + args.episodes - 1}")


def out_dir(args: argparse.Namespace) -> Path:
    return Path(args.out) if args.out else RUNS_DIR / "comparison"


def compare_runs(args: argparse.Namespace) -> int:
    """--runs: the paper's tables and DSR plot from training run directories (--per-run: the per-run table)."""
    if args.per_run:
        text, md, png = write_per_run(args.runs, out_dir(args), held_out_play(args), args.test_episodes,
                                      args.test_scenarios or TEST_SCENARIOS)
    else:
        text, md, png = write_comparison(args.runs, out_dir(args), args.test_episodes, resolve_device(args.device),
                                         progress=not args.no_progress)
    print(text)
    print(f"wrote {md} and {png}")
    return 0


def episodes(args: argparse.Namespace, env: gym.Env, policy: Policy, observers: Sequence[EpisodeObserver] = ()
             ) -> Callable[[dict[str, Any], str], Iterator[EpisodeResult]]:
    """(reset options, label) -> the evaluation's episodes, here or on --workers processes."""
    progress = not args.no_progress
    if not args.workers:
        return lambda options, desc: iter_episodes(env, policy, args.episodes, args.seed, options, observers,
                                                   progress, desc)
    make = functools.partial(env_from_args, args), functools.partial(make_policy, args)
    record = None if args.record is None else functools.partial(recorders, args.record)
    return lambda options, desc: with_progress(
        iter_parallel_episodes(*make, args.episodes, args.seed, options, args.workers, make_observers=record),
        args.episodes, progress, desc)


def held_out_play(args: argparse.Namespace) -> HeldOutPlay:
    """--per-run's test evaluations, each played as a plain evaluation of ``--policy checkpoint --checkpoint FILE``
    (or ``--policy scripted``) plays it: the same policies, ``--device`` and ``--workers``."""
    def play(checkpoint: Path | None, scenario: str, seeds: range, desc: str) -> Iterator[EpisodeResult]:
        one = argparse.Namespace(**{**vars(args), "policy": "scripted" if checkpoint is None else "checkpoint",
                                    "checkpoint": None if checkpoint is None else str(checkpoint),
                                    "scenario": scenario, "episodes": len(seeds), "seed": seeds.start,
                                    "aircraft": None, "n_threats": None, "r_det_m": None})
        env = env_from_args(one)
        try:
            yield from episodes(one, env, make_policy(one, env))({}, desc)
        finally:
            env.close()
    return play


def check_per_run(args: argparse.Namespace) -> None:
    """--per-run's flags: with --runs, N >= 1; --test-scenarios only with it."""
    if args.per_run and not args.runs:
        raise ConfigError(None, "--per-run", "--runs RUN_DIR... (it tabulates training runs)")
    if args.test_scenarios is not None and not args.per_run:
        raise ConfigError(None, "--test-scenarios", "--per-run (the scenarios of its test evaluations)")
    if args.test_episodes is None:
        args.test_episodes = 100 if args.per_run else 0
    if args.per_run and args.test_episodes < 1:
        raise ConfigError(None, "--test-episodes", f"at least 1 with --per-run, got {args.test_episodes}")


def check_workers(args: argparse.Namespace) -> None:
    if args.workers and (args.mavlink or args.tacview_live):
        raise ConfigError(None, "--mavlink/--tacview-live", "--workers 0: a live link shows one episode at a time")
    if args.workers and args.policy == "random":
        raise ConfigError(None, "--workers", "0 with --policy random (its stream runs across episodes, so "
                                             "spreading them would change them)")


def evaluate_axis(args: argparse.Namespace, env: gym.Env, policy: Policy) -> int:
    """--threat-sweep (paper Table 4) or --sweep KEY=...: SR per point, printed; with --out also written."""
    play = episodes(args, env, policy)
    if args.threat_sweep is not None:
        options = {k: v for k, v in reset_options(args).items() if k != "n_threats"}
        summaries = threat_axis(play, parse_range(args.threat_sweep), options)
        axis, stem = "threats", "threat_sweep"
    else:
        axis, values = parse_axis(args.sweep)
        summaries = scenario_axis(play, args.scenario, axis, values, reset_options(args))
        stem = f"sweep_{axis.replace('.', '_')}"
    table = axis_table(summaries, axis)
    print(table)
    if args.out:
        out = Path(args.out)
        try:
            written = [write_atomically(out / f"{stem}.md", lambda f: f.write(table.encode()))]
            if args.sweep is not None:
                text = axis_json(summaries, axis)
                written.append(write_atomically(out / f"{stem}.json", lambda f: f.write(text.encode())))
                written.append(plot_axis({describe_policy(args): summaries}, axis, out / f"{stem}.png"))
        except OSError as exc:
            raise ConfigError(args.out, "--out", f"a writable directory ({exc.strerror or exc})") from None
        print("wrote " + ", ".join(str(p) for p in written))
    return 0


def describe_policy(args: argparse.Namespace) -> str:
    return f"checkpoint {Path(args.checkpoint).name}" if args.policy == "checkpoint" else args.policy


def check_arguments(args: argparse.Namespace) -> None:
    """Everything that can be checked before a simulation: ranges, seeds and where the outputs go."""
    if args.threat_sweep is not None and args.sweep is not None:
        raise ConfigError(None, "--sweep", "one axis at a time; got --threat-sweep too")
    if args.threat_sweep is not None:
        parse_range(args.threat_sweep)
    if args.sweep is not None:
        parse_axis(args.sweep)
    if args.n_threats is not None and args.n_threats > MAX_THREATS:
        raise ConfigError(None, "--n-threats", f"an integer 0..{MAX_THREATS}, got {args.n_threats}")
    if args.seed + args.episodes - 1 > MAX_SEED:
        raise ConfigError(None, "--seed", f"seeds up to {MAX_SEED} for all {args.episodes} episodes, got {args.seed}")
    check_per_run(args)
    if args.runs or args.out:
        check_output_dir(out_dir(args), "--out")
    if args.record is not None:
        check_output_dir(args.record, "--record")
    check_tacview_arguments(args)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.policy is None:
        args.policy = "checkpoint" if args.checkpoint else "scripted"
    results: list[EpisodeResult] = []
    env = None
    try:
        swept = args.threat_sweep is not None or args.sweep is not None
        if (args.runs or swept) and (args.record or args.mavlink or args.tacview_live):
            mode = "--runs" if args.runs else "--threat-sweep / --sweep"
            raise ConfigError(None, "--record/--mavlink/--tacview-live",
                              f"a plain evaluation; {mode} does not record or stream")
        check_arguments(args)
        if args.runs:
            return compare_runs(args)
        check_workers(args)
        if args.policy == "checkpoint" and args.checkpoint is not None:
            args.checkpoint = str(acting_file(args.checkpoint))  # a run directory: its best policy, said so
        env = env_from_args(args)
        policy = make_policy(args, env)
        if swept:
            return evaluate_axis(args, env, policy)
        observers = make_observers(args, env)
        print(describe(args, env), flush=True)
        for result in episodes(args, env, policy, observers)(reset_options(args), "evaluate"):
            results.append(result)
    except ConfigError as exc:
        return bad_input(exc)
    except WorkerFailure as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt as exc:  # SIGINT or SIGTERM: the results of the episodes that finished
        print(f"interrupted after {len(results)} episodes", file=sys.stderr)
        if results:
            print(format_summary(summarize(results)))
        return stopping.exit_status(exc)
    finally:
        if env is not None:
            env.close()
    print(format_summary(summarize(results)))
    if args.out:
        about = {"policy": describe_policy(args), "scenario": args.scenario, "seeds": f"{args.seed}.."
                 f"{args.seed + len(results) - 1}", "options": reset_options(args)}
        print("wrote " + ", ".join(map(str, write_evaluation(Path(args.out), results, about))))
    return 0


cli = process_entry(main)
"""The ``redcrl-evaluate`` / ``evaluate.py`` entry."""

if __name__ == "__main__":
    cli()
