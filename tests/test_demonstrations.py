"""Demonstrations in the replay (``demo_episodes``, issue 19): a new run first stores that many scripted-guidance
episodes, started like training episodes from their own seed stream at the curriculum's stages in turn; they
count no env steps, no curriculum outcome and no updates; a resumed run plays none and continues bit for bit;
a plain Gymnasium env has no scripted guidance to fly them."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

from agent_support import SMALL, TINY
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.env.make import env_for
from redcrl_jsbsim.episodes.rollout import EpisodeStart, run_episode
from redcrl_jsbsim.episodes.seeding import demo_seed, mix_draw
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.training import Trainer, train

CPU = torch.device("cpu")
DEMOS = {**SMALL, "demo_episodes": 3, "buffer_size": 5000, "curriculum": "adt"}


class Actions:
    """Observer that keeps every action of an episode."""

    def __init__(self) -> None:
        self.actions: list[np.ndarray] = []

    def on_reset(self, *args) -> None:
        self.actions.clear()

    def on_step(self, env, action, *rest) -> None:
        self.actions.append(np.asarray(action, np.float32).copy())

    def on_episode_end(self, *args) -> None:
        """Only steps matter."""

    def close(self) -> None:
        """Holds nothing open."""


def _trained(tmp_path: Path, name: str, episodes: int, config: dict = DEMOS) -> Trainer:
    trainer = Trainer(make_config("redcrl", config), TINY, seed=5, device=CPU)
    run = RunDir(tmp_path / name)
    run.create({"algo": "redcrl"})
    train(trainer, run, episodes=episodes, progress=False)
    return trainer


def test_the_scripted_guidance_fills_the_replay_before_the_first_episode(tmp_path: Path) -> None:
    trainer = _trained(tmp_path, "a", 1)
    try:
        stored = trainer.replay.state_dict()["action"]
        played, stages = Actions(), trainer.curriculum.stages
        env = env_for(TINY)
        try:
            guidance, demo_steps, frame = ScriptedGuidance.for_env(env), 0, 0
            for k in range(3):
                seed = demo_seed(5, k)
                start = EpisodeStart(k, seed, trainer.adapter.reset_options(stages[k % len(stages)], mix_draw(seed)))
                result = run_episode(env, guidance, start, [played])
                assert result.r_det_m == stages[k % len(stages)]  # the curriculum's stages in turn
                assert np.array_equal(np.stack(played.actions), stored[frame:frame + result.steps])
                demo_steps += result.steps
                frame += result.steps + 1  # an episode's frames: its observations and the last next one
        finally:
            env.close()
        assert len(stages) == 2 and len(trainer.replay) == demo_steps + trainer.env_steps
        assert 0 < trainer.env_steps < demo_steps  # only the agent's episode counts
        assert trainer.curriculum.episodes == trainer.episode == 1
        assert trainer.updates == trainer.env_steps - SMALL["learning_starts"] + 1  # update_every 1, none before
    finally:
        trainer.close()
    without = _trained(tmp_path, "b", 1, {**DEMOS, "demo_episodes": 0})
    try:
        assert len(without.replay) == without.env_steps == trainer.env_steps
    finally:
        without.close()


def test_a_resumed_run_plays_no_demonstrations_again_and_continues_bit_for_bit(tmp_path: Path) -> None:
    straight = _trained(tmp_path, "a", 4)
    first = _trained(tmp_path, "b", 2)
    first.close()
    resumed = Trainer.from_checkpoint(RunDir(tmp_path / "b").checkpoint_file, CPU, algo="redcrl")
    try:
        before = len(resumed.replay)
        train(resumed, RunDir(tmp_path / "b"), episodes=4, progress=False)
        assert len(resumed.replay) - before == resumed.env_steps - first.env_steps
        rows_a, rows_b = ([{k: v for k, v in r.items() if k != "wall_s"} for r in RunDir(tmp_path / n).read_csv()]
                          for n in "ab")
        assert len(rows_a) == 4 and rows_a == rows_b
        a, b = straight.agent.learner.actor.state_dict(), resumed.agent.learner.actor.state_dict()
        assert all(torch.equal(a[k], b[k]) for k in a)
        sa, sb = straight.replay.state_dict(), resumed.replay.state_dict()
        assert all(np.array_equal(sa[k], sb[k]) for k in ("obs", "action", "reward"))
    finally:
        straight.close()
        resumed.close()


def test_a_plain_env_has_no_scripted_guidance_to_demonstrate(tmp_path: Path) -> None:
    one = np.ones(1, np.float32)
    env = gym.wrappers.RescaleAction(gym.make("Pendulum-v1"), -one, one)
    trainer = Trainer(make_config("td3", {**SMALL, "demo_episodes": 1}), "Pendulum-v1", seed=0, device=CPU, env=env)
    run = RunDir(tmp_path / "p")
    run.create({"algo": "td3"})
    try:
        with pytest.raises(ConfigError, match="LRGDE env"):
            train(trainer, run, episodes=1, progress=False)
        assert len(trainer.replay) == 0
    finally:
        trainer.close()
