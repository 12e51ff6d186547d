"""Prioritized replay's exponent is ``priority_exponent``; the old key ``alpha`` (config files, flags,
checkpoints and config.yaml written before the rename) still loads under the new name."""

from __future__ import annotations

from pathlib import Path

import pytest

from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides
from redcrl_jsbsim.agent.parts import build_replay
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.training.resume import check_matches


def test_old_key_sets_the_new_field_and_reaches_the_buffer() -> None:
    config = apply_overrides(AgentConfig(), {"alpha": 0.7, "replay": "prioritized", "buffer_size": 100})
    assert config.priority_exponent == 0.7 and "alpha" not in config.to_dict()
    assert build_replay(config, 3, 1).alpha == 0.7


def test_old_and_new_key_together_is_an_error() -> None:
    with pytest.raises(ConfigError, match="old name of 'priority_exponent'"):
        apply_overrides(AgentConfig(), {"alpha": 0.5, "priority_exponent": 0.5}, "cfg.yaml")
    with pytest.raises(ConfigError, match="priority_exponent: a number in"):
        apply_overrides(AgentConfig(), {"alpha": -1.0})


def test_resume_of_a_run_started_before_the_rename() -> None:
    """config.yaml has ``alpha`` and lacks later fields; the checkpoint a resumed run wrote has the new keys."""
    old_yaml = {k: v for k, v in AgentConfig().to_dict().items() if k not in ("priority_exponent", "learner")}
    old_yaml |= {"alpha": 0.3, "algo": "redcrl", "seed": 0, "scenario": "lrgde_quick"}
    state = {"algo": "redcrl", "run": {"seed": 0, "scenario": "lrgde_quick"}, "config": AgentConfig().to_dict()}
    check_matches(old_yaml, Path("config.yaml"), state, Path("latest.pt"))
    check_matches(old_yaml, Path("config.yaml"), {**state, "config": {**old_yaml}}, Path("latest.pt"))
    for changed in ({"priority_exponent": 0.5}, {"learner": "other"}, {"unknown_key": 1}):
        with pytest.raises(ConfigError, match=next(iter(changed))):
            check_matches(old_yaml, Path("config.yaml"), {**state, "config": {**state["config"], **changed}},
                          Path("latest.pt"))
