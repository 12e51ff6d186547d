"""Draw one episode's air from the scenario's ``atmosphere`` section."""

from __future__ import annotations

import math

import numpy as np

from redcrl_jsbsim.flight import STILL_AIR, TURBULENCE_MODELS, Atmosphere, Gust, wind_from
from redcrl_jsbsim.scenario.realism import Atmosphere as AtmosphereSection

_JSBSIM_SEED_MAX = 2**31 - 1


def draw_atmosphere(section: AtmosphereSection, rng: np.random.Generator, duration_s: float) -> Atmosphere:
    """Wind speed and direction from their ranges, the turbulence seed, and the gusts over ``duration_s``."""
    if section.still:
        return STILL_AIR
    wind, turb = section.wind, section.turbulence
    north, east = wind_from(float(rng.uniform(*wind.speed_mps)), float(rng.uniform(*wind.from_deg)))
    model = TURBULENCE_MODELS[turb.model]
    return Atmosphere(
        wind_north_mps=north,
        wind_east_mps=east,
        turbulence=model,
        severity=turb.severity if model else 0,
        windspeed_20ft_mps=turb.windspeed_20ft if model else 0.0,
        seed=int(rng.integers(1, _JSBSIM_SEED_MAX)),
        gusts=_draw_gusts(section, rng, duration_s),
    )


def _draw_gusts(section: AtmosphereSection, rng: np.random.Generator, duration_s: float) -> tuple[Gust, ...]:
    g = section.gusts
    if g is None:
        return ()
    gusts = []
    t = float(rng.exponential(g.mean_interval_s))
    while t < duration_s:
        speed, direction = float(rng.uniform(*g.speed_mps)), float(rng.uniform(0.0, 2.0 * math.pi))
        gusts.append(Gust(t, speed * math.cos(direction), speed * math.sin(direction), g.rise_s, g.steady_s, g.fall_s))
        t += g.rise_s + g.steady_s + g.fall_s + float(rng.exponential(g.mean_interval_s))
    return tuple(gusts)
