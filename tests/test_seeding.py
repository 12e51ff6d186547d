"""Every stream of a training run is its own child of the run's seed (issue 11); the legacy scheme, kept for
runs started before, is the one whose agent noise drew what episode 0's env drew."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.episodes.seeding import (LEGACY_SCHEME, SCHEME, VALIDATION_SEEDS, agent_seeds, demo_seed,
                                          episode_seed, replay_seeds, validation_seeds, worker_episode_seed, worker_seeds)
from agent_support import SMALL

SEEDS = (0, 5, 11, 2**63 - 1)


def agent_noise_state(seed: int, scheme: int) -> dict:
    agent = Agent(make_config("redcrl", SMALL), 11, 1, torch.device("cpu"), agent_seeds(seed, scheme))
    return agent.noise_rng.bit_generator.state


def env_state(env_seed: int) -> dict:
    """The state of the Generator an env reset with ``env_seed`` draws from (gymnasium: default_rng(seed))."""
    return np.random.default_rng(env_seed).bit_generator.state


@pytest.mark.parametrize("seed", SEEDS)
def test_the_agent_noise_is_not_episode_0s_env_stream(seed: int) -> None:
    assert agent_noise_state(seed, SCHEME) != env_state(episode_seed(seed, 0))
    # the collision issue 11 removed: still there in the legacy scheme, which must not change
    assert agent_noise_state(seed, LEGACY_SCHEME) == env_state(episode_seed(seed, 0, LEGACY_SCHEME))


@pytest.mark.parametrize("seed", SEEDS)
def test_the_replay_sampler_is_not_seeded_like_episode_1(seed: int) -> None:
    assert int(replay_seeds(seed).generate_state(1)[0]) != episode_seed(seed, 1)
    assert int(replay_seeds(seed, LEGACY_SCHEME).generate_state(1)[0]) == episode_seed(seed, 1, LEGACY_SCHEME)


@pytest.mark.parametrize("seed", SEEDS)
def test_no_two_streams_of_a_run_share_a_seed(seed: int) -> None:
    words = [*agent_seeds(seed).generate_state(3).tolist(), int(replay_seeds(seed).generate_state(1)[0])]
    words += [episode_seed(seed, e) for e in range(2000)]
    for start in range(4):
        words.append(int(worker_seeds(seed, start).generate_state(1)[0]))
        words += [worker_episode_seed(seed, start, k) for k in range(200)]
    words += [demo_seed(seed, k) for k in range(500)]
    assert len(set(words)) == len(words) == 4 + 2000 + 4 * 201 + 500


def test_the_legacy_scheme_is_the_one_runs_used_before() -> None:
    """What episode_seed, Agent(seed) and the replay Generator were before issue 11, for runs started then."""
    assert episode_seed(11, 3, LEGACY_SCHEME) == int(np.random.SeedSequence([11, 3]).generate_state(1)[0])
    assert agent_seeds(11, LEGACY_SCHEME).generate_state(3).tolist() == \
        np.random.SeedSequence(11).generate_state(3).tolist()
    assert replay_seeds(11, LEGACY_SCHEME).generate_state(4).tolist() == \
        np.random.SeedSequence([11, 1]).generate_state(4).tolist()
    # workers were children (2, n[, k]) already: the same in both schemes
    assert worker_seeds(11, 1).generate_state(1)[0] == np.random.SeedSequence(11, spawn_key=(2, 1)).generate_state(1)[0]


@pytest.mark.parametrize("seed", (*range(8), 11, 2**63 - 1))
def test_validation_seeds_are_disjoint_from_every_other_stream(seed: int) -> None:
    """Validation plays fixed env seeds 3000..3999: no training episode (in-process or a worker's) is seeded
    with one, and no test set of the project (tests 1000..1099, the shipped policies' selection 2000..2149,
    their test 5000..5019) reaches them."""
    validation = set(VALIDATION_SEEDS)
    assert set(validation_seeds(3000, 50)) <= validation and min(validation) == 3000 and max(validation) == 3999
    training = {episode_seed(seed, e) for e in range(5000)}
    training |= {episode_seed(seed, e, LEGACY_SCHEME) for e in range(2000)}
    training |= {worker_episode_seed(seed, start, k) for start in range(8) for k in range(500)}
    training |= {demo_seed(seed, k) for k in range(1000)}  # demonstrations (demo_episodes)
    streams = {*agent_seeds(seed).generate_state(3).tolist(), int(replay_seeds(seed).generate_state(1)[0])}
    assert not validation & (training | streams)
    for tests in (range(1000, 1100), range(2000, 2150), range(5000, 5020)):
        assert not validation & set(tests)
