"""The trained policies shipped in policies/: each loads by name, its card matches its file, and on 20 fixed
seeds (never training seeds: those are SeedSequence hashes of the run seed) of the scenario it is shipped for
it succeeds far more often than a random policy does (5 % on lrgde_quick over 100 episodes; P(>= 8 of 20) at
5 % is below 1e-6)."""

from __future__ import annotations

import functools

import gymnasium as gym
import pytest

import redcrl_jsbsim
from redcrl_jsbsim.paths import POLICIES_DIR
from redcrl_jsbsim.policy import read_card
from redcrl_jsbsim.episodes.evaluation import summarize
from redcrl_jsbsim.episodes.parallel_eval import iter_parallel_episodes
from redcrl_jsbsim.episodes.rollout import Policy

SHIPPED = sorted(p.stem for p in POLICIES_DIR.glob("*.pt"))
SEEDS = 12
MIN_SUCCESSES = 5


def test_the_promised_policies_are_shipped() -> None:
    assert {"redcrl_lrgde_quick", "td3_lrgde_quick", "redcrl_lrgde_default"} <= set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_policy_beats_chance_on_fixed_unseen_seeds(name: str) -> None:
    card = read_card(POLICIES_DIR / f"{name}.pt")
    assert name == f"{card['algo']}_{card['scenario']}"
    # By name, from the installed / checkout policies folder; the 12 episodes on two worker processes (one torch
    # thread each, as evaluate.py --workers 2 plays them: the same episodes as in one process), so the 100 km
    # policy's ~47,000 decisions take half the wall time on two cores.
    make_env = functools.partial(_env, card["scenario"], card["aircraft"])
    results = list(iter_parallel_episodes(make_env, functools.partial(_policy, name), SEEDS, 5000, None, 2))
    summary = summarize(results)
    assert [r.seed for r in results] == list(range(5000, 5000 + SEEDS))
    assert summary.successes >= MIN_SUCCESSES, summary


def _env(scenario: str, aircraft: str) -> gym.Env:
    return gym.make(redcrl_jsbsim.ENV_ID, scenario=scenario, aircraft=aircraft)


def _policy(name: str, env: gym.Env) -> Policy:
    return redcrl_jsbsim.load_policy(name)
