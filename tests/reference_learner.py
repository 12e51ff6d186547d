"""The learner as it was before issue 9 (main at commit a85c9c6), kept as the reference the faster update is tested
against (tests/test_learner_equivalence.py). Not part of the package.

Copied as it was: MaskedLSTM's formulation (each row gathered so its real steps come first, one ``nn.LSTM``
call per direction, the backward direction flipped, outputs gathered back), the networks' forward passes
over it, and TD3's update with foreach Adam. It runs on the package's network modules, whose parameter
layout did not change, so a reference and a new learner built from one agent start from equal weights.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.networks import BLPNActor, BLPNCritic, BLPNInput, MLPActor, MLPCritic
from redcrl_jsbsim.agent.sequence import MaskedLSTM
from redcrl_jsbsim.agent.td3 import TensorBatch, UpdateResult, smoothed_action, soft_update, td_target, to_tensors


def _gather_time(x: torch.Tensor, index: torch.Tensor) -> torch.Tensor:
    return torch.gather(x, 1, index.unsqueeze(-1).expand(-1, -1, x.shape[-1]))


def masked_lstm(lstm: MaskedLSTM, x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    length = x.shape[1]
    real = mask.sum(dim=1).long()
    pad = length - real
    steps = torch.arange(length, device=x.device)
    to_front = (steps.unsqueeze(0) + pad.unsqueeze(1)) % length
    to_back = (steps.unsqueeze(0) - pad.unsqueeze(1)) % length
    last = (real - 1).view(-1, 1, 1).expand(-1, 1, lstm.hidden)
    summary: list[torch.Tensor] = []
    for depth, fwd in enumerate(lstm.forward_layers):
        fwd_out, _ = fwd(_gather_time(x, to_front))
        summary = [fwd_out.gather(1, last).squeeze(1)]
        outputs = [_gather_time(fwd_out, to_back)]
        if lstm.backward_layers is not None:
            bwd_out, _ = lstm.backward_layers[depth](torch.flip(x, dims=[1]))
            summary.append(bwd_out.gather(1, last).squeeze(1))
            outputs.append(torch.flip(bwd_out, dims=[1]))
        x = torch.cat(outputs, dim=-1)
    return torch.cat(summary, dim=-1)


def _blpn_inputs(inputs: BLPNInput, obs_hist, act_hist, mask) -> torch.Tensor:
    seq = masked_lstm(inputs.sequence, torch.cat([obs_hist[..., inputs.o1_dim:], act_hist], dim=-1), mask)
    return torch.cat([seq, inputs.own_state(obs_hist[:, -1, : inputs.o1_dim])], dim=-1)


def preactivation(actor: nn.Module, obs_hist, act_hist, mask) -> torch.Tensor:
    if isinstance(actor, MLPActor):
        return actor.body(obs_hist[:, -1])
    if isinstance(actor, BLPNActor):
        return actor.head(_blpn_inputs(actor.inputs, obs_hist, act_hist, mask))
    return actor.head(masked_lstm(actor.encoder, torch.cat([obs_hist, act_hist], dim=-1), mask))


def critic_q(critic: nn.Module, obs_hist, act_hist, mask, action) -> torch.Tensor:
    if isinstance(critic, MLPCritic):
        return critic.body(torch.cat([obs_hist[:, -1], action], dim=-1)).squeeze(-1)
    if isinstance(critic, BLPNCritic):
        features = _blpn_inputs(critic.inputs, obs_hist, act_hist, mask)
    else:
        features = masked_lstm(critic.encoder, torch.cat([obs_hist, act_hist], dim=-1), mask)
    return critic.head(torch.cat([features, action], dim=-1)).squeeze(-1)


def _optimizer(params, lr: float, config: AgentConfig) -> torch.optim.Optimizer:
    if config.optimizer == "adamw":
        return torch.optim.AdamW(params, lr=lr, weight_decay=config.weight_decay, amsgrad=config.amsgrad,
                                 foreach=True)
    return torch.optim.Adam(params, lr=lr, amsgrad=config.amsgrad, foreach=True)


class ReferenceTD3:
    """TD3's update as it was (the copied formulation above)."""

    def __init__(self, actor: nn.Module, critics: Sequence[nn.Module], config: AgentConfig, seed: int) -> None:
        self.config = config
        self.device = torch.device("cpu")
        self.actor = copy.deepcopy(actor)
        self.critics = copy.deepcopy(nn.ModuleList(critics))
        self.actor_target = copy.deepcopy(self.actor).requires_grad_(False)
        self.critics_target = copy.deepcopy(self.critics).requires_grad_(False)
        self._actor_params = list(self.actor.parameters())
        self._critic_params = list(self.critics.parameters())
        self._target_params = list(self.actor_target.parameters()) + list(self.critics_target.parameters())
        self._online_params = self._actor_params + self._critic_params
        self.actor_optimizer = _optimizer(self._actor_params, config.lr_actor, config)
        self.critic_optimizer = _optimizer(self._critic_params, config.lr_critic, config)
        self.generator = torch.Generator()
        self.generator.manual_seed(seed)
        self.updates = 0

    @torch.no_grad()
    def target(self, b: TensorBatch) -> torch.Tensor:
        next_action = smoothed_action(torch.tanh(preactivation(self.actor_target, b.next_obs_hist, b.next_act_hist,
                                                               b.next_mask)),
                                      self.config.target_noise, self.config.target_noise_clip, self.generator)
        next_q = [critic_q(c, b.next_obs_hist, b.next_act_hist, b.next_mask, next_action) for c in self.critics_target]
        return td_target(b.reward, b.terminated, next_q, torch.pow(self.config.gamma, b.n_steps))

    @torch.no_grad()
    def td_errors(self, batch: Any) -> np.ndarray:
        b = to_tensors(batch, self.device)
        next_action = torch.tanh(preactivation(self.actor_target, b.next_obs_hist, b.next_act_hist, b.next_mask))
        next_q = [critic_q(c, b.next_obs_hist, b.next_act_hist, b.next_mask, next_action) for c in self.critics_target]
        y = td_target(b.reward, b.terminated, next_q, torch.pow(self.config.gamma, b.n_steps))
        q = [critic_q(c, b.obs_hist, b.act_hist, b.mask, b.action) for c in self.critics]
        return torch.stack([(qi - y).abs() for qi in q]).mean(0).cpu().numpy()

    def update(self, batch: Any) -> UpdateResult:
        b = to_tensors(batch, self.device)
        y = self.target(b)
        q = [critic_q(c, b.obs_hist, b.act_hist, b.mask, b.action) for c in self.critics]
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
            z = preactivation(self.actor, b.obs_hist, b.act_hist, b.mask)
            penalty = self.config.preact_penalty * z.pow(2).mean()
            loss = -critic_q(self.critics[0], b.obs_hist, b.act_hist, b.mask, torch.tanh(z)).mean() + penalty
            self.actor_optimizer.zero_grad(set_to_none=True)
            loss.backward(inputs=self._actor_params)
            self._clip(self._actor_params)
            self.actor_optimizer.step()
            actor_loss = float(loss.detach())
            soft_update(self._target_params, self._online_params, self.config.tau)
        td_abs = torch.stack([e.detach().abs() for e in errors]).mean(0)
        return UpdateResult(td_abs.cpu().numpy(), float(critic_loss.detach()), actor_loss,
                            float(q[0].detach().mean()))

    def _clip(self, params: list[nn.Parameter]) -> None:
        if self.config.grad_clip_value > 0:
            nn.utils.clip_grad_value_(params, self.config.grad_clip_value, foreach=True)
        if self.config.max_grad_norm > 0:
            nn.utils.clip_grad_norm_(params, self.config.max_grad_norm, foreach=True)
