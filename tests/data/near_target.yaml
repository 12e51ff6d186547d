# tiny_quick with the UAV launched about 2 km from the target and 14 s episodes: an untrained policy succeeds on
# some seeds and not on others, so validation SRs vary within a few episodes (tests/test_validation.py).
base: tiny_quick.yaml
name: near_target
description: tiny_quick launched near the target, for validation tests.
timing:
  time_limit_s: 14
uav:
  launch_area: {center_m: [1500, 1500], size_m: [1000, 1000]}
  heading_offset_deg: [-90, 90]
threats:
  along_fraction: [0.2, 0.4]
  lateral_offset_m: [-300, 300]
  influence_radius_m: [300, 400]
  cutoff_radius_m: [100, 200]
curriculum:
  r_det_max_m: 1400
  n_stages: 2
