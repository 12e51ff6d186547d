# lrgde_quick_wide with lrgde_default's five threats, for training only: a share of training episodes
# (AgentConfig mix_scenarios, mix_share) start from here, so a policy trained on lrgde_quick meets as many
# threats on the way as on the paper's 100 km task, with lrgde_default's threat sizes scaled to this zone
# (influence 5-8 km and cutoff 2-4 km there, on a line about 5.4 times as long). Test episodes stay on
# lrgde_quick and lrgde_default themselves.
base: lrgde_quick_wide.yaml
name: lrgde_quick_dense
description: lrgde_quick launched like lrgde_default, 5 threats sized like lrgde_default's.

threats:
  count: 5
  along_fraction: [0.15, 0.85]      # lrgde_default's
  influence_radius_m: [1000, 1500]  # lrgde_default's 5000-8000 m scaled to the shorter line
  cutoff_radius_m: [400, 750]       # lrgde_default's 2000-4000 m scaled the same way
