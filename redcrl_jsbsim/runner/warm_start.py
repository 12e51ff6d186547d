"""``train.py --init-from SRC``: a new run whose networks start from another run's (fine-tuning, transfer).

From a run's checkpoint the actor, the critics and both targets are copied;
from a policy file (``policies/*.pt``) the actor and its target only, and the
critics start fresh. Everything else starts as in any new run: an empty
replay buffer, fresh optimisers (so a smaller ``lr_*`` takes effect), the
curriculum at its first stage (``--set curriculum=fixed`` trains at the
scenario's own R_det at once), the exploration noise at ``noise_sigma``, and
the run's own seeds. The networks must have the same shape: every field of
:data:`SHAPE_FIELDS` equal in both configs, else a ConfigError naming the
file and the field, before anything is written.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from redcrl_jsbsim.agent.checkpoint import POLICY_FORMAT, load_checkpoint, resolve
from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.td3 import TD3
from redcrl_jsbsim.errors import ConfigError

SHAPE_FIELDS = ("network", "history_len", "o1_dim", "hidden", "lstm_hidden", "actor_lstm_layers",
                "critic_lstm_layers", "o1_hidden", "n_critics")
"""The AgentConfig fields that decide the networks' shapes."""


def init_networks(learner: TD3, config: AgentConfig, source: str | Path, obs_dim: int, act_dim: int) -> str:
    """Copy the networks of ``source`` (a run directory, checkpoint, policy file or shipped policy name) into
    ``learner``; returns the resolved file (recorded as the run's ``init_from``)."""
    state = load_checkpoint(source, obs_dim=obs_dim, act_dim=act_dim, policy_ok=True)
    file = resolve(source)
    theirs = state["config"] if isinstance(state["config"], dict) else {}
    ours = config.to_dict()
    for field in SHAPE_FIELDS:
        if theirs.get(field) != ours[field]:
            raise ConfigError(file, f"config.{field}", f"{ours[field]!r} as in the new run (the networks must have "
                                                       f"the same shape), got {theirs.get(field)!r}")
    try:
        if state["format"] == POLICY_FORMAT:
            _load_actor(learner, state["actor"])
        else:
            weights: dict[str, Any] = state["agent"]["learner"]
            _load_actor(learner, weights["actor"])
            learner.critics.load_state_dict(weights["critics"])
            learner.critics_target.load_state_dict(weights["critics_target"])
            learner.actor_target.load_state_dict(weights["actor_target"])
    except (KeyError, TypeError, RuntimeError) as exc:
        raise ConfigError(file, "agent", f"network weights matching the file's config ({exc})") from None
    return str(file.resolve())


def _load_actor(learner: TD3, weights: dict[str, Any]) -> None:
    learner.actor.load_state_dict(weights)
    learner.actor_target.load_state_dict(weights)
