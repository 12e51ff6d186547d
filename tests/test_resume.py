"""--resume continues bit for bit: the updates after a resume equal those of a run that never stopped;
Ctrl-C writes a checkpoint from which the run continues."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import numpy as np
import pytest
import torch

from redcrl_jsbsim import stopping
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.episodes.seeding import LEGACY_SCHEME, SCHEME, episode_seed
from redcrl_jsbsim.training.training import Trainer, train
from agent_support import SMALL, TINY, edit_checkpoint, load_script, set_flags

CPU = torch.device("cpu")


def recorder(trainer: Trainer) -> list[tuple]:
    """Every update's figures, exactly (bytes of the |TD| array)."""
    log: list[tuple] = []
    trainer.update_hooks.append(
        lambda n, r: log.append((n, r.critic_loss, r.actor_loss, r.q_mean, r.td_abs.tobytes())))
    return log


class SeedLog:
    """Observer that keeps the env seed of every episode the trainer plays."""

    def __init__(self, trainer: Trainer) -> None:
        self.seeds: list[int] = []
        trainer.observers.append(self)

    def on_reset(self, env, obs, info, start) -> None:
        self.seeds.append(start.seed)

    def on_step(self, *args) -> None:
        """Only resets matter."""

    def on_episode_end(self, env, info) -> None:
        """Only resets matter."""

    def close(self) -> None:
        """Holds nothing open."""


def new_run(tmp_path: Path, name: str, algo: str = "redcrl", seeding: int = SCHEME) -> tuple[Trainer, RunDir]:
    trainer = Trainer(make_config(algo, SMALL), TINY, seed=11, device=CPU, seeding=seeding)
    run = RunDir(tmp_path / name)
    run.create({"algo": algo})
    return trainer, run


def flat_state(trainer: Trainer) -> dict[str, torch.Tensor]:
    """Every network's weights and every tensor the learner holds (SAC's log-temperature)."""
    parts = vars(trainer.agent.learner).items()
    tensors = {name: value.detach() for name, value in parts if isinstance(value, torch.Tensor)}
    return tensors | {f"{m}.{k}": v for m, mod in parts if isinstance(mod, torch.nn.Module)
                      for k, v in mod.state_dict().items()}


SLOW = pytest.mark.slow  # SAC: 70 s (MLP) and 100 s (BLPN) on the 2-core machine


@pytest.mark.parametrize("algo", ["redcrl", "td3", pytest.param("sac", marks=SLOW),
                                  pytest.param("sac_blpn", marks=SLOW)])
def test_next_updates_after_resume_equal_an_uninterrupted_run(tmp_path: Path, algo: str) -> None:
    straight, run_a = new_run(tmp_path, "a", algo)
    log_a = recorder(straight)
    train(straight, run_a, episodes=4, progress=False)

    first, run_b = new_run(tmp_path, "b", algo)
    log_b = recorder(first)
    train(first, run_b, episodes=2, progress=False)
    first.close()
    resumed = Trainer.from_checkpoint(run_b.checkpoint_file, CPU, algo=algo)
    log_resumed = recorder(resumed)
    train(resumed, run_b, episodes=4, progress=False)

    assert resumed.episode == straight.episode == 4
    assert len(log_resumed) >= 100, "the test must cover at least 100 updates after the resume"
    assert log_b + log_resumed == log_a  # bit for bit, update by update
    a, b = flat_state(straight), flat_state(resumed)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    ra, rb = straight.replay.state_dict(), resumed.replay.state_dict()
    assert all(np.array_equal(ra[k], rb[k]) for k in ra)
    assert straight.curriculum.state_dict() == resumed.curriculum.state_dict()
    assert straight.agent.noise.state_dict() == resumed.agent.noise.state_dict()
    for t in (straight, resumed):
        t.close()


def test_a_run_started_before_seeding_scheme_2_resumes_with_its_legacy_seeds(tmp_path: Path) -> None:
    """A checkpoint without run.seeding (written before issue 11) continues with the seeds it started with."""
    straight, run_a = new_run(tmp_path, "a", "td3", seeding=LEGACY_SCHEME)
    log_a, seeds_a = recorder(straight), SeedLog(straight)
    train(straight, run_a, episodes=3, progress=False)
    straight.close()

    first, run_b = new_run(tmp_path, "b", "td3", seeding=LEGACY_SCHEME)
    log_b = recorder(first)
    train(first, run_b, episodes=2, progress=False)
    first.close()
    assert load_checkpoint(run_b.checkpoint_file)["run"]["seeding"] == LEGACY_SCHEME
    edit_checkpoint(run_b.path, lambda s: s["run"].pop("seeding"))  # now as a checkpoint from before issue 11

    resumed = Trainer.from_checkpoint(run_b.checkpoint_file, CPU, algo="td3")
    log_resumed, seeds_resumed = recorder(resumed), SeedLog(resumed)
    train(resumed, run_b, episodes=3, progress=False)
    resumed.close()
    assert resumed.seeding == LEGACY_SCHEME
    assert seeds_a.seeds == [episode_seed(11, e, LEGACY_SCHEME) for e in range(3)]
    assert seeds_resumed.seeds == seeds_a.seeds[2:] != [episode_seed(11, 2)]  # the current scheme would differ
    assert len(log_resumed) > 0 and log_b + log_resumed == log_a
    assert load_checkpoint(run_b.checkpoint_file)["run"]["seeding"] == LEGACY_SCHEME  # never restamped as 2


def test_a_new_run_records_its_seeding_scheme(tmp_path: Path) -> None:
    trainer, run = new_run(tmp_path, "a", "td3")
    seeds = SeedLog(trainer)
    train(trainer, run, episodes=2, progress=False)
    trainer.close()
    assert load_checkpoint(run.checkpoint_file)["run"]["seeding"] == SCHEME == 2
    assert seeds.seeds == [episode_seed(11, e) for e in range(2)]
    assert seeds.seeds[0] != episode_seed(11, 0, LEGACY_SCHEME)


def test_train_py_resume_matches_a_straight_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    train_py = load_script("train")
    common = ["--algo", "rtd3", "--scenario", str(TINY), "--seed", "5", "--device", "cpu", "--no-progress",
              *set_flags(SMALL)]
    assert train_py.main([*common, "--episodes", "3", "--run-dir", str(tmp_path / "a")]) == 0
    assert train_py.main([*common, "--episodes", "1", "--run-dir", str(tmp_path / "b")]) == 0
    assert train_py.main(["--resume", str(tmp_path / "b"), "--episodes", "3", "--no-progress"]) == 0
    a = load_checkpoint(tmp_path / "a")
    b = load_checkpoint(tmp_path / "b")
    for key in ("actor", "critics", "actor_optimizer", "critic_optimizer"):
        assert repr(a["agent"]["learner"][key]) == repr(b["agent"]["learner"][key]), key
    assert a["agent"]["learner"]["updates"] == b["agent"]["learner"]["updates"] > 100
    strip = lambda rows: [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]  # noqa: E731
    assert strip(RunDir(tmp_path / "a").read_csv()) == strip(RunDir(tmp_path / "b").read_csv())


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_ctrl_c_finishes_the_episode_and_the_run_continues_exactly(tmp_path: Path, signum: int) -> None:
    """Ctrl-C and SIGTERM (schedulers, systemd, timeout) alike: same rows, updates and parameters after --resume."""
    straight, run_a = new_run(tmp_path, "a")
    log_a = recorder(straight)
    train(straight, run_a, episodes=3, progress=False)
    straight.close()

    trainer, run = new_run(tmp_path, "c")
    log_c = recorder(trainer)
    # A real signal in the middle of episode 2 (update 70 of ~41 per episode), whatever the shell left
    # SIGINT at (ignored under `nohup ... &`): train() installs its own handlers.
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    trainer.update_hooks.append(lambda n, r: os.kill(os.getpid(), signum) if n == 70 else None)
    assert train(trainer, run, episodes=5, progress=False) == "interrupted"
    assert trainer.stop_requested and trainer.episode == 2  # the cut episode ran to its end and counts
    assert len(run.read_csv()) == 2
    assert stopping.received() == signum and stopping.exit_status() == 128 + signum  # 130 or 143
    steps_at_stop = trainer.env_steps
    trainer.close()
    assert {s: signal.getsignal(s) for s in before} == before  # handlers restored

    resumed = Trainer.from_checkpoint(run.checkpoint_file, CPU)
    log_resumed = recorder(resumed)
    assert resumed.episode == 2 and resumed.env_steps == steps_at_stop
    assert train(resumed, run, episodes=3, progress=False) == "done"
    assert [r["episode"] for r in run.read_csv()] == ["1", "2", "3"]
    assert log_c + log_resumed == log_a  # update by update as if never interrupted
    strip = lambda rows: [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]  # noqa: E731
    assert strip(run.read_csv()) == strip(run_a.read_csv())
    a, b = flat_state(straight), flat_state(resumed)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    resumed.close()
