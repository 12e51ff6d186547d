"""The one episode loop: observers see reset options and stage; training episodes are recorded and streamed."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import pytest

from agent_support import SMALL, TINY, load_script, set_flags
from redcrl_jsbsim import ENV_ID
from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.export.recording import load_recording
from redcrl_jsbsim.export.verify import compare, resimulate
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.episodes import EpisodeStart, env_for, make_env, run_episode
from redcrl_jsbsim.training.run_dir import RunDir
from test_mavlink import LOOPBACK, run_with_ground_station

train = load_script("train")


class Starts:
    """Remembers what each reset was started with."""

    def __init__(self) -> None:
        self.starts: list[EpisodeStart] = []
        self.steps = 0
        self.ends = 0

    def on_reset(self, env, obs, info, start) -> None:
        self.starts.append(start)

    def on_step(self, env, action, obs, reward, terminated, truncated, info) -> None:
        self.steps += 1

    def on_episode_end(self, env, info) -> None:
        self.ends += 1

    def close(self) -> None:
        pass


def test_make_env_builds_through_gymnasium_make() -> None:
    env = make_env(ENV_ID, seed=3, idx=1, scenario=TINY)()
    try:
        assert isinstance(env, gym.Wrapper) and isinstance(env.unwrapped, LRGDEEnv)
        assert env.unwrapped.scenario.name == "tiny_quick"
    finally:
        env.close()


def test_observers_see_the_options_and_stage_of_each_reset() -> None:
    env = env_for(TINY)
    try:
        watcher = Starts()
        start = EpisodeStart(4, 21, {"r_det_m": 3000.0, "n_threats": 1}, stage=1)
        result = run_episode(env, ScriptedGuidance.for_env(env), start, [watcher])
        assert watcher.starts == [start] and watcher.steps == result.steps and watcher.ends == 1
        assert result.r_det_m == 3000.0 and len(env.unwrapped.snapshot().threats) == 1
        assert (result.episode, result.seed) == (4, 21)
    finally:
        env.close()


def test_training_episodes_are_recorded_streamed_and_resimulate_exactly(tmp_path: Path) -> None:
    run = tmp_path / "run"
    argv = ["--algo", "redcrl", "--scenario", str(TINY), "--episodes", "4", "--seed", "2", "--device", "cpu",
            "--no-progress", "--run-dir", str(run), "--record-every", "2", *set_flags(SMALL)]
    code, got = run_with_ground_station(lambda port: train.main([*argv, "--mavlink", f"udpout:{LOOPBACK}:{port}"]))
    assert code == 0
    rows = RunDir(run).read_csv()
    files = sorted((run / "episodes").iterdir())
    assert [f.name.split("_seed_")[0] for f in files] == ["episode_00001", "episode_00003"]  # the 2nd and 4th
    for path in files:
        recording = load_recording(path)
        row = rows[recording.header.episode_index]
        assert recording.header.options == {"r_det_m": float(row["r_det"])}
        assert recording.header.stage == int(row["stage"]) and len(recording["actions"]) == int(row["steps"])
        assert compare(recording, resimulate(recording)).exact
    assert len(got["GLOBAL_POSITION_INT"]) >= 0.9 * sum(int(r["steps"]) for r in rows)


def test_a_bad_mavlink_endpoint_fails_before_the_run_dir_exists(tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    code = train.main(["--algo", "td3", "--scenario", str(TINY), "--run-dir", str(tmp_path / "run"),
                       "--mavlink", "udpout:nowhere"])
    assert code == 2 and capsys.readouterr().err.startswith("error: --mavlink")
    assert not (tmp_path / "run").exists()
