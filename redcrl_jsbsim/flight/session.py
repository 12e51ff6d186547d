"""One JSBSim instance of a staged aircraft: load, initial conditions, engines, gear, trim.

Every reset flies a freshly loaded FGFDMExec (loading a staged model takes ~5 ms,
less than the trim). Measured on jsbsim 1.3.3: ``reset_to_initial_conditions`` is
bit-identical to a fresh instance only while the initial conditions do not change,
because each trim writes its solution back into JSBSim's IC object and the IC
setters carry its round-off (an implicit 1e-13 fps wind, attitude bits) into the
next episode. A fresh instance per reset removes that history by construction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import jsbsim

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.flight import autopilot
from redcrl_jsbsim.flight.aircraft import JSBSIM_ROOT, AircraftSpec, model_dir
from redcrl_jsbsim.flight.atmosphere import STILL_AIR, Atmosphere, set_initial_air, start_turbulence
from redcrl_jsbsim.flight.jsbsim_log import quiet_jsbsim, recent_messages
from redcrl_jsbsim.flight.model_staging import staged_aircraft_path
from redcrl_jsbsim.flight.state import FT

_TRIM_LONGITUDINAL = 1


@dataclass(frozen=True)
class InitialConditions:
    """Where a reset puts the aircraft: trimmed, wings level, at this position, altitude, speed, heading."""

    lat_deg: float
    lon_deg: float
    alt_m: float
    tas_mps: float
    heading_deg: float


class JSBSimSession:
    """Owns the FGFDMExec (``fdm``, replaced at every reset); sets up trimmed flight, nothing more."""

    def __init__(self, spec: AircraftSpec, physics_hz: float) -> None:
        self.spec = spec
        self.physics_hz = physics_hz
        self._log = quiet_jsbsim()
        self._aircraft_path = staged_aircraft_path(spec.model, model_dir(spec))
        self.fdm = self._load()  # validates the model now; the first reset flies this instance
        self._fresh = True

    def _load(self) -> jsbsim.FGFDMExec:
        root = JSBSIM_ROOT
        fdm = jsbsim.FGFDMExec(str(root))
        fdm.set_debug_level(0)
        fdm.set_aircraft_path(str(self._aircraft_path))
        fdm.set_engine_path(str(root / "engine"))
        fdm.set_systems_path(str(root / "systems"))
        try:
            loaded = fdm.load_model(self.spec.model)
        except jsbsim.BaseError as exc:
            loaded, why = False, str(exc)
        else:
            why = recent_messages(self._log)
        if not loaded:
            raise ConfigError(self.spec.source or self.spec.name, "model",
                              f"JSBSim could not load {self.spec.model!r}: {why}")
        fdm.set_dt(1.0 / self.physics_hz)
        return fdm

    def _set_ic(self, ic: InitialConditions) -> None:
        fdm = self.fdm
        fdm["ic/lat-geod-deg"] = ic.lat_deg
        fdm["ic/long-gc-deg"] = ic.lon_deg
        fdm["ic/h-sl-ft"] = ic.alt_m / FT
        fdm["ic/psi-true-deg"] = ic.heading_deg % 360.0
        fdm["ic/vt-fps"] = ic.tas_mps / FT

    def check_envelope(self, ic: InitialConditions) -> None:
        """ConfigError naming every IC value that lies outside the aircraft's envelope."""
        env = self.spec.envelope
        bad = []
        if not env.alt_min_m <= ic.alt_m <= env.alt_max_m:
            bad.append(f"alt_m = {ic.alt_m:g} outside {env.alt_min_m:g}..{env.alt_max_m:g} m")
        if not env.tas_min_mps <= ic.tas_mps <= env.tas_max_mps:
            bad.append(f"tas_mps = {ic.tas_mps:g} outside {env.tas_min_mps:g}..{env.tas_max_mps:g} m/s")
        if not -90.0 <= ic.lat_deg <= 90.0:
            bad.append(f"lat_deg = {ic.lat_deg:g} outside -90..90")
        if not all(math.isfinite(v) for v in (ic.lat_deg, ic.lon_deg, ic.alt_m, ic.tas_mps, ic.heading_deg)):
            bad.append(f"non-finite value in {ic}")
        if bad:
            raise ConfigError(self.spec.source or self.spec.name, "initial conditions",
                              f"aircraft {self.spec.name!r} cannot start there: " + "; ".join(bad))

    def reset(self, ic: InitialConditions, air: Atmosphere = STILL_AIR) -> None:
        """A fresh instance at ``ic`` in the air ``air``, engines running, gear up, trimmed; the autopilot
        engaged to hold the altitude and true airspeed of ``ic``."""
        self.check_envelope(ic)
        if not self._fresh:
            self.fdm = self._load()
        self._fresh = False
        fdm = self.fdm
        autopilot.configure(fdm, self.spec)
        fdm[autopilot.ENGAGE] = 0.0
        if self.spec.retract_gear:  # before run_ic, which starts the gear actuator from its command
            fdm["gear/gear-cmd-norm"] = 0.0
            fdm["gear/gear-pos-norm"] = 0.0
        self._set_ic(ic)
        set_initial_air(fdm, air, ic.tas_mps, ic.heading_deg)
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        try:
            fdm.do_trim(_TRIM_LONGITUDINAL)
        except jsbsim.BaseError as exc:
            env = self.spec.envelope
            raise ConfigError(
                self.spec.source or self.spec.name, "initial conditions",
                f"aircraft {self.spec.name!r} does not trim at alt_m = {ic.alt_m:g}, tas_mps = {ic.tas_mps:g} "
                f"(envelope: alt {env.alt_min_m:g}..{env.alt_max_m:g} m, tas {env.tas_min_mps:g}.."
                f"{env.tas_max_mps:g} m/s; JSBSim: {exc})") from None
        start_turbulence(fdm, air)
        fdm[autopilot.THROTTLE_TRIM] = fdm["fcs/throttle-cmd-norm[0]"]
        self.set_targets(ic.alt_m, ic.tas_mps)
        fdm[autopilot.NZ_CMD] = 0.0
        fdm[autopilot.ENGAGE] = 1.0

    def set_targets(self, alt_m: float, tas_mps: float) -> None:
        self.fdm[autopilot.ALT_TARGET] = alt_m
        self.fdm[autopilot.TAS_TARGET] = tas_mps
