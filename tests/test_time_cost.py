"""A cost per decision (``time_cost``, issue 19): every reward the learner stores -- its own steps, a worker's
whole episodes and the scripted demonstrations -- is the env's reward less the cost c, a terminated ending other
than a success also pays c gamma / (1 - gamma), and the env's reward and the episode's return stay the paper's;
0 stores the env's rewards bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from agent_support import SMALL, TINY
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.training.demonstrations import fill_with_demonstrations
from redcrl_jsbsim.training.training import Trainer

CPU = torch.device("cpu")
NO_UPDATES = {**SMALL, "learning_starts": 10**6}


def stored_rewards(trainer: Trainer) -> np.ndarray:
    """Every reward slot of the ring (it never wraps here): one per stored step, 0 in the others (a slot
    that holds only an episode's last frame, or nothing yet)."""
    return trainer.replay._reward.copy()


def played(time_cost: float, demos: int = 0) -> tuple[np.ndarray, int, float]:
    """Store ``demos`` demonstrations, then play one training episode: the reward slots, the steps stored and
    the training episode's return."""
    config = make_config("redcrl", {**NO_UPDATES, "time_cost": time_cost, "demo_episodes": demos})
    trainer = Trainer(config, TINY, seed=0, device=CPU)
    reports: list[str] = []
    try:
        if demos:
            fill_with_demonstrations(trainer, reports.append)
        summary = trainer.run_episode()
        demo_steps = int(reports[0].split(" steps in the replay")[0].rsplit(" ", 1)[1]) if demos else 0
        return stored_rewards(trainer), summary.steps + demo_steps, summary.ret
    finally:
        trainer.close()


@pytest.mark.parametrize("demos", [0, 1])
def test_the_cost_comes_off_every_stored_reward_and_not_off_the_return(demos: int) -> None:
    paper, steps, paper_return = played(0.0, demos)
    costed, costed_steps, costed_return = played(0.25, demos)
    assert steps == costed_steps > 10  # no update was made: the same actions
    diff = costed.astype(np.float64) - paper
    per_step = np.abs(diff + 0.25) < 1e-5  # float32 slots: |r| up to 20
    ending = np.abs(diff + 0.25 + 0.25 * 0.99 / 0.01) < 1e-4  # a terminated step that is not a success
    assert per_step.sum() + ending.sum() == steps and ending.sum() <= 1 + demos
    assert (diff[~(per_step | ending)] == 0).all()
    assert costed_return == paper_return


@pytest.mark.parametrize(("success_m", "last"), [(None, -2.0 - 0.5 - 0.5 * 0.99 / 0.01), (800.0, -2.5)])
def test_a_workers_episode_pays_the_cost_per_step_and_for_the_time_an_early_end_leaves(
        success_m: float | None, last: float) -> None:
    config = make_config("redcrl", {**NO_UPDATES, "time_cost": 0.5})
    trainer = Trainer(config, TINY, seed=0, device=CPU)
    try:
        dim = trainer.env.observation_space.shape[0]
        obs = np.zeros((4, dim), np.float32)
        trainer.store_episode(obs, np.zeros((3, 1), np.float32), np.array([1.0, 0.0, -2.0], np.float32),
                              terminated=True, truncated=False, success_distance_m=success_m)
        trainer.store_episode(obs, np.zeros((3, 1), np.float32), np.array([1.0, 0.0, -2.0], np.float32),
                              terminated=False, truncated=True, success_distance_m=None)  # a time limit
        np.testing.assert_allclose(stored_rewards(trainer)[:8], [0.5, -0.5, last, 0.0, 0.5, -0.5, -2.5, 0.0],
                                   rtol=1e-6)
        assert trainer.env_steps == 6
    finally:
        trainer.close()


def test_no_cost_stores_the_envs_rewards_bit_for_bit() -> None:
    config = make_config("redcrl", NO_UPDATES)
    assert config.time_cost == 0.0
    trainer = Trainer(config, TINY, seed=0, device=CPU)
    try:
        trainer.store_episode(np.zeros((3, trainer.env.observation_space.shape[0]), np.float32),
                              np.zeros((2, 1), np.float32), np.array([0.1, -0.0], np.float32), terminated=False,
                              truncated=True, success_distance_m=None)
        stored = stored_rewards(trainer)[:3]
        assert stored.tobytes() == np.array([0.1, -0.0, 0.0], np.float32).tobytes()
    finally:
        trainer.close()


@pytest.mark.parametrize("store", ["store_step", "store_demonstration_step"])
def test_a_single_step_ending_in_a_threat_pays_for_the_time_it_leaves(store: str) -> None:
    config = make_config("redcrl", {**NO_UPDATES, "time_cost": 0.5})
    trainer = Trainer(config, TINY, seed=0, device=CPU)
    try:
        zero = np.zeros(trainer.env.observation_space.shape[0], np.float32)
        getattr(trainer, store)(zero, np.zeros(1, np.float32), -10.0, zero, True, False, None)
        getattr(trainer, store)(zero, np.zeros(1, np.float32), 10.0, zero, True, False, 900.0)  # a success
        np.testing.assert_allclose(stored_rewards(trainer)[:4], [-10.0 - 0.5 - 49.5, 0.0, 9.5, 0.0], rtol=1e-6)
    finally:
        trainer.close()
