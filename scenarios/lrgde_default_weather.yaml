# lrgde_default in weather: a steady wind of 5-25 m/s from any direction (drawn per episode), gusts
# of 3-8 m/s about every 30 s, moderate MIL-F-8785C (Dryden) turbulence, and the sensor errors of
# lrgde_quick_noisy. Same layout, rules and reward as lrgde_default.
base: lrgde_default.yaml
name: lrgde_default_weather
description: lrgde_default with wind, gusts, moderate turbulence and imperfect sensors.
atmosphere:
  wind: {speed_mps: [5, 25], from_deg: [0, 360]}
  gusts: {mean_interval_s: 30, speed_mps: [3, 8]}
  turbulence: {model: milspec, severity: moderate}
sensor:
  errors:
    navigation: {position_sigma_m: 50, altitude_sigma_m: 20, heading_sigma_deg: 1, speed_sigma_mps: 2,
                 correlation_time_s: 60}
    detection_probability: {left: 0.8, front: 0.9, right: 0.8}
    range_sigma_m: 50
    bearing_sigma_deg: 1
    target: {delay_decisions: 5, position_sigma_m: 30}
