"""The scenario file format: one pydantic model per YAML section.

Every model forbids unknown keys so a typo is an error, not a silently ignored
setting. Ranges (``[lo, hi]``) are drawn uniformly at every reset; a single
number means a fixed value (field types: :mod:`.fields`; the ``atmosphere``
and ``sensor.errors`` sections: :mod:`.realism`). Cross-field and geometric consistency (launch area
inside the zone, cutoff <= influence radius, ...) lives in
:mod:`redcrl_jsbsim.scenario.checks`, where each failure can name its field.
Units are SI; angles end in ``_deg`` in the file.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import Field, PrivateAttr, model_validator
from pydantic import Strict as StrictType

from redcrl_jsbsim.scenario.fields import (MAX_DISTANCE_M, MAX_SPEED_MPS, MAX_THREATS, AngleRange, Distance,
                                           FractionRange, Point, PositiveRange, SpeedRange, Strict,
                                           Text, Weight, range_of)
from redcrl_jsbsim.scenario.realism import Atmosphere, SensorErrors
from redcrl_jsbsim.validate import Int, Real


class Reference(Strict):
    """Origin of the local east-north-up frame (the centre of the mission zone)."""

    lat_deg: Real = Field(ge=-80, le=80)
    lon_deg: Real = Field(ge=-180, le=180)


class Timing(Strict):
    physics_hz: Real = Field(120.0, gt=0, le=1000)
    """JSBSim steps per second; at most 1000 (an episode's cost grows with it)."""
    decision_period_s: Real = Field(0.1, gt=0, le=10)
    time_limit_s: Real = Field(gt=0, le=7200)


class Zone(Strict):
    """Rectangle centred on the reference point; leaving it or the altitude band ends the episode."""

    size_m: tuple[Distance, Distance]
    alt_min_m: Real = Field(ge=0, le=100_000)
    alt_max_m: Real = Field(gt=0, le=100_000)


class Rect(Strict):
    center_m: Point
    size_m: tuple[Annotated[Real, Field(ge=0, le=MAX_DISTANCE_M)], Annotated[Real, Field(ge=0, le=MAX_DISTANCE_M)]]


class Uav(Strict):
    launch_area: Rect
    altitude_m: PositiveRange
    tas_mps: range_of(gt=0, le=MAX_SPEED_MPS)
    heading_offset_deg: range_of(ge=-180, le=180) = (0.0, 0.0)
    """Initial heading relative to the bearing of the target's start."""


class Stationary(Strict):
    kind: Literal["stationary"]


class ConstantVelocity(Strict):
    kind: Literal["constant_velocity"]
    speed_mps: SpeedRange
    heading_deg: AngleRange


class Waypoints(Strict):
    """Absolute route (ENU metres) driven after the start point."""

    kind: Literal["waypoints"]
    speed_mps: SpeedRange
    waypoints_m: list[Point] = Field(min_length=1, max_length=1000)
    at_end: Literal["stop", "loop", "reverse"] = "loop"


class RandomHeading(Strict):
    """Constant speed; every ``change_interval_s`` the heading changes by U(-max, max)."""

    kind: Literal["random_heading"]
    speed_mps: SpeedRange
    heading_deg: AngleRange
    change_interval_s: Real = Field(ge=0.01, le=1e6)
    max_change_deg: Real = Field(gt=0, le=180)


class Patrol(Strict):
    """Loop through waypoints given as offsets from the drawn start, turned by ``rotation_deg``."""

    kind: Literal["patrol"]
    speed_mps: SpeedRange
    offsets_m: list[Point] = Field(min_length=1, max_length=1000)
    rotation_deg: AngleRange = (0.0, 360.0)


TargetMotion = Annotated[
    Union[Stationary, ConstantVelocity, Waypoints, RandomHeading], Field(discriminator="kind")
]
ThreatMotion = Annotated[Union[Stationary, ConstantVelocity, Patrol], Field(discriminator="kind")]


class Target(Strict):
    start_m: Point
    motion: TargetMotion = Stationary(kind="stationary")


class Threats(Strict):
    """Threats drawn around the line from the UAV's start to the target's start (paper Fig. 9).

    A threat's centre is ``uav + s * (target - uav) + o * unit_left`` with
    ``s ~ along_fraction`` and ``o ~ lateral_offset_m`` (positive = left of the line).
    """

    count: Int = Field(ge=0, le=MAX_THREATS)
    along_fraction: FractionRange
    lateral_offset_m: range_of(ge=-1e6, le=1e6)
    influence_radius_m: PositiveRange
    cutoff_radius_m: PositiveRange
    motion: ThreatMotion = Stationary(kind="stationary")


class Sensor(Strict):
    """Front-hemisphere sensor: sectors left [-az, -f), front [-f, f], right (f, az]."""

    range_m: Distance
    azimuth_deg: Real = Field(90.0, gt=0, le=90)
    front_half_width_deg: Real = Field(30.0, gt=0, lt=90)
    errors: SensorErrors = SensorErrors()
    """Navigation error, detection probability, range / bearing noise, target datalink (default: none)."""


class Mission(Strict):
    r_det_m: Distance
    """Success when the horizontal distance to the target is at most this (the final curriculum stage)."""


class Curriculum(Strict):
    """ADT range over R_det: stages from ``r_det_max_m`` (easiest) down to ``r_det_min_m``.

    ``r_det_min_m`` is the scenario's own ``mission.r_det_m``; it may be omitted in the file.
    """

    r_det_min_m: Distance
    r_det_max_m: Distance
    n_stages: Int = Field(ge=1, le=100)


class BasicReward(Strict):
    success: Weight = 10.0
    takeover: Weight = -1.0
    failure: Weight = -1.0


class PotentialWeights(Strict):
    """Weights of Phi_d, Phi_psi and Phi_thr, and the range over which Phi_thr's f_norm runs."""

    distance: Weight = 1.0
    azimuth: Weight = 1.0
    threat: Weight = 1.0
    threat_range: Literal["sensor", "influence"] = "sensor"
    """sensor: f_norm(d) over [0, sensor range], every sensed threat lowers Phi; influence: over the threat's
    [cutoff, influence] radii, so Phi_thr is 0 outside the influence radius and -1/2 at the cutoff."""


class EventRewards(Strict):
    """Immediate reward r_j of the six events (paper Table 1)."""

    los_lock_in: Weight = 1.0
    approach: Weight = 1.0
    front_threat_gone: Weight = 1.0
    fewer_threats: Weight = 1.0
    los_unlock: Weight = -1.0
    new_threat: Weight = -1.0


class Reward(Strict):
    gamma: Real = Field(0.9, gt=0, le=1)
    """Discount used in the shaping term; set it to the agent's gamma to keep the optimal policy."""
    basic: BasicReward = BasicReward()
    potential: PotentialWeights = PotentialWeights()
    events: EventRewards = EventRewards()
    event_decay: Real = Field(1.0, gt=0, le=1e3)
    """An event pays r_j * exp(-event_decay * t), t = decisions since it last occurred."""
    events_scope: Literal["field_of_view", "observed"] = "field_of_view"
    """Threats events 3, 4 and 6 count: every threat in the sensor's field of view, or only each sector's
    nearest (the ones the observation and Phi_thr show)."""
    front_gone_on: Literal["left_front", "undetected"] = "left_front"
    """Event 3 fires when a counted front threat leaves the front sector (also into a side sector), or only
    when it is no longer counted at all (spec Table 1: "no longer detected")."""
    zero_terminal_potential: Annotated[bool, StrictType()] = False
    """Phi(s_T) = 0 on a terminated step (not on a time-limit truncation, which bootstraps), so the shaped
    return sums to -Phi(s_0) and no longer depends on where the episode ends."""


HASH_NEUTRAL_DEFAULTS = {"events_scope": "field_of_view", "front_gone_on": "left_front",
                         "zero_terminal_potential": False}
"""Reward options added after content hashes were first written: at these values (the behaviour before
them) they stay out of the hash, so checkpoints and policy cards from before still match their scenario."""


class Scenario(Strict):
    name: Annotated[Text, Field(min_length=1, max_length=200)]
    description: Text = ""
    aircraft: Annotated[str, StrictType(), Field(pattern=r"^[A-Za-z0-9_.-]{1,100}$")] = "f16"
    """A name in aircraft/ (letters, digits, ``_ . -``; no path)."""
    reference: Reference
    timing: Timing
    zone: Zone
    uav: Uav
    target: Target
    threats: Threats
    sensor: Sensor
    mission: Mission
    curriculum: Curriculum
    reward: Reward = Reward()
    atmosphere: Atmosphere = Atmosphere()
    """Steady wind, gusts and turbulence (default: still air)."""
    _source: Path | None = PrivateAttr(None)

    @model_validator(mode="before")
    @classmethod
    def _curriculum_ends_at_mission(cls, data: Any) -> Any:
        """Fill ``curriculum.r_det_min_m`` from ``mission.r_det_m`` so the value has one source."""
        if isinstance(data, dict) and isinstance(data.get("curriculum"), dict):
            mission = data.get("mission")
            if isinstance(mission, dict) and "r_det_m" in mission:
                curriculum = dict(data["curriculum"])
                curriculum.setdefault("r_det_min_m", mission["r_det_m"])
                data = {**data, "curriculum": curriculum}
        return data

    @property
    def source(self) -> Path | None:
        """The file this scenario was loaded from (None when built in code); errors name it."""
        return self._source

    def content_sha256(self) -> str:
        """SHA-256 of the resolved scenario (``base:`` files merged, defaults filled): equal for equal content,
        wherever the file lives; training checkpoints keep it so a resume notices an edited scenario."""
        data = self.model_dump(mode="json")
        reward = data["reward"]
        for key, value in HASH_NEUTRAL_DEFAULTS.items():
            if reward[key] == value:
                del reward[key]
        text = json.dumps(data, sort_keys=True)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    @property
    def r_det_m(self) -> float:
        return self.mission.r_det_m

    @property
    def max_steps(self) -> int:
        """Decisions until the time limit truncates the episode."""
        return int(round(self.timing.time_limit_s / self.timing.decision_period_s))
