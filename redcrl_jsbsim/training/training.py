"""The training loop (paper Algorithm 3), its logs and its checkpoints.

Per episode: the curriculum (ADT or fixed) sets R_det for the reset, the agent
acts with exploration noise, every step is stored once, every ``update_every``
steps (:mod:`~redcrl_jsbsim.training.schedule`) the learner makes ``updates_per_step`` TD3 updates from the replay
sampler and hands the |TD| back as new priorities (MFTE re-scores the whole
buffer every ``rescore_every`` updates), and at episode end the curriculum
records the outcome and may switch stage.

Seeding block: one ``seed`` makes everything, each stream its own child of it (:mod:`~redcrl_jsbsim.episodes.seeding`):
the agent's network init, noise and smoothing streams (:class:`~redcrl_jsbsim.agent.agent.Agent`), the replay
sampler's Generator, and the env seed of episode ``e``, a pure function of ``(seed, e)``, so no env RNG state
needs saving. Checkpoints hold every stream and the scheme (``run.seeding``; without it: the legacy one), so a
run resumed from a checkpoint written at an episode end continues bit for bit (on CPU).

Episodes are played by :func:`~redcrl_jsbsim.episodes.rollout.run_episode`, the loop every episode of the
project goes through: the in-process learner is one of its observers (the recorder and the MAVLink link of
``train.py --record-every / --mavlink`` are others, in :attr:`Trainer.observers`). Rollout workers
(:mod:`redcrl_jsbsim.training.worker_feed`) replace :meth:`Trainer.run_episode` with whole episodes played
elsewhere; :meth:`Trainer.finish_episode` books them the same way.

Ctrl-C or SIGTERM (:mod:`redcrl_jsbsim.stopping`): the first one lets the current episode finish as it would
have (at most the scenario's time limit; a few seconds of CPU), logs it and writes a
checkpoint, so ``--resume`` continues exactly where an uninterrupted run would
be. A second signal aborts at once; the last checkpoint (written after the first
episode and every ``checkpoint_every`` episodes) stays, and a resume re-runs the
episodes after it, bit for bit as after a SIGKILL.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
import torch
from tqdm import tqdm

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.checkpoint import load_checkpoint, write_checkpoint
from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides, fill_absent
from redcrl_jsbsim.agent.parts import build_curriculum, build_replay, curriculum_factor
from redcrl_jsbsim.agent.replay import MFTEReplay
from redcrl_jsbsim.agent.replay.stage_switch import settle_successes
from redcrl_jsbsim.agent.td3 import UpdateResult
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.stopping import Graceful
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.training.demonstrations import demonstrations_due, fill_with_demonstrations
from redcrl_jsbsim.training.in_process import InProcessLearning
from redcrl_jsbsim.env.contract import adapter_for
from redcrl_jsbsim.episodes.rollout import EpisodeObserver, EpisodeResult, EpisodeStart, env_for, run_episode
from redcrl_jsbsim.training.resume import Position, check_run_fields, progress_section
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.schedule import updates_due_on, updates_owed
from redcrl_jsbsim.episodes.seeding import SCHEME, agent_seeds, episode_seed, mix_draw, replay_seeds
from redcrl_jsbsim.training.tb_events import EventLog
from redcrl_jsbsim.training.train_log import EpisodeSummary, episode_scalars
from redcrl_jsbsim.training.validation import Validation, ValidationState
from redcrl_jsbsim.episodes.validators import Validator, local_validator


class Trainer:
    """Env, agent, replay and curriculum of one run, and the loop that drives them. Only its own methods change
    its state (observers, warm starts, the feeds' steps and wall time; tests/test_trainer_state.py checks)."""

    def __init__(self, config: AgentConfig, scenario: str | Path, seed: int, device: torch.device,
                 seeding: int = SCHEME, env: gym.Env | None = None) -> None:
        self.env = env_for(scenario) if env is None else env
        """The env trained on: LRGDE on ``scenario``, or any Gymnasium ``env`` handed in (``scenario`` names it)."""
        self.adapter = sc = adapter_for(self.env, (config.mix_scenarios, config.mix_share))
        """All the trainer reads of the env beyond Gymnasium's API (:mod:`~redcrl_jsbsim.env.contract`)."""
        if config.gamma is None:
            if sc.reward_gamma >= 1.0:
                self.env.close()
                raise ConfigError(sc.source, "reward.gamma", "below 1 for an agent without its own gamma: this "
                                  "scenario's shaping is undiscounted, so set the agent's (--set gamma=0.99)")
            config = dataclasses.replace(config, gamma=sc.reward_gamma)
        if config.stage_switch == "relabel" and sc.zero_terminal_potential:
            self.env.close()
            raise ConfigError(sc.source, "reward.zero_terminal_potential", "false with stage_switch: relabel (a "
                              "relabelled success would keep the zeroed potential of a terminal step)")
        self.config = config
        self.scenario = str(Path(sc.source).resolve()) if sc.source is not None else str(scenario)
        """Absolute path of the scenario file, so a resumed run finds it from any working directory."""
        self.scenario_sha256 = sc.content_sha256()
        """What the run trains on; a resume refuses a scenario file whose content changed."""
        self.seed = int(seed)
        self.seeding = seeding
        """The seeding scheme (:mod:`~redcrl_jsbsim.episodes.seeding`): the current one, or a resumed run's own."""
        self.init_from: str | None = None
        """The checkpoint or policy file the networks started from (:mod:`~redcrl_jsbsim.training.warm_start`)."""
        obs_dim = self.env.observation_space.shape[0]
        act_dim = self.env.action_space.shape[0]
        self.agent = Agent(config, obs_dim, act_dim, device, agent_seeds(self.seed, seeding))
        self.agent.explore = True
        self.replay = build_replay(config, obs_dim, act_dim)
        self.replay_rng = np.random.default_rng(replay_seeds(self.seed, seeding))
        self.curriculum = build_curriculum(config, sc.scenario)
        self.success_bonus = sc.success_bonus
        """R_b of a success: what ``stage_switch: relabel`` takes off a stale success."""
        self.reset_curriculum_factor()
        self.episode = 0
        """Episodes finished."""
        self.env_steps = 0
        self.wall_s = 0.0
        """Training wall time over all sessions of the run."""
        self.stop_requested = False
        self.update_hooks: list[Callable[[int, UpdateResult], None]] = []
        self.observers: list[EpisodeObserver] = []
        """Observers of the in-process episodes besides the learner (recorder, MAVLink link); closed with it."""
        self.worker_starts = 0
        """Rollout workers started over all sessions (each start gets its own seeds)."""
        self.validation = ValidationState()
        """The bookkeeping of the run's validations (:mod:`~redcrl_jsbsim.training.validation`)."""
        self._learning = InProcessLearning(self)
        self._loss_sums = np.zeros(3)
        self._loss_counts = np.zeros(3)

    @property
    def updates(self) -> int:
        return self.agent.learner.updates

    def position(self) -> Position:
        """Where the run stands (episode, env steps, updates, wall time, curriculum stage)."""
        return Position(self.episode, self.env_steps, self.updates, self.wall_s, self.curriculum.stage)

    # -- what others hand in ----------------------------------------------------------
    def add_observer(self, observer: EpisodeObserver) -> None:
        """Let ``observer`` see the in-process episodes (after the learner); closed with the trainer."""
        self.observers.append(observer)

    def warm_start_from(self, source: str | Path, with_replay: bool = False) -> None:
        """Start a new run from the networks (and with ``with_replay`` the replay buffer) of ``source``
        (:func:`~redcrl_jsbsim.training.warm_start.warm_start`); recorded as :attr:`init_from`."""
        from redcrl_jsbsim.training.warm_start import warm_start  # it imports Trainer (for types)

        self.init_from = warm_start(self, source, with_replay)

    def store_step(self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray, terminated: bool,
                   truncated: bool, success_distance_m: float | None) -> None:
        """Store one in-process step, count it and make the updates due on it."""
        reward -= self.step_cost(terminated, success_distance_m)
        self.replay.add(obs, action, reward, next_obs, terminated, truncated, success_distance_m=success_distance_m)
        self.env_steps += 1
        self.learn()

    def store_demonstration_step(self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray,
                                 terminated: bool, truncated: bool, success_distance_m: float | None) -> None:
        """Store one step of a demonstration (:mod:`~redcrl_jsbsim.training.demonstrations`): replay only."""
        reward -= self.step_cost(terminated, success_distance_m)
        self.replay.add(obs, action, reward, next_obs, terminated, truncated, success_distance_m=success_distance_m)

    def store_episode(self, obs: np.ndarray, actions: np.ndarray, rewards: np.ndarray, terminated: bool,
                      truncated: bool, success_distance_m: float | None) -> None:
        """Store a whole episode played elsewhere (a worker's) and count its steps; no updates."""
        costs = np.full(len(rewards), self.config.time_cost)
        costs[-1] = self.step_cost(terminated, success_distance_m)
        self.replay.add_episode(obs, actions, rewards - costs, terminated, truncated,
                                success_distance_m=success_distance_m)
        self.env_steps += len(actions)

    def step_cost(self, terminated: bool, success_distance_m: float | None) -> float:
        """What the learner takes off a step's reward (``time_cost``, 0 by default): the cost per decision, and on a
        terminated step that is not a success also the cost of all the time it leaves, c gamma / (1 - gamma), so
        that ending an episode early (leaving the zone, a threat) saves nothing of it."""
        c = self.config.time_cost
        if terminated and success_distance_m is None and c:
            return c + c * self.config.gamma / (1.0 - self.config.gamma)
        return c

    def add_wall_time(self, seconds: float) -> None:
        """Count ``seconds`` (a feed's or a validation's wait) as training wall time."""
        self.wall_s += seconds

    def next_worker_start(self) -> int:
        """The index of a rollout worker start (its seeds), counted over all sessions."""
        self.worker_starts += 1
        return self.worker_starts - 1

    def request_stop(self) -> None:
        """End :func:`train` after the episode in play (the first Ctrl-C or SIGTERM)."""
        self.stop_requested = True

    # -- one episode ------------------------------------------------------------------
    def run_episode(self) -> EpisodeSummary:
        """Play and learn one episode in this process, to its end even after a Ctrl-C (see the module doc)."""
        start = time.perf_counter()
        r_det, stage, version = self.curriculum.r_det, self.curriculum.stage, self.updates
        env_seed = episode_seed(self.seed, self.episode, self.seeding)
        begin = EpisodeStart(self.episode, env_seed, self.adapter.reset_options(r_det, mix_draw(env_seed)), stage)
        result = run_episode(self.env, self.agent, begin, [self._learning, *self.observers])
        self.add_wall_time(time.perf_counter() - start)
        return self.finish_episode(result, r_det, stage, version)

    def finish_episode(self, result: EpisodeResult, r_det: float, stage: int, version: int) -> EpisodeSummary:
        """Book a finished episode (from here or from a worker): curriculum outcome, learning rates from LT on,
        noise schedule, count."""
        record = self.curriculum.record(result.success)
        if record.switched:
            self.reset_curriculum_factor()
        if self.curriculum.task_learned and self.config.late_lr_factor != 1.0:
            self.agent.learner.scale_learning_rates(self.config.late_lr_factor)  # from LT on (setting, not scaling)
        settle_successes(self.replay, self.curriculum.r_det, self.config.stage_switch, self.success_bonus)
        self.agent.noise.end_episode()
        self.episode += 1
        return EpisodeSummary(self.episode, result.episode_return, result.success, record.reported_success,
                              result.reason, result.steps, r_det, stage, self.curriculum.stage_dsr,
                              self.curriculum.reported_dsr, self.updates, self.wall_s, version)

    def reset_curriculum_factor(self) -> None:
        """MFTE's lambda for the current stage (``mfte_lambda_mode``); priorities evaluated from now on use it."""
        if isinstance(self.replay, MFTEReplay):
            self.replay.curriculum_factor = curriculum_factor(self.config, self.curriculum)

    def learning_due(self) -> bool:
        """Enough steps collected for updates (``learning_starts`` and one batch)."""
        return self.env_steps >= self.config.learning_starts and len(self.replay) >= self.config.batch_size

    def learn(self) -> None:
        """The updates due on the env step just stored (:func:`~redcrl_jsbsim.training.schedule.updates_due_on`)."""
        due = updates_due_on(self.config, self.env_steps)
        if due and self.learning_due():
            for _ in range(due):
                self.update()

    def update_owed(self) -> bool:
        """Whether the learner is behind the schedule for the steps booked so far (the worker feed's budget)."""
        return self.learning_due() and self.updates < updates_owed(self.config, self.env_steps)

    def update(self) -> None:
        """One TD3 update from a replay sample, its |TD| back as priorities, MFTE re-scoring when due."""
        cfg = self.config
        learner = self.agent.learner
        batch = self.replay.sample(cfg.batch_size, self.replay_rng)
        result = learner.update(batch)
        self.replay.update_priorities(batch.indices, result.td_abs)
        self._loss_sums += (result.critic_loss, result.actor_loss or 0.0, result.q_mean)
        self._loss_counts += (1, result.actor_loss is not None, 1)
        for hook in self.update_hooks:
            hook(learner.updates, result)
        if cfg.rescore_every and learner.updates % cfg.rescore_every == 0:
            self.replay.rescore(learner.td_errors)

    def pop_losses(self) -> dict[str, float]:
        """Mean critic loss, actor loss and Q since the last call (for the logs)."""
        means = np.divide(self._loss_sums, self._loss_counts, out=np.full(3, math.nan), where=self._loss_counts > 0)
        self._loss_sums[:] = 0.0
        self._loss_counts[:] = 0.0
        return dict(zip(("critic", "actor", "q_mean"), means.tolist()))

    # -- checkpoints ------------------------------------------------------------------
    def run_section(self) -> dict[str, Any]:
        """The checkpoint's ``run``: what the run trains on, its seed and seeding scheme."""
        return {"scenario": self.scenario, "scenario_sha256": self.scenario_sha256, "seed": self.seed,
                "seeding": self.seeding, **({"init_from": self.init_from} if self.init_from else {})}

    def state_dict(self) -> dict[str, Any]:
        return {
            "algo": self.config.algo,
            "obs_dim": self.agent.obs_dim,
            "act_dim": self.agent.act_dim,
            "config": self.config.to_dict(),
            "agent": self.agent.state_dict(),
            "replay": self.replay.state_dict(),
            "replay_rng": self.replay_rng.bit_generator.state,
            "curriculum": self.curriculum.state_dict(),
            "run": self.run_section(),
            "progress": progress_section(self.position().counters(), self.worker_starts),
            "torch_rng": torch.get_rng_state(),
            "validation": self.validation.state_dict(),
        }

    def save(self, path: Path) -> None:
        state = self.state_dict()
        write_atomically(path, lambda f: write_checkpoint(f, state))

    def load_state_dict(self, state: dict[str, Any], source: Path) -> None:
        """Restore a checkpoint made by :meth:`state_dict` (ConfigError naming ``source`` if it does not fit)."""
        try:
            self.agent.load_state_dict(state["agent"])
            self.replay.load_state_dict(state["replay"])
            self.curriculum.load_state_dict(state["curriculum"])
            self.replay_rng.bit_generator.state = state["replay_rng"]
            torch.set_rng_state(state["torch_rng"])
            if "validation" in state:  # absent in checkpoints written before validation existed
                self.validation.load_state_dict(state["validation"])
            position = Position.of_checkpoint(state)
        except ConfigError as exc:
            raise ConfigError(source, exc.field, exc.expected) from None
        except (KeyError, RuntimeError, ValueError, TypeError) as exc:
            raise ConfigError(source, None, f"a checkpoint of this run's configuration ({exc})") from None
        self.episode, self.env_steps, self.wall_s = position.episode, position.env_steps, position.wall_s
        self.worker_starts = int(state["progress"].get("worker_starts", 0))

    @classmethod
    def from_checkpoint(cls, path: Path, device: torch.device, algo: str | None = None) -> Trainer:
        """Rebuild a run from its checkpoint: config, scenario and seed as they were."""
        return cls.from_state(load_checkpoint(path, algo=algo), path, device)

    @classmethod
    def from_state(cls, state: dict[str, Any], path: Path, device: torch.device) -> Trainer:
        """:meth:`from_checkpoint` of a checkpoint already read from ``path`` by :func:`load_checkpoint`."""
        if not isinstance(state["config"], dict):
            raise ConfigError(path, "config", "a mapping of hyper-parameters")
        config = apply_overrides(AgentConfig(), fill_absent(state["config"]), f"{path} (config)")
        run = check_run_fields(state, path)
        trainer = cls(config, run["scenario"], run["seed"], device, run["seeding"])
        if run.get("scenario_sha256") not in (None, trainer.scenario_sha256):
            trainer.close()
            raise ConfigError(run["scenario"], None, f"the scenario this run was trained on (content SHA-256 "
                              f"{run['scenario_sha256'][:12]}..., now {trainer.scenario_sha256[:12]}...): the file "
                              "changed since; restore it or start a new run")
        if state["obs_dim"] != trainer.agent.obs_dim:
            raise ConfigError(path, "obs_dim", f"{trainer.agent.obs_dim} (this environment's observation size), "
                                               f"but the checkpoint has {state['obs_dim']}")
        trainer.load_state_dict(state, path)
        trainer.init_from = run.get("init_from")
        return trainer

    def close(self) -> None:
        self.env.close()
        for observer in self.observers:
            observer.close()


class EpisodeFeed(Protocol):
    """Where :func:`train` gets its episodes: the trainer itself (in-process) or a worker feed."""

    def run_episode(self) -> EpisodeSummary | None: ...


def train(trainer: Trainer, run: RunDir, episodes: int, progress: bool = True, max_wall_s: float | None = None,
          feed: EpisodeFeed | None = None, validator: Validator | None = None,
          reselector: Validator | None = None) -> str:
    """Train until ``episodes`` episodes in total, or until the run's training wall time (summed over resumes)
    reaches ``max_wall_s``, or until validation stops it early; returns "done", "out of time", "early stop" or
    "interrupted" (a checkpoint is written in all four). Episodes come from ``feed`` (rollout workers) or, by
    default, from the trainer itself; validations (``validate_every`` > 0) are played by ``validator``, by default
    on this machine's spare cores (:func:`~redcrl_jsbsim.episodes.validators.local_validator`), and the
    re-validation at the end (``reselect_top`` > 0) by ``reselector``, by default on all of this machine's cores."""
    feed = feed or trainer
    cfg = trainer.config
    events = EventLog(run.tb_dir)
    bar = tqdm(total=episodes, initial=min(trainer.episode, episodes), desc=f"train {cfg.algo}", unit="ep",
               disable=not progress, dynamic_ncols=True)
    validation = None
    if cfg.validate_every:
        validation = Validation(trainer, run, validator or local_validator(cfg, 0, tqdm.write))
        tqdm.write(f"validation: {cfg.validation_episodes} episodes every {cfg.validate_every} episodes, "
                   f"{validation.validator.description}")
    status = "done"
    last_updates, last_wall = trainer.updates, trainer.wall_s
    try:
        with Graceful(trainer, tqdm.write, "finishing this episode, then writing a checkpoint"):
            if demonstrations_due(trainer):
                fill_with_demonstrations(trainer, tqdm.write)
            if validation is not None:
                validation.step(events)  # a resumed run plays the validation in flight at its checkpoint again
            while not trainer.validation.stopped:
                if (spent := trainer.position().spent(episodes, max_wall_s)) is not None:
                    status = spent
                    break
                summary = feed.run_episode()
                if summary is None:
                    status = "interrupted"
                    break
                run.append_csv(summary.row())
                ups = (summary.updates - last_updates) / max(summary.wall_s - last_wall, 1e-9)
                last_updates, last_wall = summary.updates, summary.wall_s
                events.write(episode_scalars(trainer, summary, ups), trainer.env_steps)
                bar.update(1)
                if trainer.stop_requested:
                    status = "interrupted"
                    break
                if validation is not None:
                    validation.step(events)
                bar.set_postfix(DSR=f"{summary.dsr_reported:.2f}", stage=f"{summary.stage + 1}/"
                                f"{trainer.curriculum.n_stages}", stage_DSR=f"{summary.dsr_stage:.2f}",
                                ret=f"{summary.ret:.1f}", upd_s=f"{ups:.0f}",
                                **(validation.postfix() if validation is not None else {}))
                if trainer.episode % cfg.checkpoint_every == 0 or trainer.episode == 1:
                    trainer.save(run.checkpoint_file)  # also after the first episode: every run can resume
            if trainer.validation.stopped:
                status = "early stop"
            elif validation is not None and status != "interrupted":
                validation.finish(events)
            if validation is not None and status != "interrupted":
                validation.reselect(reselector or local_validator(cfg, 0, tqdm.write, learner_idle=True))
                if trainer.stop_requested:
                    status = "interrupted"
        trainer.save(run.checkpoint_file)
    finally:
        if validation is not None:
            validation.close()
        bar.close()
    return status
