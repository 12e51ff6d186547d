"""Field types shared by every scenario section: ranges, bounded numbers, text, and the strict base model.

Ranges (``[lo, hi]``) are drawn uniformly at every reset; a single number means
a fixed value. Numbers are finite ints or floats, never bools or strings.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field
from pydantic import Strict as StrictType

from redcrl_jsbsim.validate import Real


def _scalar_to_pair(value: Any) -> Any:
    """One number x is the fixed range [x, x]."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return (value, value)
    return value


def _ordered(pair: tuple[float, float]) -> tuple[float, float]:
    if pair[0] > pair[1]:
        raise ValueError(f"a range [lo, hi] with lo <= hi, got [{pair[0]}, {pair[1]}]")
    return pair


MAX_DISTANCE_M = 1e6
"""Largest zone side, coordinate, radius or sensor range (1000 km; the default zone is 100 km)."""
MAX_SPEED_MPS = 1000.0
"""Fastest target or threat."""
MAX_THREATS = 64
"""Most threats in a scenario, a reset (``n_threats``) or a threat sweep."""
MAX_WEIGHT = 1e6
"""Largest magnitude of a reward weight."""


def range_of(**bounds: float) -> Any:
    """A ``[lo, hi]`` range whose two ends both satisfy ``bounds`` (ge, gt, le, lt)."""
    end = Annotated[Real, Field(**bounds)]
    return Annotated[tuple[end, end], BeforeValidator(_scalar_to_pair), AfterValidator(_ordered)]


PositiveRange = range_of(gt=0, le=MAX_DISTANCE_M)
SpeedRange = range_of(ge=0, le=MAX_SPEED_MPS)
FractionRange = range_of(ge=0, le=1)
AngleRange = range_of(ge=-360, le=360)
Coordinate = Annotated[Real, Field(ge=-MAX_DISTANCE_M, le=MAX_DISTANCE_M)]
Point = tuple[Coordinate, Coordinate]
Distance = Annotated[Real, Field(gt=0, le=MAX_DISTANCE_M)]
Weight = Annotated[Real, Field(ge=-MAX_WEIGHT, le=MAX_WEIGHT)]
Text = Annotated[str, StrictType(), Field(max_length=10_000)]


class Strict(BaseModel):
    """Base of every section: unknown keys are errors; loaded scenarios are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
