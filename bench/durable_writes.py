"""Cost of durable writes (fsync of every file and folder written) on the training loop.

    python bench/durable_writes.py [--episodes 30] [--repeats 3]

Trains the same seeded tiny TD3 run (tests/data/tiny_quick.yaml, 60-decision episodes, a checkpoint after
every episode: the worst case, the default is every 25) with the writes as shipped (episodes.csv row and
TensorBoard point appended and fsynced, checkpoint written atomically with file and folder fsynced) and with
``os.fsync`` made a no-op (the baseline: the same writes, left to the page cache), interleaved in every repeat
so that machine load hits both alike. Reports the fastest repeat of each and the median overhead within a
repeat, and the share of the durable runs' wall time spent inside fsync itself (the direct figure: on a loaded
machine the difference of two wall times is mostly noise). Target: durability adds at most 5 % to the wall
time of training.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from unittest import mock

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import torch  # noqa: E402

from redcrl_jsbsim.agent.presets import make_config  # noqa: E402
from redcrl_jsbsim.training.run_dir import RunDir  # noqa: E402
from redcrl_jsbsim.training.training import Trainer, train  # noqa: E402

TINY = Path(__file__).resolve().parent.parent / "tests" / "data" / "tiny_quick.yaml"
SMALL = {"hidden": [16, 16], "lstm_hidden": 8, "o1_hidden": 8, "history_len": 4, "batch_size": 16,
         "buffer_size": 2000, "learning_starts": 20, "update_every": 1, "rescore_every": 40, "checkpoint_every": 1}
TARGET_OVERHEAD = 0.05


def run(episodes: int, folder: Path, durable: bool) -> tuple[float, int, float]:
    """Wall seconds of one training run, the fsyncs it made and the seconds spent in them."""
    calls, spent = [0], [0.0]
    real = os.fsync

    def counted(fd: int) -> None:
        calls[0] += 1
        if durable:
            start = time.perf_counter()
            real(fd)
            spent[0] += time.perf_counter() - start

    trainer = Trainer(make_config("td3", SMALL), TINY, seed=1, device=torch.device("cpu"))
    run_dir = RunDir(folder)
    run_dir.create({"algo": "td3"})
    with mock.patch("os.fsync", counted):
        start = time.perf_counter()
        train(trainer, run_dir, episodes, progress=False)
        wall = time.perf_counter() - start
    trainer.close()
    return wall, calls[0], spent[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=30)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    torch.set_num_threads(1)
    times: dict[bool, list[float]] = {True: [], False: []}
    fsyncs, in_fsync = 0, []
    with tempfile.TemporaryDirectory(dir=Path(__file__).resolve().parent.parent) as tmp:  # the project's disk
        for repeat in range(args.repeats):
            for durable in (False, True):
                wall, calls, spent = run(args.episodes, Path(tmp) / f"{repeat}_{durable}", durable)
                times[durable].append(wall)
                fsyncs = calls
                if durable:
                    in_fsync.append(spent / wall)
    overheads = [d / b - 1.0 for d, b in zip(times[True], times[False])]
    best_b, best_d = min(times[False]), min(times[True])
    print(f"{args.episodes} episodes, {fsyncs} fsyncs per run ({fsyncs / args.episodes:.1f} per episode)")
    print(f"baseline (no fsync): {best_b:.2f} s   durable: {best_d:.2f} s   ratio {best_d / best_b:.3f}")
    print(f"median overhead within a repeat: {statistics.median(overheads):+.1%} (target at most "
          f"{TARGET_OVERHEAD:.0%}); per episode {1e3 * (best_d - best_b) / args.episodes:+.1f} ms")
    print(f"time inside fsync (measured directly, robust to load): median {statistics.median(in_fsync):.2%} of "
          f"the durable runs' wall time")


if __name__ == "__main__":
    main()
