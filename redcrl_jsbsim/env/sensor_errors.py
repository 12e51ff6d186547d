"""What the UAV's sensors report instead of the truth: the scenario's ``sensor.errors``.

- **Navigation** (own position, altitude, heading, true airspeed): each error is a
  first-order Gauss-Markov process, ``x' = a x + sqrt(1 - a^2) sigma w`` with
  ``a = exp(-dt / tau)``, started from its stationary distribution: an error that
  wanders with correlation time ``tau``, not white noise per step.
- **Threats**: the on-board sensor measures range and bearing relative to the
  airframe, so the navigation error does not enter; each threat in range is
  detected with its sector's probability in every decision, and its range and
  bearing get white Gaussian noise; the sector follows the measured bearing
  (a measured range beyond the sensor range or a bearing behind it is unseen).
- **Target**: its position arrives over a datalink ``delay_decisions`` old with
  white position noise; distance and bearing are then computed from the *sensed*
  own position and heading.

Every draw comes from the generator passed to :meth:`SensorErrorModel.reset`
(spawned off the env's ``np_random``), in a fixed order, so a seed fixes them.
"""

from __future__ import annotations

import math
from collections import deque
from typing import NamedTuple

import numpy as np

from redcrl_jsbsim.env.sensing import Sensor, SensorReading
from redcrl_jsbsim.scenario.realism import SensorErrors

_PI, _TAU = math.pi, 2.0 * math.pi


class Sensed(NamedTuple):
    """What the agent saw in one decision (SI, radians); ``info["sensed"]``."""

    e_m: float  #: own position (navigation solution)
    n_m: float
    alt_m: float
    heading_rad: float
    tas_mps: float
    target_e_m: float  #: the target's position as the datalink reports it
    target_n_m: float
    d_los_m: float
    dpsi_los_rad: float
    reading: SensorReading  #: threats per sector as measured


class SensorErrorModel:
    """Navigation error, detection, range / bearing noise and the target datalink of one episode."""

    def __init__(self, errors: SensorErrors, sensor: Sensor, decision_period_s: float) -> None:
        nav = errors.navigation
        self._a = math.exp(-decision_period_s / nav.correlation_time_s)
        self._b = math.sqrt(1.0 - self._a * self._a)
        #: sigma of the navigation errors: east, north, altitude, heading, speed (Python floats: five
        #: numbers per step are cheaper than numpy arrays)
        self._sigma = (nav.position_sigma_m, nav.position_sigma_m, nav.altitude_sigma_m,
                       math.radians(nav.heading_sigma_deg), nav.speed_sigma_mps)
        p = errors.detection_probability
        self._p_detect = (p.left, p.front, p.right)
        self._range_sigma = errors.range_sigma_m
        self._bearing_sigma = math.radians(errors.bearing_sigma_deg)
        self._delay = errors.target.delay_decisions
        self._target_sigma = errors.target.position_sigma_m
        self._sensor = sensor
        self._rng = np.random.default_rng(0)
        self._nav = [0.0] * 5
        self._target_history: deque[tuple[float, float]] = deque(maxlen=self._delay + 1)

    def reset(self, rng: np.random.Generator, target_e: float, target_n: float) -> None:
        """A new episode: navigation errors from their stationary distribution, the datalink filled
        with the target's start (nothing older exists)."""
        self._rng = rng
        self._nav = [s * z for s, z in zip(self._sigma, rng.standard_normal(5).tolist())]
        self._target_history.clear()
        self._target_history.extend([(target_e, target_n)] * (self._delay + 1))

    def advance(self, target_e: float, target_n: float) -> None:
        """One decision later: the navigation errors wander, the datalink gets the target's position."""
        a, b = self._a, self._b
        self._nav = [a * x + b * s * z for x, s, z in zip(self._nav, self._sigma, self._rng.standard_normal(5).tolist())]
        self._target_history.append((target_e, target_n))

    def sense(self, e: float, n: float, alt: float, heading: float, tas: float,
              hits: list[tuple[int, float, float]]) -> Sensed:
        """The sensed own state, target line of sight and threat reading at the true (e, n, heading);
        ``hits`` are the true (index, distance, bearing) of the threats in range (``Sensor.hits``)."""
        de, dn, dh, dpsi, dv = self._nav
        se, sn, s_heading = e + de, n + dn, (heading + dpsi) % _TAU
        z = self._rng.standard_normal(2 + 2 * len(hits)).tolist()  # target east, north, then range, bearing per hit
        te, tn = self._target_history[0]
        te, tn = te + self._target_sigma * z[0], tn + self._target_sigma * z[1]
        lx, ly = te - se, tn - sn
        d_los = math.hypot(lx, ly)
        dpsi_los = (math.atan2(lx, ly) - s_heading + _PI) % _TAU - _PI
        return Sensed(se, sn, alt + dh, s_heading, tas + dv, te, tn, d_los, dpsi_los,
                      self._measure_threats(hits, z[2:]))

    def _measure_threats(self, hits: list[tuple[int, float, float]], z: list[float]) -> SensorReading:
        sensor = self._sensor
        if not hits:
            return sensor.pick(())
        draws = self._rng.random(len(hits)).tolist()
        measured = []
        p_detect, range_sigma, bearing_sigma, range_m = self._p_detect, self._range_sigma, self._bearing_sigma, \
            sensor.range_m
        for j, (i, d, b) in enumerate(hits):
            k = sensor.sector_of(b)
            if k < 0 or draws[j] >= p_detect[k]:
                continue
            d_m = max(d + range_sigma * z[2 * j], 0.0)
            b_m = (b + bearing_sigma * z[2 * j + 1] + _PI) % _TAU - _PI
            if d_m <= range_m:
                measured.append((i, d_m, b_m))
        return sensor.pick(measured)
