"""Aircraft definitions: one YAML file per aircraft under ``aircraft/``, data not code.

A definition names the JSBSim model, the envelope in which it trims and may fly,
the limits the autopilot enforces, the autopilot gains and the default initial
conditions. Adding an aircraft means adding a YAML file (and, optionally, a
JSBSim model under ``aircraft/models/<model>/``); no Python changes.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated

import jsbsim
from pydantic import BaseModel, ConfigDict, Field, Strict, ValidationError, model_validator

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.paths import AIRCRAFT_DIR, check_data_dir
from redcrl_jsbsim.safe_yaml import read_mapping
from redcrl_jsbsim.validate import Real

#: The data JSBSim's package bundles (aircraft/, engine/, systems/), found from the module itself:
#: jsbsim.get_default_root_dir() searches only site.getsitepackages() and fails when jsbsim is
#: reached another way (PYTHONPATH, a .pth file, a venv layered over another environment).
JSBSIM_ROOT = Path(jsbsim.__file__).resolve().parent

#: Project JSBSim models live here and shadow the bundled ones of the same name.
PROJECT_MODELS_SUBDIR = "models"


#: Physically plausible ranges (a definition outside them is a typo, not an aircraft): from the Dead Sea shore to
#: above the U-2's and SR-71's ceilings (~26 km), speeds to Mach ~3.5, load factors to 15 g (airframes, not
#: pilots: fighters are built for 9 g, small UAVs for ~15 g) and -10 g, roll rates to 720 deg/s, stall angles
#: of attack to 90 deg.
MIN_ALT_M, MAX_ALT_M = -500.0, 30_000.0
MAX_TAS_MPS = 1_200.0
MAX_LOAD_G, MIN_LOAD_G = 15.0, -10.0
MAX_ROLL_RATE_DPS = 720.0
MAX_ALPHA_DEG = 90.0


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Envelope(_Strict):
    """Where the aircraft trims at the reset and may fly; outside it the core reports OUT_OF_ENVELOPE."""

    alt_min_m: Real = Field(ge=MIN_ALT_M, le=MAX_ALT_M, description="lowest altitude the aircraft may fly, metres")
    alt_max_m: Real = Field(ge=MIN_ALT_M, le=MAX_ALT_M, description="highest altitude the aircraft may fly, metres")
    tas_min_mps: Real = Field(gt=0, le=MAX_TAS_MPS, description="lowest true airspeed, m/s")
    tas_max_mps: Real = Field(gt=0, le=MAX_TAS_MPS, description="highest true airspeed, m/s")

    @model_validator(mode="after")
    def _ordered(self) -> "Envelope":
        if self.alt_min_m >= self.alt_max_m:
            raise ValueError("alt_min_m must be below alt_max_m")
        if self.tas_min_mps >= self.tas_max_mps:
            raise ValueError("tas_min_mps must be below tas_max_mps")
        return self


class Limits(_Strict):
    """Hard limits of the autopilot: command clip, roll rate, g and angle-of-attack protection."""

    nz_max_g: Real = Field(gt=0, le=MAX_LOAD_G, description="bound of the steering load factor command |n_z|")
    roll_rate_max_dps: Real = Field(gt=0, le=MAX_ROLL_RATE_DPS,
                                    description="bound of the commanded roll rate, degrees per second")
    n_max_g: Real = Field(gt=1, le=MAX_LOAD_G, description="largest normal load factor the autopilot commands")
    n_min_g: Real = Field(ge=MIN_LOAD_G, lt=1, description="smallest normal load factor the autopilot commands")
    alpha_protect_deg: Real = Field(gt=0, le=MAX_ALPHA_DEG,
                                    description="angle of attack where the load-factor command starts to be cut")
    alpha_max_deg: Real = Field(gt=0, le=MAX_ALPHA_DEG, description="stall angle of attack: never to be reached")

    @model_validator(mode="after")
    def _consistent(self) -> "Limits":
        if self.alpha_protect_deg >= self.alpha_max_deg:
            raise ValueError("alpha_protect_deg must be below alpha_max_deg")
        if (1.0 + self.nz_max_g**2) ** 0.5 > self.n_max_g:
            raise ValueError("n_max_g must be at least sqrt(1 + nz_max_g^2), the load of a limit turn")
        return self


class AutopilotGains(_Strict):
    """Gains of the n_z autopilot (SI units; 'norm' is a normalised JSBSim control, -1..1)."""

    nz_prefilter_tau_s: Real = Field(gt=0, description="first-order prefilter on the load-factor command")
    ki_turn: Real = Field(ge=0, description="turn trim: bank-command n_z per g*s of turn error (V psidot / g)")
    turn_trim_max_g: Real = Field(ge=0, description="bound of the turn trim")
    turn_trim_gate_deg: Real = Field(gt=0, description="turn trim integrates only within this bank error")
    kp_nz: Real = Field(description="elevator norm per g of load-factor error")
    ki_nz: Real = Field(description="elevator norm per g*s")
    k_pitch_rate: Real = Field(0.0, description="elevator norm per rad/s of pitch rate (damping)")
    k_bank: Real = Field(gt=0, description="roll-rate command per rad of bank error, 1/s")
    k_roll_ff: Real = Field(0.0, description="aileron norm per rad/s of bank-rate command (feedforward)")
    kp_roll_rate: Real = Field(description="aileron norm per rad/s of bank-rate error")
    ki_roll_rate: Real = Field(description="aileron norm per rad")
    kp_beta: Real = Field(description="rudder norm per rad of sideslip")
    ki_beta: Real = Field(description="rudder norm per rad*s of sideslip")
    k_turn_yaw_rate: Real = Field(0.0, description="rudder norm per rad/s of the coordinated-turn yaw rate (feedforward)")
    rudder_cmd_max: Real = Field(1.0, gt=0, description="bound of the rudder command (beyond 1 only for FBW inputs)")
    k_alt: Real = Field(gt=0, description="vertical-speed command per metre of altitude error, 1/s")
    vs_max_mps: Real = Field(gt=0, description="bound of the vertical-speed command")
    k_speed_protect: Real = Field(0.0, ge=0, description="vertical-speed command cut (m/s) per m/s of airspeed "
                                  "below the target minus speed_protect_margin_mps: gives up height, not speed")
    speed_protect_margin_mps: Real = Field(5.0, gt=0, description="airspeed deficit before the speed protection acts")
    kp_vs: Real = Field(description="vertical load-factor correction per m/s of vertical-speed error, g*s/m")
    ki_vs: Real = Field(description="vertical load-factor correction per metre, g/m")
    dn_max_g: Real = Field(gt=0, description="bound of the altitude-hold vertical load-factor correction")
    k_alpha: Real = Field(ge=0, description="load-factor cut per degree beyond alpha_protect_deg")
    kp_tas: Real = Field(description="throttle per m/s of airspeed error")
    ki_tas: Real = Field(description="throttle per metre of airspeed error")


class InitialDefaults(_Strict):
    """Default initial conditions (the ones a bare ``reset()`` uses)."""

    lat_deg: Real = Field(ge=-90, le=90, description="latitude, degrees")
    lon_deg: Real = Field(ge=-180, le=180, description="longitude, degrees")
    alt_m: Real = Field(description="altitude, metres (inside the envelope)")
    tas_mps: Real = Field(gt=0, description="true airspeed, m/s (inside the envelope)")
    heading_deg: Real = Field(description="true heading, degrees clockwise from north")


class AircraftSpec(_Strict):
    """One supported aircraft (see module docstring)."""

    name: str = Field(description="aircraft name; defaults to the file's name")
    model: str = Field(description="JSBSim model name: aircraft/models/<model>/ first, then the bundled models")
    description: str = Field("", description="free text describing the aircraft")
    retract_gear: Annotated[bool, Strict()] = Field(True, description="raise the gear before trimming (harmless on fixed gear)")
    settle_s: Real = Field(gt=0, le=600, description="time after a step command from which the turn counts as settled")
    envelope: Envelope
    limits: Limits
    autopilot: AutopilotGains
    initial: InitialDefaults
    source: str = Field("", description="file the definition was read from (filled by load_aircraft)")

    @model_validator(mode="after")
    def _initial_inside_envelope(self) -> "AircraftSpec":
        env, ic = self.envelope, self.initial
        if not env.alt_min_m <= ic.alt_m <= env.alt_max_m:
            raise ValueError(f"initial.alt_m {ic.alt_m} outside envelope {env.alt_min_m}..{env.alt_max_m} m")
        if not env.tas_min_mps <= ic.tas_mps <= env.tas_max_mps:
            raise ValueError(f"initial.tas_mps {ic.tas_mps} outside envelope {env.tas_min_mps}..{env.tas_max_mps} m/s")
        return self


def available_aircraft(aircraft_dir: Path = AIRCRAFT_DIR) -> list[str]:
    """Names accepted by :func:`load_aircraft`: the YAML files in the aircraft folder."""
    return sorted(p.stem for p in Path(aircraft_dir).glob("*.yaml"))


def load_aircraft(name: str, aircraft_dir: Path = AIRCRAFT_DIR) -> AircraftSpec:
    """Read ``<aircraft_dir>/<name>.yaml``; ConfigError names the file and field on any problem."""
    aircraft_dir = check_data_dir(aircraft_dir, "aircraft YAML files")
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_.-]{1,100}", name):
        raise ConfigError(aircraft_dir, "aircraft", f"an aircraft name (letters, digits, _ . -), got {name!r}")
    path = aircraft_dir / f"{name}.yaml"
    if not path.is_file():
        known = ", ".join(available_aircraft(aircraft_dir)) or "none"
        raise ConfigError(aircraft_dir, "aircraft", f"unknown aircraft {name!r}; available: {known}")
    data = read_mapping(path, "aircraft")
    data.setdefault("name", name)
    data["source"] = str(path)
    try:
        spec = AircraftSpec.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        field = ".".join(str(p) for p in err["loc"]) or None
        raise ConfigError(path, field, f"{err['msg']} (got {err.get('input')!r})") from None
    model_dir(spec)  # fail here, with the file named, if the JSBSim model does not exist
    return spec


def model_dir(spec: AircraftSpec) -> Path:
    """Folder of the spec's JSBSim model: the project copy if present, else the bundled model."""
    project = (Path(spec.source).parent if spec.source else AIRCRAFT_DIR) / PROJECT_MODELS_SUBDIR
    for root in (project, JSBSIM_ROOT / "aircraft"):
        candidate = root / spec.model
        if (candidate / f"{spec.model}.xml").is_file():
            return candidate
    raise ConfigError(spec.source or spec.name, "model",
                      f"no JSBSim model {spec.model!r} under {project} or the bundled JSBSim aircraft")
