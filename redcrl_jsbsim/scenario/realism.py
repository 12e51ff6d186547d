"""Scenario sections for moving air and imperfect sensors; every default is still air and perfect sensing.

``atmosphere``: the steady wind (speed and the direction it blows *from*, each a
fixed value or a ``[lo, hi]`` range drawn per episode), optional 1-cosine gusts
at random times, and one of JSBSim's turbulence models (``none``, ``tustin``,
``milspec``: both Dryden spectra after MIL-F-8785C) with a severity (``light``,
``moderate``, ``severe`` or the probability-of-exceedance index 1..7) and the wind
speed at 20 ft, which sets the intensity below 1000 ft above ground.

``sensor.errors``: a wandering navigation error of the own position, altitude,
heading and speed (first-order Gauss-Markov with a correlation time), a
detection probability per sector and decision, range and bearing noise on each
detected threat, and a target datalink delayed by a number of decisions with
position noise.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field

from redcrl_jsbsim.scenario.fields import MAX_DISTANCE_M, Strict, range_of
from redcrl_jsbsim.validate import Int, Real

#: severity name -> MIL-F-8785C probability-of-exceedance index (JSBSim's table rows 1..7)
SEVERITY_INDEX = {"light": 3, "moderate": 4, "severe": 6}
_KT = 0.514444
MAX_WIND_MPS = 150.0
"""Strongest steady wind or gust (jet streams reach about 100 m/s)."""
WindRange = range_of(ge=0, le=MAX_WIND_MPS)
WindSpeed = Annotated[Real, Field(ge=0, le=MAX_WIND_MPS)]
Seconds = Annotated[Real, Field(gt=0, le=1e6)]
Sigma = Annotated[Real, Field(ge=0, le=MAX_DISTANCE_M)]
Probability = Annotated[Real, Field(ge=0, le=1)]


def _severity_index(value: Any) -> Any:
    """A name light / moderate / severe stands for the index 3 / 4 / 6."""
    if isinstance(value, str):
        if value not in SEVERITY_INDEX:
            raise ValueError(f"light, moderate, severe or an index 1..7, got {value!r}")
        return SEVERITY_INDEX[value]
    return value


class Wind(Strict):
    speed_mps: WindRange = (0.0, 0.0)
    """Steady wind speed, m/s (a range is drawn per episode)."""
    from_deg: range_of(ge=0, le=360) = (0.0, 360.0)
    """Meteorological direction: where the wind comes from (270 = a west wind, blowing east)."""


class Gusts(Strict):
    """1-cosine gusts in a random horizontal direction; the waits between them are exponential."""

    mean_interval_s: Seconds
    """Mean wait between two gusts, seconds (exponentially distributed)."""
    speed_mps: range_of(gt=0, le=MAX_WIND_MPS)
    """Peak gust speed, m/s, drawn per gust."""
    rise_s: Seconds = 2.0
    """Seconds from zero to the peak (1-cosine ramp)."""
    steady_s: Annotated[Real, Field(ge=0, le=1e6)] = 1.0
    """Seconds the peak is held."""
    fall_s: Seconds = 2.0
    """Seconds from the peak back to zero."""


class Turbulence(Strict):
    model: Literal["none", "tustin", "milspec"] = "none"
    """JSBSim turbulence model: none, tustin or milspec (both Dryden spectra after MIL-F-8785C)."""
    severity: Annotated[Int, Field(ge=1, le=7), BeforeValidator(_severity_index)] = SEVERITY_INDEX["moderate"]
    """Probability-of-exceedance index 1..7 of MIL-F-8785C, or light (3), moderate (4), severe (6)."""
    windspeed_20ft_mps: WindSpeed | None = None
    """Wind speed 20 ft above ground (intensity below 1000 ft); default by severity: 15 / 30 / 45 kt."""

    @property
    def windspeed_20ft(self) -> float:
        if self.windspeed_20ft_mps is not None:
            return self.windspeed_20ft_mps
        knots = 15.0 if self.severity <= 3 else (30.0 if self.severity <= 5 else 45.0)
        return knots * _KT


class Atmosphere(Strict):
    wind: Wind = Wind()
    """The steady wind (default: none)."""
    gusts: Gusts | None = None
    """Random 1-cosine gusts (default: none)."""
    turbulence: Turbulence = Turbulence()
    """Continuous turbulence (default: none)."""

    @property
    def still(self) -> bool:
        return self.wind.speed_mps == (0.0, 0.0) and self.gusts is None and self.turbulence.model == "none"


class Navigation(Strict):
    """Own-ship navigation error: each value wanders as a first-order Gauss-Markov process."""

    position_sigma_m: Sigma = 0.0
    """Standard deviation of the horizontal position error, metres."""
    altitude_sigma_m: Sigma = 0.0
    """Standard deviation of the altitude error, metres."""
    heading_sigma_deg: Annotated[Real, Field(ge=0, le=180)] = 0.0
    """Standard deviation of the heading error, degrees."""
    speed_sigma_mps: Annotated[Real, Field(ge=0, le=1000)] = 0.0
    """Standard deviation of the airspeed error, m/s."""
    correlation_time_s: Seconds = 60.0
    """Correlation time of every navigation error, seconds (lag-1 autocorrelation exp(-dt / tau))."""


def _per_sector(value: Any) -> Any:
    """One number is the probability of every sector."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return {"left": value, "front": value, "right": value}
    return value


class Detection(Strict):
    """Probability that a threat in a sector is seen in one decision (independently each decision)."""

    left: Probability = 1.0
    """Detection probability in the left sector."""
    front: Probability = 1.0
    """Detection probability in the front sector."""
    right: Probability = 1.0
    """Detection probability in the right sector."""


class TargetLink(Strict):
    """The target's position comes over a datalink: ``delay_decisions`` old, with position noise."""

    delay_decisions: Int = Field(0, ge=0, le=1000)
    """Age of the target position the agent sees, in decisions."""
    position_sigma_m: Sigma = 0.0
    """Standard deviation of the noise on the received target position, metres."""


class SensorErrors(Strict):
    navigation: Navigation = Navigation()
    """Own-ship navigation error."""
    detection_probability: Annotated[Detection, BeforeValidator(_per_sector)] = Detection()
    """Per-sector probability of seeing a threat in one decision."""
    range_sigma_m: Sigma = 0.0
    """White noise on each detected threat range, metres."""
    bearing_sigma_deg: Annotated[Real, Field(ge=0, le=180)] = 0.0
    """White noise on each detected threat bearing, degrees."""
    target: TargetLink = TargetLink()
    """The target datalink: delay and position noise."""

    @property
    def perfect(self) -> bool:
        return self == SensorErrors()
