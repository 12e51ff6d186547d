"""Top-down picture of an episode in the style of the paper's Fig. 12: the one drawing behind both the
trajectory plot of a recording (:mod:`redcrl_jsbsim.export.plot_trajectory`) and the env's
``render_mode="rgb_array"`` frames.

Zone (grey outline), UAV track (blue), target track (green) with the detection
range R_det around its latest position, each threat's influence radius
(dashed, light) and cutoff radius (solid, dark) at its start position, plus its
track when it moves. Drawn with matplotlib's object API on an Agg canvas, so it
works without a display and leaves pyplot's global state alone.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

from redcrl_jsbsim.env.snapshot import WorldSnapshot, threat_label

_OUTCOME_MARKER = {"success": ("*", "tab:green"), "threat": ("X", "tab:red")}
_KM = 1e-3


class EpisodeTracks(NamedTuple):
    """What the drawing needs, in the scenario's local ENU metres (T steps, K threats)."""

    uav_e_m: np.ndarray  #: (T,)
    uav_n_m: np.ndarray
    target_e_m: np.ndarray  #: (T,)
    target_n_m: np.ndarray
    threat_e_m: np.ndarray  #: (T, K)
    threat_n_m: np.ndarray
    threat_radius_m: np.ndarray  #: (K,) influence radii
    threat_cutoff_m: np.ndarray  #: (K,) cutoff radii
    zone_size_m: tuple[float, float]  #: east x north extent, centred on the reference point
    r_det_m: float
    aircraft: str
    reason: str | None  #: None while the episode runs


def draw_episode(ax: Axes, t: EpisodeTracks) -> None:
    """Draw ``t`` into ``ax`` (km axes, equal aspect, legend); the title is the caller's."""
    half_e, half_n = t.zone_size_m[0] / 2 * _KM, t.zone_size_m[1] / 2 * _KM
    ax.add_patch(Rectangle((-half_e, -half_n), 2 * half_e, 2 * half_n, fill=False, edgecolor="0.5",
                           linewidth=1.0, label="zone"))
    for k in range(t.threat_radius_m.size):
        east, north = t.threat_e_m[:, k] * _KM, t.threat_n_m[:, k] * _KM
        radius, cutoff = t.threat_radius_m[k] * _KM, t.threat_cutoff_m[k] * _KM
        first = k == 0
        ax.add_patch(Circle((east[0], north[0]), radius, facecolor="tab:red", alpha=0.10, edgecolor="none"))
        ax.add_patch(Circle((east[0], north[0]), radius, fill=False, edgecolor="tab:red", linestyle="--",
                            linewidth=1.0, label="threat influence radius" if first else None))
        ax.add_patch(Circle((east[0], north[0]), cutoff, facecolor="tab:red", alpha=0.35, edgecolor="darkred",
                            linewidth=1.2, label="threat cutoff radius" if first else None))
        if np.ptp(east) > 0 or np.ptp(north) > 0:
            ax.plot(east, north, color="darkred", linewidth=0.8, linestyle=":")
            ax.add_patch(Circle((east[-1], north[-1]), cutoff, fill=False, edgecolor="darkred", linestyle=":"))
        ax.annotate(threat_label(k), (east[0], north[0]), ha="center", va="center", fontsize=7, color="darkred")

    te, tn = t.target_e_m * _KM, t.target_n_m * _KM
    ax.plot(te, tn, color="tab:green", linewidth=1.5, label="target track")
    ax.plot(te[0], tn[0], "s", color="tab:green", markersize=6, label="target start")
    ax.add_patch(Circle((te[-1], tn[-1]), t.r_det_m * _KM, fill=False, edgecolor="tab:green", linestyle="-.",
                        label=f"R_det = {t.r_det_m:.0f} m ({'final' if t.reason else 'current'} target position)"))

    ue, un = t.uav_e_m * _KM, t.uav_n_m * _KM
    ax.plot(ue, un, color="tab:blue", linewidth=1.8, label=f"UAV ({t.aircraft})")
    ax.plot(ue[0], un[0], "^", color="tab:blue", markersize=8, label="UAV start")
    marker, color = _OUTCOME_MARKER.get(t.reason or "", ("o", "black"))
    ax.plot(ue[-1], un[-1], marker, color=color, markersize=11, label=f"end: {t.reason}" if t.reason else "UAV now")

    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East (km)")
    ax.set_ylabel("North (km)")
    ax.grid(True, linewidth=0.4, alpha=0.6)
    ax.legend(loc="best", fontsize=7, framealpha=0.85)


def new_figure(width_in: float, height_in: float, dpi: int, layout: str | None = "constrained") -> Figure:
    """A figure on its own Agg canvas (no pyplot, no display)."""
    fig = Figure(figsize=(width_in, height_in), dpi=dpi, layout=layout)
    FigureCanvasAgg(fig)
    return fig


class FrameRenderer:
    """The env's ``rgb_array`` frames: keeps the episode's snapshots, draws them on request.

    Frames are ``(size_px, size_px, 3)`` uint8, the view fixed to the zone so
    that consecutive frames line up in a video.
    """

    def __init__(self, size_px: int = 640, dpi: int = 100) -> None:
        self._fig = new_figure(size_px / dpi, size_px / dpi, dpi, layout=None)  # fixed margins: half the cost
        self._track: list[WorldSnapshot] = []
        self._reason: str | None = None

    def start(self, snapshot: WorldSnapshot) -> None:
        self._track, self._reason = [snapshot], None

    def add(self, snapshot: WorldSnapshot, reason: str | None) -> None:
        self._track.append(snapshot)
        self._reason = reason

    def frame(self, zone_size_m: tuple[float, float], aircraft: str, title: str) -> np.ndarray:
        track, reason = self._track, self._reason
        if not track:
            raise RuntimeError("render() before reset()")
        threats = [s.threats for s in track]
        tracks = EpisodeTracks(
            np.array([s.uav_e_m for s in track]), np.array([s.uav_n_m for s in track]),
            np.array([s.target.e_m for s in track]), np.array([s.target.n_m for s in track]),
            np.array([[x.e_m for x in row] for row in threats]).reshape(len(track), -1),
            np.array([[x.n_m for x in row] for row in threats]).reshape(len(track), -1),
            np.array([x.influence_radius_m for x in threats[0]]), np.array([x.cutoff_radius_m for x in threats[0]]),
            zone_size_m, track[-1].r_det_m, aircraft, reason)
        fig = self._fig
        fig.clear()
        ax = fig.add_axes((0.12, 0.07, 0.85, 0.87))
        draw_episode(ax, tracks)
        half_e, half_n = zone_size_m[0] / 2 * _KM, zone_size_m[1] / 2 * _KM
        ax.set_aspect("equal", adjustable="box")  # the whole zone, the same view in every frame
        ax.set_xlim(-half_e, half_e)
        ax.set_ylim(-half_n, half_n)
        ax.set_title(title, fontsize=9)
        fig.canvas.draw()
        return np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
