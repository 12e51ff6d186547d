"""The update schedule, the one rule both ways of feeding the learner follow: ``updates_per_step`` updates on
each env step whose count (from 1) is a multiple of ``update_every``, from step ``learning_starts`` on.

The in-process learner makes :func:`updates_due_on` updates after each step it stores; the worker feed makes
updates between episodes until the learner has made :func:`updates_owed` for the steps received. Both make
updates only while :meth:`~redcrl_jsbsim.training.training.Trainer.learning_due` (one batch in the replay).
"""

from __future__ import annotations

from redcrl_jsbsim.agent.config import AgentConfig


def updates_owed(config: AgentConfig, env_steps: int) -> int:
    """Updates the schedule has called for over the first ``env_steps`` env steps of a run."""
    first = max(config.learning_starts, 1)
    due_steps = env_steps // config.update_every - (first - 1) // config.update_every
    return max(due_steps, 0) * config.updates_per_step


def updates_due_on(config: AgentConfig, env_steps: int) -> int:
    """Updates due on the step that brought the run to ``env_steps`` steps (0 or ``updates_per_step``)."""
    return updates_owed(config, env_steps) - updates_owed(config, env_steps - 1)
