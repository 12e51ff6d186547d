# A small LRGDE for fast iteration on a laptop CPU: a 20 km zone, 2 threats on
# the way, a slowly driving target about 9 km away (a few hundred decisions per
# successful episode). Same rules and reward as lrgde_default.
name: lrgde_quick
description: Small zone, 2 stationary threats, episodes of a few hundred decisions.
aircraft: f16

reference: {lat_deg: 40.0, lon_deg: 20.0}

timing:
  physics_hz: 120
  decision_period_s: 0.1
  time_limit_s: 100

zone:
  size_m: [20000, 20000]
  alt_min_m: 500
  alt_max_m: 10000

uav:
  launch_area: {center_m: [-3500, -3500], size_m: [2000, 2000]}
  altitude_m: [3000, 5000]
  tas_mps: [180, 220]
  heading_offset_deg: [-45, 45]

target:
  start_m: [3000, 3000]
  motion: {kind: constant_velocity, speed_mps: [5, 10], heading_deg: [0, 360]}

threats:
  count: 2
  along_fraction: [0.3, 0.7]
  lateral_offset_m: [-2000, 2000]
  influence_radius_m: [1200, 2000]
  cutoff_radius_m: [600, 1000]
  motion: {kind: stationary}

sensor:
  range_m: 5000
  azimuth_deg: 90
  front_half_width_deg: 30

mission:
  r_det_m: 1000

curriculum:                      # ADT 2000 -> 1000 m: both threats stay in play at every stage (docs/defaults.md)
  r_det_max_m: 2000
  n_stages: 2

reward:                          # lrgde_default's (the project's, see there)
  gamma: 1.0
  basic: {success: 10.0, takeover: -1.0, failure: -10.0}
  potential: {distance: 1.0, azimuth: 5.0, threat: 5.0, threat_range: influence}
