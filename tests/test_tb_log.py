"""The TensorBoard log holds one point per episode after any number of resumes (issue 21): a resume cuts the
event files back to the checkpoint, so the episodes it plays again are not logged twice."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from agent_support import SMALL, TINY, load_script, set_flags
from redcrl_jsbsim.training.run_dir import RunDir

train = load_script("train")


def logged(run: Path, tag: str = "train/episode") -> list[tuple[int, float]]:
    """(step, value) of every point of ``tag``, as TensorBoard reads them, nothing purged."""
    acc = EventAccumulator(str(run / "tb"), purge_orphaned_data=False)
    acc.Reload()
    return [(e.step, e.value) for e in acc.Scalars(tag)]


def test_one_point_per_episode_after_resumes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = tmp_path / "r"
    ckpt = RunDir(run).checkpoint_file
    assert train.main(["--algo", "td3", "--scenario", str(TINY), "--seed", "4", "--episodes", "1", "--device",
                       "cpu", "--no-progress", "--run-dir", str(run), *set_flags({**SMALL, "checkpoint_every": 100})
                       ]) == 0
    shutil.copy(ckpt, tmp_path / "after_1.pt")
    assert train.main(["--resume", str(run), "--episodes", "3", "--no-progress"]) == 0
    assert [v for _, v in logged(run)] == [1, 2, 3]
    shutil.copy(tmp_path / "after_1.pt", ckpt)  # as after a SIGKILL whose last checkpoint was episode 1's
    assert train.main(["--resume", str(run), "--episodes", "4", "--no-progress"]) == 0  # re-runs 2 and 3
    assert train.main(["--resume", str(run), "--episodes", "5", "--no-progress"]) == 0
    points = logged(run)
    assert [v for _, v in points] == [1, 2, 3, 4, 5]
    steps = [s for s, _ in points]
    assert steps == sorted(set(steps))  # one point per step, in order
    assert [int(r["episode"]) for r in RunDir(run).read_csv()] == [1, 2, 3, 4, 5]
    assert [v for _, v in logged(run, "charts/updates")] == [float(r["updates"]) for r in RunDir(run).read_csv()]
