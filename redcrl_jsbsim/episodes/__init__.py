"""Playing episodes: the one episode loop (rollout) with its policy and observer protocols, evaluation and its
summary, the episode seeds, rollout workers, local process pools, the Ray pool and the validators.

The lowest of three layers: :mod:`redcrl_jsbsim.training` imports it, :mod:`redcrl_jsbsim.experiments` imports
both, and it imports neither."""

from redcrl_jsbsim.episodes.evaluation import EvaluationSummary, format_summary, iter_episodes, run_episodes, summarize
from redcrl_jsbsim.episodes.rollout import (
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
