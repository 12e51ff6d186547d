# export_short in weather: a 15 m/s wind, moderate Tustin turbulence and every sensor error, for the
# export tests of wind and sensed-vs-true values (and exact re-simulation in turbulence).
base: export_short.yaml
name: export_weather
description: export_short with wind, turbulence and sensor errors.
atmosphere:
  wind: {speed_mps: 15, from_deg: [0, 360]}
  turbulence: {model: tustin, severity: moderate}
sensor:
  errors:
    navigation: {position_sigma_m: 40, heading_sigma_deg: 1, speed_sigma_mps: 2}
    detection_probability: 0.8
    range_sigma_m: 30
    bearing_sigma_deg: 1
    target: {delay_decisions: 3, position_sigma_m: 20}
