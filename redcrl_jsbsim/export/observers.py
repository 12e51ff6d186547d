"""Episode observers (see runner.rollout.EpisodeObserver): the episode recorder and the live MAVLink link."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from redcrl_jsbsim import ENV_ID
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.validate import check_output_dir
from redcrl_jsbsim.export.capture import EpisodeCapture, frame_from_snapshot
from redcrl_jsbsim.export.events import EventTracker
from redcrl_jsbsim.export.mavlink_link import MavlinkLink, episode_params
from redcrl_jsbsim.export.recording import save_recording

if TYPE_CHECKING:  # the observer protocol's start record; runner never imports export
    from redcrl_jsbsim.runner.rollout import EpisodeStart


def episode_file_name(episode: int, seed: int | None) -> str:
    return f"episode_{episode:05d}_seed_{seed}.npz"


class EpisodeRecorder:
    """Write every ``every``-th episode (1 = all; K: the K-th, 2K-th, ...) to
    ``directory/episode_<index>_seed_<seed>.npz`` when it ends, with the reset options and curriculum stage
    of its start (what re-simulation needs)."""

    def __init__(self, directory: str | Path, every: int = 1) -> None:
        self.directory = check_output_dir(directory, "--record")  # created with the first episode file
        self.every = int(every)
        self.written: list[Path] = []
        self._capture = EpisodeCapture()
        self._episode = 0
        self._seed: int | None = None
        self._active = False

    def on_reset(self, env: gym.Env, obs: np.ndarray, info: dict[str, Any], start: EpisodeStart) -> None:
        self._episode, self._seed = start.episode, start.seed
        self._active = (start.episode + 1) % self.every == 0
        if self._active:
            self._capture.begin(env, info, start.seed, start.episode, start.options, ENV_ID, start.stage)

    def on_step(self, env: gym.Env, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None:
        if self._active:
            self._capture.add(env, action, reward, info)

    def on_episode_end(self, env: gym.Env, info: dict[str, Any]) -> None:
        if not self._active:
            return
        path = self.directory / episode_file_name(self._episode, self._seed)
        try:
            self.written.append(save_recording(self._capture.recording(), path))
        except OSError as exc:  # a full disk or a removed directory: say so, leave no partial file
            raise ConfigError(str(path), "--record", f"a writable directory for episode files ({exc})") from None

    def close(self) -> None:
        """Nothing is held open: each episode is written when it ends."""


class MavlinkObserver:
    """Stream an evaluation live to a ground station; it owns (and closes) its link."""

    def __init__(self, link: MavlinkLink) -> None:
        self.link = link
        self._tracker = EventTracker()

    def on_reset(self, env: gym.Env, obs: np.ndarray, info: dict[str, Any], start: EpisodeStart) -> None:
        core = env.unwrapped
        snapshot = core.snapshot()
        self.link.set_params(episode_params(float(info["r_det_m"]), len(snapshot.threats),
                                            core.scenario.timing.decision_period_s))
        self.link.begin_episode()
        events = self._tracker.reset(snapshot.t_s, info)
        self.link.send_frame(frame_from_snapshot(snapshot, info["distance_to_target_m"]), events)

    def on_step(self, env: gym.Env, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None:
        snapshot = env.unwrapped.snapshot()
        events = self._tracker.step(snapshot.step, snapshot.t_s, info)
        self.link.send_frame(frame_from_snapshot(snapshot, info["distance_to_target_m"]), events)

    def on_episode_end(self, env: gym.Env, info: dict[str, Any]) -> None:
        self.link.service()

    def close(self) -> None:
        self.link.close()
