"""Trained policies as small files: export one from a run, load it to act.

A policy file holds the actor's weights, the agent config that built it and a
model card (algorithm, scenario, aircraft, seed, episodes, wall time), and no
replay buffer, critics or optimiser state: a few hundred kB where the run's
checkpoint is tens of MB. It is read with ``torch.load(weights_only=True)``
like the checkpoints, and ``evaluate.py --checkpoint FILE`` takes it as it
takes a run directory.

    python -m redcrl_jsbsim.policy runs/redcrl_lrgde_quick_seed0 policies/redcrl_lrgde_quick.pt
    python -m redcrl_jsbsim.policy policies/redcrl_lrgde_quick.pt policies/redcrl_lrgde_default.pt \\
        --for-scenario lrgde_default       # the same weights, shipped for the 100 km task (a transfer)

    import redcrl_jsbsim
    policy = redcrl_jsbsim.load_policy("policies/redcrl_lrgde_quick.pt")
    policy.reset(); action = policy.act(obs, info)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import torch

from redcrl_jsbsim.agent.agent import Agent, resolve_device
from redcrl_jsbsim.agent.checkpoint import (CHECKPOINT_FILE, POLICY_FORMAT, best_or_resolved, load_checkpoint,
                                            write_checkpoint)
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.cli import add_version, bad_input
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.validate import check_output_file
from redcrl_jsbsim.scenario import load_scenario


def policy_state(checkpoint: str | Path, for_scenario: str | Path | None = None) -> dict[str, Any]:
    """What a policy file holds, taken from a training checkpoint (a run directory or its .pt file) or from a
    policy file. ``for_scenario``: the scenario the policy is shipped for when it is not the one it was trained
    on (a transfer); the card then names it as ``scenario`` and the training scenario as ``trained_on``."""
    state = load_checkpoint(checkpoint, policy_ok=True)
    if state["format"] == POLICY_FORMAT:
        out = {k: state[k] for k in ("algo", "obs_dim", "act_dim", "config", "actor")}
        card = dict(state["card"])
        card.setdefault("trained_on", card["scenario"])
    else:
        run, progress = state.get("run", {}), state.get("progress", {})
        if "scenario" not in run or "seed" not in run:
            raise ConfigError(checkpoint, "run", "the scenario and seed of the run (a checkpoint written by train.py)")
        trained = load_scenario(run["scenario"])
        card = {"algo": state["algo"], "scenario": trained.name, "trained_on": trained.name,
                "scenario_sha256": run.get("scenario_sha256") or trained.content_sha256(),
                "aircraft": trained.aircraft, "seed": int(run["seed"]), "episodes": int(progress.get("episode", 0)),
                "env_steps": int(progress.get("env_steps", 0)), "wall_s": float(progress.get("wall_s", 0.0)),
                "updates": int(state["agent"]["learner"]["updates"]),
                **({"init_from": run["init_from"]} if run.get("init_from") else {}),
                **({"validation": state["validation"]} if "validation" in state else {})}
        learner = state["agent"]["learner"]
        out = {"algo": state["algo"], "obs_dim": state["obs_dim"], "act_dim": state["act_dim"],
               "config": state["config"], "actor": learner.get("actor_ema", learner["actor"])}
    if for_scenario is not None:
        card["scenario"] = load_scenario(for_scenario).name
    return {**out, "card": card}


def export_policy(checkpoint: str | Path, out: str | Path, for_scenario: str | Path | None = None) -> dict[str, Any]:
    """Write the policy file of ``checkpoint`` to ``out`` (atomically); returns its model card."""
    state = policy_state(checkpoint, for_scenario)
    write_atomically(out, lambda f: write_checkpoint(f, state, kind=POLICY_FORMAT))
    return state["card"]


def read_card(path: str | Path) -> dict[str, Any]:
    """The model card of a policy file."""
    state = load_checkpoint(path, policy_ok=True)
    if state["format"] != POLICY_FORMAT:
        raise ConfigError(path, "format", f"{POLICY_FORMAT!r} (a policy file, not a run's checkpoint)")
    return state["card"]


def acting_file(path: str | Path) -> Path:
    """The file a policy is read from: a run directory's best validated policy (ckpt/best.pt) when it has one,
    said in one line on stderr, else the file ``path`` names (``RUN_DIR/ckpt/latest.pt`` gives the latest)."""
    file, best = best_or_resolved(path)
    if best:
        record = load_checkpoint(file).get("validation", {})
        print(f"{path}: the best validated policy ({file}: episode {record.get('episode')}, validation SR "
              f"{record.get('sr', float('nan')):.1%}); the latest is {file.with_name(CHECKPOINT_FILE)}",
              file=sys.stderr)
    return file


def load_policy(path: str | Path, device: str | torch.device = "cpu") -> Agent:
    """A trained policy (a policy file, a run's checkpoint, or a run directory: its best validated policy, see
    :func:`acting_file`) ready to act: ``reset()`` per episode, then ``act(obs, info)`` per step, deterministic
    (no exploration noise; the averaged actor where the run kept one)."""
    device = resolve_device(device) if isinstance(device, str) else device
    return Agent.from_checkpoint(acting_file(path), device)


def build_parser() -> argparse.ArgumentParser:
    """The arguments of ``python -m redcrl_jsbsim.policy``."""
    parser = argparse.ArgumentParser(prog="python -m redcrl_jsbsim.policy",
                                     description="Export a trained run's policy as a small weights-only file.")
    parser.add_argument("checkpoint", help="a run directory, RUN_DIR/ckpt, a checkpoint .pt file or a policy file")
    parser.add_argument("out", type=Path, help="the policy file to write (e.g. policies/redcrl_lrgde_quick.pt)")
    parser.add_argument("--for-scenario", metavar="SCENARIO",
                        help="the scenario the policy is shipped for, when not the one it was trained on "
                             "(the card keeps that one as trained_on), e.g. lrgde_default")
    return add_version(parser)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        check_output_file(args.out, "out")
        card = export_policy(args.checkpoint, args.out, args.for_scenario)
    except ConfigError as exc:
        return bad_input(exc)
    print(f"wrote {args.out} ({args.out.stat().st_size / 1024:.0f} kB): " +
          ", ".join(f"{k} {v}" for k, v in card.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
