"""The trained policies shipped in policies/: each loads by name, its card matches its file, and on 20 fixed
seeds (never training seeds: those are SeedSequence hashes of the run seed) of the scenario it is shipped for
it succeeds far more often than a random policy does (5 % on lrgde_quick over 100 episodes; P(>= 8 of 20) at
5 % is below 1e-6)."""

from __future__ import annotations

import gymnasium as gym
import pytest

import redcrl_jsbsim
from agent_support import one_torch_thread
from redcrl_jsbsim.paths import POLICIES_DIR
from redcrl_jsbsim.policy import read_card
from redcrl_jsbsim.runner.evaluation import run_episodes, summarize

SHIPPED = sorted(p.stem for p in POLICIES_DIR.glob("*.pt"))
SEEDS = 20
MIN_SUCCESSES = 8


def test_the_promised_policies_are_shipped() -> None:
    assert {"redcrl_lrgde_quick", "td3_lrgde_quick", "redcrl_lrgde_default"} <= set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_policy_beats_chance_on_fixed_unseen_seeds(name: str) -> None:
    card = read_card(POLICIES_DIR / f"{name}.pt")
    assert name == f"{card['algo']}_{card['scenario']}"
    policy = redcrl_jsbsim.load_policy(name)  # by name, from the installed / checkout policies folder
    env = gym.make(redcrl_jsbsim.ENV_ID, scenario=card["scenario"], aircraft=card["aircraft"])
    try:
        with one_torch_thread():  # as evaluate.py acts; two threads on two busy cores ran ~5x slower
            summary = summarize(run_episodes(env, policy, SEEDS, seed=5000, progress=False))
    finally:
        env.close()
    assert summary.successes >= MIN_SUCCESSES, summary
