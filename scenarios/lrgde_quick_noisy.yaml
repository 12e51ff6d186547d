# lrgde_quick with imperfect sensors, in still air: a navigation error that wanders (50 m position,
# 20 m altitude, 1 deg heading, 2 m/s airspeed; correlation time 60 s), threats seen with 90 %
# probability per decision (80 % at the sides), 50 m range and 1 deg bearing noise, and the target's
# position over a datalink 5 decisions (0.5 s) old with 30 m noise. Same layout, rules and reward.
base: lrgde_quick.yaml
name: lrgde_quick_noisy
description: lrgde_quick with navigation error, detection probability, range / bearing noise and a delayed target link.
sensor:
  errors:
    navigation: {position_sigma_m: 50, altitude_sigma_m: 20, heading_sigma_deg: 1, speed_sigma_mps: 2,
                 correlation_time_s: 60}
    detection_probability: {left: 0.8, front: 0.9, right: 0.8}
    range_sigma_m: 50
    bearing_sigma_deg: 1
    target: {delay_decisions: 5, position_sigma_m: 30}
