"""What a training run reports per episode: the CSV row, the TensorBoard scalars, the progress bar."""

from __future__ import annotations

import math
from typing import Any, NamedTuple


class EpisodeSummary(NamedTuple):
    """One finished training episode: the CSV row (see run_dir.CSV_FIELDS)."""

    episode: int
    """1-based, in the order episodes finished."""
    ret: float
    success_stage: bool
    success_reported: bool
    reason: str
    steps: int
    r_det: float
    stage: int
    dsr_stage: float
    dsr_reported: float
    updates: int
    wall_s: float
    policy_version: int
    """Learner updates behind the weights that acted (at the episode's start; in-process they keep learning)."""

    def row(self) -> dict[str, Any]:
        values = self._asdict()
        values["return"] = round(values.pop("ret"), 6)
        values["success_stage"] = int(self.success_stage)
        values["success_reported"] = int(self.success_reported)
        values["wall_s"] = round(self.wall_s, 3)
        return values


def episode_scalars(trainer: Any, s: EpisodeSummary, ups: float) -> dict[str, float]:
    """The episode's TensorBoard scalars (``trainer``: a training.training.Trainer), logged at its env-step count."""
    cur = trainer.curriculum
    scalars = {
        "train/episode_return": s.ret, "train/episode_steps": s.steps, "train/success_stage": float(s.success_stage),
        "train/success_reported": float(s.success_reported), "train/episode": s.episode,
        "charts/dsr_reported": s.dsr_reported, "charts/dsr_stage": s.dsr_stage, "charts/updates_per_s": ups,
        "charts/updates": s.updates, "charts/noise_sigma": trainer.agent.noise.sigma, "charts/wall_s": s.wall_s,
        "charts/policy_lag": s.updates - s.policy_version,
        "curriculum/stage": s.stage, "curriculum/r_det_m": s.r_det, "curriculum/difficulty": cur.difficulty,
        "replay/size": len(trainer.replay),
    }
    beta = getattr(trainer.replay, "beta", None)
    if beta is not None:
        scalars["replay/beta"] = beta
    losses = trainer.pop_losses()
    if not math.isnan(losses["critic"]):
        scalars.update({"losses/critic": losses["critic"], "losses/q_mean": losses["q_mean"]})
    if not math.isnan(losses["actor"]):
        scalars["losses/actor"] = losses["actor"]
    return scalars
