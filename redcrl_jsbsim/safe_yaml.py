"""The one reader of user YAML: bounded size, UTF-8, no aliases, every problem a ConfigError.

PyYAML's ``safe_load`` never runs code, but it expands aliases: a few hundred
bytes of nested anchors (a "billion laughs" file) become gigabytes in memory.
Scenario, aircraft and config files have no use for anchors, so an alias is
refused with the line it is on; so are keys given twice, files above
:data:`MAX_BYTES`, bytes that are not UTF-8 and nesting deep enough to exhaust
the parser's recursion.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from redcrl_jsbsim.errors import ConfigError

MAX_BYTES = 1 << 20
"""Largest YAML/JSON file read (1 MiB; the shipped files are a few kB)."""


class _NoAliasLoader(yaml.SafeLoader):
    """SafeLoader that refuses ``*alias`` (and so ``<<: *merge``) references."""

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(None, None, "aliases (*name) are not allowed", event.start_mark)
        return super().compose_node(parent, index)

    def construct_mapping(self, node: Any, deep: bool = False) -> Any:
        """A key given twice is an error (PyYAML would keep the last one without a word)."""
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                duplicate = key in seen
                seen.add(key)
            except TypeError:  # an unhashable key: the base class reports it
                break
            if duplicate:
                raise yaml.constructor.ConstructorError(None, None, f"each key once; {key!r} appears twice",
                                                        key_node.start_mark)
        return super().construct_mapping(node, deep=deep)


def read_text(path: str | Path, what: str = "file") -> str:
    """The UTF-8 text of ``path``, at most :data:`MAX_BYTES` (ConfigError naming the file otherwise)."""
    path = Path(path)
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise ConfigError(path, None, f"a {what}; no such file") from None
    except OSError as exc:
        raise ConfigError(path, None, f"a readable {what} ({exc.strerror or exc})") from None
    if len(data) > MAX_BYTES:
        raise ConfigError(path, None, f"a {what} of at most {MAX_BYTES // 1024} KiB")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(path, None, f"a UTF-8 text {what} (byte {exc.start} is not UTF-8)") from None


def parse_yaml(text: str, source: str | Path | None) -> Any:
    """Parse YAML text (no aliases); ConfigError with the line and column of the problem."""
    try:
        return yaml.load(text, Loader=_NoAliasLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(source, None, f"valid YAML; {problem}{where}") from None
    except RecursionError:
        raise ConfigError(source, None, "YAML nested less deeply") from None


def read_yaml(path: str | Path, what: str = "YAML file") -> Any:
    """:func:`read_text` then :func:`parse_yaml`; ``.json`` files are parsed as JSON (same limits)."""
    text = read_text(path, what)
    if Path(path).suffix.lower() != ".json":
        return parse_yaml(text, path)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ConfigError(path, None, f"valid JSON; {exc.msg} at line {exc.lineno}, column {exc.colno}") from None
    except RecursionError:
        raise ConfigError(path, None, "JSON nested less deeply") from None


def read_mapping(path: str | Path, what: str, allow_empty: bool = False) -> dict[str, Any]:
    """:func:`read_yaml` of a ``what`` file ("scenario", "config", ...) that must hold a mapping with text keys
    (an empty file is ``{}`` if ``allow_empty``)."""
    data = read_yaml(path, f"{what} file")
    if data is None and allow_empty:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(path, None, f"a YAML mapping of {what} keys, got {type(data).__name__}")
    bad = next((k for k in data if not isinstance(k, str)), None)
    if bad is not None:
        raise ConfigError(path, None, f"keys that are names (text), got {bad!r}")
    return data
