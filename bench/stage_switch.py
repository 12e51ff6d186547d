"""Size of the two AMFER fidelity problems in a real training checkpoint (issue 11); changes no file.

    python bench/stage_switch.py RUN_DIR/ckpt/latest.pt            # a checkpoint written after an ADT switch
    python bench/stage_switch.py CKPT --lambdas 0.5 1 2 3          # more lambdas in the MFTE table

1. Stale successes (``stage_switch``): stored steps that ended an episode in success farther from the
   target than the current R_det. Taken from the buffer's success ledger, or, in checkpoints written before
   it existed, read back from the buffer: a terminated transition whose reward exceeds half the success bonus, at
   the distance its final observation's d_LOS encodes. Printed: how many, their share of the stored
   transitions, of MFTE's sampling probability and of the critic's expected (IS-weighted) squared TD error,
   the same for the ``n_step``-step spans whose returns read them.
2. MFTE's lambda (``mfte_lambda_mode``): f_LV, f_DV, f_IV, priority and P / uniform of crash steps (reward
   below half the failure reward), their n-step spans, takeovers, successes and all other steps, under the
   checkpoint's constant lambda, the ``stage`` lambda of its current stage and each ``--lambdas`` value,
   from |TD| re-evaluated under the checkpoint's networks (about 10 s per 100,000 transitions).
3. The critic's |TD| on the stale spans before and after ``relabel`` (applied in memory only).
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np
import torch

from redcrl_jsbsim.agent.parts import curriculum_factor
from redcrl_jsbsim.agent.replay import MFTEReplay
from redcrl_jsbsim.agent.replay.mfte import diversity, intrinsic_value, learning_value, mfte_priority
from redcrl_jsbsim.agent.replay.stage_switch import settle_successes
from redcrl_jsbsim.training.training import Trainer


def stored_successes(trainer: Trainer) -> tuple[np.ndarray, np.ndarray, str]:
    """(positions, final distances in m) of the stored successes, and where they were read from. A ledger
    read back from an older checkpoint's buffer is put into the (in-memory) buffer, for the relabel below."""
    replay = trainer.replay
    state = replay.successes.state(replay.oldest_position)
    if state["success_position"].size:
        return state["success_position"], state["success_distance"], "success ledger"
    filled = min(replay._head, replay.capacity)
    slots = np.flatnonzero(replay._terminated[:filled] & (replay._reward[:filled] > trainer.success_bonus / 2))
    positions = replay._positions(slots)
    # a transition, not an episode's final frame (whose flags are left over from an overwritten step)
    slots = slots[(positions < replay._head - 1)
                  & (replay._episode_start[(slots + 1) % replay.capacity] == replay._episode_start[slots])]
    d_los_max = trainer.env.unwrapped.observation_scale.d_los_max
    slots = slots[np.argsort(replay._positions(slots))]
    distance = replay._obs[(slots + 1) % replay.capacity, 3].astype(np.float64) * d_los_max
    positions = replay._positions(slots)
    for position, d in zip(positions, distance):
        replay.successes.record(int(position), float(d), replay.oldest_position)
    return positions, distance, "read back from terminal rewards and final observations"


def td_of(trainer: Trainer, slots: np.ndarray) -> np.ndarray:
    """|TD| of ``slots`` under the trainer's networks, as a re-score computes it."""
    replay, out = trainer.replay, np.empty(slots.size)
    for start in range(0, slots.size, 4096):
        chunk = slots[start : start + 4096]
        out[start : start + chunk.size] = trainer.agent.learner.td_errors(
            replay._assemble(chunk, np.ones(chunk.size, np.float32)))
    return out


def spans(trainer: Trainer, positions: np.ndarray) -> np.ndarray:
    """Slots of the transitions whose n-step returns read the steps at ``positions``."""
    replay = trainer.replay
    if not len(positions):
        return np.zeros(0, np.int64)
    return np.unique(np.concatenate([replay.reaching(int(p)) for p in positions]) % replay.capacity)


def loss_share(trainer: Trainer, td: np.ndarray, live: np.ndarray, group: np.ndarray) -> float:
    """Share of ``group`` in the critic's expected IS-weighted squared TD error under the current sampling."""
    replay = trainer.replay
    p = replay.probabilities(live) if hasattr(replay, "probabilities") else np.full(live.size, 1 / live.size)
    w = (live.size * p) ** -getattr(replay, "beta", 0.0)
    share = np.zeros(replay.capacity)
    share[live] = p * w * td[live] ** 2
    return float(share[group].sum() / share.sum())


def stale_report(trainer: Trainer, td: np.ndarray, live: np.ndarray) -> np.ndarray:
    """Counts and sampling shares of the stale successes; returns the slots of their spans."""
    replay, r_det = trainer.replay, trainer.curriculum.r_det
    positions, distance, source = stored_successes(trainer)
    stale = positions[distance > r_det]
    print(f"\n1. stale successes at R_det {r_det:g} m ({source}): {len(positions)} stored successes, "
          f"final distance {distance.min():.0f}..{distance.max():.0f} m" if len(positions) else "no successes")
    slots = stale % replay.capacity
    span = spans(trainer, stale)
    p = replay.probabilities(np.arange(replay.capacity)) if hasattr(replay, "probabilities") else None
    for name, group in (("success steps", slots), (f"{replay.n_step}-step spans", span)):
        share = f", {100 * p[group].sum():.3f} % of the sampling probability" if p is not None else ""
        share += f", {100 * loss_share(trainer, td, live, group):.2f} % of the critic's expected squared TD"
        print(f"   {name}: {group.size} = {100 * group.size / live.size:.3f} % of {live.size} transitions{share}")
    return span


def relabel_report(trainer: Trainer, td: np.ndarray, span: np.ndarray) -> None:
    """The critic's |TD| on the stale spans with their old terminal targets and after relabelling them."""
    before = td[span]
    settle_successes(trainer.replay, trainer.curriculum.r_det, "relabel", trainer.success_bonus)
    after = td_of(trainer, span)
    print(f"\n3. critic |TD| on the stale spans: mean {before.mean():.3f} (median {np.median(before):.3f}) with the "
          f"terminal +{trainer.success_bonus:g}; after relabel {after.mean():.3f} (median {np.median(after):.3f})")


def lambda_report(trainer: Trainer, td: np.ndarray, live: np.ndarray, lambdas: list[float]) -> None:
    """MFTE's factors, priority and sampling rate of crashes and the rest under each lambda."""
    replay = trainer.replay
    assert isinstance(replay, MFTEReplay)
    cfg, sc = trainer.config, trainer.env.unwrapped.scenario
    terminal = live[replay._terminated[live]]
    reward = replay._reward[terminal]
    crash = terminal[reward < sc.reward.basic.failure / 2]
    success = terminal[reward > trainer.success_bonus / 2]
    groups = {"crash steps": crash, "crash spans": spans(trainer, replay._positions(crash)), "successes": success,
              "takeovers": np.setdiff1d(terminal, np.concatenate([crash, success])),
              "other steps": np.setdiff1d(live, terminal)}
    stage = curriculum_factor(dataclasses.replace(cfg, mfte_lambda_mode="stage"), trainer.curriculum)
    f_dv = diversity(replay._counts, replay.n_max)
    f_iv = intrinsic_value(replay._reward, *replay.reward_range)
    print(f"\n2. MFTE factors (alpha {replay.alpha:g}, weights {tuple(round(w, 3) for w in replay.weights)}, reward "
          f"range {replay.reward_range[0]:.2f}..{replay.reward_range[1]:.2f}, |TD| median {np.median(td[live]):.3f})")
    settings = [("constant", cfg.mfte_lambda), (f"stage (f(g) {trainer.curriculum.difficulty:g})", stage)]
    for name, lam in [*settings, *((f"lambda {v:g}", v) for v in lambdas)]:
        f_lv = learning_value(td, lam, replay.k1, replay.k2)
        p = mfte_priority(f_lv, f_dv, f_iv, replay.weights) + replay.eps
        leaves = np.zeros(replay.capacity)
        leaves[live] = p[live] ** replay.alpha
        ratio = leaves / leaves.sum() * live.size
        print(f"   {name}: lambda {lam:g}")
        for group, slots in groups.items():
            if slots.size:
                print(f"     {group:12s} n {slots.size:6d}  |TD| {td[slots].mean():6.3f}  f_LV {f_lv[slots].mean():.3f}"
                      f"  f_DV {f_dv[slots].mean():.3f}  f_IV {f_iv[slots].mean():.3f}  p {p[slots].mean():.3f}"
                      f"  P/uniform {ratio[slots].mean():.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoint", type=Path)
    parser.add_argument("--lambdas", type=float, nargs="*", default=[])
    args = parser.parse_args()
    torch.set_num_threads(1)
    trainer = Trainer.from_checkpoint(args.checkpoint, torch.device("cpu"))
    try:
        cur = trainer.curriculum
        print(f"{args.checkpoint}: episode {trainer.episode}, stage {cur.stage + 1}/{cur.n_stages} (R_det "
              f"{cur.r_det:g} m), replay {trainer.config.replay}, {len(trainer.replay)} transitions, "
              f"n_step {trainer.replay.n_step}")
        live = np.flatnonzero(trainer.replay._sampleable)
        td = np.zeros(trainer.replay.capacity)
        td[live] = td_of(trainer, live)
        span = stale_report(trainer, td, live)
        if isinstance(trainer.replay, MFTEReplay):
            lambda_report(trainer, td, live, args.lambdas)
        if span.size:
            relabel_report(trainer, td, span)  # last: it relabels the buffer (in memory only)
    finally:
        trainer.close()


if __name__ == "__main__":
    main()
