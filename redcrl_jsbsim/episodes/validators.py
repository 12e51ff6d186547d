"""Where a training run's validations are played: evaluation processes beside the learner (Ray actors with
:func:`~redcrl_jsbsim.episodes.ray_pool.ray_validator`), or the learner's own process when no core is spare.

A validator plays one :class:`ValidationJob` at a time: :meth:`start` hands it over and returns at once (the
in-process one plays it there and then), :meth:`result` waits for its episodes, in seed order. Each job is a
deterministic policy on fixed seeds, so every validator gives the same results for it
(:mod:`~redcrl_jsbsim.episodes.parallel_eval`): where it ran never changes a run.
"""

from __future__ import annotations

import functools
import os
import threading
from collections.abc import Callable
from typing import Any, NamedTuple, Protocol

import gymnasium as gym
import numpy as np
import torch

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides
from redcrl_jsbsim.episodes.evaluation import iter_episodes
from redcrl_jsbsim.episodes.parallel_eval import iter_parallel_episodes
from redcrl_jsbsim.episodes.pool import LocalPool
from redcrl_jsbsim.episodes.rollout import EpisodeResult, env_for


class ValidationJob(NamedTuple):
    """One validation: the actor's weights (CPU arrays) and the seeds (plain types: it crosses processes)."""

    config: dict[str, Any]
    scenario: str
    actor: dict[str, np.ndarray]
    seed: int
    """The first seed; episode ``i`` is reset with ``seed + i`` at the scenario's own R_det."""
    episodes: int


def validation_job(config: AgentConfig, scenario: str, agent_state: dict[str, Any], seed: int | None = None,
                   episodes: int | None = None) -> ValidationJob:
    """The validation of an agent snapshot (``Agent.state_dict()``): its acting actor (the EMA one when kept), on
    the config's validation seeds unless ``seed`` and ``episodes`` say otherwise (a re-validation)."""
    learner = agent_state["learner"]
    actor = learner.get("actor_ema", learner["actor"])
    return ValidationJob(config.to_dict(), scenario, {k: v.detach().cpu().numpy().copy() for k, v in actor.items()},
                         config.validation_seed if seed is None else seed,
                         config.validation_episodes if episodes is None else episodes)


def validation_policy(config: dict[str, Any], actor: dict[str, np.ndarray], env: gym.Env) -> Agent:
    """A CPU agent acting deterministically with ``actor`` (picklable through functools.partial)."""
    agent = Agent(apply_overrides(AgentConfig(), config, "validation config"), env.observation_space.shape[0],
                  env.action_space.shape[0], torch.device("cpu"), seed=0)
    agent.learner.load_actor({k: torch.from_numpy(v) for k, v in actor.items()})
    return agent


class Validator(Protocol):
    """Plays one validation at a time."""

    description: str
    """Where it plays them (printed when the run starts)."""

    def start(self, job: ValidationJob) -> None: ...

    def result(self) -> list[EpisodeResult]: ...

    def close(self) -> None: ...


class InProcessValidator:
    """Plays each validation in the learner's process when it starts (the learner waits for it)."""

    description = "in the learner's process (no spare core), which waits for each validation"

    def __init__(self) -> None:
        self._env: gym.Env | None = None
        self._scenario = ""
        self._results: list[EpisodeResult] = []

    def start(self, job: ValidationJob) -> None:
        if self._env is None or self._scenario != job.scenario:
            self.close()
            self._env, self._scenario = env_for(job.scenario), job.scenario
        policy = validation_policy(job.config, job.actor, self._env)
        self._results = list(iter_episodes(self._env, policy, job.episodes, job.seed, progress=False))

    def result(self) -> list[EpisodeResult]:
        return self._results

    def close(self) -> None:
        if self._env is not None:
            self._env.close()
            self._env = None


class PoolValidator:
    """Plays each validation on ``workers`` workers of a ``make_pool`` pool (:func:`iter_parallel_episodes`:
    local processes, or Ray actors), driven by a background thread that only waits on them, so the learner goes
    on learning meanwhile; ``units`` name one worker and several (the description)."""

    def __init__(self, workers: int, report: Callable[[str], None], make_pool: Callable[..., Any],
                 units: tuple[str, str], where: str = " beside the learner") -> None:
        self.workers, self._make_pool = workers, make_pool
        self.description = f"on {workers} {units[workers > 1]}{where}"
        self._report = report
        self._thread: threading.Thread | None = None
        self._cancel = threading.Event()
        self._results: list[EpisodeResult] = []
        self._error: BaseException | None = None

    def start(self, job: ValidationJob) -> None:
        self.close()
        self._cancel = threading.Event()
        self._results, self._error = [], None
        self._thread = threading.Thread(target=self._play, args=(job, self._cancel), name="validation", daemon=True)
        self._thread.start()

    def _play(self, job: ValidationJob, cancel: threading.Event) -> None:
        make = functools.partial(env_for, job.scenario), functools.partial(validation_policy, job.config, job.actor)
        episodes = iter_parallel_episodes(*make, job.episodes, job.seed, None, self.workers, self._report,
                                          make_pool=self._make_pool)
        try:
            for result in episodes:
                if cancel.is_set():
                    break
                self._results.append(result)
        except BaseException as exc:  # handed to the learner by result()
            self._error = exc
        finally:
            episodes.close()  # ends the evaluation processes

    def result(self) -> list[EpisodeResult]:
        thread = self._thread
        while thread is not None and thread.is_alive():
            thread.join(0.1)  # in steps: the learner's signal handlers (Ctrl-C) still run
        if self._error is not None:
            raise self._error
        return self._results

    def close(self) -> None:
        """Abandon the validation in flight (its processes end after their current episode)."""
        if self._thread is not None:
            self._cancel.set()
            self._thread.join()
            self._thread = None


def usable_cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def pool_validator(config: AgentConfig, workers: int, report: Callable[[str], None], cores: int,
                   make_pool: Callable[..., Any], units: tuple[str, str], learner_idle: bool = False) -> Validator:
    """A :class:`PoolValidator` on the ``cores`` left by the learner and its ``workers`` rollout workers (at most
    one per validation episode), or the learner's process when none is left. ``learner_idle``: the run's
    training is over (its re-validation), so the learner's core is free too (the rollout workers still hold
    theirs: Ray actors keep their CPUs until the run closes them)."""
    spare = cores - workers - (0 if learner_idle else 1)
    if spare < 1:
        return InProcessValidator()
    episodes = max(config.validation_episodes, config.reselect_episodes) if learner_idle else config.validation_episodes
    return PoolValidator(min(spare, episodes), report, make_pool, units, "" if learner_idle else " beside the learner")


def local_validator(config: AgentConfig, workers: int, report: Callable[[str], None],
                    learner_idle: bool = False) -> Validator:
    """Evaluation processes on this machine's cores left by the learner and its ``workers`` rollout workers."""
    return pool_validator(config, workers, report, usable_cores(), LocalPool,
                          ("evaluation process", "evaluation processes"), learner_idle)
