"""The paper's algorithms as compositions of parts: network x update rule x replay x curriculum.

Every preset starts from the :class:`~redcrl_jsbsim.agent.config.AgentConfig`
defaults and changes only the fields that make it that algorithm, so sizes,
learning rates, noise and loop settings are shared and the comparison is about
the parts. Exploration noise is the same decaying OU process for all.

=========  =========  ===================  ==========================  ==========
preset     network    update rule          replay                      curriculum
=========  =========  ===================  ==========================  ==========
ddpg       MLP        DDPG (1 critic)      uniform                     fixed
td3        MLP        TD3                  uniform                     fixed
rdpg       LSTM       DDPG (1 critic)      uniform                     fixed
rtd3       LSTM       TD3                  uniform                     fixed
dcrl       MLP        TD3                  MFTE: LV + DV (no IV)       fixed
td3_blpn   BLPN       TD3                  uniform                     fixed
td3_amfer  MLP        TD3                  MFTE: LV + DV + IV          ADT
redcrl     BLPN       TD3                  MFTE: LV + DV + IV          ADT
redcrl_u   BLPN       TD3                  uniform                     ADT
sac        MLP        SAC                  uniform                     fixed
sac_blpn   BLPN       SAC                  uniform                     fixed
=========  =========  ===================  ==========================  ==========

``redcrl_u`` (``redcrl_uniform``) is a control, not one of the paper's algorithms: REDCRL with MFTE
replaced by uniform replay, so that a comparison with ``redcrl`` isolates MFTE's own effect from ADT's
(with ``beta0 = 1`` MFTE's importance weights make the critic's expected gradient uniform replay's).

DCRL (Ren et al. 2018, "Self-paced prioritized curriculum learning with
coverage penalty") prioritises by a self-paced function of |TD| plus a coverage
penalty on often-replayed transitions: exactly MFTE's learning value and
diversity factors, without the reward factor and without a task curriculum.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides
from redcrl_jsbsim.errors import ConfigError

_MLP = {"network": "mlp"}
_DDPG_RULE = {"n_critics": 1, "policy_delay": 1, "target_noise": 0.0}
_PLAIN = {"replay": "uniform", "curriculum": "fixed"}
_SAC_RULE = {"policy_delay": 1, "target_noise": 0.0}  # SAC updates its actor every step, smooths by sampling

PRESETS: dict[str, dict[str, Any]] = {
    "ddpg": {**_MLP, **_DDPG_RULE, **_PLAIN},
    "td3": {**_MLP, **_PLAIN},
    "rdpg": {"network": "lstm", **_DDPG_RULE, **_PLAIN},
    "rtd3": {"network": "lstm", **_PLAIN},
    "dcrl": {**_MLP, "replay": "mfte", "mfte_weights": [0.5, 0.5, 0.0], "curriculum": "fixed"},
    "td3_blpn": {"network": "blpn", **_PLAIN},
    "td3_amfer": {**_MLP, "replay": "mfte", "curriculum": "adt"},
    "redcrl": {"network": "blpn", "replay": "mfte", "curriculum": "adt"},
    "redcrl_uniform": {"network": "blpn", "replay": "uniform", "curriculum": "adt"},
    "sac": {"learner": "sac", **_MLP, **_SAC_RULE, **_PLAIN},
    "sac_blpn": {"learner": "sac", "network": "blpn", **_SAC_RULE, **_PLAIN},
}

#: How tables and plots name each preset (the paper's spelling).
DISPLAY_NAMES: dict[str, str] = {
    "ddpg": "DDPG", "td3": "TD3", "rdpg": "RDPG", "rtd3": "RTD3", "dcrl": "DCRL",
    "td3_blpn": "TD3+BLPN", "td3_amfer": "TD3+AMFER", "redcrl": "REDCRL",
    "redcrl_uniform": "REDCRL (uniform replay)", "sac": "SAC", "sac_blpn": "SAC+BLPN",
}

#: Table 5's ablation cases in the paper's order: (preset, has BLPN, has AMFER).
ABLATION_CASES: tuple[tuple[str, bool, bool], ...] = (
    ("td3", False, False), ("td3_blpn", True, False), ("td3_amfer", False, True), ("redcrl", True, True),
)


def make_config(algo: str, overrides: dict[str, Any] | None = None, source: str | Path | None = None) -> AgentConfig:
    """Preset ``algo`` with ``overrides`` (config file, then flags) applied and validated."""
    if algo not in PRESETS:
        raise ConfigError(source, "algo", f"one of {', '.join(PRESETS)}, got {algo!r}")
    config = apply_overrides(AgentConfig(), {**PRESETS[algo], "algo": algo}, f"preset {algo}")
    if overrides:
        if "algo" in overrides and overrides["algo"] != algo:
            raise ConfigError(source, "algo", f"the preset being built ({algo}); choose the preset with --algo")
        config = apply_overrides(config, overrides, source)
    return config
