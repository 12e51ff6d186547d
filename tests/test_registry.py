"""Component registries: every name a config field allows is registered, an unknown name is a ConfigError
listing the known ones, and a registration outside the field's names or twice is refused."""

from __future__ import annotations

import dataclasses
import typing

import pytest

from redcrl_jsbsim.agent.config import AgentConfig, NetworkKind
from redcrl_jsbsim.agent.learners import LEARNERS
from redcrl_jsbsim.agent.networks import ACTORS, CRITICS, build_actor
from redcrl_jsbsim.agent.parts import CURRICULA, LAMBDA_MODES, NOISES, REPLAYS, build_noise, build_replay
from redcrl_jsbsim.agent.registry import Registry
from redcrl_jsbsim.agent.td3 import LOSSES, OPTIMIZERS
from redcrl_jsbsim.errors import ConfigError

REGISTRIES = (LEARNERS, ACTORS, CRITICS, REPLAYS, NOISES, CURRICULA, LAMBDA_MODES, OPTIMIZERS, LOSSES)


@pytest.mark.parametrize("registry", REGISTRIES, ids=lambda r: r.field)
def test_every_allowed_name_is_registered(registry: Registry) -> None:
    hint = typing.get_type_hints(AgentConfig)[registry.field]
    assert set(registry.names) == set(typing.get_args(hint)) == set(registry.allowed)


@pytest.mark.parametrize("field, build, registry", [
    ("network", lambda c: build_actor(c, 11, 1), ACTORS), ("replay", lambda c: build_replay(c, 11, 1), REPLAYS),
    ("noise", lambda c: build_noise(c, 1), NOISES)], ids=["network", "replay", "noise"])
def test_unknown_name_lists_the_known_ones(field, build, registry) -> None:
    """A config that slipped past apply_overrides (built directly) still fails at the lookup, clearly."""
    with pytest.raises(ConfigError) as info:
        build(dataclasses.replace(AgentConfig(), **{field: "nonesuch"}))
    assert info.value.field == field and "got 'nonesuch'" in info.value.expected
    assert all(known in info.value.expected for known in registry.names)


def test_lookup_error_names_source_and_every_known_name() -> None:
    with pytest.raises(ConfigError) as info:
        LEARNERS.get("nonesuch", "cfg.yaml")
    assert info.value.field == "learner" and info.value.source == "cfg.yaml"
    assert str(info.value).count("td3") == 1 and "got 'nonesuch'" in str(info.value)


def test_registration_outside_the_field_names_or_twice_is_refused() -> None:
    registry: Registry[int] = Registry("network", NetworkKind)
    registry.add("mlp", 1)
    with pytest.raises(ValueError, match="twice"):
        registry.add("mlp", 2)
    with pytest.raises(ValueError, match="not one of"):
        registry.register("transformer")(3)
    assert registry.get("mlp") == 1 and registry.names == ("mlp",)
