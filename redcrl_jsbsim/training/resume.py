"""What ``--resume`` checks before it continues a run: the checkpoint, config.yaml and episodes.csv agree.

A checkpoint carries the algorithm, every hyper-parameter, the seed, its seeding
scheme and the content hash of the scenario; the run directory's config.yaml says what the run
is. A resume refuses any disagreement (a checkpoint copied from another run,
an edited scenario, a hand-edited config.yaml) and any damaged field, each as a
:class:`~redcrl_jsbsim.errors.ConfigError` naming the file and the field.
"""

from __future__ import annotations

import csv
import math
import re
import sys
from pathlib import Path
from typing import Any, NamedTuple

from redcrl_jsbsim.agent.config import RENAMED, AgentConfig
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.training.run_dir import CSV_FIELDS, RunDir
from redcrl_jsbsim.episodes.seeding import LEGACY_SCHEME, SCHEMES
from redcrl_jsbsim.validate import check_seed

_SHA256 = re.compile(r"[0-9a-f]{64}")


class Position(NamedTuple):
    """Where a run stands, worked out here only: :meth:`~redcrl_jsbsim.training.training.Trainer.position` of a
    live run, :meth:`of_checkpoint` of a saved one (resume, the sweep's run status); checkpoints and validation
    snapshots store its counters."""

    episode: int
    """Episodes finished."""
    env_steps: int
    updates: int
    wall_s: float
    """Training wall time over all sessions of the run."""
    stage: int
    """The curriculum stage (0-based)."""

    @classmethod
    def of_checkpoint(cls, state: dict[str, Any]) -> Position:
        """The position a checkpoint (read by :func:`~redcrl_jsbsim.agent.checkpoint.load_checkpoint`) was
        written at."""
        progress = state["progress"]
        return cls(int(progress["episode"]), int(progress["env_steps"]), int(state["agent"]["learner"]["updates"]),
                   float(progress["wall_s"]), int(state["curriculum"]["stage"]))

    def counters(self) -> dict[str, Any]:
        """Episode, env steps, updates and wall time (a validation snapshot's keys)."""
        return {"episode": self.episode, "env_steps": self.env_steps, "updates": self.updates, "wall_s": self.wall_s}

    def spent(self, episodes: int, max_wall_s: float | None) -> str | None:
        """"done" once ``episodes`` episodes are finished, "out of time" once the wall time reaches ``max_wall_s``
        (None: no limit), else None: the run goes on."""
        if self.episode >= episodes:
            return "done"
        return "out of time" if max_wall_s is not None and self.wall_s >= max_wall_s else None


def progress_section(counters: dict[str, Any], worker_starts: int) -> dict[str, Any]:
    """A checkpoint's ``progress``: a position's (or snapshot's) episode, env steps and wall time, and the
    worker starts."""
    return {"episode": counters["episode"], "env_steps": counters["env_steps"], "wall_s": counters["wall_s"],
            "worker_starts": worker_starts}


def check_run_fields(state: dict[str, Any], path: Path) -> dict[str, Any]:
    """The checkpoint's ``run`` (scenario, its hash, seed, seeding scheme) and ``progress`` sections, type-checked;
    the ``run`` returned has ``seeding`` filled in (the legacy scheme for a checkpoint written before it was kept)."""
    run = state.get("run")
    if not isinstance(run, dict):
        raise ConfigError(path, "run", "the scenario and seed of the run (incomplete checkpoint)")
    if not isinstance(run.get("scenario"), str) or not run["scenario"]:
        raise ConfigError(path, "run.scenario", f"the scenario file of the run, got {run.get('scenario')!r}")
    digest = run.get("scenario_sha256")
    if digest is None:  # written before checkpoints kept it: say so, the next checkpoint has it
        print(f"warning: {path}: run.scenario_sha256: absent (an older checkpoint), so the scenario cannot be "
              f"checked; it is taken as it is now", file=sys.stderr)
    elif not isinstance(digest, str) or not _SHA256.fullmatch(digest):
        raise ConfigError(path, "run.scenario_sha256", f"the scenario's content hash (64 hex digits), got {digest!r}")
    check_seed(run.get("seed"), path, "run.seed")
    seeding = run.get("seeding", LEGACY_SCHEME)  # absent: started before issue 11, it goes on with those seeds
    if isinstance(seeding, bool) or not isinstance(seeding, int) or seeding not in SCHEMES:
        raise ConfigError(path, "run.seeding", f"a seeding scheme of this version ({' or '.join(map(str, SCHEMES))}), "
                                               f"got {seeding!r}")
    if not isinstance(run.get("init_from", ""), str):
        raise ConfigError(path, "run.init_from", f"the file the networks started from, got {run['init_from']!r}")
    progress = state.get("progress")
    if not isinstance(progress, dict):
        raise ConfigError(path, "progress", "the episode, step and wall-time counters (incomplete checkpoint)")
    for key in ("episode", "env_steps"):
        value = progress.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ConfigError(path, f"progress.{key}", f"an integer >= 0, got {value!r}")
    wall = progress.get("wall_s")
    if isinstance(wall, bool) or not isinstance(wall, (int, float)) or not 0.0 <= wall < math.inf:
        raise ConfigError(path, "progress.wall_s", f"a finite number of seconds >= 0, got {wall!r}")
    return {**run, "seeding": seeding}


def read_run_config(run_dir: RunDir) -> dict[str, Any]:
    """config.yaml of a run directory, with its run keys type-checked."""
    if not run_dir.config_file.is_file():
        raise ConfigError(run_dir.path, "--resume", f"a run directory made by train.py (no {run_dir.config_file.name})")
    config = run_dir.read_config()
    for key in ("algo", "scenario"):
        if not isinstance(config.get(key), str):
            raise ConfigError(run_dir.config_file, key, f"a text value (as train.py wrote it), got {config.get(key)!r}")
    check_seed(config.get("seed"), run_dir.config_file)
    episodes = config.get("episodes")
    if isinstance(episodes, bool) or not isinstance(episodes, int) or not 1 <= episodes <= 10**9:
        raise ConfigError(run_dir.config_file, "episodes", f"an integer 1..10**9, got {episodes!r}")
    return config


def check_matches(config: dict[str, Any], source: Path, state: dict[str, Any], path: Path) -> None:
    """The checkpoint ``state`` read from ``path`` belongs to the run whose config.yaml (``source``) is ``config``."""
    if state["algo"] != config["algo"]:
        raise ConfigError(path, "algo", f"{config['algo']!r} as in {source}, but the checkpoint is {state['algo']!r}")
    if state["run"]["seed"] != config["seed"]:
        raise ConfigError(path, "run.seed", f"{config['seed']} as in {source}, got {state['run']['seed']}")
    if not _same_file(state["run"]["scenario"], config["scenario"]):
        raise ConfigError(path, "run.scenario", f"the run's scenario {config['scenario']} (as in {source}), but the "
                                                f"checkpoint was trained on {state['run']['scenario']}")
    ours = {RENAMED.get(key, key): value for key, value in config.items()}
    defaults = AgentConfig().to_dict()  # a key config.yaml lacks was added since the run started: its default
    for key, value in state["config"].items():
        key = RENAMED.get(key, key)
        if key not in ours and key not in defaults or ours.get(key, defaults.get(key)) != value:
            raise ConfigError(source, key, f"{value!r} as in the checkpoint {path} (config.yaml was changed or the "
                                           f"checkpoint comes from another run), got {ours.get(key)!r}")


def _same_file(a: str, b: str) -> bool:
    """Two scenario paths name the same file (or, for a name such as lrgde_quick, the same name)."""
    return a == b or Path(a).resolve() == Path(b).resolve()


def read_episode_rows(run_dir: RunDir, episodes_done: int) -> list[dict[str, str]]:
    """episodes.csv's rows, checked: train.py's header, rows numbered 1, 2, ..., at least ``episodes_done``."""
    file = run_dir.csv_file
    try:
        with open(file, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames
            rows = list(reader)
    except FileNotFoundError:
        raise ConfigError(file, None, "the episode log of the run (missing)") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ConfigError(file, None, f"a readable episode log ({exc})") from None
    if header is None or tuple(header) != CSV_FIELDS:
        raise ConfigError(file, "header", f"the columns {','.join(CSV_FIELDS)}, got {header}")
    for i, row in enumerate(rows[:episodes_done]):
        if row.get("episode") != str(i + 1) or None in row or any(v is None for v in row.values()):
            raise ConfigError(file, f"row {i + 1}", f"episode {i + 1} with {len(CSV_FIELDS)} columns, got {row}")
    if len(rows) < episodes_done:
        raise ConfigError(file, None, f"at least {episodes_done} episode rows (the checkpoint's count), "
                                      f"found {len(rows)}")
    return rows
