# lrgde_quick with the spec's literal readings of its reward (docs/paper-differences.md, "Where this differs from the
# paper"): events 3, 4 and 6 count only the observed threat of each sector (the nearest), event 3
# fires only when the front threat is no longer observed at all (not when it moves to a side
# sector), and the potential of a terminal state is 0, so undiscounted shaping sums to -Phi(s_0).
# lrgde_quick keeps the defaults its fixture, documented results and shipped policies were made with.
base: lrgde_quick.yaml
name: lrgde_quick_spec_events
description: lrgde_quick with observed-threat events, event 3 on disappearance and Phi(s_T) = 0.

reward:
  events_scope: observed
  front_gone_on: undetected
  zero_terminal_potential: true
