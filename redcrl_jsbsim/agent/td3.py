"""The TD3 update rule over history windows; DDPG/RDPG are its one-critic, undelayed, unsmoothed case.

One update: clipped double-Q target with target policy smoothing, y = r on
termination only (a time-limit truncation still bootstraps), bootstrapping with
gamma ** n_steps after the n-step reward the replay summed, importance-weighted
critic loss, actor updated by the deterministic policy gradient every
``policy_delay`` critic updates, then Polyak-averaged targets. The update
returns |TD| per sampled transition so a prioritized or MFTE buffer can re-score
them, and :meth:`TD3.td_errors` gives the same figure for any batch without
touching the networks (MFTE's periodic re-scoring of the whole buffer).

Work shared between networks is done once: the target actor and the target
critics read one :class:`~redcrl_jsbsim.agent.sequence.Window` of the next
histories, the critics one of the sampled histories (the LSTM input and its
padding channel are built once per window), and the actor step evaluates
critic 1's history features without autograd (they do not depend on the
action, so only its head carries the gradient to the actor). Adam runs fused
(one kernel over all parameters) and an update reads its results back to the
host once, at its end.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from redcrl_jsbsim.agent.config import AgentConfig, LossKind, OptimizerKind
from redcrl_jsbsim.agent.learner import Learner, UpdateResult, clip_gradients, restore_generator, update_result
from redcrl_jsbsim.agent.networks import Actor, Critic, build_actor, build_critic
from redcrl_jsbsim.agent.registry import Registry
from redcrl_jsbsim.agent.sequence import Window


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


#: fused: one kernel over every parameter (CPU and CUDA); measured 3.3x faster than foreach on the BLPN
#: critics' step here (0.19 against 0.64 ms), which itself was ~3x faster than a loop per tensor.
_IMPLEMENTATION = {"fused": True, "foreach": None}


#: ``(params, lr, config) -> optimizer`` by ``AgentConfig.optimizer``.
OPTIMIZERS: Registry[Callable[[list[nn.Parameter], float, AgentConfig], torch.optim.Optimizer]] = Registry(
    "optimizer", OptimizerKind)
OPTIMIZERS.add("adam", lambda params, lr, c: torch.optim.Adam(params, lr=lr, amsgrad=c.amsgrad, **_IMPLEMENTATION))
OPTIMIZERS.add("adamw", lambda params, lr, c: torch.optim.AdamW(params, lr=lr, weight_decay=c.weight_decay,
                                                                amsgrad=c.amsgrad, **_IMPLEMENTATION))
#: ``(q per critic, y, q - y per critic) -> per-sample critic loss`` by ``AgentConfig.loss``.
LOSSES: Registry[Callable[[list[torch.Tensor], torch.Tensor, list[torch.Tensor]], torch.Tensor]] = Registry(
    "loss", LossKind)
LOSSES.add("mse", lambda q, y, errors: sum(e.pow(2) for e in errors))
LOSSES.add("huber", lambda q, y, errors: sum(F.huber_loss(qi, y, reduction="none") for qi in q))


def _load_optimizer(optimizer: torch.optim.Optimizer, state: dict[str, Any]) -> None:
    """Load moments and steps; keep this code's kernel choice (checkpoints before issue 9 name foreach)."""
    optimizer.load_state_dict(state)
    for group in optimizer.param_groups:
        group.update(_IMPLEMENTATION)


class TD3(Learner):
    """Actor, ``n_critics`` critics, their targets and optimisers, and the update step."""

    def __init__(self, actor: Actor, critics: Sequence[Critic], config: AgentConfig,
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
        self.actor_ema: Actor | None = None
        """The Polyak-averaged actor (``actor_ema_tau`` > 0): what validation, export and evaluation act with."""
        if config.actor_ema_tau > 0:
            self.actor_ema = copy.deepcopy(self.actor).requires_grad_(False)
            self._ema_params = list(self.actor_ema.parameters())
        optimizer = OPTIMIZERS.get(config.optimizer)
        self.actor_optimizer = optimizer(self._actor_params, config.lr_actor, config)
        self.critic_optimizer = optimizer(self._critic_params, config.lr_critic, config)
        self.generator = torch.Generator(device=device)
        self.generator.manual_seed(seed)
        self.updates = 0

    @classmethod
    def build(cls, config: AgentConfig, obs_dim: int, act_dim: int, device: torch.device, seed: int) -> TD3:
        """The actor and ``n_critics`` critics ``config.network`` names (drawing their init from torch's global
        RNG, in that order), and the learner over them."""
        actor = build_actor(config, obs_dim, act_dim)
        return cls(actor, [build_critic(config, obs_dim, act_dim) for _ in range(config.n_critics)], config, device,
                   seed)

    def action(self, window: Window, rng: np.random.Generator | None = None) -> torch.Tensor:
        """pi(h) = tanh(z(h)), deterministic (exploration noise is the agent's); exploring (``rng`` given) with the
        online actor, else with :attr:`eval_actor` (the EMA actor when ``actor_ema_tau`` > 0)."""
        actor = self.actor if rng is not None else self.eval_actor
        return torch.tanh(actor.preactivation_on(window))

    # -- targets and errors ---------------------------------------------------------
    @torch.no_grad()
    def target(self, b: TensorBatch) -> torch.Tensor:
        """TD target y for a batch (draws target smoothing noise from the learner's generator)."""
        window = Window(b.next_obs_hist, b.next_act_hist, b.next_mask)
        next_action = smoothed_action(torch.tanh(self.actor_target.preactivation_on(window)),
                                      self.config.target_noise, self.config.target_noise_clip, self.generator)
        return self._bootstrap(b, window, next_action)

    def _bootstrap(self, b: TensorBatch, window: Window, next_action: torch.Tensor) -> torch.Tensor:
        next_q = [c.q_from(c.features_on(window), next_action) for c in self.critics_target]
        discount = torch.pow(self.config.gamma, b.n_steps)  # type: ignore[arg-type]
        return td_target(b.reward, b.terminated, next_q, discount)

    def _q(self, window: Window, action: torch.Tensor) -> list[torch.Tensor]:
        return [c.q_from(c.features_on(window), action) for c in self.critics]

    @torch.no_grad()
    def td_errors(self, batch: Any) -> np.ndarray:
        """|TD| under the current networks without smoothing noise: re-scores stored transitions, no side effects."""
        b = to_tensors(batch, self.device)
        window = Window(b.next_obs_hist, b.next_act_hist, b.next_mask)
        y = self._bootstrap(b, window, torch.tanh(self.actor_target.preactivation_on(window)))
        q = self._q(Window(b.obs_hist, b.act_hist, b.mask), b.action)
        return torch.stack([(qi - y).abs() for qi in q]).mean(0).cpu().numpy()

    # -- the update ---------------------------------------------------------------
    def update(self, batch: Any) -> UpdateResult:
        """One critic step, and every ``policy_delay``-th call an actor step and soft target update."""
        b = to_tensors(batch, self.device)
        y = self.target(b)
        window = Window(b.obs_hist, b.act_hist, b.mask)
        q = self._q(window, b.action)
        errors = [qi - y for qi in q]
        critic_loss = (b.weights * LOSSES.get(self.config.loss)(q, y, errors)).mean()
        self.critic_optimizer.zero_grad(set_to_none=True)
        critic_loss.backward()
        clip_gradients(self._critic_params, self.config)
        self.critic_optimizer.step()
        self.updates += 1

        scalars = [critic_loss.detach(), q[0].detach().mean()]
        if self.updates % self.config.policy_delay == 0:
            scalars.append(self._actor_step(window))
            soft_update(self._target_params, self._online_params, self.config.tau)
            if self.actor_ema is not None:
                soft_update(self._ema_params, self._actor_params, self.config.actor_ema_tau)
        return update_result(errors, scalars)

    def _actor_step(self, window: Window) -> torch.Tensor:
        """Deterministic policy gradient through the history (RDPG form): maximise Q_1(h, pi(h)).

        ``preact_penalty`` * mean(z^2) on the pre-tanh output z: once tanh saturates its gradient vanishes and
        the actor can stick at a bound for good (seen here: a BLPN actor pinned at n_z = +1, circling until
        the time limit); the penalty's gradient does not vanish and pulls z back.
        """
        z = self.actor.preactivation_on(window)
        critic = self.critics[0]
        with torch.no_grad():  # Q_1's history features do not depend on the action: no gradient reaches them
            features = critic.features_on(window)
        loss = -critic.q_from(features, torch.tanh(z)).mean() + self.config.preact_penalty * z.pow(2).mean()
        self.actor_optimizer.zero_grad(set_to_none=True)
        loss.backward(inputs=self._actor_params)
        clip_gradients(self._actor_params, self.config)
        self.actor_optimizer.step()
        return loss.detach()

    # -- the actor that acts outside training --------------------------------------
    @property
    def eval_actor(self) -> Actor:
        """The averaged actor when ``actor_ema_tau`` > 0, else the actor itself."""
        return self.actor if self.actor_ema is None else self.actor_ema

    def load_actor(self, weights: dict[str, Any]) -> None:
        """Act with ``weights`` (a policy file's or a validation's actor): into the actor and its average."""
        self.actor.load_state_dict(weights)
        if self.actor_ema is not None:
            self.actor_ema.load_state_dict(weights)

    # -- persistence --------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Tensors and plain containers only (loadable with torch.load(weights_only=True))."""
        ema = {} if self.actor_ema is None else {"actor_ema": self.actor_ema.state_dict()}
        return {
            "actor": self.actor.state_dict(), "critics": self.critics.state_dict(),
            "actor_target": self.actor_target.state_dict(), "critics_target": self.critics_target.state_dict(),
            "actor_optimizer": self.actor_optimizer.state_dict(), "critic_optimizer": self.critic_optimizer.state_dict(),
            "generator": self.generator.get_state(), "generator_device": self.device.type, "updates": self.updates,
            **ema,
        }

    def load_networks(self, actor: dict[str, Any], learner_state: dict[str, Any] | None) -> None:
        self.load_actor(actor)  # an EMA actor starts at the copied one
        self.actor_target.load_state_dict(actor)
        if learner_state is not None:
            self.critics.load_state_dict(learner_state["critics"])
            self.critics_target.load_state_dict(learner_state["critics_target"])
            self.actor_target.load_state_dict(learner_state["actor_target"])

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.actor.load_state_dict(state["actor"])
        if self.actor_ema is not None:  # a checkpoint of a run without one: the average starts at the actor
            self.actor_ema.load_state_dict(state.get("actor_ema", state["actor"]))
        self.critics.load_state_dict(state["critics"])
        self.actor_target.load_state_dict(state["actor_target"])
        self.critics_target.load_state_dict(state["critics_target"])
        _load_optimizer(self.actor_optimizer, state["actor_optimizer"])
        _load_optimizer(self.critic_optimizer, state["critic_optimizer"])
        self.updates = int(state["updates"])
        restore_generator(self, self.generator, state)
