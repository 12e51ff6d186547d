"""Actor and critic networks: MLP (DDPG/TD3), one-way LSTM (RDPG/RTD3) and BLPN (REDCRL).

Every network reads the same left-padded history window that replay sampling and
acting both build (``obs_hist (B, L, obs_dim)``, ``act_hist (B, L, act_dim)``,
``mask (B, L)`` with True = real step), so one code path serves acting and
learning. The recurrent encoders never let a padded step influence their summary
(:class:`~redcrl_jsbsim.agent.sequence.MaskedLSTM`), which makes the output
independent of how much padding there is and of what the padding holds (tested).

Besides ``forward`` on tensors, each network reads a
:class:`~redcrl_jsbsim.agent.sequence.Window` (``preactivation_on`` /
``features_on`` + ``q_from``), so the update rule can hand one window to the
target actor and both target critics and have its LSTM input built once, and
can evaluate a critic's encoder without autograd where only its head needs a
gradient (the actor step).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import torch
from torch import nn

from redcrl_jsbsim.agent.config import AgentConfig, NetworkKind
from redcrl_jsbsim.agent.registry import Registry
from redcrl_jsbsim.agent.sequence import MaskedLSTM, Window

#: Scale of the uniform init of the last layer (DDPG paper): starts actions near 0
#: and Q near 0 so early targets are not dominated by random network output.
FINAL_LAYER_INIT = 3e-3


def mlp(in_dim: int, hidden: Sequence[int], out_dim: int) -> nn.Sequential:
    """ReLU MLP with a small-initialised linear output layer."""
    layers: list[nn.Module] = []
    width = in_dim
    for size in hidden:
        layers += [nn.Linear(width, size), nn.ReLU()]
        width = size
    out = nn.Linear(width, out_dim)
    nn.init.uniform_(out.weight, -FINAL_LAYER_INIT, FINAL_LAYER_INIT)
    nn.init.uniform_(out.bias, -FINAL_LAYER_INIT, FINAL_LAYER_INIT)
    layers.append(out)
    return nn.Sequential(*layers)


class Actor(nn.Module):
    """pi(h) = tanh(z(h)); the update rule also reads z to keep the actor out of tanh saturation. ``out_dim``
    (default act_dim) sizes z: a Gaussian policy reads its mean and log-std from 2 act_dim outputs."""

    def preactivation_on(self, window: Window) -> torch.Tensor:
        raise NotImplementedError

    def preactivation(self, obs_hist: torch.Tensor, act_hist: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        return self.preactivation_on(Window(obs_hist, act_hist, mask))

    def forward(self, obs_hist: torch.Tensor, act_hist: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.preactivation(obs_hist, act_hist, mask))


class Critic(nn.Module):
    """Q(h, a) = q_from(features(h), a): the history's features do not depend on the action; ``head`` reads
    (features, a)."""

    def features_on(self, window: Window) -> torch.Tensor:
        raise NotImplementedError

    def q_from(self, features: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.head(torch.cat([features, action], dim=-1)).squeeze(-1)

    def forward(
        self, obs_hist: torch.Tensor, act_hist: torch.Tensor, mask: torch.Tensor, action: torch.Tensor
    ) -> torch.Tensor:
        return self.q_from(self.features_on(Window(obs_hist, act_hist, mask)), action)


class MLPActor(Actor):
    """pi(o_t): the current observation only (DDPG, TD3); tanh keeps actions in [-1, 1]."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: Sequence[int], out_dim: int | None = None) -> None:
        super().__init__()
        self.body = mlp(obs_dim, hidden, out_dim or act_dim)

    def preactivation_on(self, window: Window) -> torch.Tensor:
        return self.body(window.now)


class MLPCritic(Critic):
    """Q(o_t, a_t) on the current observation."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: Sequence[int]) -> None:
        super().__init__()
        self.body = mlp(obs_dim + act_dim, hidden, 1)

    def features_on(self, window: Window) -> torch.Tensor:
        return window.now

    def q_from(self, features: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.body(torch.cat([features, action], dim=-1)).squeeze(-1)


class RecurrentActor(Actor):
    """pi(h_t) with a one-way LSTM over the whole (o, a_prev) history (RDPG, RTD3)."""

    def __init__(self, obs_dim: int, act_dim: int, lstm_hidden: int, lstm_layers: int, hidden: Sequence[int],
                 out_dim: int | None = None) -> None:
        super().__init__()
        self.encoder = MaskedLSTM(obs_dim + act_dim, lstm_hidden, lstm_layers, bidirectional=False)
        self.head = mlp(self.encoder.out_dim, hidden, out_dim or act_dim)

    def preactivation_on(self, window: Window) -> torch.Tensor:
        return self.head(self.encoder.summarize(window.lstm_input(0), window))


class RecurrentCritic(Critic):
    """Q(h_t, a_t): one-way LSTM summary of the history plus the current action."""

    def __init__(self, obs_dim: int, act_dim: int, lstm_hidden: int, lstm_layers: int, hidden: Sequence[int]) -> None:
        super().__init__()
        self.encoder = MaskedLSTM(obs_dim + act_dim, lstm_hidden, lstm_layers, bidirectional=False)
        self.head = mlp(self.encoder.out_dim + act_dim, hidden, 1)

    def features_on(self, window: Window) -> torch.Tensor:
        return self.encoder.summarize(window.lstm_input(0), window)


class BLPNInput(nn.Module):
    """BLPN input block: Bi-LSTM over the (o2, a_prev) history + dense layer over o1 of now.

    o1 (own flight state) is fully observed, so only its current value is used;
    o2 (relative target/threat observations) is partially observed, so its
    history carries the information the current observation lacks.
    """

    def __init__(self, obs_dim: int, act_dim: int, o1_dim: int, o1_hidden: int, lstm_hidden: int, lstm_layers: int) -> None:
        super().__init__()
        if not 0 < o1_dim < obs_dim:
            raise ValueError(f"BLPN needs 0 < o1_dim < obs_dim, got o1_dim={o1_dim}, obs_dim={obs_dim}")
        self.o1_dim = o1_dim
        self.sequence = MaskedLSTM(obs_dim - o1_dim + act_dim, lstm_hidden, lstm_layers, bidirectional=True)
        self.own_state = nn.Sequential(nn.Linear(o1_dim, o1_hidden), nn.ReLU())
        self.out_dim = self.sequence.out_dim + o1_hidden

    def forward(self, window: Window) -> torch.Tensor:
        seq = self.sequence.summarize(window.lstm_input(self.o1_dim), window)
        return torch.cat([seq, self.own_state(window.now[:, : self.o1_dim])], dim=-1)


class BLPNActor(Actor):
    """BLPN actor: input block -> fully connected middle block -> tanh output."""

    def __init__(
        self, obs_dim: int, act_dim: int, o1_dim: int, o1_hidden: int, lstm_hidden: int, lstm_layers: int, hidden: Sequence[int],
        out_dim: int | None = None,
    ) -> None:
        super().__init__()
        self.inputs = BLPNInput(obs_dim, act_dim, o1_dim, o1_hidden, lstm_hidden, lstm_layers)
        self.head = mlp(self.inputs.out_dim, hidden, out_dim or act_dim)

    def preactivation_on(self, window: Window) -> torch.Tensor:
        return self.head(self.inputs(window))


class BLPNCritic(Critic):
    """BLPN critic: the actor's input block plus the current action -> FC middle -> scalar Q."""

    def __init__(
        self, obs_dim: int, act_dim: int, o1_dim: int, o1_hidden: int, lstm_hidden: int, lstm_layers: int, hidden: Sequence[int]
    ) -> None:
        super().__init__()
        self.inputs = BLPNInput(obs_dim, act_dim, o1_dim, o1_hidden, lstm_hidden, lstm_layers)
        self.head = mlp(self.inputs.out_dim + act_dim, hidden, 1)

    def features_on(self, window: Window) -> torch.Tensor:
        return self.inputs(window)


#: Actor builders ``(config, obs_dim, act_dim, out_dim) -> actor`` and critic builders ``(config, obs_dim,
#: act_dim) -> critic`` by ``AgentConfig.network``.
ACTORS: Registry[Callable[[AgentConfig, int, int, int | None], Actor]] = Registry("network", NetworkKind)
CRITICS: Registry[Callable[[AgentConfig, int, int], Critic]] = Registry("network", NetworkKind)
ACTORS.add("mlp", lambda c, obs, act, out: MLPActor(obs, act, c.hidden, out))
CRITICS.add("mlp", lambda c, obs, act: MLPCritic(obs, act, c.hidden))
ACTORS.add("lstm", lambda c, obs, act, out: RecurrentActor(obs, act, c.lstm_hidden, c.actor_lstm_layers, c.hidden,
                                                            out))
CRITICS.add("lstm", lambda c, obs, act: RecurrentCritic(obs, act, c.lstm_hidden, c.critic_lstm_layers, c.hidden))
ACTORS.add("blpn", lambda c, obs, act, out: BLPNActor(obs, act, c.o1_dim, c.o1_hidden, c.lstm_hidden,
                                                      c.actor_lstm_layers, c.hidden, out))
CRITICS.add("blpn", lambda c, obs, act: BLPNCritic(obs, act, c.o1_dim, c.o1_hidden, c.lstm_hidden,
                                                   c.critic_lstm_layers, c.hidden))


def build_actor(config: AgentConfig, obs_dim: int, act_dim: int, out_dim: int | None = None) -> Actor:
    """The actor that ``config.network`` names, sized by the config, with ``out_dim`` outputs (default act_dim)."""
    return ACTORS.get(config.network)(config, obs_dim, act_dim, out_dim)


def build_critic(config: AgentConfig, obs_dim: int, act_dim: int) -> Critic:
    """One critic of the kind ``config.network`` names (TD3 builds two)."""
    return CRITICS.get(config.network)(config, obs_dim, act_dim)
