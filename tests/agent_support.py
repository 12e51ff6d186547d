"""Helpers for the agent tests: the tiny scenario, CPU-tiny hyper-parameters, train.py / evaluate.py in process."""

from __future__ import annotations

import contextlib
import hashlib
import importlib
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import torch

from redcrl_jsbsim.agent.checkpoint import load_checkpoint, write_checkpoint
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.training.run_dir import RunDir

TINY = PROJECT_ROOT / "tests" / "data" / "tiny_quick.yaml"
"""lrgde_quick with 60-decision episodes."""
TINY_WIDE = PROJECT_ROOT / "tests" / "data" / "tiny_wide.yaml"
"""TINY launched wider, 30-decision episodes: the training mix's second scenario."""



def tiny_copy(folder: Path) -> Path:
    """TINY as ``folder/tiny.yaml``, its ``base:`` made absolute, so a test can take the file away."""
    copy = folder / "tiny.yaml"
    copy.write_text(TINY.read_text().replace("../../scenarios/", f"{PROJECT_ROOT / 'scenarios'}/"))
    return copy


#: Hyper-parameters that keep every preset's networks and buffer tiny (values as train.py --set reads them).
SMALL = {"hidden": [16, 16], "lstm_hidden": 8, "o1_hidden": 8, "history_len": 4, "batch_size": 16,
         "buffer_size": 2000, "learning_starts": 20, "update_every": 1, "rescore_every": 40, "validate_every": 0,
         "reselect_top": 0, "mix_share": 0}


def load_script(name: str) -> ModuleType:
    """The command behind train.py / evaluate.py (``redcrl_jsbsim.commands.<name>``), to call in process."""
    return importlib.import_module(f"redcrl_jsbsim.commands.{name}")


def set_flags(overrides: dict) -> list[str]:
    """--set NAME=VALUE flags for train.py."""
    flags = []
    for name, value in overrides.items():
        text = "[" + ",".join(map(str, value)) + "]" if isinstance(value, list) else str(value)
        flags += ["--set", f"{name}={text}"]
    return flags


def tree_digest(path: Path) -> dict[str, str]:
    """sha256 of every file under ``path`` (to prove a failed command changed nothing)."""
    return {str(p.relative_to(path)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(path.rglob("*")) if p.is_file()}



@contextlib.contextmanager
def one_torch_thread() -> Iterator[None]:
    """One intra-op thread, as training uses, restored after: a learner test with two threads on two shared cores
    ran ~20x slower here."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def run_cli(main, argv: list[str], capsys) -> tuple[int, str]:
    """A CLI ``main`` in process: its exit code (argparse's SystemExit included) and stderr, never a traceback."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err


def save_state(run: Path, state: dict) -> None:
    """Write ``state`` (as :func:`load_checkpoint` gave it) back as ``run``'s checkpoint."""
    state = {k: v for k, v in state.items() if k not in ("format", "version")}
    write_atomically(RunDir(run).checkpoint_file, lambda f: write_checkpoint(f, state))


def edit_checkpoint(run: Path, edit) -> None:
    """Load ``run``'s checkpoint, apply ``edit(state)`` and write it back."""
    state = load_checkpoint(run)
    edit(state)
    save_state(run, state)
