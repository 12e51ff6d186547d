"""Top-down picture of one recorded episode in the style of the paper's Fig. 12.

The drawing is :func:`redcrl_jsbsim.env.render.draw_episode`, the same one as
the env's ``rgb_array`` frames; this module feeds it a recording and writes the PNG.
"""

from __future__ import annotations

import io
from pathlib import Path

from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.env.render import EpisodeTracks, draw_episode, new_figure
from redcrl_jsbsim.export.recording import Recording


def recording_tracks(recording: Recording) -> EpisodeTracks:
    """The drawing's input from a recording."""
    a = recording.columns()
    h = recording.header
    zone = h.scenario.resolved["zone"]["size_m"]
    return EpisodeTracks(a["east_m"], a["north_m"], a["target_east_m"], a["target_north_m"], a["threat_east_m"],
                         a["threat_north_m"], a["threat_radius_m"], a["threat_cutoff_m"], (zone[0], zone[1]),
                         h.r_det_m, h.aircraft, h.reason or "unfinished")


def plot_trajectory(recording: Recording, path: str | Path, title: str | None = None) -> Path:
    """Write the PNG to ``path`` atomically and return it."""
    fig = new_figure(7.5, 7.0, dpi=120)
    ax = fig.add_subplot()
    draw_episode(ax, recording_tracks(recording))
    h = recording.header
    t_s = recording["t_s"]
    ax.set_title(title or f"{Path(h.scenario.path).stem}: episode {h.episode_index}, seed {h.seed}, "
                          f"{h.reason or 'unfinished'} after {t_s[-1] - t_s[0]:.1f} s", fontsize=10)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    data = buffer.getvalue()
    return write_atomically(path, lambda handle: handle.write(data))
