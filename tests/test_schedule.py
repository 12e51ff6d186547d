"""The update schedule (training.schedule): in-process and worker-fed learning make the same updates for the
same steps, also when learning_starts is not a multiple of update_every."""

from __future__ import annotations

import torch

from agent_support import SMALL, TINY, one_torch_thread
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.episodes.workers import RolloutWorker, WorkerState
from redcrl_jsbsim.training.schedule import updates_owed
from redcrl_jsbsim.training.training import Trainer
from redcrl_jsbsim.training.worker_feed import WorkerFeed

CONFIG = make_config("td3", {**SMALL, "learning_starts": 10, "update_every": 7, "updates_per_step": 2,
                             "batch_size": 4, "sync_every": 10})


def counted(steps: int) -> int:
    """The schedule written out step by step: 2 updates on steps 14, 21, 28, ... (multiples of 7 from step 10;
    the 60-step episodes end between them, where counting from learning_starts on would be one too many)."""
    return sum(2 for n in range(1, steps + 1) if n % 7 == 0 and n >= 10)


class InlinePool:
    """A worker pool of one RolloutWorker played in this process (no processes, same episodes)."""

    def __init__(self, n: int, make_spec, report) -> None:
        self.worker = RolloutWorker(make_spec(0))
        self.state: WorkerState | None = None

    def publish(self, state: WorkerState) -> None:
        self.state = state

    def poll(self, timeout: float) -> list:
        state, self.state = self.state, None
        return [self.worker.play(state)]

    def close(self) -> None:
        self.worker.close()


def test_the_formula_counts_like_the_step_by_step_rule() -> None:
    for config in (CONFIG, make_config("td3", {"learning_starts": 0, "update_every": 3})):
        for steps in range(0, 40):
            expected = sum(config.updates_per_step for n in range(1, steps + 1)
                           if n % config.update_every == 0 and n >= config.learning_starts)
            assert updates_owed(config, steps) == expected


def test_in_process_and_worker_fed_learning_follow_one_schedule() -> None:
    with one_torch_thread():
        trainer = Trainer(CONFIG, TINY, seed=0, device=torch.device("cpu"))
        try:
            booked = []
            for _ in range(3):
                trainer.run_episode()
                booked.append((trainer.env_steps, trainer.updates))
        finally:
            trainer.close()
        assert all(updates == counted(steps) for steps, updates in booked) and booked[-1][1] > 0

        fed = Trainer(CONFIG, TINY, seed=0, device=torch.device("cpu"))
        try:
            with WorkerFeed(fed, 1, InlinePool) as feed:
                steps_before = []
                for _ in range(3):
                    steps_before.append(fed.env_steps)
                    summary = feed.run_episode()
                    # the feed learns what the steps booked so far owe before it takes the next episode
                    assert summary is not None and summary.updates == counted(steps_before[-1])
        finally:
            fed.close()
        assert fed.updates == counted(steps_before[-1]) and fed.updates > 0
