"""Soft actor-critic over history windows: squashed Gaussian actor, twin critics, learned temperature.

The actor is any registered network (``AgentConfig.network``: MLP, LSTM, BLPN) with 2 act_dim outputs, the
mean and the log-std of a Gaussian over the pre-tanh action u; a = tanh(u), and log pi(a|h) carries tanh's
change of variables. One update: y = r + gamma ** n_steps (1 - terminated) (min_i Q'_i(h', a') -
temperature log pi(a'|h')) with a' sampled, the importance-weighted critic loss (``AgentConfig.loss``), then
every ``policy_delay``-th update an actor step minimising temperature log pi(a|h) - min_i Q_i(h, a)
(reparameterised sample), a temperature step driving the policy's entropy to -act_dim, and Polyak-averaged
target critics. The temperature (Haarnoja et al. 2018's alpha; that name is prioritized replay's exponent
here) is learned as its log, from ``init_temperature`` at ``lr_temperature``. Acting explores by sampling
(the agent's noise process is not used); evaluation and policy files act with tanh(mean).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.learner import Learner, UpdateResult, clip_gradients, restore_generator, update_result
from redcrl_jsbsim.agent.networks import Actor, Critic, build_actor, build_critic
from redcrl_jsbsim.agent.sequence import Window
from redcrl_jsbsim.agent.td3 import LOSSES, OPTIMIZERS, TensorBatch, _load_optimizer, soft_update, td_target, to_tensors

LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0
"""The actor's log-std is squashed into this range (tanh), so the policy neither collapses nor explodes."""


def gaussian(actor: Actor, window: Window) -> tuple[torch.Tensor, torch.Tensor]:
    """Mean and std of the pre-tanh action u, (B, act_dim) each."""
    mean, raw = actor.preactivation_on(window).chunk(2, dim=-1)
    log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (torch.tanh(raw) + 1.0)
    return mean, log_std.exp()


def squashed(mean: torch.Tensor, std: torch.Tensor, eps: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """a = tanh(mean + std eps) and log pi(a) summed over the action, tanh's Jacobian included (the stable form
    log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)))."""
    u = mean + std * eps
    log_prob = (-0.5 * eps.pow(2) - std.log() - 0.5 * math.log(2 * math.pi)).sum(-1)
    log_prob = log_prob - (2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))).sum(-1)
    return torch.tanh(u), log_prob


class SAC(Learner):
    """Squashed Gaussian actor, ``n_critics`` critics with targets, log-temperature, their optimisers."""

    samples_actions = True

    def __init__(self, actor: Actor, critics: Sequence[Critic], config: AgentConfig, device: torch.device,
                 seed: int, act_dim: int) -> None:
        if config.gamma is None:
            raise ValueError("config.gamma is None: resolve it (the scenario's reward.gamma) before building SAC")
        self.config, self.device, self.act_dim = config, device, int(act_dim)
        self.actor = actor.to(device)
        self.critics = nn.ModuleList(critics).to(device)
        self.critics_target = copy.deepcopy(self.critics).requires_grad_(False)
        self._actor_params = list(self.actor.parameters())
        self._critic_params = list(self.critics.parameters())
        self._target_params = list(self.critics_target.parameters())
        self.log_temperature = torch.tensor([math.log(config.init_temperature)], device=device, requires_grad=True)
        self.target_entropy = -float(act_dim)
        optimizer = OPTIMIZERS.get(config.optimizer)
        self.actor_optimizer = optimizer(self._actor_params, config.lr_actor, config)
        self.critic_optimizer = optimizer(self._critic_params, config.lr_critic, config)
        # Adam whatever ``optimizer`` says: AdamW's weight decay would pull the log-temperature to 0.
        self.temperature_optimizer = OPTIMIZERS.get("adam")([self.log_temperature], config.lr_temperature, config)
        self.generator = torch.Generator(device=device)
        self.generator.manual_seed(seed)
        self.updates = 0

    @classmethod
    def build(cls, config: AgentConfig, obs_dim: int, act_dim: int, device: torch.device, seed: int) -> SAC:
        """The Gaussian actor (2 act_dim outputs) and ``n_critics`` critics ``config.network`` names."""
        actor = build_actor(config, obs_dim, act_dim, 2 * act_dim)
        return cls(actor, [build_critic(config, obs_dim, act_dim) for _ in range(config.n_critics)], config, device,
                   seed, act_dim)

    @property
    def temperature(self) -> float:
        """The entropy weight now."""
        return float(self.log_temperature.detach().exp())

    def action(self, window: Window, rng: np.random.Generator | None = None) -> torch.Tensor:
        """tanh(mean), or with ``rng`` a sample of the squashed Gaussian (its noise drawn from ``rng``)."""
        mean, std = gaussian(self.actor, window)
        if rng is None:
            return torch.tanh(mean)
        eps = torch.as_tensor(rng.standard_normal(mean.shape, dtype=np.float32), device=mean.device)
        return torch.tanh(mean + std * eps)

    def _sample(self, window: Window) -> tuple[torch.Tensor, torch.Tensor]:
        mean, std = gaussian(self.actor, window)
        eps = torch.randn(mean.shape, generator=self.generator, device=mean.device, dtype=mean.dtype)
        return squashed(mean, std, eps)

    @staticmethod
    def _min_q(critics: nn.ModuleList, window: Window, action: torch.Tensor) -> torch.Tensor:
        return torch.stack([c.q_from(c.features_on(window), action) for c in critics]).amin(0)

    def _discount(self, b: TensorBatch) -> torch.Tensor:
        return torch.pow(self.config.gamma, b.n_steps)  # type: ignore[arg-type]

    @torch.no_grad()
    def target(self, b: TensorBatch) -> torch.Tensor:
        """Soft TD target y (samples a' from the learner's generator)."""
        window = Window(b.next_obs_hist, b.next_act_hist, b.next_mask)
        next_action, log_prob = self._sample(window)
        soft_q = self._min_q(self.critics_target, window, next_action) - self.log_temperature.exp() * log_prob
        return td_target(b.reward, b.terminated, [soft_q], self._discount(b))

    @torch.no_grad()
    def td_errors(self, batch: Any) -> np.ndarray:
        """|TD| with the mean next action and no entropy term: re-scores stored transitions, no side effects."""
        b = to_tensors(batch, self.device)
        next_window = Window(b.next_obs_hist, b.next_act_hist, b.next_mask)
        next_q = self._min_q(self.critics_target, next_window, self.action(next_window))
        y = td_target(b.reward, b.terminated, [next_q], self._discount(b))
        window = Window(b.obs_hist, b.act_hist, b.mask)
        q = [c.q_from(c.features_on(window), b.action) for c in self.critics]
        return torch.stack([(qi - y).abs() for qi in q]).mean(0).cpu().numpy()

    def update(self, batch: Any) -> UpdateResult:
        """One critic step, and every ``policy_delay``-th call an actor, temperature and soft target step."""
        b = to_tensors(batch, self.device)
        y = self.target(b)
        window = Window(b.obs_hist, b.act_hist, b.mask)
        q = [c.q_from(c.features_on(window), b.action) for c in self.critics]
        errors = [qi - y for qi in q]
        critic_loss = (b.weights * LOSSES.get(self.config.loss)(q, y, errors)).mean()
        self._step(self.critic_optimizer, critic_loss, self._critic_params)
        self.updates += 1
        scalars = [critic_loss.detach(), q[0].detach().mean()]
        if self.updates % self.config.policy_delay == 0:
            scalars.append(self._actor_step(window))
            soft_update(self._target_params, self._critic_params, self.config.tau)
        return update_result(errors, scalars)

    def _actor_step(self, window: Window) -> torch.Tensor:
        """Reparameterised actor step through min_i Q_i (history features without autograd: they do not depend
        on the action), then the temperature step on the same sample's log pi."""
        action, log_prob = self._sample(window)
        with torch.no_grad():
            features = [c.features_on(window) for c in self.critics]
        q = torch.stack([c.q_from(f, action) for c, f in zip(self.critics, features)]).amin(0)
        loss = (self.log_temperature.detach().exp() * log_prob - q).mean()
        self._step(self.actor_optimizer, loss, self._actor_params)
        temperature_loss = -(self.log_temperature * (log_prob.detach() + self.target_entropy)).mean()
        self._step(self.temperature_optimizer, temperature_loss, [self.log_temperature])
        return loss.detach()

    def _step(self, optimizer: torch.optim.Optimizer, loss: torch.Tensor, params: list[torch.Tensor]) -> None:
        optimizer.zero_grad(set_to_none=True)
        loss.backward(inputs=params)
        clip_gradients(params, self.config)
        optimizer.step()

    # -- persistence --------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Tensors and plain containers only (loadable with torch.load(weights_only=True))."""
        return {
            "actor": self.actor.state_dict(), "critics": self.critics.state_dict(),
            "critics_target": self.critics_target.state_dict(), "log_temperature": self.log_temperature.detach().cpu(),
            "actor_optimizer": self.actor_optimizer.state_dict(), "critic_optimizer": self.critic_optimizer.state_dict(),
            "temperature_optimizer": self.temperature_optimizer.state_dict(),
            "generator": self.generator.get_state(), "generator_device": self.device.type, "updates": self.updates,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.load_networks(state["actor"], state)
        with torch.no_grad():
            self.log_temperature.copy_(state["log_temperature"])
        _load_optimizer(self.actor_optimizer, state["actor_optimizer"])
        _load_optimizer(self.critic_optimizer, state["critic_optimizer"])
        _load_optimizer(self.temperature_optimizer, state["temperature_optimizer"])
        self.updates = int(state["updates"])
        restore_generator(self, self.generator, state)

    def load_networks(self, actor: dict[str, Any], learner_state: dict[str, Any] | None) -> None:
        self.actor.load_state_dict(actor)
        if learner_state is not None:
            self.critics.load_state_dict(learner_state["critics"])
            self.critics_target.load_state_dict(learner_state["critics_target"])
