"""The reward's readings of the spec (scenario ``reward.events_scope``, ``front_gone_on`` and
``zero_terminal_potential``): which threats events 3, 4 and 6 count, when event 3 fires, and Phi(s_T)."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import pytest
import torch

from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.env.reward import EVENT_NAMES, EventInputs, RewardModel
from redcrl_jsbsim.env.sensing import FRONT, Sensor
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.scenario import load_scenario
from redcrl_jsbsim.scenario.schema import Reward
from agent_support import load_script, run_cli
from lrgde_support import potential_of, rollout, write_scenario

SENSOR = Sensor(5000.0)  # left [-90, -30), front [-30, 30], right (30, 90] degrees
AHEAD, RIGHT, LEFT = 0.0, math.radians(45), math.radians(-60)
SCOPES = ("field_of_view", "observed")


def fired(before: list, after: list, scope: str, front_gone_on: str = "left_front") -> set[str]:
    """Events the reward pays on the step from the sensor hits ``before`` to ``after`` ((index, m, rad) each)."""
    reward = Reward(events_scope=scope, front_gone_on=front_gone_on)
    model = RewardModel(reward)

    def inputs(hits: list) -> EventInputs:
        return EventInputs(False, False, *SENSOR.pick(hits).event_masks(scope == "observed"))

    model.reset(0.0, inputs(before))
    _, terms = model.step(0.0, inputs(after), None)
    return {name for name in EVENT_NAMES if terms[name] == getattr(reward.events, name)}


@pytest.mark.parametrize("scope", SCOPES)
def test_event_3_on_a_front_threat_moving_to_a_side_sector_while_still_detected(scope: str) -> None:
    front, side, gone = [(0, 2000.0, AHEAD)], [(0, 2000.0, RIGHT)], []
    assert fired(front, side, scope) == {"front_threat_gone"}  # today: leaving the front sector is enough
    assert fired(front, side, scope, "undetected") == set()  # spec: it is still detected
    assert fired(front, gone, scope, "undetected") == {"front_threat_gone", "fewer_threats"}


def test_event_3_counts_a_front_threat_hidden_behind_a_nearer_one_as_gone_only_when_observed() -> None:
    before = [(0, 2000.0, AHEAD), (1, 1000.0, RIGHT)]
    after = [(0, 2000.0, RIGHT), (1, 1000.0, RIGHT)]  # threat 0 joins the right sector, behind threat 1
    assert fired(before, after, "field_of_view", "undetected") == set()
    assert fired(before, after, "observed", "undetected") == {"front_threat_gone", "fewer_threats"}


def test_event_6_a_farther_threat_entering_an_occupied_sector_is_new_only_in_the_field_of_view() -> None:
    near = [(0, 1000.0, LEFT)]
    assert fired(near, near + [(1, 4000.0, LEFT)], "field_of_view") == {"new_threat"}
    assert fired(near, near + [(1, 4000.0, LEFT)], "observed") == set()  # still hidden behind threat 0
    assert fired(near, near + [(1, 500.0, LEFT)], "observed") == {"new_threat"}  # nearer: it is observed now


def test_event_4_losing_the_hidden_threat_of_a_sector_is_fewer_only_in_the_field_of_view() -> None:
    two = [(0, 1000.0, LEFT), (1, 4000.0, LEFT)]
    assert fired(two, two[:1], "field_of_view") == {"fewer_threats"}
    assert fired(two, two[:1], "observed") == set()
    assert fired(two, two[1:], "observed") == {"new_threat"}  # threat 1 shows instead: still one observed
    assert fired(two, [], "observed") == {"fewer_threats"}


def _fires(steps: list, name: str) -> list[bool]:
    return [info["reward_terms"][name] in (1.0, -1.0) for *_, info in steps]


def test_observed_events_follow_the_observed_sectors_over_a_real_episode(tmp_path: Path) -> None:
    line_up = {"threats": {"lateral_offset_m": 0}, "uav": {"heading_offset_deg": 0}}  # both threats dead ahead
    counts = {}
    for scope in SCOPES:
        env = LRGDEEnv(write_scenario(tmp_path, {**line_up, "reward": {"events_scope": scope,
                                                                       "front_gone_on": "undetected"}}))
        policy = ScriptedGuidance.for_env(env)
        (_, info0), steps = rollout(env, policy.act, seed=0)
        env.close()
        counts[scope] = [sum(_fires(steps, name)) for name in EVENT_NAMES]
    sectors = [info0["sectors"]] + [info["sectors"] for *_, info in steps]  # of the observed run, the last one
    seen = [{i for i in s if i >= 0} for s in sectors]
    assert _fires(steps, "new_threat") == [bool(b - a) for a, b in zip(seen, seen[1:])]
    assert _fires(steps, "fewer_threats") == [len(b) < len(a) for a, b in zip(seen, seen[1:])]
    assert _fires(steps, "front_threat_gone") == [s[FRONT] >= 0 and s[FRONT] not in b
                                                   for s, b in zip(sectors, seen[1:])]
    assert counts["observed"] != counts["field_of_view"]  # the threat hidden behind the first one counts there


@pytest.mark.parametrize("zero", [False, True])
def test_undiscounted_shaping_sums_to_minus_phi0_only_with_the_terminal_potential_zeroed(zero: bool,
                                                                                        tmp_path: Path) -> None:
    env = LRGDEEnv(write_scenario(tmp_path, {"reward": {"gamma": 1.0, "zero_terminal_potential": zero}}))
    (_, info0), steps = rollout(env, ScriptedGuidance.for_env(env).act, seed=3)
    assert steps[-1][2] and not steps[-1][3]  # terminated
    total = sum(info["reward_terms"]["potential"] for *_, info in steps)
    phi_end, phi_start = potential_of(env, steps[-1][4]), potential_of(env, info0)
    env.close()
    assert abs(phi_end) > 0.5  # else the two readings could not be told apart
    assert total == pytest.approx(-phi_start + (0.0 if zero else phi_end), abs=1e-9)


def test_a_truncated_episode_keeps_its_final_potential(tmp_path: Path) -> None:
    env = LRGDEEnv(write_scenario(tmp_path, {"timing": {"time_limit_s": 3},
                                             "reward": {"gamma": 1.0, "zero_terminal_potential": True}}))
    (_, info0), steps = rollout(env, ScriptedGuidance.for_env(env).act, seed=3)
    assert steps[-1][3] and not steps[-1][2]  # truncated: the learner bootstraps from s_T, so Phi(s_T) stays
    total = sum(info["reward_terms"]["potential"] for *_, info in steps)
    assert total == pytest.approx(potential_of(env, steps[-1][4]) - potential_of(env, info0), abs=1e-9)
    env.close()


def test_the_spec_variant_sets_all_three_readings() -> None:
    reward = load_scenario("lrgde_quick_spec_events").reward
    assert (reward.events_scope, reward.front_gone_on, reward.zero_terminal_potential) == ("observed", "undetected",
                                                                                           True)
    assert load_scenario("lrgde_quick").reward == Reward(**{**reward.model_dump(), "events_scope": "field_of_view",
                                                            "front_gone_on": "left_front",
                                                            "zero_terminal_potential": False})


def test_the_readings_at_their_old_values_keep_the_content_hash(tmp_path: Path) -> None:
    """Checkpoints and the shipped policies' cards from before the readings existed still match lrgde_quick."""
    trained_on = torch.load(PROJECT_ROOT / "policies" / "td3_lrgde_quick.pt", weights_only=True)["card"]
    digest = trained_on["scenario_sha256"]
    assert load_scenario("lrgde_quick").content_sha256() == digest
    old = {"events_scope": "field_of_view", "front_gone_on": "left_front", "zero_terminal_potential": False}
    assert load_scenario(write_scenario(tmp_path, {"reward": old})).content_sha256() == digest
    new = {"events_scope": "observed", "front_gone_on": "undetected", "zero_terminal_potential": True}
    for key, value in new.items():
        assert load_scenario(write_scenario(tmp_path, {"reward": {key: value}})).content_sha256() != digest


@pytest.mark.parametrize("key, value, words", [("events_scope", "all", "'field_of_view' or 'observed'"),
                                               ("front_gone_on", "behind", "'left_front' or 'undetected'"),
                                               ("zero_terminal_potential", "yes", "valid boolean"),
                                               ("zero_terminal_potential", 1, "valid boolean")])
def test_a_bad_reading_is_one_error_naming_file_and_field(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                          key: str, value: object, words: str) -> None:
    bad = write_scenario(tmp_path, {"reward": {key: value}}, filename="bad.yaml")
    code, err = run_cli(load_script("evaluate").main, ["--scenario", str(bad), "--episodes", "1", "--no-progress"],
                        capsys)
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1 and lines[0].startswith(f"error: {bad}: reward.{key}: ") and words in err


def test_the_reward_terms_example_counts_the_fires_it_prints(capsys: pytest.CaptureFixture[str]) -> None:
    spec = importlib.util.spec_from_file_location("reward_terms", PROJECT_ROOT / "examples" / "reward_terms.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)  # type: ignore[union-attr]
    assert example.main(["--scenario", "lrgde_quick", "--episodes", "2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "lrgde_quick, scripted, seeds 0..1"
    fires = dict(item.split() for item in lines[3].removeprefix("fires per episode: ").split(", "))
    env = LRGDEEnv("lrgde_quick")
    steps = [step for seed in (0, 1) for step in rollout(env, ScriptedGuidance.for_env(env).act, seed=seed)[1]]
    env.close()
    counted = [sum(_fires(steps, name)) for name in EVENT_NAMES]
    assert [float(fires[name]) for name in EVENT_NAMES] == [c / 2 for c in counted] and sum(counted) > 0
    assert example.main(["--scenario", "no_such_scenario"]) == 2
    assert capsys.readouterr().err.startswith("error: ")
