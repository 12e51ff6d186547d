# lrgde_default with the paper's reward (spec section 2) instead of the project's:
# shaping discounted with gamma 0.9 (policy-invariant for an agent with gamma 0.9),
# unweighted potentials over the sensor range, and a crash that costs -1.
# Use it with the authors' hyper-parameters: --config configs/paper.yaml.
base: lrgde_default.yaml
name: lrgde_paper
description: lrgde_default with the paper's reward (gamma 0.9 shaping, -1 crash).

reward:
  gamma: 0.9
  basic: {failure: -1.0}
  potential: {azimuth: 1.0, threat: 1.0, threat_range: sensor}
