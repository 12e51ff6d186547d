"""Loops that drive envs: the one episode loop (rollout), evaluation, training, metrics and reports."""

from redcrl_jsbsim.runner.evaluation import EvaluationSummary, format_summary, iter_episodes, run_episodes, summarize
from redcrl_jsbsim.runner.rollout import (
    EpisodeObserver,
    EpisodeResult,
    EpisodeStart,
    Policy,
    env_for,
    make_env,
    run_episode,
)

__all__ = [
    "EpisodeObserver",
    "EpisodeResult",
    "EpisodeStart",
    "EvaluationSummary",
    "Policy",
    "env_for",
    "format_summary",
    "iter_episodes",
    "make_env",
    "run_episode",
    "run_episodes",
    "summarize",
]
