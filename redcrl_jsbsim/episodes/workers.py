"""A rollout worker: its own env and a CPU copy of the acting policy, playing WHOLE training episodes.

Per-step messages between processes cost more than the physics (Gymnasium's AsyncVectorEnv with 2 workers ran
at 0.64 x one env), so a worker plays a whole episode with the last weights it was sent and hands over the
episode's arrays (:class:`EpisodeData`). The same :class:`RolloutWorker` runs in a local process
(:mod:`~redcrl_jsbsim.episodes.pool`) or as a Ray actor (:mod:`~redcrl_jsbsim.episodes.ray_pool`).

Seeds: worker start ``n`` of a run with seed ``s`` (every start, replacements included, gets the next ``n``)
draws its noise stream and the env seed of its ``k``-th episode from ``SeedSequence(s, spawn_key=(2, n[, k]))``,
children of the run's one seed that never meet the in-process streams (:mod:`~redcrl_jsbsim.episodes.seeding`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
import torch

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides
from redcrl_jsbsim.episodes.rollout import EpisodeObserver, EpisodeResult, EpisodeStart, env_for, run_episode
from redcrl_jsbsim.env.contract import adapter_for
from redcrl_jsbsim.episodes.seeding import mix_draw, worker_episode_seed, worker_seeds

class WorkerSpec(NamedTuple):
    """Everything a worker is built from (plain types: it crosses process and machine boundaries)."""

    config: dict[str, Any]
    scenario: str
    run_seed: int
    slot: int
    """Which of the N workers (a replacement takes its slot)."""
    start: int
    """Worker starts before this one in the run: picks the seeds."""
    observers: Callable[[int], Sequence[EpisodeObserver]] | None = None
    """Picklable ``start -> observers`` of the worker's own episodes (``train.py --record-every``)."""


class WorkerState(NamedTuple):
    """What the learner sends: acting weights, the noise schedule and the curriculum's R_det."""

    version: int
    """Learner updates behind ``actor``."""
    actor: dict[str, np.ndarray]
    noise: dict[str, Any]
    r_det: float
    stage: int


class EpisodeData(NamedTuple):
    """One whole episode: T steps, T + 1 observations (the last is the final next observation)."""

    slot: int
    obs: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    terminated: bool
    truncated: bool
    result: EpisodeResult
    r_det: float
    stage: int
    version: int


def actor_arrays(agent: Agent) -> dict[str, np.ndarray]:
    """The actor's weights as CPU numpy arrays (pickled plainly; no tensors shared between processes)."""
    return {k: v.detach().cpu().numpy().copy() for k, v in agent.learner.actor.state_dict().items()}


class _Collector:
    """Observer that keeps the episode's arrays."""

    def __init__(self) -> None:
        self.obs: list[np.ndarray] = []
        self.actions: list[np.ndarray] = []
        self.rewards: list[float] = []
        self.flags = (False, False)

    def on_reset(self, env: Any, obs: np.ndarray, info: dict[str, Any], start: EpisodeStart) -> None:
        self.obs, self.actions, self.rewards = [obs], [], []

    def on_step(self, env: Any, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None:
        self.obs.append(obs)
        self.actions.append(action)
        self.rewards.append(float(reward))
        self.flags = (bool(terminated), bool(truncated))

    def on_episode_end(self, env: Any, info: dict[str, Any]) -> None:
        """Everything was kept per step."""

    def close(self) -> None:
        """Holds nothing open."""


class RolloutWorker:
    """Plays training episodes with exploration noise on its own env; one torch thread."""

    def __init__(self, spec: WorkerSpec) -> None:
        torch.set_num_threads(1)
        self.spec = spec
        config = apply_overrides(AgentConfig(), spec.config, "worker config")
        self.env = env_for(spec.scenario)
        self.adapter = adapter_for(self.env, (config.mix_scenarios, config.mix_share))
        self.agent = Agent(config, self.env.observation_space.shape[0], self.env.action_space.shape[0],
                           torch.device("cpu"), int(worker_seeds(spec.run_seed, spec.start).generate_state(1)[0]))
        self.agent.explore = True
        self.state: WorkerState | None = None
        self.episodes = 0
        self._collector = _Collector()
        self._observers = [self._collector, *(spec.observers(spec.start) if spec.observers else ())]

    def set_state(self, state: WorkerState) -> None:
        self.agent.learner.actor.load_state_dict({k: torch.from_numpy(v) for k, v in state.actor.items()})
        self.agent.noise.load_state_dict(state.noise)
        self.state = state

    def episode_seed(self, k: int) -> int:
        """Env seed of this worker's ``k``-th episode."""
        return worker_episode_seed(self.spec.run_seed, self.spec.start, k)

    def play(self, state: WorkerState | None = None) -> EpisodeData:
        """Take ``state`` when given (newer weights), then play one episode: the call both pools make."""
        if state is not None:
            self.set_state(state)
        return self.collect()

    def collect(self) -> EpisodeData:
        """One whole episode with the weights of the last :meth:`set_state`."""
        state = self.state
        if state is None:
            raise RuntimeError("collect() before the learner sent any weights")
        seed = self.episode_seed(self.episodes)
        start = EpisodeStart(self.episodes, seed, self.adapter.reset_options(state.r_det, mix_draw(seed)), state.stage)
        result = run_episode(self.env, self.agent, start, self._observers)
        self.episodes += 1
        c = self._collector
        return EpisodeData(self.spec.slot, np.asarray(c.obs, dtype=np.float32), np.asarray(c.actions, np.float32),
                           np.asarray(c.rewards), *c.flags, result, state.r_det, state.stage, state.version)

    def close(self) -> None:
        self.env.close()
        for observer in self._observers:
            observer.close()
