# lrgde_quick in moderate MIL-F-8785C (Dryden) turbulence, still mean air: the base of docs/results/weather.md's
# turbulence-severity sweep (evaluate.py --sweep atmosphere.turbulence.severity=light,moderate,severe).
base: lrgde_quick.yaml
name: lrgde_quick_turbulence
description: lrgde_quick in moderate MIL-spec turbulence.
atmosphere:
  turbulence: {model: milspec, severity: moderate}
