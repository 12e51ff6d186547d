"""Scripted guidance: pursuit + proportional navigation to the target, safety-cone threat avoidance.

It reads only the observation (decoded to physical units with the env's fixed
scales) and the scenario's published threat sizes, and flies through the same
action as a learning agent, so its success rate is a fair reference for every
scenario.

Law, every decision:
1. aim at the target: desired relative bearing ``beta = dpsi_LOS``;
2. for each seen threat, nearest first, whose safety circle (radius
   ``margin * largest cutoff radius``) lies before the target: if ``beta`` falls
   inside the cone the circle subtends, move ``beta`` to the cone's nearer edge
   (inside the circle the cone is the whole half-plane, so it turns away);
3. turn-rate command ``omega = k_bearing * beta + N * LOS rate`` (the PN term
   only while no threat deflects the aim), with the LOS rate estimated as the
   change of ``dpsi_LOS`` plus the UAV's own turn rate ``g n_z / V``;
4. ``n_z = V omega / g``, scaled by the aircraft's limit into the action.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from redcrl_jsbsim.env.observation import ObservationScale

G = 9.80665


@dataclass(frozen=True)
class GuidanceGains:
    bearing_per_s: float = 0.6  #: turn rate (rad/s) per radian of bearing error
    pn_gain: float = 3.0  #: navigation constant N
    safety_margin: float = 1.3  #: safety radius = margin * the scenario's largest cutoff radius


class ScriptedGuidance:
    """A :class:`~redcrl_jsbsim.episodes.evaluation.Policy` that needs no training."""

    def __init__(self, scale: ObservationScale, safety_radius_m: float, decision_period_s: float,
                 gains: GuidanceGains = GuidanceGains()) -> None:
        self.scale, self.safety_radius_m, self.dt, self.gains = scale, safety_radius_m, decision_period_s, gains
        self._prev_dpsi: float | None = None

    @classmethod
    def pursuit_for_env(cls, env: Any) -> "ScriptedGuidance":
        """The same law without threat avoidance (safety radius 0): how much of a scenario the threats decide."""
        return cls.for_env(env, GuidanceGains(safety_margin=0.0))

    @classmethod
    def for_env(cls, env: Any, gains: GuidanceGains = GuidanceGains()) -> "ScriptedGuidance":
        """Built from an LRGDE env (wrapped or not): its observation scales and its scenario's threat sizes."""
        u = env.unwrapped
        safety = gains.safety_margin * u.scenario.threats.cutoff_radius_m[1]
        return cls(u.observation_scale, safety, u.scenario.timing.decision_period_s, gains)

    def reset(self) -> None:
        self._prev_dpsi = None

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        o = self.scale.decode(obs)
        v = max(o.v_mps, 1.0)
        beta = o.dpsi_los_rad
        deflected = False
        rs, rng = self.safety_radius_m, self.scale.sensor_range * (1.0 - 1e-6)
        threats = sorted(((o.d_front_m, o.dpsi_front_rad), (o.d_left_m, o.dpsi_left_rad),
                          (o.d_right_m, o.dpsi_right_rad)))
        for d, b in threats:
            if d >= rng or d - rs > o.d_los_m:
                continue  # empty sector, or the threat's safety circle lies beyond the target
            half = math.pi / 2 if d <= rs else math.asin(rs / d)
            if abs(beta - b) < half:
                beta = b - half if beta < b else b + half
                deflected = True
        omega = self.gains.bearing_per_s * beta
        if self._prev_dpsi is not None and not deflected:
            los_rate = (o.dpsi_los_rad - self._prev_dpsi) / self.dt + G * o.nz_g / v
            omega += self.gains.pn_gain * los_rate
        self._prev_dpsi = o.dpsi_los_rad
        nz = v * omega / G
        return np.array([min(max(nz / self.scale.nz_max, -1.0), 1.0)], dtype=np.float32)
