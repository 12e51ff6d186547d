# Cessna 172 (JSBSim c172x; project copy under models/c172x without the <output> blocks).
name: c172x
model: c172x
description: Cessna 172 single-engine propeller aircraft; slow-aircraft reference.
retract_gear: false
settle_s: 8.0           # step responses are judged from here on
envelope:
  alt_min_m: 100
  alt_max_m: 4000
  tas_min_mps: 35
  tas_max_mps: 60           # 65 m/s no longer trims above ~1400 m
limits:
  nz_max_g: 0.7            # bank 35 deg, normal load 1.22 g
  roll_rate_max_dps: 20
  n_max_g: 2.0
  n_min_g: 0.0
  alpha_protect_deg: 12
  alpha_max_deg: 16
autopilot:
  nz_prefilter_tau_s: 0.5
  ki_turn: 0.2
  turn_trim_max_g: 0.1
  turn_trim_gate_deg: 2
  kp_nz: 0.6
  ki_nz: 1.5
  k_pitch_rate: 1.0
  k_bank: 1.5
  kp_roll_rate: 0.5
  ki_roll_rate: 0.3
  kp_beta: 1.0
  ki_beta: 0.5
  k_alt: 0.2
  vs_max_mps: 5
  k_speed_protect: 0.5    # below 42 m/s give up height before speed: a downdraft it cannot climb out of (turbulence)
  speed_protect_margin_mps: 8
  kp_vs: 0.05
  ki_vs: 0.01
  dn_max_g: 0.3
  k_alpha: 0.3
  kp_tas: 0.05
  ki_tas: 0.01
initial:
  lat_deg: 40.0
  lon_deg: 20.0
  alt_m: 1500
  tas_mps: 50
  heading_deg: 0
