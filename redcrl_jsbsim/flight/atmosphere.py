"""Moving air for one episode: steady wind, discrete gusts and JSBSim's own turbulence models.

Everything is written through JSBSim's atmosphere properties, in the order the
simulator needs (measured on jsbsim 1.3.3):

- the **steady wind** goes into the initial conditions (``ic/vw-mag-fps``,
  ``ic/vw-dir-deg``, the direction it blows *to*) together with the ground velocity
  that puts the air-relative velocity on the heading at the wanted true airspeed;
  ``run_ic`` hands the wind to FGWinds and the trim then starts in moving air (a wind
  written to ``atmosphere/wind-*-fps`` before ``run_ic`` or the trim is reset by them);
- **turbulence** (``atmosphere/turb-type``: 0 none, 3 MIL-F-8785C Dryden, 4 Tustin
  Dryden; ``atmosphere/turbulence/milspec/severity``, the probability-of-exceedance
  index 1..7, and ``.../windspeed_at_20ft_AGL-fps``, which sets the intensity below
  1000 ft AGL) is switched on after the trim, which fails in turbulent air;
- FGWinds' random generator is seeded through ``atmosphere/randomseed`` before
  ``run_ic``: the same seed gives the same turbulence bit for bit, another seed
  another sequence;
- **gusts** are JSBSim 1-cosine gusts (``atmosphere/cosine-gust/*``, local NED frame),
  started at drawn times by :meth:`AtmosphereRun.due` from the decision loop.

Still air (:data:`STILL_AIR`) writes nothing, so still-air episodes are the ones
flown before moving air existed, bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import jsbsim

FT = 0.3048
TURBULENCE_MODELS = {"none": 0, "milspec": 3, "tustin": 4}  #: scenario name -> atmosphere/turb-type
_COSINE_GUST_FRAME_NED = 3


@dataclass(frozen=True)
class Gust:
    """A 1-cosine gust: starts at ``t_s``, ramps up over ``rise_s``, holds, ramps down over ``fall_s``."""

    t_s: float
    north_mps: float  #: the gust's velocity (direction and magnitude), local frame
    east_mps: float
    rise_s: float
    steady_s: float
    fall_s: float


@dataclass(frozen=True)
class Atmosphere:
    """The air of one episode, already drawn (the scenario layer draws ranges; see env.weather)."""

    wind_north_mps: float = 0.0  #: steady wind, the velocity of the air mass (positive = blowing to the north)
    wind_east_mps: float = 0.0
    turbulence: int = 0  #: atmosphere/turb-type (see TURBULENCE_MODELS)
    severity: int = 0  #: MIL-F-8785C probability-of-exceedance index 1..7 (0 = off)
    windspeed_20ft_mps: float = 0.0
    seed: int = 0  #: atmosphere/randomseed, 0..2**31 - 2
    gusts: tuple[Gust, ...] = ()

    @property
    def still(self) -> bool:
        return self == STILL_AIR

    @property
    def wind_mps(self) -> float:
        return math.hypot(self.wind_north_mps, self.wind_east_mps)


STILL_AIR = Atmosphere()


def wind_from(speed_mps: float, from_deg: float) -> tuple[float, float]:
    """(north, east) velocity of a wind of ``speed_mps`` blowing *from* ``from_deg`` (meteorological)."""
    to = math.radians(from_deg + 180.0)
    return speed_mps * math.cos(to), speed_mps * math.sin(to)


def set_initial_air(fdm: jsbsim.FGFDMExec, air: Atmosphere, tas_mps: float, heading_deg: float) -> None:
    """Before ``run_ic``: the random seed, the wind, and the ground velocity of flight at ``tas_mps``
    along ``heading_deg`` through that wind (the initial altitude and heading are already set)."""
    if air.still:
        return
    fdm["atmosphere/randomseed"] = air.seed
    if air.wind_mps == 0.0:
        return
    fdm["ic/vw-mag-fps"] = air.wind_mps / FT
    fdm["ic/vw-dir-deg"] = math.degrees(math.atan2(air.wind_east_mps, air.wind_north_mps)) % 360.0
    h = math.radians(heading_deg)
    fdm["ic/vn-fps"] = (tas_mps * math.cos(h) + air.wind_north_mps) / FT
    fdm["ic/ve-fps"] = (tas_mps * math.sin(h) + air.wind_east_mps) / FT
    fdm["ic/vd-fps"] = 0.0


def start_turbulence(fdm: jsbsim.FGFDMExec, air: Atmosphere) -> None:
    """After the trim: switch the turbulence model on."""
    if air.turbulence == 0:
        return
    fdm["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] = air.windspeed_20ft_mps / FT
    fdm["atmosphere/turbulence/milspec/severity"] = air.severity
    fdm["atmosphere/turb-type"] = air.turbulence


def start_gust(fdm: jsbsim.FGFDMExec, gust: Gust) -> None:
    magnitude = math.hypot(gust.north_mps, gust.east_mps)
    fdm["atmosphere/cosine-gust/startup-duration-sec"] = gust.rise_s
    fdm["atmosphere/cosine-gust/steady-duration-sec"] = gust.steady_s
    fdm["atmosphere/cosine-gust/end-duration-sec"] = gust.fall_s
    fdm["atmosphere/cosine-gust/magnitude-ft_sec"] = magnitude / FT
    fdm["atmosphere/cosine-gust/frame"] = _COSINE_GUST_FRAME_NED
    fdm["atmosphere/cosine-gust/X-velocity-ft_sec"] = gust.north_mps / FT
    fdm["atmosphere/cosine-gust/Y-velocity-ft_sec"] = gust.east_mps / FT
    fdm["atmosphere/cosine-gust/Z-velocity-ft_sec"] = 0.0
    fdm["atmosphere/cosine-gust/start"] = 1


class AtmosphereRun:
    """The gusts still to come in one episode; :meth:`due` starts those whose time has come."""

    __slots__ = ("_gusts", "_next_t")

    def __init__(self, air: Atmosphere) -> None:
        self._gusts = sorted(air.gusts, key=lambda g: g.t_s, reverse=True)
        self._next_t = self._gusts[-1].t_s if self._gusts else math.inf

    def due(self, fdm: jsbsim.FGFDMExec, t_s: float) -> None:
        """Start every gust whose time is at most ``t_s`` (cheap when none is: one comparison)."""
        while t_s >= self._next_t:
            start_gust(fdm, self._gusts.pop())
            self._next_t = self._gusts[-1].t_s if self._gusts else math.inf


class WindReader:
    """The wind the aircraft is in now (steady + gust + turbulence), m/s, through property nodes."""

    __slots__ = ("_getters",)

    def __init__(self, fdm: jsbsim.FGFDMExec) -> None:
        manager = fdm.get_property_manager()
        self._getters = tuple(manager.get_node(f"atmosphere/total-wind-{axis}-fps").get_double_value
                              for axis in ("north", "east", "down"))

    def read(self) -> tuple[float, float, float]:
        n, e, d = (g() * FT for g in self._getters)
        return n, e, d
