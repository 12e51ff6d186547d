# tiny_quick launched like lrgde_quick_wide, cut to 3 s (30 decisions): the training-mix tests'
# second scenario (tests/test_scenario_mix.py).
base: tiny_quick.yaml
name: tiny_wide
description: tiny_quick launched faster, higher and with wider headings; 3 s episodes.
timing:
  time_limit_s: 3
uav:
  altitude_m: [3000, 7000]
  tas_mps: [180, 280]
  heading_offset_deg: [-60, 60]
