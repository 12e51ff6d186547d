"""Learning rates from LT on (``late_lr_factor``, issue 19): the actor and the critics learn at the factor times
their rates from the first episode whose DSR against the final R_det reaches the CSR, stay there when the DSR
drops again, and a resume keeps them. Episodes are booked through :meth:`Trainer.finish_episode` with a
one-episode DSR window, so tiny_quick's first success switches ADT from 4000 m to 1000 m and the next is LT."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from agent_support import SMALL, TINY
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.episodes.rollout import EpisodeResult
from redcrl_jsbsim.training.training import Trainer

CPU = torch.device("cpu")


def outcome(success: bool, r_det: float) -> EpisodeResult:
    return EpisodeResult(0, 0, "success" if success else "threat", success, -1 if success else 0, 5, 0.5, 1.0,
                         800.0, r_det, 0.0)


def rates(trainer: Trainer) -> tuple[float, float]:
    learner = trainer.agent.learner
    return learner.actor_optimizer.param_groups[0]["lr"], learner.critic_optimizer.param_groups[0]["lr"]


def book(trainer: Trainer, success: bool) -> None:
    cur = trainer.curriculum
    trainer.finish_episode(outcome(success, cur.r_det), cur.r_det, cur.stage, trainer.updates)


@pytest.mark.parametrize("preset", ["redcrl", "sac"])
def test_rates_drop_at_lt_stay_down_and_survive_a_resume(preset: str, tmp_path: Path) -> None:
    config = make_config(preset, {**SMALL, "curriculum": "adt", "dsr_window": 1, "learning_starts": 10**6,
                                  "late_lr_factor": 0.25})
    full = (config.lr_actor, config.lr_critic)
    trainer = Trainer(config, TINY, seed=0, device=CPU)
    try:
        book(trainer, False)
        book(trainer, True)  # the 4000 m stage passed: not LT yet (no success against the final R_det)
        assert trainer.curriculum.at_final_stage and rates(trainer) == full
        book(trainer, False)
        assert rates(trainer) == full
        book(trainer, True)  # LT
        assert rates(trainer) == (full[0] * 0.25, full[1] * 0.25)
        book(trainer, False)  # the DSR falls below the CSR again: the rates stay
        assert not trainer.curriculum.task_learned and rates(trainer) == (full[0] * 0.25, full[1] * 0.25)
        state = trainer.state_dict()
    finally:
        trainer.close()
    resumed = Trainer(config, TINY, seed=0, device=CPU)
    try:
        assert rates(resumed) == full
        resumed.load_state_dict(state, tmp_path / "ckpt.pt")
        assert rates(resumed) == (full[0] * 0.25, full[1] * 0.25)
    finally:
        resumed.close()


def test_the_default_factor_1_keeps_the_rates() -> None:
    config = make_config("redcrl", {**SMALL, "dsr_window": 1, "learning_starts": 10**6})
    trainer = Trainer(config, TINY, seed=0, device=CPU)
    try:
        for success in (True, True, True):
            book(trainer, success)
        assert trainer.curriculum.task_learned and rates(trainer) == (config.lr_actor, config.lr_critic)
    finally:
        trainer.close()
