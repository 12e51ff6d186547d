"""Still air and perfect sensors are the defaults: lrgde_quick flies exactly as before moving air existed.

The fixture was recorded on main (a68b793) before the atmosphere and sensor-error sections were added; it also
pins the reward's default readings of the spec (``events_scope: field_of_view``, ``front_gone_on: left_front``,
``zero_terminal_potential: false``), which lrgde_quick keeps.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.episodes import iter_episodes

FIXTURE = Path(__file__).parent / "data" / "lrgde_quick_scripted_seeds_0_99.json"


@pytest.mark.parametrize("episodes", [30, pytest.param(100, marks=pytest.mark.slow)])
def test_lrgde_quick_scripted_seeds_0_to_99_are_bit_identical_to_before(episodes: int) -> None:
    """The default run checks seeds 0..29 (about 6 s), ``-m slow`` all 100."""
    recorded = json.loads(FIXTURE.read_text())["episodes"][:episodes]
    env = LRGDEEnv("lrgde_quick")
    flown = [[r.seed, r.reason, r.steps, float(r.episode_return).hex(), float(r.final_distance_m).hex()]
             for r in iter_episodes(env, ScriptedGuidance.for_env(env), episodes, seed=0, progress=False)]
    env.close()
    assert flown == recorded
