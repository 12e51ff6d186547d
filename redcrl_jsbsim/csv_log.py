"""A CSV file of fixed columns that grows a row at a time: a training run's episodes.csv and validation.csv, an
evaluation's episodes.csv."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from redcrl_jsbsim.atomic import append_durably, write_atomically
from redcrl_jsbsim.errors import ConfigError


class CsvLog:
    """A CSV file of fixed columns that grows a row at a time (episodes.csv, validation.csv)."""

    def __init__(self, path: Path, fields: Sequence[str]) -> None:
        self.path = path
        self.fields = tuple(fields)

    def read(self) -> list[dict[str, str]]:
        """The rows as written (strings); [] when absent."""
        if not self.path.is_file():
            return []
        try:
            with open(self.path, newline="", encoding="utf-8") as f:
                return list(csv.DictReader(f))
        except (OSError, UnicodeDecodeError, csv.Error) as exc:
            raise ConfigError(self.path, None, f"a readable log ({exc})") from None

    def rewrite(self, rows: Sequence[dict[str, Any]]) -> None:
        """Replace the file atomically with the header and ``rows``."""
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=self.fields, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
        data = buf.getvalue().encode()
        write_atomically(self.path, lambda f: f.write(data))

    def append(self, row: dict[str, Any]) -> None:
        """One row, appended whole and fsynced (the header first when the file is new)."""
        if not self.path.is_file():
            self.rewrite([])
        buf = io.StringIO()
        csv.DictWriter(buf, fieldnames=self.fields, lineterminator="\n").writerow(row)
        append_durably(self.path, buf.getvalue().encode())
