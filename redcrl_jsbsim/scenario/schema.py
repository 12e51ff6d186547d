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
    """Latitude of the zone centre, degrees."""
    lon_deg: Real = Field(ge=-180, le=180)
    """Longitude of the zone centre, degrees."""


class Timing(Strict):
    physics_hz: Real = Field(120.0, gt=0, le=1000)
    """JSBSim steps per second; at most 1000 (an episode's cost grows with it)."""
    decision_period_s: Real = Field(0.1, gt=0, le=10)
    """Seconds between two agent decisions (one action each); the physics steps run in between."""
    time_limit_s: Real = Field(gt=0, le=7200)
    """Simulated seconds after which the episode is truncated (reason ``time_limit``)."""


class Zone(Strict):
    """Rectangle centred on the reference point; leaving it or the altitude band ends the episode."""

    size_m: tuple[Distance, Distance]
    """East-west and north-south side of the zone, metres."""
    alt_min_m: Real = Field(ge=0, le=100_000)
    """Lowest altitude of the band, metres above sea level; below it the episode ends (``altitude``)."""
    alt_max_m: Real = Field(gt=0, le=100_000)
    """Highest altitude of the band, metres; above it the episode ends (``altitude``)."""


class Rect(Strict):
    center_m: Point
    """Centre of the rectangle, east and north metres from the reference point."""
    size_m: tuple[Annotated[Real, Field(ge=0, le=MAX_DISTANCE_M)], Annotated[Real, Field(ge=0, le=MAX_DISTANCE_M)]]
    """East-west and north-south side of the rectangle, metres (0: a point)."""


class Uav(Strict):
    launch_area: Rect
    """Rectangle the UAV starts in, drawn uniformly at every reset."""
    altitude_m: PositiveRange
    """Initial altitude, metres; the autopilot holds it."""
    tas_mps: range_of(gt=0, le=MAX_SPEED_MPS)
    """Initial true airspeed, m/s; the autopilot holds it (inside the aircraft envelope)."""
    heading_offset_deg: range_of(ge=-180, le=180) = (0.0, 0.0)
    """Initial heading relative to the bearing of the target's start."""


class Stationary(Strict):
    kind: Literal["stationary"]
    """Selects this motion: does not move."""


class ConstantVelocity(Strict):
    kind: Literal["constant_velocity"]
    """Selects this motion: a straight line at constant speed."""
    speed_mps: SpeedRange
    """Ground speed, m/s."""
    heading_deg: AngleRange
    """Course, degrees clockwise from north."""


class Waypoints(Strict):
    """Absolute route (ENU metres) driven after the start point."""

    kind: Literal["waypoints"]
    """Selects this motion: drive a route of absolute waypoints."""
    speed_mps: SpeedRange
    """Ground speed, m/s."""
    waypoints_m: list[Point] = Field(min_length=1, max_length=1000)
    """The route, east and north metres from the reference point, driven after the start point."""
    at_end: Literal["stop", "loop", "reverse"] = "loop"
    """At the last waypoint: stop, loop back to the first, or drive the route in reverse."""


class RandomHeading(Strict):
    """Constant speed; every ``change_interval_s`` the heading changes by U(-max, max)."""

    kind: Literal["random_heading"]
    """Selects this motion: constant speed with random heading changes."""
    speed_mps: SpeedRange
    """Ground speed, m/s."""
    heading_deg: AngleRange
    """Initial course, degrees clockwise from north."""
    change_interval_s: Real = Field(ge=0.01, le=1e6)
    """Seconds between two heading changes."""
    max_change_deg: Real = Field(gt=0, le=180)
    """Largest heading change, degrees (drawn from U(-max, max))."""


class Patrol(Strict):
    """Loop through waypoints given as offsets from the drawn start, turned by ``rotation_deg``."""

    kind: Literal["patrol"]
    """Selects this motion: loop through waypoints around the drawn start."""
    speed_mps: SpeedRange
    """Ground speed, m/s."""
    offsets_m: list[Point] = Field(min_length=1, max_length=1000)
    """Waypoints as east and north offsets from the drawn start, metres."""
    rotation_deg: AngleRange = (0.0, 360.0)
    """Rotation applied to the offsets, degrees, drawn per episode."""


TargetMotion = Annotated[
    Union[Stationary, ConstantVelocity, Waypoints, RandomHeading], Field(discriminator="kind")
]
ThreatMotion = Annotated[Union[Stationary, ConstantVelocity, Patrol], Field(discriminator="kind")]


class Target(Strict):
    start_m: Point
    """Where the target starts, east and north metres from the reference point."""
    motion: TargetMotion = Stationary(kind="stationary")
    """How the target moves, selected by ``kind``."""


class Threats(Strict):
    """Threats drawn around the line from the UAV's start to the target's start (paper Fig. 9).

    A threat's centre is ``uav + s * (target - uav) + o * unit_left`` with
    ``s ~ along_fraction`` and ``o ~ lateral_offset_m`` (positive = left of the line).
    """

    count: Int = Field(ge=0, le=MAX_THREATS)
    """Number of threats (a reset option ``n_threats`` or ``--n-threats`` overrides it)."""
    along_fraction: FractionRange
    """Fraction s of the way from the UAV to the target at which a threat is drawn."""
    lateral_offset_m: range_of(ge=-1e6, le=1e6)
    """Offset o from the UAV-target line, metres, positive to the left."""
    influence_radius_m: PositiveRange
    """Radius within which a threat lowers the potential and is avoided, metres."""
    cutoff_radius_m: PositiveRange
    """Radius whose entry ends the episode (reason ``threat``), metres; at most the influence radius."""
    motion: ThreatMotion = Stationary(kind="stationary")
    """How each threat moves, selected by ``kind``."""


class Sensor(Strict):
    """Front-hemisphere sensor: sectors left [-az, -f), front [-f, f], right (f, az]."""

    range_m: Distance
    """Detection range of threats, metres; threat distances are normalised by it."""
    azimuth_deg: Real = Field(90.0, gt=0, le=90)
    """Half-width of the field of view, degrees (90: the front hemisphere)."""
    front_half_width_deg: Real = Field(30.0, gt=0, lt=90)
    """Half-width of the front sector, degrees; the side sectors take the rest of the azimuth."""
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
    """Hardest (last) stage R_det, metres; defaults to ``mission.r_det_m``."""
    r_det_max_m: Distance
    """Easiest (first) stage R_det, metres."""
    n_stages: Int = Field(ge=1, le=100)
    """Number of ADT stages from r_det_max_m down to r_det_min_m."""


PartNames = Annotated[tuple[Annotated[str, StrictType(), Field(pattern=r"^[a-z][a-z0-9_]{0,49}$")], ...],
                      Field(max_length=64)]
"""Names of reward terms or termination conditions (the env checks each against its table)."""


class BasicReward(Strict):
    success: Weight = 10.0
    """Reward when the episode ends in success."""
    takeover: Weight = -1.0
    """Reward when the episode ends in a takeover (left the zone or altitude band, diverged)."""
    failure: Weight = -1.0
    """Reward when the episode ends inside a threat cutoff radius."""


class PotentialWeights(Strict):
    """Weights of Phi_d, Phi_psi and Phi_thr, and the range over which Phi_thr's f_norm runs."""

    distance: Weight = 1.0
    """Weight of the distance potential Phi_d."""
    azimuth: Weight = 1.0
    """Weight of the line-of-sight azimuth potential Phi_psi."""
    threat: Weight = 1.0
    """Weight of the threat potential Phi_thr (one term per sector)."""
    threat_range: Literal["sensor", "influence"] = "sensor"
    """sensor: f_norm(d) over [0, sensor range], every sensed threat lowers Phi; influence: over the threat's
    [cutoff, influence] radii, so Phi_thr is 0 outside the influence radius and -1/2 at the cutoff."""


class EventRewards(Strict):
    """Immediate reward r_j of the six events (paper Table 1)."""

    los_lock_in: Weight = 1.0
    """Event 1: the target comes inside the sensor azimuth (LOS lock-in)."""
    approach: Weight = 1.0
    """Event 2: the LOS closure rate turns positive."""
    front_threat_gone: Weight = 1.0
    """Event 3: a threat leaves the front sector (see ``front_gone_on``)."""
    fewer_threats: Weight = 1.0
    """Event 4: the count of counted threats drops."""
    los_unlock: Weight = -1.0
    """Event 5: the target leaves the sensor azimuth."""
    new_threat: Weight = -1.0
    """Event 6: a threat not counted before is counted now."""


class Reward(Strict):
    gamma: Real = Field(0.9, gt=0, le=1)
    """Discount used in the shaping term; set it to the agent's gamma to keep the optimal policy."""
    basic: BasicReward = BasicReward()
    """Terminal rewards by outcome."""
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
    terms: PartNames | None = None
    """Reward terms paid, by name (``basic``, ``potential`` and the six events of ``events``; the env's
    ``reward_terms.TERMS``), summed in that order whatever the order here; each reads its weights from this
    section. null: all eight, the paper's reward."""


class Termination(Strict):
    """Which conditions end an episode, by name; they are checked in a fixed order, so one reason wins."""

    conditions: PartNames | None = None
    """Conditions that end an episode (``threat``, ``success``, ``left_zone``, ``altitude``,
    ``out_of_envelope``; the env's ``termination.CONDITIONS``), checked in that order whatever the order here;
    a non-finite state (``diverged``) and the time limit always end it. null: all five."""


HASH_NEUTRAL_DEFAULTS = {"reward": {"events_scope": "field_of_view", "front_gone_on": "left_front",
                                    "zero_terminal_potential": False, "terms": None},
                         "termination": {"conditions": None}}
"""Options added after content hashes were first written, by section: at these values (the behaviour before
them) they stay out of the hash, so checkpoints and policy cards from before still match their scenario."""


class Scenario(Strict):
    name: Annotated[Text, Field(min_length=1, max_length=200)]
    """Name of the scenario (run directories and reports use it)."""
    description: Text = ""
    """Free text describing the scenario."""
    aircraft: Annotated[str, StrictType(), Field(pattern=r"^[A-Za-z0-9_.-]{1,100}$")] = "f16"
    """A name in aircraft/ (letters, digits, ``_ . -``; no path)."""
    reference: Reference
    """Origin of the local frame."""
    timing: Timing
    """Physics rate, decision period and time limit."""
    zone: Zone
    uav: Uav
    """Where and how the UAV starts."""
    target: Target
    """The target: its start and motion."""
    threats: Threats
    sensor: Sensor
    mission: Mission
    """The success radius."""
    curriculum: Curriculum
    reward: Reward = Reward()
    """Reward weights, readings and terms (default: the paper reward)."""
    termination: Termination = Termination()
    """Which conditions end an episode (default: every one)."""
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
        for name, defaults in HASH_NEUTRAL_DEFAULTS.items():
            section = data[name]
            for key, value in defaults.items():
                if section[key] == value:
                    del section[key]
            if not section:
                del data[name]
        text = json.dumps(data, sort_keys=True)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    @property
    def r_det_m(self) -> float:
        return self.mission.r_det_m

    @property
    def max_steps(self) -> int:
        """Decisions until the time limit truncates the episode."""
        return int(round(self.timing.time_limit_s / self.timing.decision_period_s))
