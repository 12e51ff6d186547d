"""Registries: a config's kind names (``network: blpn``, ``replay: mfte``, ...) mapped onto what builds them.

Each component kind has one :class:`Registry`, declared next to the
:class:`~redcrl_jsbsim.agent.config.AgentConfig` field whose names it serves, and
filled where the components are defined, with the :meth:`Registry.register`
decorator or :meth:`Registry.add`. Looking up a name nobody registered is a
:class:`~redcrl_jsbsim.errors.ConfigError` that lists the known names, and a
registration must use a name the config field's ``Literal`` allows, so the
config's type and the registry cannot drift apart (tests/test_registry.py
checks that every allowed name has a registration).
"""

from __future__ import annotations

import typing
from collections.abc import Callable
from pathlib import Path
from typing import Any, Generic, TypeVar

from redcrl_jsbsim.errors import ConfigError

T = TypeVar("T")


class Registry(Generic[T]):
    """Name -> component (a class or a factory) for the config field ``field``, whose names ``kinds`` lists
    (the field's ``Literal``)."""

    def __init__(self, field: str, kinds: Any) -> None:
        self.field = field
        self.allowed: tuple[str, ...] = typing.get_args(kinds)
        self._entries: dict[str, T] = {}

    @property
    def names(self) -> tuple[str, ...]:
        """The registered names, in registration order."""
        return tuple(self._entries)

    def add(self, name: str, entry: T) -> T:
        """Register ``entry`` under ``name`` (one of the field's allowed names, not yet taken); returns it."""
        if name not in self.allowed:
            raise ValueError(f"{self.field}: {name!r} is not one of the config's names {self.allowed}")
        if name in self._entries:
            raise ValueError(f"{self.field}: {name!r} is registered twice")
        self._entries[name] = entry
        return entry

    def register(self, name: str) -> Callable[[T], T]:
        """Decorator form of :meth:`add`."""
        return lambda entry: self.add(name, entry)

    def get(self, name: str, source: str | Path | None = None) -> T:
        """The component registered as ``name``; a ConfigError naming ``source`` and the known names if none is."""
        try:
            return self._entries[name]
        except (KeyError, TypeError):
            raise ConfigError(source, self.field, f"one of {', '.join(self.names)}, got {name!r}") from None
