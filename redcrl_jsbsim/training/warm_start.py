"""``train.py --init-from SRC [--init-replay]``: a new run that starts from another run's networks (and its
replay buffer) -- fine-tuning, transfer, or a lower learning rate from a chosen checkpoint on.

From a run's checkpoint the actor, the critics and both targets are copied;
from a policy file (``policies/*.pt``) the actor and its target only, and the
critics start fresh. ``--init-replay`` also copies a checkpoint's replay
buffer with its priorities. Everything else starts as in any new run: fresh
optimisers (so a smaller ``lr_*`` takes effect), the curriculum at its first
stage (``--set curriculum=fixed`` trains at the scenario's own R_det at once),
the exploration noise at ``noise_sigma``, and the run's own seeds. The networks
must have the same shape (every field of :data:`SHAPE_FIELDS` equal in both
configs) and a copied buffer the same layout and returns (:data:`REPLAY_FIELDS`),
else a ConfigError naming the file and the field, before anything is written.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from redcrl_jsbsim.agent.checkpoint import POLICY_FORMAT, load_checkpoint, resolve
from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.learner import Learner
from redcrl_jsbsim.errors import ConfigError

if TYPE_CHECKING:
    from redcrl_jsbsim.training.training import Trainer

SHAPE_FIELDS = ("learner", "network", "history_len", "o1_dim", "hidden", "lstm_hidden", "actor_lstm_layers",
                "critic_lstm_layers", "o1_hidden", "n_critics")
"""The AgentConfig fields that decide the networks' shapes (a file without one has its default)."""
REPLAY_FIELDS = ("replay", "buffer_size", "n_step", "gamma")
"""The further fields a copied replay buffer must agree on: its sampler and size, and how its stored n-step
returns were summed (the window is ``history_len``, a shape field)."""


def warm_start(trainer: Trainer, source: str | Path, with_replay: bool = False) -> str:
    """Copy the networks of ``source`` (a run directory, checkpoint, policy file or shipped policy name), and with
    ``with_replay`` its replay buffer, into a new run's ``trainer``; returns the resolved file (recorded as the
    run's ``init_from``). Called by :meth:`~redcrl_jsbsim.training.training.Trainer.warm_start_from`."""
    agent = trainer.agent
    state = load_checkpoint(source, obs_dim=agent.obs_dim, act_dim=agent.act_dim, policy_ok=True)
    file = resolve(source)
    _check_fields(state, trainer.config, file, SHAPE_FIELDS + (REPLAY_FIELDS if with_replay else ()))
    _load_networks(agent.learner, state, file)
    if with_replay:
        if state["format"] == POLICY_FORMAT:
            raise ConfigError(file, "replay", "a run's checkpoint with its replay buffer (a policy file has none)")
        try:
            trainer.replay.load_state_dict(state["replay"])
        except ConfigError as exc:
            raise ConfigError(file, exc.field, exc.expected) from None
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(file, "replay", f"a replay buffer of this run's configuration ({exc})") from None
        trainer.reset_curriculum_factor()  # the copied buffer carries its run's lambda; this run's stage sets it
    return str(file.resolve())


def _check_fields(state: dict[str, Any], config: AgentConfig, file: Path, fields: tuple[str, ...]) -> None:
    theirs = state["config"] if isinstance(state["config"], dict) else {}
    ours, defaults = config.to_dict(), AgentConfig().to_dict()
    for field in fields:
        if (value := theirs.get(field, defaults[field])) != ours[field]:
            raise ConfigError(file, f"config.{field}", f"{ours[field]!r} as in the new run (the networks and a "
                                                       f"copied buffer must fit it), got {value!r}")


def _load_networks(learner: Learner, state: dict[str, Any], file: Path) -> None:
    try:
        if state["format"] == POLICY_FORMAT:
            learner.load_networks(state["actor"], None)
        else:
            learner.load_networks(state["agent"]["learner"]["actor"], state["agent"]["learner"])
    except (KeyError, TypeError, RuntimeError) as exc:
        raise ConfigError(file, "agent", f"network weights matching the file's config ({exc})") from None
