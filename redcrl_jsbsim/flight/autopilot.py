"""Python side of the n_z autopilot, whose loops run inside JSBSim (see nz_autopilot.xml).

Why JSBSim-side: the loops run at every physics step (120 Hz). The same loops in
Python (11 property reads, 4 writes and ~60 float operations per step) measured
0.62 x raw JSBSim speed, against 0.79 x for this system file, in one run on the
2-core development machine. Python writes the gains and targets at each reset and
the command once per decision.
"""

from __future__ import annotations

import math
from typing import Callable

import jsbsim

from redcrl_jsbsim.flight.aircraft import AircraftSpec

ENGAGE = "nzap/engage"
NZ_CMD = "nzap/nz-cmd-g"
ALT_TARGET = "nzap/alt-target-m"
TAS_TARGET = "nzap/tas-target-mps"
THROTTLE_TRIM = "nzap/throttle-trim"

#: gain property -> its value for an aircraft (SI in the YAML, the units nz_autopilot.xml uses here)
_GAINS: dict[str, Callable[[AircraftSpec], float]] = {
    "nzap/gain/prefilter-c1": lambda s: 1.0 / s.autopilot.nz_prefilter_tau_s,
    "nzap/gain/ki-turn": lambda s: s.autopilot.ki_turn,
    "nzap/gain/turn-trim-max-g": lambda s: s.autopilot.turn_trim_max_g,
    "nzap/gain/turn-trim-gate-rad": lambda s: math.radians(s.autopilot.turn_trim_gate_deg),
    "nzap/gain/kp-nz": lambda s: s.autopilot.kp_nz,
    "nzap/gain/ki-nz": lambda s: s.autopilot.ki_nz,
    "nzap/gain/k-pitch-rate": lambda s: s.autopilot.k_pitch_rate,
    "nzap/gain/k-bank": lambda s: s.autopilot.k_bank,
    "nzap/gain/roll-rate-max-rps": lambda s: math.radians(s.limits.roll_rate_max_dps),
    "nzap/gain/k-roll-ff": lambda s: s.autopilot.k_roll_ff,
    "nzap/gain/kp-roll-rate": lambda s: s.autopilot.kp_roll_rate,
    "nzap/gain/ki-roll-rate": lambda s: s.autopilot.ki_roll_rate,
    "nzap/gain/kp-beta": lambda s: s.autopilot.kp_beta,
    "nzap/gain/ki-beta": lambda s: s.autopilot.ki_beta,
    "nzap/gain/k-turn-yaw-rate": lambda s: s.autopilot.k_turn_yaw_rate,
    "nzap/gain/rudder-cmd-max": lambda s: s.autopilot.rudder_cmd_max,
    "nzap/gain/k-alt": lambda s: s.autopilot.k_alt,
    "nzap/gain/vs-max-mps": lambda s: s.autopilot.vs_max_mps,
    "nzap/gain/k-speed-protect": lambda s: s.autopilot.k_speed_protect,
    "nzap/gain/speed-protect-margin-mps": lambda s: s.autopilot.speed_protect_margin_mps,
    "nzap/gain/kp-vs": lambda s: s.autopilot.kp_vs,
    "nzap/gain/ki-vs": lambda s: s.autopilot.ki_vs,
    "nzap/gain/dn-max-g": lambda s: s.autopilot.dn_max_g,
    "nzap/gain/k-alpha": lambda s: s.autopilot.k_alpha,
    "nzap/gain/alpha-protect-deg": lambda s: s.limits.alpha_protect_deg,
    "nzap/gain/n-max-g": lambda s: s.limits.n_max_g,
    "nzap/gain/n-min-g": lambda s: s.limits.n_min_g,
    "nzap/gain/cos-bank-min": lambda s: 1.0 / s.limits.n_max_g,
    "nzap/gain/kp-tas": lambda s: s.autopilot.kp_tas,
    "nzap/gain/ki-tas": lambda s: s.autopilot.ki_tas,
}

#: Inputs the autopilot system reads and Python writes; declared in the staged model.
INPUT_PROPERTIES = (ENGAGE, NZ_CMD, ALT_TARGET, TAS_TARGET, THROTTLE_TRIM, *_GAINS)


def gain_properties(spec: AircraftSpec) -> dict[str, float]:
    """Property values (JSBSim nzap/gain/*) that configure the autopilot for ``spec``."""
    return {name: float(value(spec)) for name, value in _GAINS.items()}


def configure(fdm: jsbsim.FGFDMExec, spec: AircraftSpec) -> None:
    """Write the gains into a freshly loaded instance (declared properties start at 0)."""
    for name, value in gain_properties(spec).items():
        fdm[name] = value
