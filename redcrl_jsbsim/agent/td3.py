"""The TD3 update rule over history windows; DDPG/RDPG are its one-critic, undelayed, unsmoothed case.

One update: clipped double-Q target with target policy smoothing, y = r on
termination only (a time-limit truncation still bootstraps), bootstrapping with
gamma ** n_steps after the n-step reward the replay summed, importance-weighted
critic loss, actor updated by the deterministic policy gradient every
``policy_delay`` critic updates, then Polyak-averaged targets. The update
returns |TD| per sampled transition so a prioritized or MFTE buffer can re-score
them, and :meth:`TD3.td_errors` gives the same figure for any batch without
touching the networks (MFTE's periodic re-scoring of the whole buffer).
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from redcrl_jsbsim.agent.config import AgentConfig


class TensorBatch(NamedTuple):
    """A SequenceBatch moved to the learner's device (same field meanings)."""

    obs_hist: torch.Tensor
    act_hist: torch.Tensor
    mask: torch.Tensor
    action: torch.Tensor
    reward: torch.Tensor
    n_steps: torch.Tensor
    next_obs_hist: torch.Tensor
    next_act_hist: torch.Tensor
    next_mask: torch.Tensor
    terminated: torch.Tensor
    weights: torch.Tensor


class UpdateResult(NamedTuple):
    """What one update tells the buffer and the logs."""

    td_abs: np.ndarray
    """|y - Q| per sampled transition (mean over the critics), for priority updates."""
    critic_loss: float
    actor_loss: float | None
    """None on the critic-only updates between delayed actor updates."""
    q_mean: float


def to_tensors(batch: Any, device: torch.device) -> TensorBatch:
    """SequenceBatch of numpy arrays -> float32/bool tensors on ``device``."""

    def f(x: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(np.asarray(x, dtype=np.float32), device=device)

    def b(x: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(np.asarray(x, dtype=bool), device=device)

    return TensorBatch(
        obs_hist=f(batch.obs_hist), act_hist=f(batch.act_hist), mask=b(batch.mask), action=f(batch.action),
        reward=f(batch.reward), n_steps=f(batch.n_steps), next_obs_hist=f(batch.next_obs_hist),
        next_act_hist=f(batch.next_act_hist), next_mask=b(batch.next_mask), terminated=f(batch.terminated),
        weights=f(batch.weights),
    )


def td_target(reward: torch.Tensor, terminated: torch.Tensor, next_q: Sequence[torch.Tensor],
              discount: float | torch.Tensor) -> torch.Tensor:
    """y = r + discount * (1 - terminated) * min_i Q'_i; truncation is not termination and bootstraps.

    ``discount`` is gamma for one-step transitions, gamma ** n_steps per sample for n-step returns.
    """
    q = next_q[0]
    for other in next_q[1:]:
        q = torch.minimum(q, other)
    return reward + discount * (1.0 - terminated) * q


def smoothed_action(action: torch.Tensor, std: float, clip: float, generator: torch.Generator | None) -> torch.Tensor:
    """Target policy smoothing: a + clip(N(0, std), -clip, clip), kept inside the action box [-1, 1]."""
    if std <= 0.0:
        return action
    noise = torch.randn(action.shape, generator=generator, device=action.device, dtype=action.dtype) * std
    return (action + noise.clamp(-clip, clip)).clamp(-1.0, 1.0)


def soft_update(target: list[torch.Tensor], source: list[torch.Tensor], tau: float) -> None:
    """target <- (1 - tau) target + tau source, for matching parameter lists."""
    with torch.no_grad():
        torch._foreach_lerp_(target, source, tau)


def _optimizer(params: list[nn.Parameter], lr: float, config: AgentConfig) -> torch.optim.Optimizer:
    # foreach: one fused kernel per step instead of a Python loop per tensor (measured ~3x faster on CPU here)
    if config.optimizer == "adamw":
        return torch.optim.AdamW(params, lr=lr, weight_decay=config.weight_decay, amsgrad=config.amsgrad,
                                 foreach=True)
    return torch.optim.Adam(params, lr=lr, amsgrad=config.amsgrad, foreach=True)


class TD3:
    """Actor, ``n_critics`` critics, their targets and optimisers, and the update step."""

    def __init__(self, actor: nn.Module, critics: Sequence[nn.Module], config: AgentConfig,
                 device: torch.device, seed: int) -> None:
        if config.gamma is None:
            raise ValueError("config.gamma is None: resolve it (the scenario's reward.gamma) before building TD3")
        if len(critics) != config.n_critics:
            raise ValueError(f"config.n_critics={config.n_critics} but {len(critics)} critics were given")
        self.config = config
        self.device = device
        self.actor = actor.to(device)
        self.critics = nn.ModuleList(critics).to(device)
        self.actor_target = copy.deepcopy(self.actor).requires_grad_(False)
        self.critics_target = copy.deepcopy(self.critics).requires_grad_(False)
        # Parameter lists cached once: module.parameters() walks the module tree on every call.
        self._actor_params = list(self.actor.parameters())
        self._critic_params = list(self.critics.parameters())
        self._target_params = list(self.actor_target.parameters()) + list(self.critics_target.parameters())
        self._online_params = self._actor_params + self._critic_params
        self.actor_optimizer = _optimizer(self._actor_params, config.lr_actor, config)
        self.critic_optimizer = _optimizer(self._critic_params, config.lr_critic, config)
        self.generator = torch.Generator(device=device)
        self.generator.manual_seed(seed)
        self.updates = 0

    # -- targets and errors ---------------------------------------------------------
    @torch.no_grad()
    def target(self, b: TensorBatch) -> torch.Tensor:
        """TD target y for a batch (draws target smoothing noise from the learner's generator)."""
        next_action = smoothed_action(self.actor_target(b.next_obs_hist, b.next_act_hist, b.next_mask),
                                      self.config.target_noise, self.config.target_noise_clip, self.generator)
        next_q = [c(b.next_obs_hist, b.next_act_hist, b.next_mask, next_action) for c in self.critics_target]
        return td_target(b.reward, b.terminated, next_q, self._discount(b))

    def _discount(self, b: TensorBatch) -> torch.Tensor:
        return torch.pow(self.config.gamma, b.n_steps)  # type: ignore[arg-type]

    @torch.no_grad()
    def td_errors(self, batch: Any) -> np.ndarray:
        """|TD| under the current networks without smoothing noise: re-scores stored transitions, no side effects."""
        b = to_tensors(batch, self.device)
        next_action = self.actor_target(b.next_obs_hist, b.next_act_hist, b.next_mask)
        next_q = [c(b.next_obs_hist, b.next_act_hist, b.next_mask, next_action) for c in self.critics_target]
        y = td_target(b.reward, b.terminated, next_q, self._discount(b))
        q = [c(b.obs_hist, b.act_hist, b.mask, b.action) for c in self.critics]
        return torch.stack([(qi - y).abs() for qi in q]).mean(0).cpu().numpy()

    # -- the update ---------------------------------------------------------------
    def update(self, batch: Any) -> UpdateResult:
        """One critic step, and every ``policy_delay``-th call an actor step and soft target update."""
        b = to_tensors(batch, self.device)
        y = self.target(b)
        q = [c(b.obs_hist, b.act_hist, b.mask, b.action) for c in self.critics]
        errors = [qi - y for qi in q]
        if self.config.loss == "huber":
            per_sample = sum(F.huber_loss(qi, y, reduction="none") for qi in q)
        else:
            per_sample = sum(e.pow(2) for e in errors)
        critic_loss = (b.weights * per_sample).mean()
        self.critic_optimizer.zero_grad(set_to_none=True)
        critic_loss.backward()
        self._clip(self._critic_params)
        self.critic_optimizer.step()
        self.updates += 1

        actor_loss = None
        if self.updates % self.config.policy_delay == 0:
            actor_loss = self._actor_step(b)
            soft_update(self._target_params, self._online_params, self.config.tau)
        td_abs = torch.stack([e.detach().abs() for e in errors]).mean(0)
        return UpdateResult(td_abs.cpu().numpy(), float(critic_loss.detach()), actor_loss,
                            float(q[0].detach().mean()))

    def _actor_step(self, b: TensorBatch) -> float:
        """Deterministic policy gradient through the history (RDPG form): maximise Q_1(h, pi(h)).

        ``preact_penalty`` * mean(z^2) on the pre-tanh output z: once tanh saturates its gradient vanishes and
        the actor can stick at a bound for good (seen here: a BLPN actor pinned at n_z = +1, circling until
        the time limit); the penalty's gradient does not vanish and pulls z back.
        """
        if hasattr(self.actor, "preactivation"):
            z = self.actor.preactivation(b.obs_hist, b.act_hist, b.mask)
            action = torch.tanh(z)
            penalty = self.config.preact_penalty * z.pow(2).mean()
        else:  # any module with the actor signature (tests use hand-set ones)
            action = self.actor(b.obs_hist, b.act_hist, b.mask)
            penalty = 0.0
        loss = -self.critics[0](b.obs_hist, b.act_hist, b.mask, action).mean() + penalty
        self.actor_optimizer.zero_grad(set_to_none=True)
        loss.backward(inputs=self._actor_params)
        self._clip(self._actor_params)
        self.actor_optimizer.step()
        return float(loss.detach())

    def _clip(self, params: list[nn.Parameter]) -> None:
        if self.config.grad_clip_value > 0:
            nn.utils.clip_grad_value_(params, self.config.grad_clip_value, foreach=True)
        if self.config.max_grad_norm > 0:
            nn.utils.clip_grad_norm_(params, self.config.max_grad_norm, foreach=True)

    # -- persistence --------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Tensors and plain containers only (loadable with torch.load(weights_only=True))."""
        return {
            "actor": self.actor.state_dict(), "critics": self.critics.state_dict(),
            "actor_target": self.actor_target.state_dict(), "critics_target": self.critics_target.state_dict(),
            "actor_optimizer": self.actor_optimizer.state_dict(), "critic_optimizer": self.critic_optimizer.state_dict(),
            "generator": self.generator.get_state(), "generator_device": self.device.type, "updates": self.updates,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.actor.load_state_dict(state["actor"])
        self.critics.load_state_dict(state["critics"])
        self.actor_target.load_state_dict(state["actor_target"])
        self.critics_target.load_state_dict(state["critics_target"])
        self.actor_optimizer.load_state_dict(state["actor_optimizer"])
        self.critic_optimizer.load_state_dict(state["critic_optimizer"])
        self.updates = int(state["updates"])
        if state["generator_device"] == self.device.type:
            self.generator.set_state(state["generator"])
        else:  # CPU and CUDA generator states are different formats: continue on a stream derived from the run
            self.generator.manual_seed(int(state["generator"][:8].sum()) + self.updates)
