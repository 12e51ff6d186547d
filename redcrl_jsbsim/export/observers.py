"""Episode observers (see episodes.rollout.EpisodeObserver): the episode recorder, the live MAVLink link and the
live Tacview stream."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from redcrl_jsbsim import ENV_ID
from redcrl_jsbsim.env import contract
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.validate import check_output_dir
from redcrl_jsbsim.export.acmi import AcmiWriter, derived_columns
from redcrl_jsbsim.export.capture import EpisodeCapture, frame_from_snapshot
from redcrl_jsbsim.export.events import EventTracker
from redcrl_jsbsim.export.mavlink_link import MavlinkLink, episode_params
from redcrl_jsbsim.export.recording import save_recording
from redcrl_jsbsim.export.software import describe_software, software_versions
from redcrl_jsbsim.export.tacview_live import TacviewServer

if TYPE_CHECKING:  # the observer protocol's start record; runner never imports export
    from redcrl_jsbsim.episodes.rollout import EpisodeStart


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
    """Stream an evaluation live to a ground station; it owns (and closes) its link, and attaches the link's
    operator (if any) to every episode."""

    def __init__(self, link: MavlinkLink) -> None:
        self.link = link
        self._tracker = EventTracker()
        self._world: Any = None

    def on_reset(self, env: gym.Env, obs: np.ndarray, info: dict[str, Any], start: EpisodeStart) -> None:
        adapter = contract.adapter_for(env)
        core = self._world = adapter.world()
        if self.link.operator is not None:
            self.link.operator.attach(env)
        snapshot = core.snapshot()
        self.link.set_params(episode_params(contract.r_det_m(info), len(snapshot.threats),
                                            core.scenario.timing.decision_period_s))
        self.link.begin_episode()
        events = self._tracker.reset(adapter, snapshot.t_s, info)
        self.link.send_frame(frame_from_snapshot(snapshot, contract.distance_m(info)), events)

    def on_step(self, env: gym.Env, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None:
        snapshot = self._world.snapshot()
        if self.link.operator is not None:
            self.link.operator.stepped()
        events = self._tracker.step(snapshot.step, snapshot.t_s, info)
        self.link.send_frame(frame_from_snapshot(snapshot, contract.distance_m(info)), events)

    def on_episode_end(self, env: gym.Env, info: dict[str, Any]) -> None:
        self.link.service()

    def close(self) -> None:
        self.link.close()


class TacviewObserver:
    """Stream episodes live to Tacview viewers (:class:`~redcrl_jsbsim.export.tacview_live.TacviewServer`, owned
    and closed by it): one continuous stream, each new episode one second after the last, its objects anew."""

    def __init__(self, server: TacviewServer) -> None:
        self.server = server
        self._writer: AcmiWriter | None = None
        self._header: list[str] = []
        self._tracker = EventTracker()
        self._offset_s = 0.0
        self._world: Any = None
        server.set_join_lines(lambda: self._header + (self._writer.state_lines() if self._writer else []))

    def on_reset(self, env: gym.Env, obs: np.ndarray, info: dict[str, Any], start: EpisodeStart) -> None:
        adapter = contract.adapter_for(env)
        core = self._world = adapter.world()
        snapshot = core.snapshot()
        lines: list[str] = []
        if self._writer is None:
            self._writer = AcmiWriter(snapshot.ref_lat_deg, snapshot.ref_lon_deg, core.flight.spec.name)
            self._header = self._writer.header_lines(
                f"REDCRL live: {core.scenario.name}", describe_software(software_versions()),
                "redcrl_jsbsim.export.tacview_live", f"Aircraft {core.flight.spec.name}, scenario {core.scenario.name}")
        else:
            self._offset_s = self._writer.time_s + 1.0
            lines = self._writer.remove_all()
        self._send(snapshot, info, self._tracker.reset(adapter, snapshot.t_s, info), lines)

    def on_step(self, env: gym.Env, action: np.ndarray, obs: np.ndarray, reward: float, terminated: bool,
                truncated: bool, info: dict[str, Any]) -> None:
        snapshot = self._world.snapshot()
        self._send(snapshot, info, self._tracker.step(snapshot.step, snapshot.t_s, info))

    def _send(self, snapshot, info: dict[str, Any], events, lines: list[str] | None = None) -> None:
        row = frame_from_snapshot(snapshot, contract.distance_m(info))._asdict()
        radii = [(t.influence_radius_m, t.cutoff_radius_m) for t in snapshot.threats]
        moving = [t.speed_mps > 0.0 for t in snapshot.threats]
        frame = self._writer.frame_lines(row, derived_columns(row), radii, moving, events,  # type: ignore[union-attr]
                                         self._offset_s)
        self.server.send((lines or []) + frame)

    def on_episode_end(self, env: gym.Env, info: dict[str, Any]) -> None:
        self.server.service()

    def close(self) -> None:
        self.server.close()
