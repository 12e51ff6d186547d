"""render_mode="rgb_array": top-down frames of fixed size without a display, RecordVideo, nothing kept when off."""

from __future__ import annotations

import warnings
from pathlib import Path

import gymnasium as gym
import imageio.v3 as iio
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.wrappers import RecordVideo

import redcrl_jsbsim
from agent_support import TINY
from redcrl_jsbsim.env import LRGDEEnv

SIZE = (640, 640, 3)
BLUE = np.array([31, 119, 180])  # matplotlib's tab:blue, the UAV's track


def blue_pixels(frame: np.ndarray) -> int:
    return int((np.abs(frame.astype(int) - BLUE).sum(axis=-1) < 30).sum())


def test_frames_are_fixed_size_rgb_and_show_the_track_as_it_grows() -> None:
    env = gym.make(redcrl_jsbsim.ENV_ID, scenario="lrgde_quick", render_mode="rgb_array")
    assert env.metadata["render_fps"] == 10  # one frame per 0.1 s decision: a video plays in real time
    env.reset(seed=0)
    first = env.render()
    assert first.shape == SIZE and first.dtype == np.uint8
    for _ in range(80):
        env.step(np.array([0.5], dtype=np.float32))
    later = env.render()
    assert later.shape == SIZE
    assert blue_pixels(later) > blue_pixels(first) + 100  # 8 s of track drawn since the reset
    env.reset(seed=0)
    assert np.array_equal(env.render(), first)  # a reset starts a new track; same seed, same picture
    env.close()


def test_rendering_off_keeps_nothing_and_builds_no_snapshot(monkeypatch: pytest.MonkeyPatch) -> None:
    env = LRGDEEnv("lrgde_quick")
    monkeypatch.setattr(env, "snapshot", lambda: pytest.fail("snapshot() built while rendering is off"))
    env.reset(seed=0)
    env.step(np.zeros(1, dtype=np.float32))
    assert env.render() is None and env._renderer is None
    env.close()


def test_check_env_with_frames_passes_without_any_warning() -> None:
    env = gym.make(redcrl_jsbsim.ENV_ID, scenario="lrgde_quick", render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


def test_record_video_writes_a_playable_episode(tmp_path: Path) -> None:
    short = tmp_path / "short.yaml"
    short.write_text(f"base: {TINY}\nname: short\ntiming:\n  time_limit_s: 2\n")  # 20 decisions
    env = RecordVideo(gym.make(redcrl_jsbsim.ENV_ID, scenario=str(short), render_mode="rgb_array"),
                      str(tmp_path / "video"), episode_trigger=lambda episode: True, disable_logger=True)
    env.reset(seed=3)
    steps, done = 0, False
    while not done:
        _, _, terminated, truncated, _ = env.step(np.array([0.2], dtype=np.float32))
        steps, done = steps + 1, terminated or truncated
    env.close()
    (video,) = (tmp_path / "video").glob("*.mp4")
    frames = np.stack(list(iio.imiter(video)))
    assert iio.immeta(video)["fps"] == 10
    # the wrapper hands over the reset frame and one per step; moviepy's writer may drop the very last one
    assert steps == 20 and frames.shape[0] in (steps, steps + 1) and frames.shape[1:] == SIZE
    plain = LRGDEEnv(short, render_mode="rgb_array")
    plain.reset(seed=3)
    assert np.abs(frames[0].astype(int) - plain.render()).mean() < 3  # the env's picture, up to compression
    plain.close()
