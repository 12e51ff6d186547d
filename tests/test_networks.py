"""Networks: shapes, exact padding invariance (acting == learning), BLPN's o1/o2 split, sizes."""

from __future__ import annotations

import dataclasses

import pytest
import torch
from torch import nn

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.networks import build_actor, build_critic
from redcrl_jsbsim.agent.sequence import MaskedLSTM

OBS, ACT, L = 11, 1, 6


def config(network: str, **kw) -> AgentConfig:
    base = dict(network=network, history_len=L, hidden=(16, 16), lstm_hidden=8, o1_hidden=8)
    return dataclasses.replace(AgentConfig(), **{**base, **kw})


def window(batch: int, real: list[int], length: int = L, seed: int = 0):
    g = torch.Generator().manual_seed(seed)
    obs = torch.randn(batch, length, OBS, generator=g)
    act = torch.rand(batch, length, ACT, generator=g) * 2 - 1
    mask = torch.ones(batch, length, dtype=torch.bool)
    for b, n in enumerate(real):
        mask[b, : length - n] = False
    obs[~mask] = 0.0
    act[~mask] = 0.0
    return obs, act, mask


@pytest.mark.parametrize("network", ["mlp", "lstm", "blpn"])
def test_output_shapes_and_action_bound(network):
    torch.manual_seed(0)
    cfg = config(network)
    actor, critic = build_actor(cfg, OBS, ACT), build_critic(cfg, OBS, ACT)
    n = cfg.window
    obs, act, mask = window(5, [n, min(3, n), 1, n, min(2, n)], length=n)
    with torch.no_grad():
        for p in actor.parameters():
            p.mul_(50.0)  # drive tanh into saturation: the output must still be inside [-1, 1]
        a = actor(obs, act, mask)
        q = critic(obs, act, mask, a)
    assert a.shape == (5, ACT) and q.shape == (5,)
    assert float(a.abs().max()) <= 1.0
    assert float(a.abs().max()) > 0.9


@pytest.mark.parametrize("network", ["lstm", "blpn"])
def test_padding_neither_length_nor_content_changes_the_output(network):
    torch.manual_seed(1)
    cfg = config(network)
    actor, critic = build_actor(cfg, OBS, ACT), build_critic(cfg, OBS, ACT)
    real = [L, 4, 1, 2]
    obs, act, mask = window(len(real), real)
    action = torch.rand(len(real), ACT) * 2 - 1
    with torch.no_grad():
        a_ref, q_ref = actor(obs, act, mask), critic(obs, act, mask, action)
        garbage_obs, garbage_act = obs.clone(), act.clone()
        garbage_obs[~mask], garbage_act[~mask] = 77.0, -5.0
        assert torch.equal(actor(garbage_obs, garbage_act, mask), a_ref)
        assert torch.equal(critic(garbage_obs, garbage_act, mask, action), q_ref)
        for b, n in enumerate(real):  # each row alone, without any padding (what acting at batch 1 sees early on)
            sl = slice(L - n, L)
            one = (obs[b : b + 1, sl], act[b : b + 1, sl], mask[b : b + 1, sl])
            torch.testing.assert_close(actor(*one), a_ref[b : b + 1], rtol=0, atol=1e-6)
            torch.testing.assert_close(critic(*one, action[b : b + 1]), q_ref[b : b + 1], rtol=0, atol=1e-6)


def test_padding_matters_when_the_mask_says_real():
    """The invariance above is not a network that ignores its history."""
    torch.manual_seed(2)
    actor = build_actor(config("blpn"), OBS, ACT)
    obs, act, mask = window(1, [L])
    changed = obs.clone()
    changed[0, 0, 5] += 3.0  # oldest o2 entry, a real step
    with torch.no_grad():
        assert not torch.allclose(actor(obs, act, mask), actor(changed, act, mask))


@pytest.mark.parametrize("layers,bidirectional", [(1, True), (2, True), (2, False)])
def test_masked_lstm_equals_torch_lstm_on_the_unpadded_sequence(layers, bidirectional):
    """Values and weight gradients of every row equal those of nn.LSTM run on the row without its padding."""
    torch.manual_seed(3)
    masked = MaskedLSTM(5, 7, layers, bidirectional)
    ref = nn.LSTM(5, 7, layers, batch_first=True, bidirectional=bidirectional)
    with torch.no_grad():
        for layer in range(layers):
            for name in ("weight_ih", "weight_hh", "bias_ih", "bias_hh"):
                getattr(ref, f"{name}_l{layer}").copy_(getattr(masked.forward_layers[layer], f"{name}_l0"))
                if bidirectional:
                    getattr(ref, f"{name}_l{layer}_reverse").copy_(getattr(masked.backward_layers[layer], f"{name}_l0"))
    x = torch.randn(4, 9, 5)
    real = [9, 5, 1, 3]
    mask = torch.ones(4, 9, dtype=torch.bool)
    for b, n in enumerate(real):
        mask[b, : 9 - n] = False
    x[~mask] = 55.0  # padding content never matters
    out = masked(x, mask)
    weights = torch.randn(out.shape)
    expected_loss = 0.0
    for b, n in enumerate(real):
        _, (h, _) = ref(x[b : b + 1, 9 - n :])
        expected = torch.cat([h[-2], h[-1]], dim=-1) if bidirectional else h[-1]
        torch.testing.assert_close(out[b : b + 1], expected, rtol=0, atol=1e-6)
        expected_loss = expected_loss + (expected * weights[b]).sum()
    # gradients too: no gradient flows into or through a padded step
    (out * weights).sum().backward()
    expected_loss.backward()
    for layer in range(layers):
        for name in ("weight_ih", "weight_hh", "bias_ih", "bias_hh"):
            got = getattr(masked.forward_layers[layer], f"{name}_l0").grad
            torch.testing.assert_close(got, getattr(ref, f"{name}_l{layer}").grad, rtol=1e-5, atol=1e-6)
            if bidirectional:
                got = getattr(masked.backward_layers[layer], f"{name}_l0").grad
                torch.testing.assert_close(got, getattr(ref, f"{name}_l{layer}_reverse").grad, rtol=1e-5, atol=1e-6)


def test_blpn_reads_o1_only_at_the_current_step():
    torch.manual_seed(4)
    cfg = config("blpn")
    actor, critic = build_actor(cfg, OBS, ACT), build_critic(cfg, OBS, ACT)
    obs, act, mask = window(2, [L, L])
    action = torch.zeros(2, ACT)
    past_o1 = obs.clone()
    past_o1[:, :-1, : cfg.o1_dim] += 10.0
    now_o1 = obs.clone()
    now_o1[:, -1, : cfg.o1_dim] += 1.0
    with torch.no_grad():
        assert torch.equal(actor(past_o1, act, mask), actor(obs, act, mask))
        assert torch.equal(critic(past_o1, act, mask, action), critic(obs, act, mask, action))
        assert not torch.allclose(actor(now_o1, act, mask), actor(obs, act, mask))
        # the critic depends on the current action
        assert not torch.allclose(critic(obs, act, mask, action + 0.5), critic(obs, act, mask, action))


def test_sizes_come_from_the_config():
    small = build_actor(config("blpn", lstm_hidden=4, hidden=(8,)), OBS, ACT)
    large = build_actor(config("blpn", lstm_hidden=16, actor_lstm_layers=2, hidden=(32, 32)), OBS, ACT)
    assert small.inputs.sequence.out_dim == 8 and large.inputs.sequence.out_dim == 32
    assert len(large.inputs.sequence.forward_layers) == 2
    count = lambda m: sum(p.numel() for p in m.parameters())  # noqa: E731
    assert count(large) > 4 * count(small)
    critic = build_critic(config("lstm", critic_lstm_layers=3), OBS, ACT)
    assert len(critic.encoder.forward_layers) == 3 and critic.encoder.backward_layers is None
