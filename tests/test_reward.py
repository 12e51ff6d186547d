"""Reward (spec section 2): potential shaping telescopes, and each event fires on the step it flips."""

from __future__ import annotations

import math

import pytest

from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.env.reward import (EVENT_NAMES, EventInputs, PotentialScale, RewardModel, closeness, fired_events,
                                      potential)
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.scenario.schema import Reward
from lrgde_support import potential_of, rollout, write_scenario

SCALE = PotentialScale(d_los_max_m=10_000.0, sensor_range_m=5000.0, w_distance=1.0, w_azimuth=1.0, w_threat=1.0)
SENSOR = SCALE.threat_bounds(600.0, 2000.0)  # threat_range "sensor": the radii do not matter
EMPTY = (0.0, 0.0, 0.0)


def test_potential_by_hand() -> None:
    # Phi_d = 1/2 (1 - 2500/10000)^2, Phi_psi = 1/2 (1 - 0.5)^2, Phi_thr = -1/2 (1 - 1000/5000)^2, empty sectors 0
    front = (0.0, closeness(1000.0, SENSOR), 0.0)
    phi = potential(2500.0, -math.pi / 2, front, SCALE)
    assert phi == pytest.approx(0.5 * 0.75**2 + 0.5 * 0.5**2 - 0.5 * 0.8**2)
    weighted = SCALE._replace(w_distance=2.0, w_azimuth=0.0, w_threat=3.0)
    assert potential(2500.0, 1.0, front, weighted) == pytest.approx(0.75**2 - 1.5 * 0.8**2)
    # f_norm is 1 at the minimum, 0 at the maximum and clipped beyond it
    assert potential(0.0, 0.0, EMPTY, SCALE) == pytest.approx(1.0)
    clipped = tuple(closeness(d, SENSOR) for d in (0.0, 5000.0, 9000.0))
    assert potential(30_000.0, math.pi, clipped, SCALE) == pytest.approx(-0.5)


def test_closeness_over_the_sensor_range_or_the_threat_radii() -> None:
    assert SENSOR == (0.0, 5000.0)
    influence = SCALE._replace(threat_range="influence").threat_bounds(600.0, 2000.0)
    assert influence == (600.0, 2000.0)
    assert [closeness(d, influence) for d in (0.0, 600.0, 1300.0, 2000.0, 4000.0)] == pytest.approx([1, 1, 0.5, 0, 0])
    assert [closeness(d, SENSOR) for d in (0.0, 1000.0, 2500.0, 5000.0, 6000.0)] == pytest.approx([1, 0.8, 0.5, 0, 0])


def test_potential_rises_towards_the_target_and_falls_towards_threats() -> None:
    assert potential(1000.0, 0.0, EMPTY, SCALE) > potential(5000.0, 0.0, EMPTY, SCALE)
    assert potential(5000.0, 0.1, EMPTY, SCALE) > potential(5000.0, 1.0, EMPTY, SCALE)
    assert potential(5000.0, 0.0, (0.0, closeness(800.0, SENSOR), 0.0), SCALE) < potential(5000.0, 0.0, EMPTY, SCALE)


BASE = EventInputs(los_locked=False, closing=False, detected_mask=0b011, front_mask=0b001)
FLIPS = {  # event -> the input one step later where exactly that event's condition becomes true
    "los_lock_in": BASE._replace(los_locked=True),
    "approach": BASE._replace(closing=True),
    "front_threat_gone": BASE._replace(front_mask=0b000),  # threat 0 left the front sector, still seen
    "fewer_threats": BASE._replace(detected_mask=0b001),  # threat 1 (not in front) went out of sight
    "los_unlock": None,  # from a locked state, see below
    "new_threat": BASE._replace(detected_mask=0b111),
}


def _flip(name: str) -> tuple[EventInputs, EventInputs]:
    if name == "los_unlock":
        return BASE._replace(los_locked=True), BASE
    return BASE, FLIPS[name]


@pytest.mark.parametrize("name", EVENT_NAMES)
def test_each_event_detects_only_its_own_flip(name: str) -> None:
    before, after = _flip(name)
    fired = dict(zip(EVENT_NAMES, fired_events(before, after)))
    assert fired == {n: n == name for n in EVENT_NAMES}
    assert not any(fired_events(after, after))  # holding the new state is not an event


@pytest.mark.parametrize("name", EVENT_NAMES)
def test_each_event_pays_on_its_flip_step_then_decays_exponentially(name: str) -> None:
    reward = Reward()
    r_j = getattr(reward.events, name)
    before, after = _flip(name)
    model = RewardModel(reward)
    model.reset(0.0, before)
    flip_step = 4
    for step in range(1, 10):
        _, terms = model.step(0.0, before if step < flip_step else after, None)
        t = step - flip_step
        assert terms[name] == (0.0 if t < 0 else r_j * math.exp(-t))
        for other in EVENT_NAMES:
            if other != name:
                assert terms[other] == 0.0


def test_event_decay_rate_comes_from_the_scenario() -> None:
    model = RewardModel(Reward(event_decay=0.5))
    model.reset(0.0, BASE)
    model.step(0.0, FLIPS["approach"], None)
    _, terms = model.step(0.0, FLIPS["approach"], None)
    assert terms["approach"] == pytest.approx(math.exp(-0.5))


def test_basic_reward_per_outcome() -> None:
    model = RewardModel(Reward())
    for outcome, value in (("success", 10.0), ("failure", -1.0), ("takeover", -1.0), (None, 0.0)):
        model.reset(0.0, BASE)
        total, terms = model.step(0.0, BASE, outcome)
        assert terms["basic"] == value and total == value


@pytest.mark.parametrize("threat_range", ["sensor", "influence"])
def test_potential_shaping_telescopes_over_a_real_episode(threat_range: str, tmp_path) -> None:
    env = LRGDEEnv(write_scenario(tmp_path, {"reward": {"potential": {"threat_range": threat_range}}}))
    policy = ScriptedGuidance.for_env(env)
    gamma = env.scenario.reward.gamma
    (obs, info0), steps = rollout(env, lambda o, i: policy.act(o, i), seed=3)
    shaped = [info["reward_terms"]["potential"] for *_, info in steps]
    discounted = sum(gamma**t * f for t, f in enumerate(shaped))
    phi_end, phi_start = potential_of(env, steps[-1][4]), potential_of(env, info0)
    assert discounted == pytest.approx(gamma ** len(steps) * phi_end - phi_start, abs=1e-9)
    for (_, reward, *_, info) in steps:  # the reward is exactly the sum of its terms
        assert reward == pytest.approx(sum(info["reward_terms"].values()), abs=1e-12)
    env.close()
