# LRGDE in the paper's layout (Li et al., Drones 2026, section 5.1.1 and Fig. 9):
# a 100 km x 100 km zone, altitudes 500..10,000 m, a UAV launch area in the
# south-west, a moving target starting from a fixed point in the north-east,
# and 5 threats drawn around the straight line from the UAV to the target.
# Units: metres, seconds, m/s; angles in degrees (heading 0 = north, clockwise).
# Local frame: east-north metres around `reference`, the centre of the zone.
name: lrgde_default
description: Paper layout, 100 km zone, 5 stationary threats, target driving at constant velocity.
aircraft: f16

reference: {lat_deg: 40.0, lon_deg: 20.0}

timing:
  physics_hz: 120
  decision_period_s: 0.1        # the agent decides every 0.1 s of simulated time
  time_limit_s: 900             # then the episode is truncated (a takeover)

zone:
  size_m: [100000, 100000]      # east x north extent, centred on the reference
  alt_min_m: 500
  alt_max_m: 10000

uav:
  launch_area: {center_m: [-38000, -38000], size_m: [16000, 16000]}
  altitude_m: [3000, 7000]      # drawn uniformly; the autopilot holds it
  tas_mps: [220, 280]
  heading_offset_deg: [-60, 60] # initial heading relative to the bearing of the target's start

target:
  start_m: [30000, 30000]
  motion: {kind: constant_velocity, speed_mps: [10, 20], heading_deg: [0, 360]}

threats:
  count: 5
  along_fraction: [0.15, 0.85]      # where along the UAV -> target line
  lateral_offset_m: [-10000, 10000] # how far to the side of it (positive = left)
  influence_radius_m: [5000, 8000]
  cutoff_radius_m: [2000, 4000]     # entering it fails the mission
  motion: {kind: stationary}

sensor:
  range_m: 20000
  azimuth_deg: 90                # front hemisphere
  front_half_width_deg: 30       # sectors: left [-90, -30), front [-30, 30], right (30, 90]

mission:
  r_det_m: 2000                  # success: horizontal distance to the target <= R_det

curriculum:                      # ADT over R_det: from r_det_max_m down to mission.r_det_m
  r_det_max_m: 10000
  n_stages: 5

# The project's reward, measured to train (docs/defaults.md); the paper's is in lrgde_paper.yaml.
reward:
  gamma: 1.0                     # undiscounted shaping: with an agent gamma < 1 it also pays (1 - gamma) Phi a step [0.9]
  basic: {success: 10.0, takeover: -1.0, failure: -10.0}   # a crash costs what a success pays [-1]
  potential: {distance: 1.0, azimuth: 5.0, threat: 5.0, threat_range: influence}   # [1, 1, 1, sensor]
  events:                        # paper Table 1
    los_lock_in: 1.0
    approach: 1.0
    front_threat_gone: 1.0
    fewer_threats: 1.0
    los_unlock: -1.0
    new_threat: -1.0
  event_decay: 1.0               # an event pays r_j * exp(-event_decay * t)
