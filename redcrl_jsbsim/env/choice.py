"""Parts chosen by name from a table: the scenario's reward terms and termination conditions.

Each kind of part is a plain ``dict`` (name -> class), filled where its classes are defined; the file names
the parts it wants and the table's order, not the file's, is the order they run in.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from redcrl_jsbsim.errors import ConfigError


def choose(table: Mapping[str, object], names: Sequence[str], source: str | Path | None, field: str) -> list[str]:
    """The names of ``table`` that ``names`` lists, in the table's order; a ConfigError naming ``source``,
    ``field`` and the known names for a name the table lacks, or for one listed twice."""
    for i, name in enumerate(names):
        if name not in table:
            raise ConfigError(source, f"{field}[{i}]", f"one of {', '.join(table)}, got {name!r}")
        if name in names[:i]:
            raise ConfigError(source, f"{field}[{i}]", f"each name once, got {name!r} twice")
    return [name for name in table if name in names]
