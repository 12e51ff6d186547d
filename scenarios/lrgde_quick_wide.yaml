# lrgde_quick with the launch spread of lrgde_default, for training only: a share of training episodes
# (AgentConfig mix_scenarios, mix_share) start from here, so a policy trained on lrgde_quick has seen the
# speeds, altitudes, headings and normalised distances it meets on the paper's 100 km task. Test episodes
# stay on lrgde_quick and lrgde_default themselves.
base: lrgde_quick.yaml
name: lrgde_quick_wide
description: lrgde_quick launched like lrgde_default (farther, faster, higher, wider headings), 3 threats.

timing: {time_limit_s: 200}

uav:
  launch_area: {center_m: [-6500, -6500], size_m: [3000, 3000]}   # d_LOS 0.55..0.70 of the zone diagonal
  altitude_m: [3000, 7000]                                        # lrgde_default's
  tas_mps: [180, 280]                                             # lrgde_quick's and lrgde_default's
  heading_offset_deg: [-60, 60]                                   # lrgde_default's

target:
  start_m: [6000, 6000]

threats:
  count: 3
  along_fraction: [0.2, 0.8]
