"""The learner interface: what the agent, the trainer, checkpoints, warm starts and policy export use of an
update rule (TD3, SAC; :data:`~redcrl_jsbsim.agent.learners.LEARNERS` registers them by ``AgentConfig.learner``).

A learner owns its networks, their targets and optimisers and its random stream. ``actor`` is the acting
network: its ``state_dict`` is what a policy file and the rollout workers carry, and ``act`` turns its
output into actions. ``state_dict()`` holds tensors and plain containers only, with the acting network's
weights under ``"actor"`` and the update count under ``"updates"`` (policy export reads both from a
checkpoint).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, NamedTuple

import numpy as np
import torch
from torch import nn

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.noise import ExplorationNoise
from redcrl_jsbsim.agent.sequence import Window


class UpdateResult(NamedTuple):
    """What one update tells the buffer and the logs."""

    td_abs: np.ndarray
    """|y - Q| per sampled transition (mean over the critics), for priority updates."""
    critic_loss: float
    actor_loss: float | None
    """None on the critic-only updates between delayed actor updates."""
    q_mean: float


class Learner(ABC):
    """An update rule over history windows, and the actions of its actor."""

    actor: nn.Module
    """The acting network (exported in policy files, sent to rollout workers)."""
    updates: int
    """Updates made so far (restored with the state)."""
    device: torch.device
    config: AgentConfig
    actor_optimizer: torch.optim.Optimizer
    critic_optimizer: torch.optim.Optimizer

    @classmethod
    @abstractmethod
    def build(cls, config: AgentConfig, obs_dim: int, act_dim: int, device: torch.device, seed: int) -> Learner:
        """The learner and its networks for ``config``; network init draws from torch's global RNG (the agent
        seeds it), ``seed`` starts the learner's own stream."""

    samples_actions = False
    """True: the policy is stochastic and explores by sampling (the agent's noise process is not used)."""

    @abstractmethod
    def action(self, window: Window, rng: np.random.Generator | None = None) -> torch.Tensor:
        """Actions (B, act_dim) in [-1, 1] for a batch of windows: the deterministic policy, or with ``rng`` and
        :attr:`samples_actions` a sample of the stochastic one drawn from ``rng``."""

    def act(self, obs_hist: np.ndarray, act_hist: np.ndarray, mask: np.ndarray,
            noise: ExplorationNoise | None = None, rng: np.random.Generator | None = None) -> np.ndarray:
        """The action (act_dim,) for one window (L, .): deterministic, or exploring from ``rng`` (``noise``'s
        sample added and clipped to [-1, 1], or a sample of a stochastic policy)."""
        d = self.device
        window = Window(torch.as_tensor(obs_hist, device=d).unsqueeze(0),
                        torch.as_tensor(act_hist, device=d).unsqueeze(0), torch.as_tensor(mask, device=d).unsqueeze(0))
        with torch.inference_mode():
            action = self.action(window, rng if noise is not None else None)[0].cpu().numpy()
        if noise is None or self.samples_actions:
            return action
        return np.clip(action + noise.sample(rng), -1.0, 1.0).astype(np.float32)

    @abstractmethod
    def update(self, batch: Any) -> UpdateResult:
        """One learning step from a replay sample (a SequenceBatch)."""

    @abstractmethod
    def td_errors(self, batch: Any) -> np.ndarray:
        """|TD| of a batch under the current networks, with no side effects (MFTE's re-scoring)."""

    @abstractmethod
    def state_dict(self) -> dict[str, Any]:
        """Everything to continue learning exactly: networks, targets, optimisers, stream, ``updates``."""

    @abstractmethod
    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore :meth:`state_dict`."""

    @abstractmethod
    def load_networks(self, actor: dict[str, Any], learner_state: dict[str, Any] | None) -> None:
        """Warm start: the acting network's weights ``actor`` (its target too, where there is one) and, given a
        checkpoint's ``learner_state``, the other networks and targets; optimisers and counters stay fresh."""

    def scale_learning_rates(self, factor: float) -> None:
        """Let the actor and the critics learn at ``factor`` times ``lr_actor`` and ``lr_critic`` from now on (the
        rates live in the optimisers' state, so a resume keeps them)."""
        rates = ((self.actor_optimizer, self.config.lr_actor), (self.critic_optimizer, self.config.lr_critic))
        for optimizer, lr in rates:
            for group in optimizer.param_groups:
                group["lr"] = lr * factor

    def load_actor(self, weights: dict[str, Any]) -> None:
        """The acting network alone (a policy file): enough to act, not to go on learning."""
        self.actor.load_state_dict(weights)

    @property
    def eval_actor(self) -> nn.Module:
        """The network that acts without exploration (validation, evaluation, export): the acting network, or
        an average of it where the learner keeps one (TD3's ``actor_ema_tau``)."""
        return self.actor


def clip_gradients(params: list[nn.Parameter], config: AgentConfig) -> None:
    """``grad_clip_value`` per element, then ``max_grad_norm`` over ``params`` (0 disables either)."""
    if config.grad_clip_value > 0:
        nn.utils.clip_grad_value_(params, config.grad_clip_value, foreach=True)
    if config.max_grad_norm > 0:
        nn.utils.clip_grad_norm_(params, config.max_grad_norm, foreach=True)


def update_result(errors: list[torch.Tensor], scalars: list[torch.Tensor]) -> UpdateResult:
    """The update's one read-back to the host: mean |TD| over the critics' ``errors`` and ``scalars`` =
    (critic loss, mean Q[, actor loss])."""
    td_abs = torch.stack([e.detach().abs() for e in errors]).mean(0)
    host = torch.cat([td_abs, torch.stack(scalars)]).cpu().numpy()
    n = td_abs.shape[0]
    actor_loss = float(host[n + 2]) if len(scalars) == 3 else None
    return UpdateResult(host[:n], float(host[n]), actor_loss, float(host[n + 1]))


def restore_generator(learner: Learner, generator: torch.Generator, state: dict[str, Any]) -> None:
    """``generator`` from a state's ``generator`` (after ``updates`` is restored); CPU and CUDA generator states
    are different formats, so across devices it continues on a stream derived from the run."""
    if state["generator_device"] == learner.device.type:
        generator.set_state(state["generator"])
    else:
        generator.manual_seed(int(state["generator"][:8].sum()) + learner.updates)
