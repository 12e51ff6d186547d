"""A training run's directory: resolved config, per-episode CSV, TensorBoard log, checkpoint.

::

    RUN_DIR/config.yaml        everything needed to rerun: algo, scenario, seed, every hyper-parameter
    RUN_DIR/episodes.csv       one row per finished episode (CSV_FIELDS)
    RUN_DIR/tb/                TensorBoard event files (train/, charts/, losses/, curriculum/, replay/)
    RUN_DIR/ckpt/latest.pt     the latest checkpoint (written atomically)
    RUN_DIR/validation.csv     one row per validation (training/validation.py)
    RUN_DIR/ckpt/best.pt       the best validated policy's checkpoint (no replay) and
    RUN_DIR/best_policy.pt     its policy file, with the validation in its model card
    RUN_DIR/.lock              pid, host and command of the process using the run (redcrl_jsbsim.locking)

Checks come before writes: :func:`check_new_run_dir` refuses a directory that
cannot be created or already holds a run, before anything is written.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from redcrl_jsbsim.agent.checkpoint import checkpoint_path
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.csv_log import CsvLog
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.locking import FolderLock
from redcrl_jsbsim.safe_yaml import read_mapping

CONFIG_FILE = "config.yaml"
CSV_FILE = "episodes.csv"
TB_DIR = "tb"
CSV_FIELDS = ("episode", "return", "success_stage", "success_reported", "reason", "steps", "r_det", "stage",
              "dsr_stage", "dsr_reported", "updates", "wall_s", "policy_version")


def check_new_run_dir(path: Path) -> None:
    """ConfigError unless ``path`` is absent or an empty directory, under a writable existing directory."""
    if path.exists():
        if not path.is_dir():
            raise ConfigError(path, "--run-dir", "a directory for the run, but this is an existing file")
        if any(path.iterdir()):
            raise ConfigError(path, "--run-dir", "a new or empty directory (this one holds files; to continue "
                                                 "a run use --resume)")
    ancestor = path
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ConfigError(path, "--run-dir", f"a path that can be created, but {ancestor} is a file")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise ConfigError(path, "--run-dir", f"a writable location, but {ancestor} is not writable")


def default_run_dir(root: Path, algo: str, scenario: str, seed: int) -> Path:
    """runs/<algo>_<scenario>_seed<S>, with _2, _3... appended when taken."""
    base = root / f"{algo}_{scenario}_seed{seed}"
    candidate, n = base, 1
    while candidate.exists() and any(candidate.iterdir()):
        n += 1
        candidate = base.with_name(f"{base.name}_{n}")
    return candidate


class RunDir:
    """Paths and writers of one run directory."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.config_file = self.path / CONFIG_FILE
        self.csv_file = self.path / CSV_FILE
        self.tb_dir = self.path / TB_DIR
        self.checkpoint_file = checkpoint_path(self.path)
        self.episodes_log = CsvLog(self.csv_file, CSV_FIELDS)
        self.lock = FolderLock(self.path)
        """One process per run directory (:mod:`redcrl_jsbsim.locking`): train.py takes it (new run or ``--resume``)."""

    def create(self, resolved: dict[str, Any], lock: bool = False) -> None:
        """Make the directory (locked first with ``lock``: train.py), write its config and an empty CSV."""
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ConfigError(self.path, "--run-dir", f"a directory that can be created ({exc.strerror})") from None
        if lock:
            self.lock.acquire()
        if lock and self.config_file.exists():  # another process made a run here since the directory was checked
            self.lock.release()
            raise ConfigError(self.path, "--run-dir", "a new or empty directory (another process started a run "
                                                      "in it; to continue a run use --resume)")
        self.write_config(resolved)
        self.rewrite_csv([])

    def write_config(self, resolved: dict[str, Any]) -> None:
        text = yaml.safe_dump(resolved, sort_keys=False)
        write_atomically(self.config_file, lambda f: f.write(text.encode()))

    def read_config(self) -> dict[str, Any]:
        """config.yaml as a mapping (ConfigError naming the file if it is not one)."""
        return read_mapping(self.config_file, "config")

    def read_csv(self) -> list[dict[str, str]]:
        """The episode rows as written (strings); [] when absent."""
        return self.episodes_log.read()

    def rewrite_csv(self, rows: Sequence[dict[str, Any]]) -> None:
        """Replace the CSV atomically (resume drops rows past the checkpoint)."""
        self.episodes_log.rewrite(rows)

    def append_csv(self, row: dict[str, Any]) -> None:
        """One finished episode, appended whole and fsynced (a failed write leaves the file as it was)."""
        self.episodes_log.append(row)
