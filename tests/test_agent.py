"""The agent: presets compose the right parts; the windows it acts on are the windows replay gives back."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.networks import BLPNActor, MLPActor, RecurrentActor
from redcrl_jsbsim.agent.parts import build_curriculum, build_replay
from redcrl_jsbsim.agent.presets import PRESETS, make_config
from redcrl_jsbsim.agent.replay import MFTEReplay, SequenceReplay
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.scenario import load_scenario
from agent_support import TINY

CPU = torch.device("cpu")
EXPECTED = {  # preset: (actor, critics, policy delay, target smoothing, replay, ADT, MFTE reward weight)
    "ddpg": (MLPActor, 1, 1, False, SequenceReplay, False, None),
    "td3": (MLPActor, 2, 2, True, SequenceReplay, False, None),
    "rdpg": (RecurrentActor, 1, 1, False, SequenceReplay, False, None),
    "rtd3": (RecurrentActor, 2, 2, True, SequenceReplay, False, None),
    "dcrl": (MLPActor, 2, 2, True, MFTEReplay, False, 0.0),
    "td3_blpn": (BLPNActor, 2, 2, True, SequenceReplay, False, None),
    "td3_amfer": (MLPActor, 2, 2, True, MFTEReplay, True, 1 / 3),
    "redcrl": (BLPNActor, 2, 2, True, MFTEReplay, True, 1 / 3),
    "redcrl_uniform": (BLPNActor, 2, 2, True, SequenceReplay, True, None),
    "sac": (MLPActor, 2, 1, False, SequenceReplay, False, None),
    "sac_blpn": (BLPNActor, 2, 1, False, SequenceReplay, False, None),
}


@pytest.mark.parametrize("algo", list(PRESETS))
def test_presets_are_compositions_of_parts(algo: str) -> None:
    actor_cls, n_critics, delay, smoothing, replay_cls, adt, w_iv = EXPECTED[algo]
    config = make_config(algo, {"gamma": 0.9})
    agent = Agent(config, 11, 1, CPU, seed=0)
    assert type(agent.learner.actor) is actor_cls and len(agent.learner.critics) == n_critics
    assert config.policy_delay == delay and (config.target_noise > 0) == smoothing
    replay = build_replay(config, 11, 1)
    assert type(replay) is replay_cls
    assert replay.history == (1 if actor_cls is MLPActor else config.history_len)
    if w_iv is not None:
        assert replay.weights[2] == pytest.approx(w_iv)
    curriculum = build_curriculum(config, load_scenario(TINY))
    assert (curriculum.n_stages > 1) == adt and curriculum.stages[-1] == 1000.0


def test_unknown_preset_and_changed_algo_are_config_errors() -> None:
    with pytest.raises(ConfigError, match="algo: one of ddpg"):
        make_config("nonesuch")
    with pytest.raises(ConfigError, match="algo"):
        make_config("td3", {"algo": "redcrl"})


@pytest.mark.parametrize("algo", ["redcrl", "rtd3", "td3"])
def test_acting_windows_are_the_windows_replay_returns(algo: str) -> None:
    """Acted actions (no noise) = the actor on the windows sampled back, padded episode starts included."""
    config = make_config(algo, {"gamma": 0.9, "history_len": 5, "hidden": [16], "lstm_hidden": 8})
    agent = Agent(config, 11, 1, CPU, seed=1)
    replay = build_replay(dataclass_uniform(config), 11, 1)
    rng = np.random.default_rng(0)
    for length in (3, 9, 2):  # episodes shorter and longer than the window
        agent.reset()
        obs = rng.standard_normal(11).astype(np.float32)
        for t in range(length):
            action = agent.act(obs, {})
            nxt = rng.standard_normal(11).astype(np.float32)
            replay.add(obs, action, 0.0, nxt, t == length - 1, False)
            obs = nxt
    batch = replay.sample(400, np.random.default_rng(1))
    with torch.no_grad():
        replayed = agent.learner.actor(torch.from_numpy(batch.obs_hist), torch.from_numpy(batch.act_hist),
                                       torch.from_numpy(batch.mask)).numpy()
    np.testing.assert_allclose(replayed, batch.action, rtol=0, atol=1e-6)
    if config.window > 1:
        assert (~batch.mask).any(), "some sampled windows must be padded"


def dataclass_uniform(config):
    return dataclasses.replace(config, replay="uniform", buffer_size=100)


def test_exploration_noise_is_seeded_bounded_and_off_by_default() -> None:
    config = make_config("td3", {"gamma": 0.9, "noise_sigma": 2.0})
    obs = np.zeros(11, np.float32)
    quiet = Agent(config, 11, 1, CPU, seed=4)
    quiet.reset()
    greedy = quiet.act(obs, {})
    actions = []
    for _ in range(2):
        agent = Agent(config, 11, 1, CPU, seed=4)
        agent.explore = True
        agent.reset()
        actions.append(np.array([agent.act(obs, {}) for _ in range(200)]))
    assert np.array_equal(actions[0], actions[1])
    assert actions[0].min() >= -1.0 and actions[0].max() <= 1.0
    assert np.isclose(actions[0], 1.0).any() and np.isclose(actions[0], -1.0).any()  # sigma 2: clipped often
    assert not np.allclose(actions[0], greedy)
    assert actions[0].dtype == np.float32


def test_paper_config_file_loads_with_the_authors_code_values():
    import yaml

    from redcrl_jsbsim.agent.presets import make_config
    from redcrl_jsbsim.paths import PROJECT_ROOT

    path = PROJECT_ROOT / "configs" / "paper.yaml"
    values = yaml.safe_load(path.read_text())
    values.pop("episodes")
    config = make_config("redcrl", values, path)
    assert (config.actor_lstm_layers, config.critic_lstm_layers, config.lstm_hidden) == (4, 4, 128)
    assert (config.update_every, config.grad_clip_value, config.max_grad_norm) == (100, 100.0, 0.0)
    assert (config.noise, config.noise_reset_every, config.noise_decay) == ("adaptive_gaussian", 200, 1.001)
