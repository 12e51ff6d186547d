"""The errors a user sees as one line, never as a traceback.

:class:`ConfigError` is every configuration or input problem: callers (CLIs)
catch it, print its message and exit with status 2 (:func:`redcrl_jsbsim.cli.bad_input`);
the message always names the source (file), the field and what was expected, so the
user can fix the input without reading our code. :class:`WorkerFailure` is worker processes that
kept dying (status 1): the work is sound, the machine or a native library is not.
"""

from __future__ import annotations

from pathlib import Path


class ConfigError(ValueError):
    """Bad user input: a file, a field and what was expected."""

    def __init__(self, source: str | Path | None, field: str | None, expected: str) -> None:
        self.source = str(source) if source is not None else None
        self.field = field
        self.expected = expected
        where = ": ".join(part for part in (self.source, self.field) if part)
        super().__init__(f"{where}: {expected}" if where else expected)

    def __reduce__(self) -> tuple[type, tuple[str | None, str | None, str]]:
        return type(self), (self.source, self.field, self.expected)  # it crosses processes (workers, Ray)


class WorkerFailure(RuntimeError):
    """Worker processes kept dying: the same work ended its process too many times in a row."""
