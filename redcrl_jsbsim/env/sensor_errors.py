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
from typing import NamedTuple, Sequence

import numpy as np

from redcrl_jsbsim.env.sensing import Sensor, SensorReading
from redcrl_jsbsim.scenario.realism import SensorErrors
from redcrl_jsbsim.world import Threat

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
        #: sigma of the navigation errors: east, north, altitude, heading, speed
        self._sigma = np.array([nav.position_sigma_m, nav.position_sigma_m, nav.altitude_sigma_m,
                                math.radians(nav.heading_sigma_deg), nav.speed_sigma_mps])
        p = errors.detection_probability
        self._p_detect = (p.left, p.front, p.right)
        self._range_sigma = errors.range_sigma_m
        self._bearing_sigma = math.radians(errors.bearing_sigma_deg)
        self._delay = errors.target.delay_decisions
        self._target_sigma = errors.target.position_sigma_m
        self._sensor = sensor
        self._rng = np.random.default_rng(0)
        self._nav = np.zeros(5)
        self._target_history: deque[tuple[float, float]] = deque(maxlen=self._delay + 1)

    def reset(self, rng: np.random.Generator, target_e: float, target_n: float) -> None:
        """A new episode: navigation errors from their stationary distribution, the datalink filled
        with the target's start (nothing older exists)."""
        self._rng = rng
        self._nav = self._sigma * rng.standard_normal(5)
        self._target_history.clear()
        self._target_history.extend([(target_e, target_n)] * (self._delay + 1))

    def advance(self, target_e: float, target_n: float) -> None:
        """One decision later: the navigation errors wander, the datalink gets the target's position."""
        self._nav = self._a * self._nav + self._b * self._sigma * self._rng.standard_normal(5)
        self._target_history.append((target_e, target_n))

    def sense(self, e: float, n: float, alt: float, heading: float, tas: float,
              threats: Sequence[Threat]) -> Sensed:
        """The sensed own state, target line of sight and threat reading at the true (e, n, heading)."""
        de, dn, dh, dpsi, dv = self._nav
        se, sn, s_heading = e + de, n + dn, (heading + dpsi) % _TAU
        rng = self._rng
        te, tn = self._target_history[0]
        noise = self._target_sigma * rng.standard_normal(2)
        te, tn = te + float(noise[0]), tn + float(noise[1])
        lx, ly = te - se, tn - sn
        d_los = math.hypot(lx, ly)
        dpsi_los = (math.atan2(lx, ly) - s_heading + _PI) % _TAU - _PI
        return Sensed(se, sn, alt + dh, s_heading, tas + dv, te, tn, d_los, dpsi_los,
                      self._measure_threats(e, n, heading, threats))

    def _measure_threats(self, e: float, n: float, heading: float, threats: Sequence[Threat]) -> SensorReading:
        sensor, rng = self._sensor, self._rng
        hits = sensor.hits(e, n, heading, threats)
        if not hits:
            return sensor.pick(())
        draws = rng.random(len(hits))
        noise = rng.standard_normal((len(hits), 2))
        measured = []
        for (i, d, b), u, (nd, nb) in zip(hits, draws, noise):
            k = sensor.sector_of(b)
            if k < 0 or u >= self._p_detect[k]:
                continue
            d_m = max(d + self._range_sigma * float(nd), 0.0)
            b_m = (b + self._bearing_sigma * float(nb) + _PI) % _TAU - _PI
            if d_m <= sensor.range_m:
                measured.append((i, d_m, b_m))
        return sensor.pick(measured)
