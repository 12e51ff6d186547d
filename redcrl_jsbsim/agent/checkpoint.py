"""Checkpoint files: complete-or-absent writes, and reads that never unpickle arbitrary objects.

A checkpoint is one ``torch.save`` file of tensors and plain containers,
loaded with ``torch.load(weights_only=True)``. numpy arrays (replay storage,
priorities) are stored as tensors under a tag and come back as numpy arrays of
the same dtype. Every problem with a file -- missing, unreadable, not ours, made
for another observation size or algorithm -- is a
:class:`~redcrl_jsbsim.errors.ConfigError` naming the file and what was expected.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
import torch

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.paths import POLICIES_DIR

FORMAT = "redcrl_jsbsim.checkpoint"
POLICY_FORMAT = "redcrl_jsbsim.policy"
"""A trained policy alone (:mod:`redcrl_jsbsim.policy`): the actor's weights, its config and a model card."""
VERSION = 1
CHECKPOINT_DIR = "ckpt"
CHECKPOINT_FILE = "latest.pt"
BEST_FILE = "best.pt"
"""RUN_DIR/ckpt/best.pt: the best validated policy of a run (training/validation.py), a checkpoint without replay."""
_NDARRAY = "__ndarray__"
REQUIRED_KEYS = ("format", "version", "algo", "obs_dim", "act_dim", "config", "agent")
POLICY_KEYS = ("format", "version", "algo", "obs_dim", "act_dim", "config", "actor", "card")


def _encode(value: Any) -> Any:
    """numpy -> tagged tensors, numpy scalars -> Python scalars, tuples kept, recursively."""
    if isinstance(value, np.ndarray):
        return {_NDARRAY: torch.from_numpy(np.ascontiguousarray(value).copy())}
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, dict):
        return {k: _encode(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(_encode(v) for v in value)
    return value


def _decode(value: Any) -> Any:
    if isinstance(value, dict):
        if set(value) == {_NDARRAY}:
            return value[_NDARRAY].numpy()
        return {k: _decode(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(_decode(v) for v in value)
    return value


def checkpoint_path(run_dir: str | Path) -> Path:
    """Where a run directory keeps its latest checkpoint."""
    return Path(run_dir) / CHECKPOINT_DIR / CHECKPOINT_FILE


def resolve(path: str | Path) -> Path:
    """Accept a run directory, its ``ckpt`` directory or the file itself; a directory maps to its checkpoint file.
    A bare name that is no file here, such as ``redcrl_lrgde_quick``, is a shipped policy (``POLICIES_DIR``)."""
    path = Path(path)
    if not path.exists() and len(path.parts) == 1 and not path.suffix:
        return POLICIES_DIR / f"{path.name}.pt"
    if not path.is_dir():
        return path
    if (path / CHECKPOINT_FILE).is_file():
        return path / CHECKPOINT_FILE
    return path / CHECKPOINT_DIR / CHECKPOINT_FILE


def best_or_resolved(path: str | Path) -> tuple[Path, bool]:
    """What acting from ``path`` reads: a run directory (or its ``ckpt``) with a best policy gives that file and
    True; anything else what :func:`resolve` gives, and False (``latest.pt`` stays reachable by its path)."""
    folder = Path(path)
    folder = folder / CHECKPOINT_DIR if (folder / CHECKPOINT_DIR).is_dir() else folder
    if folder.is_dir() and (folder / BEST_FILE).is_file():
        return folder / BEST_FILE, True
    return resolve(path), False


def write_checkpoint(handle: BinaryIO, state: dict[str, Any], kind: str = FORMAT) -> None:
    """Serialise ``state`` into an open binary file.

    Callers pass this to :func:`redcrl_jsbsim.atomic.write_atomically`
    (temp file, fsync, os.replace, folder fsync), so a checkpoint on disk is always complete,
    also after a power loss. ``kind`` is FORMAT (a run's checkpoint) or
    POLICY_FORMAT (a policy file).
    """
    required = POLICY_KEYS if kind == POLICY_FORMAT else REQUIRED_KEYS
    missing = [k for k in required if k not in {"format", "version"} and k not in state]
    if missing:
        raise ValueError(f"checkpoint state lacks {missing}")
    torch.save(_encode({"format": kind, "version": VERSION, **state}), handle)


def load_checkpoint(path: str | Path, *, algo: str | None = None, obs_dim: int | None = None,
                    act_dim: int | None = None, policy_ok: bool = False) -> dict[str, Any]:
    """Read and check a checkpoint; ``algo`` / ``obs_dim`` / ``act_dim`` are what the caller needs it to be.

    ``policy_ok``: a policy file (POLICY_FORMAT, no learner state) is accepted too (acting needs no more).
    """
    file = resolve(path)
    if not file.is_file():
        raise ConfigError(file, None, "an existing checkpoint file (a run directory, RUN_DIR/ckpt or a .pt file "
                                      "written by train.py)")
    try:
        raw = torch.load(file, map_location="cpu", weights_only=True)
    except Exception as exc:  # corrupt zip, truncated file, disallowed pickle global...
        reason = str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__
        raise ConfigError(file, None, f"a checkpoint written by train.py; it could not be read ({reason})") from None
    formats = (FORMAT, POLICY_FORMAT) if policy_ok else (FORMAT,)
    if not isinstance(raw, dict) or raw.get("format") not in formats:
        raise ConfigError(file, "format", " or ".join(map(repr, formats)) + " (a file written by train.py"
                                          + (" or redcrl_jsbsim.policy)" if policy_ok else ")"))
    if raw.get("version") != VERSION:
        raise ConfigError(file, "version", f"{VERSION}, got {raw.get('version')!r}")
    for key in POLICY_KEYS if raw["format"] == POLICY_FORMAT else REQUIRED_KEYS:
        if key not in raw:
            raise ConfigError(file, key, "present in the checkpoint (incomplete file)")
    for key, want in (("algo", algo), ("obs_dim", obs_dim), ("act_dim", act_dim)):
        if want is not None and raw[key] != want:
            raise ConfigError(file, key, f"{want!r} to match the environment/run, but the checkpoint has {raw[key]!r}")
    where = _non_finite(raw, "")
    if where is not None:
        raise ConfigError(file, where.lstrip("."), "finite numbers (a damaged or tampered checkpoint), got NaN or inf")
    return _decode(raw)


def _non_finite(value: Any, where: str) -> str | None:
    """The path of the first NaN or infinity anywhere in a checkpoint's tree (None: all finite); training
    never writes one, so one is damage, as a NaN in a scenario file would be."""
    if isinstance(value, torch.Tensor):
        return where if value.is_floating_point() and not bool(torch.isfinite(value).all()) else None
    if isinstance(value, float):
        return where if not math.isfinite(value) else None
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, (list, tuple)):
        items = enumerate(value)
    else:
        return None
    for key, item in items:
        found = _non_finite(item, f"{where}.{key}" if not (isinstance(key, str) and key == _NDARRAY) else where)
        if found is not None:
            return found
    return None
