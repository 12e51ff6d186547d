# lrgde_quick in moving air: a steady wind of 0-30 m/s from any direction, drawn per episode
# (up to 15 % of the f16's 180-220 m/s; winds at 3-5 km reach that), and gusts of 2-5 m/s
# about every 20 s. Same layout, rules and reward: a seed's layout is the one it has in lrgde_quick.
base: lrgde_quick.yaml
name: lrgde_quick_wind
description: lrgde_quick with a steady wind of 0-30 m/s from any direction and gusts, drawn per episode.
atmosphere:
  wind: {speed_mps: [0, 30], from_deg: [0, 360]}
  gusts: {mean_interval_s: 20, speed_mps: [2, 5]}
