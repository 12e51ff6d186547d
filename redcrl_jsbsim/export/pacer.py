"""Play a recording back over MAVLink and / or to live Tacview viewers at real time times a speed factor."""

from __future__ import annotations

import math
import time

from tqdm import tqdm

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.events import EpisodeEvent
from redcrl_jsbsim.export.mavlink_link import MavlinkLink, episode_params
from redcrl_jsbsim.export.acmi import AcmiWriter, acmi_frames
from redcrl_jsbsim.export.recording import Recording
from redcrl_jsbsim.export.tacview_live import TacviewServer

POLL_S = 0.05
"""Longest sleep between answers to the ground station while waiting for the next frame."""


def check_speed(speed: float) -> float:
    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
        raise ConfigError("--speed", None, f"a positive, finite playback speed factor (1 = real time); got {speed!r}")
    return float(speed)


def play_recording(
    recording: Recording,
    link: MavlinkLink | None,
    speed: float = 1.0,
    show_progress: bool = True,
    tacview: TacviewServer | None = None,
) -> None:
    """Send every frame when its (scaled) time comes, to the ground station and / or the Tacview viewers;
    answer them meanwhile."""
    speed = check_speed(speed)
    h = recording.header
    services = [sink.service for sink in (link, tacview) if sink is not None]
    if link is not None:
        link.set_params(episode_params(h.r_det_m, recording.n_threats, h.decision_period_s))
        link.begin_episode()
    acmi_steps = None
    if tacview is not None:
        writer = AcmiWriter(h.ref_lat_deg, h.ref_lon_deg, h.aircraft)
        header, acmi_steps = acmi_frames(recording, writer)
        tacview.set_join_lines(lambda: header + writer.state_lines())
    events: dict[int, list[EpisodeEvent]] = {}
    for event in recording.events:
        events.setdefault(event.step, []).append(event)
    t = recording["t_s"]
    start = time.monotonic()
    where = link.endpoint if link is not None else "Tacview"
    steps = tqdm(range(recording.n_steps), desc=f"live playback x{speed:g} -> {where}",
                 unit="step", disable=not show_progress)
    for i in steps:
        due = start + (t[i] - t[0]) / speed
        while (wait := due - time.monotonic()) > 0:
            for service in services:
                service()
            time.sleep(min(wait, POLL_S))
        if link is not None:
            link.send_frame(recording.frame(i), events.get(i, ()))
        if acmi_steps is not None:
            tacview.send(next(acmi_steps))  # type: ignore[union-attr]
        if i % 10 == 0:
            steps.set_postfix(sim_t=f"{t[i]:.1f}s", alt=f"{recording['alt_m'][i]:.0f}m", refresh=False)
