"""Writes tests/data/checkpoint_v1_<algo>.pt and checkpoint_v1_expected.json with the learner as it was
before issue 9 (checkpoint format version 1): 2 training episodes on tiny_quick, then the next 30 updates
driven by the learner alone (what test_checkpoint_v1 replays on the current code).

    python tests/data/make_v1_checkpoints.py        # run from the repository root
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
import torch

from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.runner.run_dir import RunDir
from redcrl_jsbsim.runner.training import Trainer, train

DATA = Path(__file__).parent
SMALL = {"hidden": [16, 16], "lstm_hidden": 8, "o1_hidden": 8, "history_len": 4, "batch_size": 16,
         "buffer_size": 200, "learning_starts": 20, "update_every": 1, "rescore_every": 40}
UPDATES = 30


def probe_windows(window: int) -> tuple[torch.Tensor, ...]:
    g = torch.Generator().manual_seed(123)
    obs = torch.randn(4, window, 11, generator=g)
    act = torch.rand(4, window, 1, generator=g) * 2 - 1
    mask = torch.ones(4, window, dtype=torch.bool)
    for row, real in enumerate([window, max(1, window - 1), 1, max(1, window // 2)]):
        mask[row, : window - real] = False
    obs[~mask], act[~mask] = 0.0, 0.0
    action = torch.rand(4, 1, generator=g) * 2 - 1
    return obs, act, mask, action


def outputs(learner, window: int) -> dict[str, list]:
    obs, act, mask, action = probe_windows(window)
    with torch.no_grad():
        return {"actor": learner.actor(obs, act, mask).flatten().tolist(),
                "actor_target": learner.actor_target(obs, act, mask).flatten().tolist(),
                "critics": [c(obs, act, mask, action).tolist() for c in learner.critics],
                "critics_target": [c(obs, act, mask, action).tolist() for c in learner.critics_target]}


def main() -> None:
    expected = {}
    for algo in ("redcrl", "td3", "rtd3"):
        with tempfile.TemporaryDirectory() as tmp:
            trainer = Trainer(make_config(algo, SMALL), DATA / "tiny_quick.yaml", seed=3, device=torch.device("cpu"))
            run = RunDir(Path(tmp) / "run")
            run.create({"algo": algo})
            train(trainer, run, episodes=2, progress=False)
            trainer.close()
            file = DATA / f"checkpoint_v1_{algo}.pt"
            file.write_bytes(run.checkpoint_file.read_bytes())
        resumed = Trainer.from_checkpoint(file, torch.device("cpu"), algo=algo)
        learner, replay, rng = resumed.agent.learner, resumed.replay, resumed.replay_rng
        record = {"at_load": outputs(learner, resumed.config.window), "updates": []}
        for _ in range(UPDATES):
            batch = replay.sample(resumed.config.batch_size, rng)
            r = learner.update(batch)
            replay.update_priorities(batch.indices, r.td_abs)
            record["updates"].append({"critic_loss": r.critic_loss, "actor_loss": r.actor_loss, "q_mean": r.q_mean,
                                      "td_abs": r.td_abs.tolist()})
        record["after_updates"] = outputs(learner, resumed.config.window)
        record["version"] = load_checkpoint(file)["version"]
        resumed.close()
        expected[algo] = record
    (DATA / "checkpoint_v1_expected.json").write_text(json.dumps(expected) + "\n")


if __name__ == "__main__":
    main()
