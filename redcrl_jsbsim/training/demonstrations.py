"""Demonstrations in the replay (``demo_episodes``, an option beside the paper's method; issue 19).

Before a new run's first training episode the scripted guidance (:mod:`~redcrl_jsbsim.guidance.scripted`:
pursuit, proportional navigation and safety-cone threat avoidance) flies ``demo_episodes`` episodes on the
training env, and every step goes into the replay, stored as the in-process learner stores the agent's own
(:class:`~redcrl_jsbsim.training.in_process.InProcessLearning`). Demonstration ``k`` starts like a training
episode (its env seed :func:`~redcrl_jsbsim.episodes.seeding.demo_seed`, a stream of its own; the training
mix drawn from it) at the R_det of curriculum stage ``k mod n_stages``, so the final stage's threat
avoidance close to the target is in the replay from the start. They are not training episodes: no
curriculum outcome, no env steps counted (``learning_starts`` counts the agent's), no updates while they
play; their wall time counts as training time. A resumed run or a warm start with a replay plays none.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from types import SimpleNamespace
from typing import Any, Protocol

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.curriculum import DetectionCurriculum
from redcrl_jsbsim.env.contract import EnvAdapter
from redcrl_jsbsim.episodes.rollout import EpisodeStart, run_episode
from redcrl_jsbsim.episodes.seeding import demo_seed, mix_draw
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.training.in_process import InProcessLearning


class DemonstratedRun(Protocol):
    """What the demonstrations use of a :class:`~redcrl_jsbsim.training.training.Trainer`."""

    config: AgentConfig
    env: Any
    adapter: EnvAdapter
    curriculum: DetectionCurriculum
    seed: int
    episode: int
    replay: Any

    def store_demonstration_step(self, *step: Any) -> None:
        """Store one step in the replay only."""

    def add_wall_time(self, seconds: float) -> None:
        """Count ``seconds`` as training wall time."""


def demonstrations_due(trainer: DemonstratedRun) -> bool:
    """A new run (nothing played or stored yet) whose configuration asks for demonstrations."""
    return bool(trainer.config.demo_episodes) and trainer.episode == 0 and not len(trainer.replay)


def fill_with_demonstrations(trainer: DemonstratedRun, report: Callable[[str], None]) -> None:
    """Fly the trainer's ``demo_episodes`` scripted-guidance episodes into its replay (module doc)."""
    start = time.perf_counter()
    guidance = ScriptedGuidance.for_env(trainer.adapter.world())
    store = InProcessLearning(SimpleNamespace(store_step=trainer.store_demonstration_step))
    stages = trainer.curriculum.stages
    successes = steps = 0
    for k in range(trainer.config.demo_episodes):
        seed = demo_seed(trainer.seed, k)
        r_det = stages[k % len(stages)]
        begin = EpisodeStart(k, seed, trainer.adapter.reset_options(r_det, mix_draw(seed)))
        result = run_episode(trainer.env, guidance, begin, [store])
        successes += result.success
        steps += result.steps
    wall = time.perf_counter() - start
    trainer.add_wall_time(wall)
    report(f"demonstrations: {trainer.config.demo_episodes} scripted-guidance episodes ({successes} successes), "
           f"{steps} steps in the replay, {wall:.1f} s")
