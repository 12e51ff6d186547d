# lrgde_quick with the paper's reward (as lrgde_paper is lrgde_default with it): the
# reward the diagnostics of docs/defaults.md measure the project's against.
base: lrgde_quick.yaml
name: lrgde_quick_paper_reward
description: lrgde_quick with the paper's reward (gamma 0.9 shaping, -1 crash).

reward:
  gamma: 0.9
  basic: {failure: -1.0}
  potential: {azimuth: 1.0, threat: 1.0, threat_range: sensor}
