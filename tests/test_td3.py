"""TD3 / DDPG update rule with hand-set networks: twin min, smoothing, termination vs truncation,
delayed actor, soft targets, IS weights, |TD| for priorities, and a bandit it must solve."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
import torch
from torch import nn

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.networks import Actor, Critic, build_actor, build_critic
from redcrl_jsbsim.agent.learner import clip_gradients
from redcrl_jsbsim.agent.td3 import TD3, smoothed_action, td_target

GAMMA = 0.9


class ConstActor(Actor):
    """pi(h) = value = tanh(z) for every history."""

    def __init__(self, value: float) -> None:
        super().__init__()
        self.z = nn.Parameter(torch.atanh(torch.tensor(float(value))))

    @property
    def value(self) -> torch.Tensor:
        return torch.tanh(self.z)

    def preactivation_on(self, window):
        return self.z.expand(window.obs_hist.shape[0], 1)


class LinearCritic(Critic):
    """Q(h, a) = slope * a + offset: a hand-set critic whose target is computable by hand."""

    def __init__(self, slope: float, offset: float) -> None:
        super().__init__()
        self.slope = nn.Parameter(torch.tensor(float(slope)))
        self.offset = nn.Parameter(torch.tensor(float(offset)))

    def features_on(self, window):
        return window.now

    def q_from(self, features, action):
        return self.slope * action[:, 0] + self.offset


def cfg(**kw) -> AgentConfig:
    base = dict(network="mlp", gamma=GAMMA, target_noise=0.0, max_grad_norm=0.0,
                lr_actor=1e-2, lr_critic=1e-2, tau=0.25)
    return dataclasses.replace(AgentConfig(), **{**base, **kw})


def batch(n: int, reward=0.0, terminated=0.0, truncated=0.0, weights=1.0, action=0.0):
    full = lambda v: np.broadcast_to(np.asarray(v, dtype=np.float32), (n,)).copy()  # noqa: E731
    obs = np.zeros((n, 1, 11), np.float32)
    return SimpleNamespace(
        obs_hist=obs, act_hist=np.zeros((n, 1, 1), np.float32), mask=np.ones((n, 1), bool),
        action=full(action)[:, None], reward=full(reward), n_steps=np.ones(n, np.int64), next_obs_hist=obs.copy(),
        next_act_hist=np.zeros((n, 1, 1), np.float32), next_mask=np.ones((n, 1), bool),
        terminated=full(terminated).astype(bool), truncated=full(truncated).astype(bool), weights=full(weights),
        indices=np.arange(n),
    )


def hand_set(actor_value=0.5, critics=((2.0, 0.0), (0.0, 3.0)), **kw) -> TD3:
    c = cfg(n_critics=len(critics), **{"preact_penalty": 0.0, **kw})  # z of a hand-set actor is not a network's
    return TD3(ConstActor(actor_value), [LinearCritic(*p) for p in critics], c, torch.device("cpu"), seed=0)


def target(agent: TD3, b) -> np.ndarray:
    from redcrl_jsbsim.agent.td3 import to_tensors
    return agent.target(to_tensors(b, agent.device)).numpy()


def test_target_takes_the_min_of_the_twins():
    # Q'_1(a=0.5) = 1.0, Q'_2 = 3.0 -> min 1.0; swap the critics -> still 1.0
    agent = hand_set(critics=((2.0, 0.0), (0.0, 3.0)))
    np.testing.assert_allclose(target(agent, batch(3, reward=0.25)), 0.25 + GAMMA * 1.0, rtol=0, atol=1e-7)
    agent = hand_set(critics=((0.0, 3.0), (2.0, 0.0)))
    np.testing.assert_allclose(target(agent, batch(3, reward=0.25)), 0.25 + GAMMA * 1.0, rtol=0, atol=1e-7)
    # the min is per sample, not over the batch: a critic that is lower for negative actions
    y = td_target(torch.zeros(2), torch.zeros(2), [torch.tensor([1.0, 5.0]), torch.tensor([4.0, 2.0])], GAMMA)
    torch.testing.assert_close(y, torch.tensor([GAMMA * 1.0, GAMMA * 2.0]))


def test_y_is_r_on_termination_and_bootstraps_on_truncation():
    agent = hand_set()
    b = batch(4, reward=[1.0, 1.0, 1.0, -1.0], terminated=[1, 0, 0, 1], truncated=[0, 1, 0, 0])
    np.testing.assert_allclose(target(agent, b), [1.0, 1.0 + GAMMA, 1.0 + GAMMA, -1.0], rtol=0, atol=1e-7)


def test_n_step_targets_bootstrap_with_gamma_to_the_steps_summed():
    agent = hand_set()  # min Q' = 1.0
    b = batch(3, reward=2.0, terminated=[0, 0, 1])
    b.n_steps = np.array([1, 4, 4], np.int64)
    np.testing.assert_allclose(target(agent, b), [2.0 + GAMMA, 2.0 + GAMMA**4, 2.0], rtol=0, atol=1e-6)


def test_target_action_is_smoothed_clipped_and_kept_in_bounds():
    # Q' = a, so y / gamma is the smoothed target action itself
    agent = hand_set(actor_value=0.9, critics=((1.0, 0.0), (1.0, 0.0)), target_noise=0.1, target_noise_clip=0.2)
    a = target(agent, batch(20000)) / GAMMA
    assert a.min() >= 0.9 - 0.2 - 1e-6 and a.max() <= 1.0 + 1e-6
    assert np.isclose(a.max(), 1.0, atol=1e-6)  # clamped to the action bound
    inside = a[a < 1.0 - 1e-6]
    assert 0.02 < inside.std() < 0.1  # noise present; truncated N(0, 0.1)
    agent = hand_set(actor_value=0.0, critics=((1.0, 0.0), (1.0, 0.0)), target_noise=10.0, target_noise_clip=0.2)
    a = target(agent, batch(20000)) / GAMMA
    assert np.isclose(a.min(), -0.2, atol=1e-6) and np.isclose(a.max(), 0.2, atol=1e-6)
    assert np.mean(np.isclose(np.abs(a), 0.2, atol=1e-6)) > 0.9  # almost every draw hits the clip
    # no smoothing for std 0 (DDPG)
    assert torch.equal(smoothed_action(torch.full((3, 1), 0.3), 0.0, 0.2, None), torch.full((3, 1), 0.3))


def test_smoothing_noise_comes_from_the_seeded_generator():
    a = hand_set(actor_value=0.0, critics=((1.0, 0.0), (1.0, 0.0)), target_noise=0.1)
    b = hand_set(actor_value=0.0, critics=((1.0, 0.0), (1.0, 0.0)), target_noise=0.1)
    first = target(a, batch(8))
    assert np.array_equal(first, target(b, batch(8)))
    assert not np.array_equal(first, target(a, batch(8)))


def test_critic_loss_is_importance_weighted_and_td_abs_is_returned():
    agent = hand_set(critics=((2.0, 0.0), (0.0, 3.0)))
    # Q_1(a=1) = 2, Q_2 = 3, y = r + 0.9 * 1.0 (computed with the pre-update targets)
    b = batch(2, reward=[0.1, -0.5], action=1.0, weights=[1.0, 0.25])
    y = np.array([0.1 + GAMMA, -0.5 + GAMMA])
    expected_loss = np.mean(np.array([1.0, 0.25]) * ((2.0 - y) ** 2 + (3.0 - y) ** 2))
    result = agent.update(b)
    assert result.critic_loss == pytest.approx(expected_loss, rel=1e-6)
    np.testing.assert_allclose(result.td_abs, (np.abs(2.0 - y) + np.abs(3.0 - y)) / 2, rtol=1e-6)
    # a zero weight removes a transition's gradient: only sample 0 drives the step
    one = hand_set(critics=((2.0, 0.0), (0.0, 3.0)))
    one.update(batch(2, reward=[0.1, 123.0], action=1.0, weights=[1.0, 0.0]))
    alone = hand_set(critics=((2.0, 0.0), (0.0, 3.0)))
    alone.update(batch(1, reward=0.1, action=1.0, weights=1.0))
    for p, q in zip(one.critics.parameters(), alone.critics.parameters()):
        # mean over 2 vs 1 samples halves the gradient; Adam's first step is scale-invariant
        torch.testing.assert_close(p, q)


def test_actor_is_delayed_and_targets_move_by_tau_only_with_it():
    agent = hand_set(policy_delay=2, tau=0.25)
    actor0 = agent.actor.value.item()
    target_critic0 = [p.clone() for p in agent.critics_target.parameters()]
    first = agent.update(batch(4, reward=1.0, action=0.3))
    assert first.actor_loss is None
    assert agent.actor.value.item() == actor0
    assert all(torch.equal(p, q) for p, q in zip(agent.critics_target.parameters(), target_critic0))
    critics_now = [p.clone() for p in agent.critics.parameters()]
    second = agent.update(batch(4, reward=1.0, action=0.3))
    assert second.actor_loss is not None
    assert agent.actor.value.item() > actor0  # critic 1 has a positive slope: the gradient raises the action
    critics_after = list(agent.critics.parameters())
    for t0, c, t in zip(target_critic0, critics_after, agent.critics_target.parameters()):
        torch.testing.assert_close(t, t0 + 0.25 * (c.detach() - t0))
    assert any(not torch.equal(a, b) for a, b in zip(critics_now, critics_after))


def test_td_errors_has_no_side_effects():
    agent = hand_set(target_noise=0.1)
    before = {k: v.clone() for k, v in agent.critics.state_dict().items()}
    gen = agent.generator.get_state()
    b = batch(3, reward=0.0, action=1.0)
    errs = agent.td_errors(b)
    np.testing.assert_allclose(errs, (abs(2.0 - GAMMA) + abs(3.0 - GAMMA)) / 2, rtol=1e-6)
    assert torch.equal(agent.generator.get_state(), gen) and agent.updates == 0
    assert all(torch.equal(v, agent.critics.state_dict()[k]) for k, v in before.items())


def test_ddpg_configuration_uses_one_critic_and_updates_the_actor_each_step():
    agent = hand_set(critics=((2.0, 0.0),), policy_delay=1)
    np.testing.assert_allclose(target(agent, batch(2, reward=0.0)), GAMMA * 1.0, rtol=1e-6)
    assert agent.update(batch(2)).actor_loss is not None
    with pytest.raises(ValueError):
        TD3(ConstActor(0.0), [LinearCritic(1, 0)], cfg(n_critics=2), torch.device("cpu"), seed=0)


@pytest.mark.parametrize("n_critics,delay,noise", [(2, 2, 0.1), (1, 1, 0.0)])
def test_solves_a_one_step_bandit(n_critics, delay, noise):
    """r = -(a - 0.4)^2, every step terminal: the actor must find a = 0.4."""
    torch.manual_seed(0)
    c = cfg(n_critics=n_critics, policy_delay=delay, target_noise=noise, hidden=(32, 32), lr_actor=3e-3,
            lr_critic=3e-3, tau=0.05)
    agent = TD3(build_actor(c, 11, 1), [build_critic(c, 11, 1) for _ in range(n_critics)], c, torch.device("cpu"), 0)
    rng = np.random.default_rng(0)
    for _ in range(600):
        a = rng.uniform(-1, 1, 64).astype(np.float32)
        agent.update(batch(64, reward=-(a - 0.4) ** 2, terminated=1.0, action=a))
    with torch.no_grad():
        chosen = agent.actor(torch.zeros(1, 1, 11), torch.zeros(1, 1, 1), torch.ones(1, 1, dtype=torch.bool)).item()
    assert chosen == pytest.approx(0.4, abs=0.08)


@pytest.mark.parametrize("clip_value, expected", [(0.0, [3.0, -4.0]), (0.5, [0.5, -0.5])])
def test_gradients_are_clipped_by_value_when_asked(clip_value, expected):
    agent = hand_set(critics=((2.0, 0.0),), grad_clip_value=clip_value)
    params = list(agent.critics.parameters())
    for p, g in zip(params, (3.0, -4.0)):
        p.grad = torch.tensor(g)
    clip_gradients(params, agent.config)
    assert [float(p.grad) for p in params] == expected
