# lrgde_quick without threats: a learning sanity check. Flying to the target is all
# there is to learn, so an agent that cannot learn this within a few minutes has a
# problem that threats would only hide (docs/defaults.md: exploration through the
# autopilot). The undiscounted shaping (gamma 1) with a strong azimuth weight pays
# for pointing at the target every step.
base: lrgde_quick.yaml
name: lrgde_pursuit
description: lrgde_quick with no threats, for checking that an agent learns to pursue at all.

threats:
  count: 0

reward:
  gamma: 1.0
  potential: {distance: 1.0, azimuth: 5.0, threat: 1.0}
