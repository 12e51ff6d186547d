"""Exploration noise: statistics, the decay schedule, the passed generator decides every draw, state round trip."""

from __future__ import annotations

import numpy as np
import pytest

from redcrl_jsbsim.agent.noise import (NOISE_KINDS, DecayingGaussianNoise, DecayingOUNoise, GaussianNoise,
                                      OrnsteinUhlenbeckNoise)
from redcrl_jsbsim.errors import ConfigError


def test_gaussian_has_the_requested_std() -> None:
    noise = GaussianNoise(2, sigma=0.3)
    x = np.array([noise.sample(np.random.default_rng(i)) for i in range(4000)])
    assert x.shape == (4000, 2)
    np.testing.assert_allclose(x.std(axis=0), 0.3, rtol=0.05)
    np.testing.assert_allclose(x.mean(axis=0), 0.0, atol=0.02)


def test_adaptive_gaussian_divides_sigma_per_episode_down_to_the_floor() -> None:
    noise = DecayingGaussianNoise(1)  # authors' defaults: 1.0 -> 0.01, / 1.001
    assert noise.sigma == 1.0
    noise.end_episode()
    assert noise.sigma == pytest.approx(1 / 1.001, rel=1e-15)
    for _ in range(1099):
        noise.end_episode()
    assert noise.sigma == pytest.approx(1.001**-1100, rel=1e-12)
    fast = DecayingGaussianNoise(1, sigma=1.0, sigma_min=0.2, decay=2.0)
    for _ in range(5):
        fast.end_episode()
    assert fast.sigma == 0.2


@pytest.mark.parametrize("kind", [DecayingGaussianNoise, DecayingOUNoise])
def test_adaptive_sigma_restarts_every_reset_every_episodes(kind) -> None:
    noise = kind(1, sigma=0.8, sigma_min=0.01, decay=2.0, reset_every=3)
    sigmas = []
    for _ in range(7):
        noise.end_episode()
        sigmas.append(noise.sigma)
    assert sigmas == [0.4, 0.2, 0.8, 0.4, 0.2, 0.8, 0.4]
    with pytest.raises(ConfigError, match="noise_reset_every"):
        kind(1, reset_every=-1)


def test_ou_is_correlated_with_the_stationary_std_and_resets_to_mu() -> None:
    noise = OrnsteinUhlenbeckNoise(1, sigma=0.2, theta=0.15)
    rng = np.random.default_rng(0)
    x = np.array([noise.sample(rng)[0] for _ in range(60000)])
    lag1 = np.corrcoef(x[:-1], x[1:])[0, 1]
    assert lag1 == pytest.approx(1 - 0.15, abs=0.02)
    assert x[1000:].std() == pytest.approx(0.2 / np.sqrt(0.15 * (2 - 0.15)), rel=0.1)
    noise.reset()
    assert noise.sample(np.random.default_rng(5))[0] == np.random.default_rng(5).normal(0.0, 0.2)


def test_adaptive_ou_is_correlated_and_its_sigma_decays_per_episode() -> None:
    noise = DecayingOUNoise(1, sigma=0.2, theta=0.05, sigma_min=0.05, decay=2.0)
    rng = np.random.default_rng(2)
    x = np.array([noise.sample(rng)[0] for _ in range(20_000)])
    lag1 = np.corrcoef(x[1000:-1], x[1001:])[0, 1]
    assert lag1 == pytest.approx(1 - 0.05, abs=0.01)  # OU: corr(x_t, x_t+1) = 1 - theta
    assert x[1000:].std() == pytest.approx(0.2 / np.sqrt(0.05 * (2 - 0.05)), rel=0.15)
    sigmas = []
    for _ in range(4):
        noise.end_episode()
        sigmas.append(noise.sigma)
    assert sigmas == pytest.approx([0.1, 0.05, 0.05, 0.05])
    noise.reset()  # an episode starts at the mean
    assert noise.sample(np.random.default_rng(5))[0] == np.random.default_rng(5).normal(0.0, 0.05)


@pytest.mark.parametrize("kind", sorted(NOISE_KINDS))
def test_same_generator_same_noise_and_state_round_trip(kind: str) -> None:
    make = {"gaussian": lambda: GaussianNoise(2, 0.5), "adaptive_gaussian": lambda: DecayingGaussianNoise(2),
            "ou": lambda: OrnsteinUhlenbeckNoise(2), "adaptive_ou": lambda: DecayingOUNoise(2, 0.3, 0.05)}[kind]
    a = make()
    rng = np.random.default_rng(3)
    for _ in range(7):
        a.sample(rng)
    a.end_episode()
    b = make()
    b.load_state_dict(a.state_dict())
    state = rng.bit_generator.state
    rng_b = np.random.default_rng()
    rng_b.bit_generator.state = state
    for _ in range(5):
        np.testing.assert_array_equal(a.sample(rng), b.sample(rng_b))
        a.end_episode()
        b.end_episode()
    assert a.sigma == b.sigma


def test_bad_settings_and_foreign_states_are_refused() -> None:
    with pytest.raises(ConfigError, match="noise_decay"):
        DecayingGaussianNoise(1, decay=0.9)
    with pytest.raises(ConfigError, match="noise_sigma_min"):
        DecayingOUNoise(1, sigma_min=-0.1)
    with pytest.raises(ConfigError, match="noise_sigma"):
        GaussianNoise(1, sigma=-1.0)
    with pytest.raises(ConfigError, match="ou_theta"):
        OrnsteinUhlenbeckNoise(1, theta=0.0)
    with pytest.raises(ConfigError, match="kind"):
        GaussianNoise(1, 0.1).load_state_dict(OrnsteinUhlenbeckNoise(1).state_dict())
    with pytest.raises(ConfigError, match="noise.x"):
        OrnsteinUhlenbeckNoise(2).load_state_dict(OrnsteinUhlenbeckNoise(1).state_dict())
