"""LRGDE: long-range guidance of a JSBSim fixed-wing UAV to a moving target through threats."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.error import ClosedEnvironmentError

from redcrl_jsbsim.env.observation import ObservationScale
from redcrl_jsbsim.env.operator import OperatorEdits
from redcrl_jsbsim.env.options import action_value, check_reset_options
from redcrl_jsbsim.env.reward import EventInputs, PotentialScale, RewardModel, closeness, potential
from redcrl_jsbsim.env.sensing import FRONT, LEFT, RIGHT, Sensor, SensorReading, relative_bearing
from redcrl_jsbsim.env.sensor_errors import Sensed, SensorErrorModel
from redcrl_jsbsim.env.snapshot import WorldSnapshot
from redcrl_jsbsim.env.termination import Facts, Termination, first_threat_hit, outcome_of
from redcrl_jsbsim.env.weather import draw_atmosphere
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.flight import STILL_AIR, FlightCore, FlightStatus, InitialConditions, OwnshipState
from redcrl_jsbsim.scenario import Scenario, check_aircraft_fit, load_scenario
from redcrl_jsbsim.world import LocalFrame, World, draw_layout

DEFAULT_SCENARIO = "lrgde_default"
_DIVERGED, _OUT_OF_ENVELOPE = FlightStatus.DIVERGED, FlightStatus.OUT_OF_ENVELOPE


class LRGDEEnv(OperatorEdits, gym.Env[np.ndarray, np.ndarray]):
    """Long-range guidance in a dynamic environment (spec section 1) on JSBSim.

    ## Description
    A fixed-wing UAV (JSBSim, default f16, 120 Hz physics) starts in a launch
    area and must bring a moving target inside its detection range R_det while
    staying out of the cutoff radius of every threat. Threats are drawn around
    the line from the UAV to the target; the UAV sees only the nearest threat
    in each of three front sectors (left, front, right). Everything is set by a
    scenario YAML file (``scenarios/``). Distances are horizontal (ground
    range): threats and the target are on the ground, the UAV holds its altitude.

    ## Action Space
    ``Box(-1, 1, (1,), float32)``: the steering load factor n_z / nz_max of the
    aircraft (4 g for the f16); positive turns right. The flight core's
    autopilot flies it as a coordinated level turn for one decision period (0.1 s).

    ## Observation Space
    ``Box(float32, (11,))``, in spec order ``v, h, n_z, d_LOS, dpsi_LOS, d_f,
    dpsi_f, d_l, dpsi_l, d_r, dpsi_r``; speeds, altitude, load factor and
    bearings in [-1, 1], distances in [0, 1]. The scales are fixed by the
    scenario and aircraft (see :mod:`redcrl_jsbsim.env.observation`;
    ``observation_scale.decode(obs)`` gives physical units). An empty sector
    reads distance 1 (the sensor range) and the bearing of the sector's centre.
    Target and threat velocities are not observed (``info["state"]`` has them).

    ## Rewards
    ``R = R_b + F_P + F_E`` (spec section 2, weights from the scenario's
    ``reward``): basic +10 success, -1 failure, -1 takeover; potential shaping
    ``gamma Phi(s') - Phi(s)``; six events paying ``r_j exp(-t)``.
    ``info["reward_terms"]`` holds each term; ``reward.terms`` picks them
    (:mod:`redcrl_jsbsim.env.reward_terms`). ``reward.events_scope``, ``front_gone_on`` and
    ``zero_terminal_potential`` pick readings of the spec (:mod:`redcrl_jsbsim.env.reward`).

    ## Starting State
    Drawn from ``self.np_random``: UAV position in the launch area, altitude,
    airspeed and heading (offset from the bearing to the target) in their
    ranges, trimmed level; target at its predefined start with its motion drawn;
    threats around the UAV -> target line with their radii and motion drawn.

    ## Episode End
    Terminated on ``success`` (distance <= R_det), ``threat`` (inside a cutoff
    radius), ``left_zone``, ``altitude`` (outside the zone's band) or
    ``diverged`` (non-finite state, or the aircraft left its flight envelope);
    truncated at the scenario's time limit (``time_limit``). ``info["reason"]``
    says which; ``termination.conditions`` picks them (:mod:`redcrl_jsbsim.env.termination`).

    ## Arguments
    ``scenario``: a file path, a name in ``scenarios/`` or a :class:`Scenario`;
    ``aircraft``: overrides the scenario's aircraft. ``reset(options=...)``:
    ``scenario`` and ``aircraft`` reconfigure the env (kept for later episodes);
    ``n_threats`` and ``r_det_m`` override the scenario for that episode only
    (the curriculum passes ``r_det_m`` at every reset). ``render_mode``: None or
    ``"rgb_array"`` (``render()`` returns the top-down frame of the episode so far).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}  # fps = 1 / decision period (set per scenario)

    def __init__(self, scenario: str | Path | Scenario = DEFAULT_SCENARIO, aircraft: str | None = None,
                 render_mode: str | None = None) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ConfigError(None, "render_mode", f"None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self._renderer = None
        if render_mode == "rgb_array":  # matplotlib is imported only when frames are wanted
            from redcrl_jsbsim.env.render import FrameRenderer

            self._renderer = FrameRenderer()
        self.action_space = spaces.Box(-1.0, 1.0, (1,), dtype=np.float32)
        self.observation_space = ObservationScale.space()
        self._core: FlightCore | None = None
        self._configure(scenario, aircraft)
        self._world: World | None = None
        self._state: OwnshipState | None = None
        self._pending: list[Any] = []
        self.edits: list[tuple[int, Any]] = []

    # -- configuration -------------------------------------------------------------------------

    @property
    def scenario(self) -> Scenario:
        """The loaded scenario (the trainer reads its curriculum and reward sections)."""
        return self._scenario

    @property
    def flight(self) -> FlightCore:
        return self._core  # type: ignore[return-value]

    def _configure(self, scenario: str | Path | Scenario, aircraft: str | None) -> None:
        sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        termination, reward = Termination(sc), RewardModel(sc.reward, sc.source)  # an unknown name changes nothing
        name = aircraft or sc.aircraft
        t = sc.timing
        core = self._core
        if core is None or core.spec.name != name or core.physics_hz != t.physics_hz \
                or core.decision_period_s != t.decision_period_s:
            new_core = FlightCore(name, physics_hz=t.physics_hz, decision_period_s=t.decision_period_s)
            try:
                check_aircraft_fit(sc, sc.source, name, new_core.spec.envelope)
            except ConfigError:
                new_core.close()
                raise
            if core is not None:
                core.close()
            self._core = core = new_core
        else:
            check_aircraft_fit(sc, sc.source, name, core.spec.envelope)
        self._scenario = sc
        self._aircraft_override = aircraft
        self._frame = LocalFrame(sc.reference.lat_deg, sc.reference.lon_deg)
        self._sensor = Sensor(sc.sensor.range_m, sc.sensor.azimuth_deg, sc.sensor.front_half_width_deg)
        self._termination, self._reward = termination, reward
        env_spec = core.spec.envelope
        self.nz_max_g = core.spec.limits.nz_max_g
        self.potential_scale = PotentialScale.from_scenario(sc)
        self.observation_scale = ObservationScale(
            (env_spec.tas_min_mps, env_spec.tas_max_mps), (sc.zone.alt_min_m, sc.zone.alt_max_m),
            self.nz_max_g, self.potential_scale.d_los_max_m, sc.sensor.range_m, self._sensor.azimuth_rad,
        )
        self._dt = t.decision_period_s
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / t.decision_period_s}
        self._realistic = not (sc.atmosphere.still and sc.sensor.errors.perfect)
        self._errors = None if sc.sensor.errors.perfect else SensorErrorModel(sc.sensor.errors, self._sensor, self._dt)
        self._lock_rad = self._sensor.azimuth_rad
        self._observed_events = sc.reward.events_scope == "observed"

    def _parse_options(self, options: dict[str, Any] | None) -> tuple[int | None, float | None]:
        """Check every option first, then reconfigure: a bad option changes nothing."""
        n_threats, r_det, scenario, aircraft = check_reset_options(options)
        if scenario is not None or aircraft is not None:
            self._configure(scenario or self._scenario, aircraft or self._aircraft_override)
        return n_threats, r_det

    # -- episode ------------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        self._check_open()
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ConfigError("reset", "seed", f"None or an integer >= 0, got {seed!r}")
        super().reset(seed=seed)
        n_threats, r_det = self._parse_options(options)
        self._r_det = self._scenario.r_det_m if r_det is None else r_det
        sc = self._scenario
        layout = draw_layout(sc, self.np_random, n_threats)
        # weather and sensor errors draw from generators spawned off np_random: the layout's own
        # stream (which a random-heading target keeps drawing from) stays what it is in still air
        air_rng, self._sensor_rng = self.np_random.spawn(2) if self._realistic else (None, None)
        air = STILL_AIR if air_rng is None else draw_atmosphere(sc.atmosphere, air_rng, sc.timing.time_limit_s)
        uav = layout.uav
        lat, lon = self._frame.to_latlon(uav.e_m, uav.n_m)
        self._state = state = self._core.reset(  # type: ignore[union-attr]
            InitialConditions(lat, lon, uav.alt_m, uav.tas_mps, math.degrees(uav.heading_rad)), air
        )
        world = layout.world
        if self._errors is not None:
            self._errors.reset(self._sensor_rng, world.target.e, world.target.n)  # type: ignore[arg-type]
        self._set_world(world)
        self._steps = 0
        self._pending, self.edits = [], []
        self._nz_cmd = 0.0
        obs, phi, events, _, info = self._measure(state)
        self._reward.reset(phi, events)
        info["reward_terms"] = self._reward.zero_terms()
        if self._renderer is not None:
            self._renderer.start(self.snapshot())
        return obs, info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        a = action_value(action)
        self._check_open()
        if self._world is None:
            raise RuntimeError("LRGDEEnv.step() before reset()")
        a = -1.0 if a < -1.0 else (1.0 if a > 1.0 else a)
        self._nz_cmd = a * self.nz_max_g
        if self._pending:
            self._apply_edits()
        self._state = state = self._core.step(self._nz_cmd)  # type: ignore[union-attr]
        world = self._world
        world.advance(self._dt)  # type: ignore[union-attr]
        if self._errors is not None:
            self._errors.advance(world.target.e, world.target.n)  # type: ignore[union-attr]
        self._steps += 1
        obs, phi, events, reason, info = self._measure(state)
        truncated = reason == "time_limit"
        terminated = reason is not None and not truncated
        reward, info["reward_terms"] = self._reward.step(phi, events, outcome_of(reason), terminated)
        if self._renderer is not None:
            self._renderer.add(self.snapshot(), reason)
        return obs, reward, terminated, truncated, info

    def _measure(self, st: OwnshipState) -> tuple[np.ndarray, float, EventInputs, str | None, dict]:
        """Geometry, sensing, termination, observation and info of the current state."""
        ue, un = self._frame.to_enu(st.lat_deg, st.lon_deg)
        world = self._world
        threats = world.threats  # type: ignore[union-attr]
        tgt = world.target  # type: ignore[union-attr]
        de, dn = tgt.e - ue, tgt.n - un
        d_los = math.hypot(de, dn)
        heading = st.yaw_rad
        dpsi_los = relative_bearing(de, dn, heading)
        closure = (de * (st.v_east_mps - tgt.ve) + dn * (st.v_north_mps - tgt.vn)) / d_los if d_los > 0.0 else 0.0
        hits = self._sensor.hits(ue, un, heading, threats)
        reading = self._sensor.pick(hits)
        self._sectors = reading.index  # snapshot() reuses it: recorders call it every step
        status = self._core.status  # type: ignore[union-attr]
        hit = first_threat_hit(ue, un, threats)
        facts = Facts(status is _DIVERGED, status is _OUT_OF_ENVELOPE, hit, d_los, self._r_det, ue, un, st.alt_m,
                      self._steps)
        reason = self._termination.reason(facts)
        bounds = self._threat_bounds
        near = [0.0 if i < 0 else closeness(d, bounds[i]) for i, d in zip(reading.index, reading.distance)]
        phi = potential(d_los, dpsi_los, near, self.potential_scale)
        events = EventInputs(abs(dpsi_los) <= self._lock_rad, closure > 0.0, *reading.event_masks(self._observed_events))
        if self._errors is None:
            self._sensed = sensed = Sensed(ue, un, st.alt_m, heading, st.tas_mps, tgt.e, tgt.n, d_los, dpsi_los, reading)
        else:
            self._sensed = sensed = self._errors.sense(ue, un, st.alt_m, heading, st.tas_mps, hits)
        obs = self.observation_scale.encode(sensed.tas_mps, sensed.alt_m, st.nz_g, sensed.d_los_m,
                                            sensed.dpsi_los_rad, sensed.reading)
        info = {
            "state": self._full_state(st, d_los, dpsi_los, reading),
            "sensed": sensed,
            "reason": reason,
            "threat_index": hit if reason == "threat" else -1,
            "distance_to_target_m": d_los,
            "reward_terms": None,
            "r_det_m": self._r_det,
            "sectors": reading.index,
            "nz_cmd_g": self._nz_cmd,
        }
        return obs, phi, events, reason, info

    def _full_state(self, st: OwnshipState, d_los: float, dpsi_los: float, r: SensorReading) -> np.ndarray:
        """The 19-value state in spec order; an empty sector has speed and heading 0."""
        threats = self._world.threats  # type: ignore[union-attr]
        tgt = self._world.target  # type: ignore[union-attr]
        values = [st.tas_mps, st.alt_m, st.nz_g, d_los, dpsi_los, tgt.speed, tgt.heading]
        for k in (FRONT, LEFT, RIGHT):
            i = r.index[k]
            m = threats[i].motion if i >= 0 else None
            values += (r.distance[k], r.bearing[k], m.speed if m else 0.0, m.heading if m else 0.0)
        return np.array(values, dtype=np.float64)

    # -- recorders ----------------------------------------------------------------------------

    def snapshot(self) -> WorldSnapshot:
        """Own-ship, command, wind, target, threats and what was sensed now (for recorders and links)."""
        if self._state is None or self._world is None:
            raise RuntimeError("snapshot() before reset()")
        return self._snapshots.build(self._steps * self._dt, self._steps, self._state, self._nz_cmd, self._sectors,
                                     self._r_det, self._core.wind(), self._sensed)  # type: ignore[union-attr]

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: a (640, 640, 3) uint8 top-down frame of the episode so far
        (zone, threats with their radii, target, the UAV's track; :mod:`redcrl_jsbsim.env.render`); else None."""
        if self._renderer is None:
            return None
        sc = self._scenario
        return self._renderer.frame(sc.zone.size_m, self._core.spec.name,  # type: ignore[union-attr]
                                    f"{sc.name}: t = {self._steps * self._dt:.1f} s, step {self._steps}")

    def _check_open(self) -> None:
        if self._core is None:
            raise ClosedEnvironmentError("LRGDEEnv was closed: make a new env to run more episodes")

    def close(self) -> None:
        if self._core is not None:
            self._core.close()
            self._core = None

