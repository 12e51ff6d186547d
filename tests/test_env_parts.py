"""Reward terms and termination conditions chosen by the scenario (``reward.terms``, ``termination.conditions``):
a term or a condition left out changes a real episode accordingly, the default lists change nothing, and an
unknown name is one error line (exit 2)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.env.reward_terms import TERM_NAMES, TERMS
from redcrl_jsbsim.env.termination import CONDITIONS, DEFAULT_CONDITIONS, REASONS
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.scenario import load_scenario
from agent_support import load_script, run_cli
from lrgde_support import rollout, write_scenario


def _episode(path: str | Path, act=None, seed: int = 0) -> list[tuple]:
    """Every step of one episode as comparable values: obs bytes, reward bits, flags, reason, terms."""
    env = LRGDEEnv(path)
    (obs0, info0), steps = rollout(env, act or ScriptedGuidance.for_env(env).act, seed=seed)
    env.close()
    return [(obs0.tobytes(), info0["reward_terms"])] + [
        (obs.tobytes(), float(reward).hex(), terminated, truncated, info["reason"], info["threat_index"],
         {name: float(value).hex() for name, value in info["reward_terms"].items()})
        for obs, reward, terminated, truncated, info in steps]


def test_the_default_lists_written_out_in_any_order_fly_the_same_episode_bit_for_bit(tmp_path: Path) -> None:
    assert list(TERMS) == list(TERM_NAMES) and list(CONDITIONS) == list(DEFAULT_CONDITIONS)
    assert {cls.reason for cls in CONDITIONS.values()} <= set(REASONS)
    explicit = write_scenario(tmp_path, {"reward": {"terms": list(reversed(TERM_NAMES))},
                                         "termination": {"conditions": list(reversed(DEFAULT_CONDITIONS))}})
    for seed in (0, 2):  # a success and a threat hit
        flown = _episode(explicit, seed=seed)
        assert flown == _episode("lrgde_quick", seed=seed)
        assert list(flown[-1][6]) == list(TERM_NAMES)  # the table's order, not the file's


def test_events_left_out_pay_nothing_and_leave_the_flight_alone(tmp_path: Path) -> None:
    without_events = _episode(write_scenario(tmp_path, {"reward": {"terms": ["potential", "basic"]}}))
    full = _episode("lrgde_quick")
    assert [step[:1] + step[2:6] for step in without_events] == [step[:1] + step[2:6] for step in full]
    assert without_events[0][1] == {"basic": 0.0, "potential": 0.0}
    for kept, every in zip(without_events[1:], full[1:]):
        assert kept[6] == {name: every[6][name] for name in ("basic", "potential")}
        assert float.fromhex(kept[1]) == float.fromhex(kept[6]["basic"]) + float.fromhex(kept[6]["potential"])
    assert any(float.fromhex(a[1]) != float.fromhex(b[1]) for a, b in zip(without_events[1:], full[1:]))


def test_without_left_zone_an_episode_flies_on_out_of_the_zone_to_its_time_limit(tmp_path: Path) -> None:
    away = {"uav": {"heading_offset_deg": 180}, "threats": {"count": 0}}
    straight = lambda obs, info: np.zeros(1, dtype=np.float32)  # noqa: E731
    zone = _episode(write_scenario(tmp_path, away), straight, seed=2)
    assert zone[-1][4] == "left_zone"
    left_at = len(zone) - 1
    limit_s = (left_at + 30) / 10  # 30 decisions after it left the zone
    free = write_scenario(tmp_path, {**away, "timing": {"time_limit_s": limit_s},
                                     "termination": {"conditions": ["threat", "success", "altitude",
                                                                    "out_of_envelope"]}})
    env = LRGDEEnv(free)
    _, steps = rollout(env, straight, seed=2)
    half = env.scenario.zone.size_m[0] / 2
    snap = env.snapshot()
    env.close()
    assert len(steps) == left_at + 30 and steps[-1][4]["reason"] == "time_limit" and steps[-1][3]
    assert all(info["reason"] is None for *_, info in steps[:-1])
    assert max(abs(snap.uav_e_m), abs(snap.uav_n_m)) > half
    assert [s[0].tobytes() for s in steps[:left_at]] == [s[0] for s in zone[1:]]  # the same flight till then


def test_the_default_lists_keep_the_content_hash(tmp_path: Path) -> None:
    digest = load_scenario("lrgde_quick").content_sha256()
    assert load_scenario(write_scenario(tmp_path, {"reward": {"terms": None},
                                                   "termination": {"conditions": None}})).content_sha256() == digest
    assert load_scenario(write_scenario(tmp_path, {"reward": {"terms": ["basic"]}})).content_sha256() != digest


@pytest.mark.parametrize("section, key, names, field, words", [
    ("reward", "terms", ["basic", "potental"], "reward.terms[1]", "one of " + ", ".join(TERMS) + ", got 'potental'"),
    ("termination", "conditions", ["sucess"], "termination.conditions[0]",
     "one of " + ", ".join(CONDITIONS) + ", got 'sucess'"),
    ("termination", "conditions", ["threat", "threat"], "termination.conditions[1]", "each name once"),
])
def test_an_unknown_name_is_one_error_naming_file_field_and_the_known_names(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], section: str, key: str, names: list, field: str,
        words: str) -> None:
    bad = write_scenario(tmp_path, {section: {key: names}}, filename="bad.yaml")
    code, err = run_cli(load_script("evaluate").main, ["--scenario", str(bad), "--episodes", "1", "--no-progress"],
                        capsys)
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1 and lines[0].startswith(f"error: {bad}: {field}: ") and words in err


def test_a_reset_onto_a_scenario_with_an_unknown_name_changes_nothing(tmp_path: Path) -> None:
    env = LRGDEEnv("lrgde_quick")
    bad = write_scenario(tmp_path, {"reward": {"terms": ["basic", "bonus"]}})
    with pytest.raises(ConfigError, match=r"reward\.terms\[1\]: one of basic, potential, .*got 'bonus'"):
        env.reset(seed=0, options={"scenario": bad})
    assert env.scenario.name == "lrgde_quick" and set(env.reset(seed=0)[1]["reward_terms"]) == set(TERM_NAMES)
    env.close()
