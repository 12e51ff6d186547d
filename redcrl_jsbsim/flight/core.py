"""FlightCore: a JSBSim aircraft that flies one signed steering load factor per decision."""

from __future__ import annotations

import math

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.flight import autopilot
from redcrl_jsbsim.flight.aircraft import AircraftSpec, load_aircraft
from redcrl_jsbsim.flight.atmosphere import STILL_AIR, Atmosphere, AtmosphereRun, WindReader
from redcrl_jsbsim.flight.session import InitialConditions, JSBSimSession
from redcrl_jsbsim.flight.state import OwnshipState, StateReader
from redcrl_jsbsim.flight.status import FlightStatus, classify


class FlightCore:
    """An aircraft flown by the n_z autopilot: ``reset(ic)``, then ``step(nz_cmd_g)`` per decision.

    Sign convention: positive n_z = right turn (clockwise seen from above). The
    command n_z (g) is the horizontal, turning load factor of a coordinated level
    turn: the autopilot banks to atan(n_z) and pulls the normal load factor
    sqrt(1 + n_z^2), holding the altitude and true airspeed of the last reset
    (change them with :meth:`set_targets`). ``state.nz_g`` is the achieved
    horizontal load factor, signed the same way.

    Loops (inside JSBSim at every physics step, see nz_autopilot.xml): the command
    is prefiltered (first-order lag); altitude -> vertical-speed command -> PI
    vertical load-factor correction dv; the lift vector of the turn then gives
    bank = atan2(n_z, 1 + dv) and normal load factor sqrt(n_z^2 + (1 + dv)^2)
    (never more than (1 + dv)/cos(bank) while still rolling in), so altitude and
    turn do not fight. Bank -> bank-rate command (rate limited) -> aileron PI with
    feedforward; a slow turn trim integrates the achieved-vs-commanded n_z once the
    bank is captured; sideslip -> rudder PI plus the coordinated-turn yaw rate fed
    forward; normal load factor, cut beyond the protection angle of attack and
    clipped to the g limits -> elevator PI (anti-windup); true airspeed ->
    throttle PI around the trim throttle.

    Moving air (:class:`~redcrl_jsbsim.flight.atmosphere.Atmosphere`, per reset): the
    autopilot holds true airspeed (JSBSim's ``vt``, relative to the air mass) and
    altitude; the turn follows the specific force, so it turns the air-relative
    velocity and the ground track drifts with the wind. ``wind()`` reads the wind
    the aircraft is in (steady + gust + turbulence).

    A non-finite state sets ``status`` to DIVERGED (the core then stops stepping);
    leaving the envelope sets OUT_OF_ENVELOPE. Neither raises.
    """

    def __init__(self, aircraft: str | AircraftSpec = "f16", physics_hz: float = 120.0,
                 decision_period_s: float = 0.1) -> None:
        self.spec = aircraft if isinstance(aircraft, AircraftSpec) else load_aircraft(aircraft)
        if not (physics_hz > 0 and math.isfinite(physics_hz)):
            raise ConfigError(None, "physics_hz", f"a positive frequency, got {physics_hz!r}")
        steps = round(decision_period_s * physics_hz)
        if steps < 1 or abs(steps - decision_period_s * physics_hz) > 1e-9 * max(1.0, steps):
            raise ConfigError(None, "decision_period_s",
                              f"a whole multiple of the physics step 1/{physics_hz:g} s, got {decision_period_s!r} s "
                              f"({decision_period_s * physics_hz:g} physics steps)")
        self.physics_hz = physics_hz
        self.decision_period_s = decision_period_s
        self.steps_per_decision = steps
        self._session = JSBSimSession(self.spec, physics_hz)
        self._substeps = range(steps)
        self._nz_max = self.spec.limits.nz_max_g
        self.state: OwnshipState | None = None
        self.status = FlightStatus.OK
        self.atmosphere = STILL_AIR  #: the air of the last reset

    def reset(self, ic: InitialConditions | None = None, air: Atmosphere = STILL_AIR) -> OwnshipState:
        """Trimmed level flight at ``ic`` (default: the aircraft's initial conditions) in the air ``air``;
        ConfigError if it cannot."""
        self.state = None
        ic = ic or InitialConditions(**self.spec.initial.model_dump())
        self._session.reset(ic, air)
        fdm = self._session.fdm  # a new instance: bind the cached accessors to it
        self._reader = StateReader(fdm)
        self._wind = WindReader(fdm)
        self._air = AtmosphereRun(air)
        self.atmosphere = air
        self._set_nz = fdm.get_property_manager().get_node(autopilot.NZ_CMD).set_double_value
        self._run = fdm.run
        self.state = self._reader.read()
        self.status = classify(self.state, self.spec.envelope)
        return self.state

    def step(self, nz_cmd_g: float) -> OwnshipState:
        """Fly one decision period with ``nz_cmd_g`` (clipped to +-limits.nz_max_g)."""
        if self.state is None:
            raise RuntimeError("FlightCore.step() before a successful reset()")
        if self.status is FlightStatus.DIVERGED:
            return self.state
        nz = float(nz_cmd_g)
        if not math.isfinite(nz):
            raise ValueError(f"nz_cmd_g must be finite, got {nz_cmd_g!r}")
        self._set_nz(min(max(nz, -self._nz_max), self._nz_max))
        self._air.due(self._session.fdm, self.state.t_s)
        run = self._run
        for _ in self._substeps:
            run()
        self.state = state = self._reader.read()
        self.status = classify(state, self.spec.envelope)
        return state

    def wind(self) -> tuple[float, float, float]:
        """Wind at the aircraft now, (north, east, down) m/s: steady + gust + turbulence."""
        return self._wind.read()

    def set_targets(self, alt_m: float | None = None, tas_mps: float | None = None) -> None:
        """Change the altitude and/or airspeed the autopilot holds (until the next reset)."""
        if self.state is None:
            raise RuntimeError("FlightCore.set_targets() before a successful reset()")
        fdm = self._session.fdm
        self._session.set_targets(fdm[autopilot.ALT_TARGET] if alt_m is None else alt_m,
                                  fdm[autopilot.TAS_TARGET] if tas_mps is None else tas_mps)

    def close(self) -> None:
        """Release the JSBSim instance."""
        self._session = None  # type: ignore[assignment]
        self._reader = self._wind = None  # type: ignore[assignment]
        self._run = self._set_nz = None  # type: ignore[assignment]
        self.state = None

    def __enter__(self) -> "FlightCore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
