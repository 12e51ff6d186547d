"""Validation benchmark: the learner's updates per second with validation on and off, in one run, and their
ratio (target >= 0.95); likewise with the EMA actor (``actor_ema_tau``) on and off.

    python bench/validation.py                 # about 1.5 minutes
    python bench/validation.py --blocks 6 --block-s 20 --validation-episodes 20

The learner is train.py's (``Trainer.update``: replay sample, TD3 update, priorities; the default REDCRL
config, one torch thread) on a replay of synthetic steps. An "on" block is one validation interval as training
runs it: a snapshot of the agent handed to :func:`~redcrl_jsbsim.episodes.validators.local_validator`'s
validator (evaluation processes on the spare cores, or the learner's own process when none is spare), updates
while it plays, and at the block's end its result, waited for if it is not done (training waits there too).
The defaults play validation episodes at about training's rate (6 episodes of an untrained actor, which fly
to the time limit, about 1 s each, per 12 s block; training: 50 every 20 training episodes, 60 to 100 s early
on, 0.5 to 0.8 per second) but start an evaluation process 5 to 8 times as often (one per block), so the
figure is a conservative one. "Off" blocks run updates alone; blocks alternate, so that other load on a
shared machine slows both alike. The EMA pair alternates two learners, one with ``actor_ema_tau`` 0.005.
"""

from __future__ import annotations

import argparse
import copy
import os
import time

import numpy as np
import torch
from tqdm import tqdm

from redcrl_jsbsim.agent.agent import set_cpu_threads
from redcrl_jsbsim.agent.presets import make_config
from replay_measure import fill
from redcrl_jsbsim.training.training import Trainer
from redcrl_jsbsim.episodes.validators import local_validator, usable_cores, validation_job

TARGET = 0.95
CPU = torch.device("cpu")


def learner(scenario: str, overrides: dict) -> Trainer:
    trainer = Trainer(make_config("redcrl", overrides), scenario, seed=0, device=CPU)
    fill(trainer.replay, 20_000, 500, np.random.default_rng(0))
    trainer.update()  # warm-up
    return trainer


def updates_for(trainer: Trainer, seconds: float) -> tuple[int, float]:
    """Updates made in about ``seconds``; (count, seconds taken)."""
    start, n = time.perf_counter(), 0
    while time.perf_counter() - start < seconds:
        trainer.update()
        n += 1
    return n, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="lrgde_quick", help="scenario of the validations (default: %(default)s)")
    parser.add_argument("--blocks", type=int, default=3, help="blocks per condition (default: %(default)s)")
    parser.add_argument("--block-s", type=float, default=12.0, help="seconds per block (default: %(default)s)")
    parser.add_argument("--validation-episodes", type=int, default=6,
                        help="episodes per validation (default: %(default)s)")
    args = parser.parse_args()

    trainer = learner(args.scenario, {"validation_episodes": args.validation_episodes})
    set_cpu_threads(trainer.config, CPU)
    validator = local_validator(trainer.config, 0, tqdm.write)
    cfg = trainer.config
    print(f"validation bench: {usable_cores()} cores (load average {os.getloadavg()[0]:.1f}), learner on 1 torch "
          f"thread; validations of "
          f"{cfg.validation_episodes} {args.scenario} episodes {validator.description}")
    totals = {"off": [0, 0.0], "on": [0, 0.0]}
    cpu = {"off": 0.0, "on": 0.0}
    for _ in tqdm(range(args.blocks), desc="validation on/off", leave=False):
        for condition in ("off", "on"):
            start, start_cpu = time.perf_counter(), time.process_time()
            if condition == "on":  # what train() does when a validation is due: snapshot, hand it over
                validator.start(validation_job(cfg, trainer.scenario, copy.deepcopy(trainer.agent.state_dict())))
            n, _ = updates_for(trainer, args.block_s)
            if condition == "on":
                validator.result()  # as at episode k + validate_every: wait if it is not done
            totals[condition][0] += n
            totals[condition][1] += time.perf_counter() - start
            cpu[condition] += time.process_time() - start_cpu
    rate = {k: n / s for k, (n, s) in totals.items()}
    ratio = rate["on"] / rate["off"]
    print(f"updates/s with a validation in flight: {rate['on']:.1f}, without: {rate['off']:.1f}; ratio {ratio:.3f} "
          f"({'meets' if ratio >= TARGET else 'MISSES'} the >= {TARGET} target; {args.blocks} alternating blocks "
          f"of {args.block_s:g} s each, {cfg.validation_episodes} validation episodes per block)")
    per_cpu = {k: totals[k][0] / cpu[k] for k in cpu}
    print(f"updates per CPU second of the learner's process (its validation thread included, the evaluation "
          f"processes not): {per_cpu['on']:.1f} on, {per_cpu['off']:.1f} off; ratio {per_cpu['on'] / per_cpu['off']:.3f} "
          "(what validation costs the learner where a core is spare)")
    validator.close()
    trainer.close()
    print(f"load average at the end: {os.getloadavg()[0]:.1f} on {usable_cores()} cores (others' processes take "
          "the cores a validation would use)")

    pair = {"off": learner(args.scenario, {}), "on": learner(args.scenario, {"actor_ema_tau": 0.005})}
    totals = {"off": [0, 0.0], "on": [0, 0.0]}
    for _ in tqdm(range(2 * args.blocks), desc="EMA on/off", leave=False):
        for condition, t in pair.items():
            n, s = updates_for(t, args.block_s / 5)
            totals[condition][0] += n
            totals[condition][1] += s
    rate = {k: n / s for k, (n, s) in totals.items()}
    ratio = rate["on"] / rate["off"]
    print(f"updates/s with the EMA actor (actor_ema_tau 0.005): {rate['on']:.1f}, without: {rate['off']:.1f}; "
          f"ratio {ratio:.3f} ({'meets' if ratio >= TARGET else 'MISSES'} the >= {TARGET} target)")
    for t in pair.values():
        t.close()


if __name__ == "__main__":
    main()
