"""Read a scenario YAML file into a validated :class:`Scenario`, or fail with a ConfigError.

A file may start from another one with ``base: other.yaml`` (relative to the
file) and override only what differs: mappings merge key by key, anything else
replaces. That keeps the threat-count sweep from copying the default layout.
"""

from __future__ import annotations

import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.paths import SCENARIOS_DIR, named_file
from redcrl_jsbsim.safe_yaml import read_mapping
from redcrl_jsbsim.scenario.checks import check_scenario
from redcrl_jsbsim.scenario.schema import Scenario

SCENARIO_SUFFIXES = (".yaml", ".yml")


def resolve_scenario_path(name_or_path: str | Path) -> Path:
    """A path as given, or a bare name such as ``lrgde_quick`` looked up in the scenarios folder (see paths)."""
    return named_file(name_or_path, SCENARIOS_DIR, "scenario YAML files", SCENARIO_SUFFIXES)


def load_scenario(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None) -> Scenario:
    """Load, merge ``base`` files, validate and check a scenario; remember where it came from.

    ``overrides`` maps dotted keys (``atmosphere.wind.speed_mps``) to values laid over the file
    before validation (what ``evaluate.py --sweep`` varies); errors still name the file and field.
    """
    path = resolve_scenario_path(name_or_path)
    data = _read_merged(path, ())
    for key, value in (overrides or {}).items():
        nested: Any = value
        for part in reversed(key.split(".")):
            nested = {part: nested}
        data = deep_merge(data, nested)
    scenario = validate_scenario(data, path)
    scenario._source = path
    return scenario


def validate_scenario(data: Any, source: str | Path) -> Scenario:
    """A scenario from already-read data (a file's mapping, a recording's embedded copy), fully checked."""
    if not isinstance(data, dict):
        raise ConfigError(source, None, f"a mapping of scenario sections, got {type(data).__name__}")
    try:
        scenario = Scenario.model_validate(data)
    except ValidationError as exc:
        raise _config_error(Path(source), exc, data) from None
    check_scenario(scenario, source)
    return scenario


def _read_merged(path: Path, chain: tuple[Path, ...]) -> dict[str, Any]:
    resolved = path.resolve()
    if resolved in chain:
        cycle = " -> ".join(p.name for p in (*chain, resolved))
        raise ConfigError(path, "base", f"a base chain without cycles, got {cycle}")
    data = read_mapping(path, "scenario")
    base = data.pop("base", None)
    if base is None:
        return data
    if not isinstance(base, str) or not base:
        raise ConfigError(path, "base", f"a scenario file name (string), got {base!r}")
    base_path = path.parent / base
    if not base_path.exists():
        raise ConfigError(path, "base", f"an existing scenario file, {base_path} does not exist")
    return deep_merge(_read_merged(base_path, (*chain, resolved)), data)


def deep_merge(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``override`` laid over it, mapping by mapping (how ``base:`` files combine)."""
    merged = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = value
    return merged


def _config_error(path: Path, exc: ValidationError, data: dict[str, Any]) -> ConfigError:
    """The first schema error as (file, dotted field path, expected); later ones are counted."""
    errors = exc.errors(include_url=False)
    first = errors[0]
    field, model = _field_path(first["loc"], data)
    if first["type"] == "extra_forbidden":
        allowed = sorted(model.model_fields) if model is not None else []
        expected = "a known key" + (f" (one of: {', '.join(allowed)})" if allowed else "") + "; unknown key"
    elif first["type"] == "missing":
        expected = "this required field; it is missing"
    elif first["type"] == "value_error":
        expected = str(first["ctx"]["error"])
    else:
        expected = f"{first['msg']}, got {_short(first.get('input'))}"
    if len(errors) > 1:
        expected += f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})"
    return ConfigError(path, field or None, expected)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _field_path(loc: tuple[Any, ...], data: Any) -> tuple[str, type[BaseModel] | None]:
    """Dotted path of ``loc`` (without pydantic's union tags) and the model owning its last key."""
    parts: list[str] = []
    node: Any = data
    model: type[BaseModel] | None = Scenario
    owner: type[BaseModel] | None = Scenario
    for item in loc:
        if isinstance(item, int):
            parts[-1:] = [f"{parts[-1]}[{item}]"] if parts else [f"[{item}]"]
            node = node[item] if isinstance(node, (list, tuple)) and item < len(node) else None
            model = None
            continue
        if isinstance(node, dict) and item not in node and node.get("kind") == item:
            continue  # pydantic names the chosen union member; the file has no such key
        owner = model
        parts.append(str(item))
        node = node.get(item) if isinstance(node, dict) else None
        model = _submodel(owner, str(item), node)
    return ".".join(parts), owner


def _submodel(model: type[BaseModel] | None, key: str, node: Any) -> type[BaseModel] | None:
    """The model class of ``model.key`` for the value ``node`` (picking a union member by ``kind``)."""
    if model is None or key not in model.model_fields:
        return None
    candidates = _model_classes(model.model_fields[key].annotation)
    if len(candidates) > 1 and isinstance(node, dict):
        kind = node.get("kind")
        for candidate in candidates:
            field = candidate.model_fields.get("kind")
            if field is not None and kind in typing.get_args(field.annotation):
                return candidate
        return None
    return candidates[0] if len(candidates) == 1 else None


def _model_classes(annotation: Any) -> list[type[BaseModel]]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _model_classes(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for arg in typing.get_args(annotation) for m in _model_classes(arg)]
    return []
