"""ADT stage switches (``stage_switch``: keep / relabel / retire) and the stage-tied MFTE lambda.

Buffers hold four episodes: a success far out (stale once R_det drops below its final distance), a
success close in (still a success), a crash and a time limit. The trainer tests book episodes through
:meth:`Trainer.finish_episode`, in process and from a stand-in worker pool, with a one-episode DSR window
so that the first success switches tiny_quick's ADT from 4000 m to 1000 m.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from agent_support import SMALL, TINY
from redcrl_jsbsim.agent.config import AgentConfig, apply_overrides
from redcrl_jsbsim.agent.curriculum import DetectionCurriculum
from redcrl_jsbsim.agent.parts import curriculum_factor
from redcrl_jsbsim.agent.presets import make_config
from redcrl_jsbsim.agent.replay import REPLAY_KINDS, MFTEReplay, SequenceReplay
from redcrl_jsbsim.agent.replay.stage_switch import settle_successes
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.paths import PROJECT_ROOT
from redcrl_jsbsim.episodes.rollout import EpisodeResult
from redcrl_jsbsim.training.training import Trainer
from redcrl_jsbsim.training.worker_feed import WorkerFeed
from redcrl_jsbsim.episodes.workers import EpisodeData

GAMMA, N, BONUS = 0.5, 3, 10.0
#: (steps, how it ends, final distance of a success)
EPISODES = [(6, "success", 1500.0), (5, "success", 800.0), (4, "crash", None), (3, "time_limit", None)]


def fill(buffer: SequenceReplay) -> list[tuple[int, int]]:
    """The four episodes (rewards 1, 2, 3... and the bonus / -10 at the end); (first, last) positions of each."""
    spans, position = [], 0
    for e, (steps, end, distance) in enumerate(EPISODES):
        for t in range(steps):
            last = t == steps - 1
            reward = float(t + 1) + (BONUS if last and end == "success" else -10.0 if last and end == "crash" else 0)
            buffer.add(np.array([e, t], np.float32), np.array([0.1 * t], np.float32), reward,
                       np.array([e, t + 1], np.float32), last and end != "time_limit", last and end == "time_limit",
                       success_distance_m=distance if last else None)
        spans.append((position, position + steps - 1))
        position += steps + 1
    return spans


def every_transition(buffer: SequenceReplay):
    slots = np.flatnonzero(buffer._sampleable)
    return buffer._assemble(slots, np.ones(slots.size, np.float32))


def new_buffer(kind: str) -> SequenceReplay:
    return REPLAY_KINDS[kind](100, 2, 1, 2, n_step=N, gamma=GAMMA)


@pytest.mark.parametrize("kind", ["uniform", "prioritized", "mfte"])
def test_relabel_cuts_exactly_the_stale_success_and_its_returns_bootstrap(kind: str) -> None:
    buffer = new_buffer(kind)
    spans = fill(buffer)
    before = every_transition(buffer)
    assert settle_successes(buffer, 1000.0, "relabel", BONUS) == 1
    after = every_transition(buffer)
    stale_end = spans[0][1]
    changed = np.flatnonzero((before.reward != after.reward) | (before.terminated != after.terminated)
                             | (before.truncated != after.truncated) | (before.n_steps != after.n_steps))
    assert after.indices[changed].tolist() == list(range(stale_end - N + 1, stale_end + 1))
    for k, position in enumerate(range(stale_end - N + 1, stale_end + 1)):
        row = int(np.flatnonzero(after.indices == position)[0])
        steps = stale_end - position + 1
        rewards = [position - spans[0][0] + 1 + j for j in range(steps)]  # the bonus is gone
        assert after.reward[row] == pytest.approx(sum(r * GAMMA**j for j, r in enumerate(rewards)))
        assert after.n_steps[row] == steps == N - k
        assert not after.terminated[row] and after.truncated[row]  # bootstraps from the final observation
        np.testing.assert_array_equal(after.next_obs_hist[row, -1], [0, 6])
    close_success = spans[1][1]
    assert buffer._terminated[close_success] and buffer._reward[close_success] == 5 + BONUS
    assert len(buffer) == 18 and settle_successes(buffer, 1000.0, "relabel", BONUS) == 0  # done once


@pytest.mark.parametrize("kind", ["uniform", "mfte"])
def test_retire_removes_the_stale_success_and_the_returns_that_read_it(kind: str) -> None:
    buffer = new_buffer(kind)
    spans = fill(buffer)
    assert settle_successes(buffer, 1000.0, "retire", BONUS) == 1
    gone = set(range(spans[0][1] - N + 1, spans[0][1] + 1))
    live = set(np.flatnonzero(buffer._sampleable).tolist())
    assert len(buffer) == 18 - N and not gone & live and set(range(spans[0][0], spans[0][1] - N + 1)) <= live
    drawn = buffer.sample(2000, np.random.default_rng(0)).indices
    assert not gone & set(drawn.tolist()) and set(drawn.tolist()) == live
    if isinstance(buffer, MFTEReplay):
        assert buffer.probabilities(np.array(sorted(gone))).sum() == 0.0


def test_keep_changes_nothing_and_a_relabelled_step_is_scored_as_new() -> None:
    kept, edited = new_buffer("mfte"), new_buffer("mfte")
    for buffer in (kept, edited):
        fill(buffer)
        buffer.update_priorities(np.arange(25), np.full(25, 3.0))
    state = kept.state_dict()
    assert settle_successes(kept, 1000.0, "keep", BONUS) == 0
    for key, value in kept.state_dict().items():
        np.testing.assert_array_equal(value, state[key])
    settle_successes(edited, 1000.0, "relabel", BONUS)
    edited.probabilities(np.arange(3))  # applies the deferred priority writes
    span = np.arange(3, 6)
    np.testing.assert_allclose(edited._sum.leaves[span], edited._new_priorities(span) ** edited.alpha)
    assert (edited._sum.leaves[span] > kept._sum.leaves[span]).all()  # f_LV 1 again; |TD| 3 was far from lambda
    others = np.setdiff1d(np.flatnonzero(edited._sampleable), span)
    np.testing.assert_array_equal(edited._sum.leaves[others], kept._sum.leaves[others])
    with pytest.raises(ValueError, match="not a stored terminated step"):
        edited.cut(5, -BONUS)


def test_the_ledger_survives_a_checkpoint_and_old_states_load_without_it() -> None:
    buffer = new_buffer("mfte")
    fill(buffer)
    restored, old = new_buffer("mfte"), new_buffer("mfte")
    state = buffer.state_dict()
    assert state["success_position"].tolist() == [5, 11] and state["success_distance"].tolist() == [1500, 800]
    restored.load_state_dict(state)
    old.load_state_dict({k: v for k, v in state.items() if not k.startswith("success_")})
    assert len(old.successes) == 0 and settle_successes(old, 1000.0, "relabel", BONUS) == 0
    assert settle_successes(restored, 1000.0, "relabel", BONUS) == 1
    samples = [b.sample(64, np.random.default_rng(3)) for b in (buffer, old)]
    np.testing.assert_array_equal(samples[0].indices, samples[1].indices)  # the ledger changes no draw
    with pytest.raises(ConfigError, match="success_distance"):
        new_buffer("mfte").load_state_dict({**state, "success_distance": np.zeros(1)})


def test_the_ledger_forgets_overwritten_successes() -> None:
    buffer = SequenceReplay(12, 2, 1, 1)
    fill(buffer)  # 22 frames through a 12-frame ring: the stale success (position 5) is gone, 11 stays
    assert buffer.state_dict()["success_position"].tolist() == [11]
    assert settle_successes(buffer, 100.0, "relabel", BONUS) == 1 and not buffer._terminated[11]
    with pytest.raises(ValueError, match="success_distance_m"):
        buffer.add(np.zeros(2), np.zeros(1), 0.0, np.zeros(2), True, False, success_distance_m=float("nan"))


def test_config_names_bad_values() -> None:
    with pytest.raises(ConfigError, match="stage_switch"):
        apply_overrides(AgentConfig(), {"stage_switch": "drop"})
    with pytest.raises(ConfigError, match="mfte_lambda_mode"):
        apply_overrides(AgentConfig(), {"mfte_lambda_mode": "reward"})
    with pytest.raises(ConfigError, match="mfte_lambda_final"):
        apply_overrides(AgentConfig(), {"mfte_lambda_final": -1})
    with pytest.raises(ConfigError, match="zero_terminal_potential") as err:
        Trainer(make_config("redcrl", {**SMALL, "stage_switch": "relabel"}),
                PROJECT_ROOT / "scenarios" / "lrgde_quick_spec_events.yaml", seed=0, device=torch.device("cpu"))
    assert "lrgde_quick_spec_events.yaml" in str(err.value)


def test_stage_lambda_runs_from_mfte_lambda_to_mfte_lambda_final() -> None:
    config = apply_overrides(AgentConfig(), {"mfte_lambda_mode": "stage", "mfte_lambda_final": 2.0})
    curriculum = DetectionCurriculum(1000.0, 3000.0, 3, window=1)
    factors = []
    for _ in range(3):
        factors.append(curriculum_factor(config, curriculum))
        curriculum.record(True)
    assert factors == [0.5, 1.25, 2.0]
    assert curriculum_factor(AgentConfig(), curriculum) == 0.5
    assert curriculum_factor(config, DetectionCurriculum.fixed(1000.0)) == 2.0


def success(episode: int, r_det: float, distance: float, steps: int) -> EpisodeResult:
    return EpisodeResult(episode, 0, "success", True, -1, steps, steps * 0.1, 10.0, distance, r_det, 0.0)


def switching_trainer(**overrides) -> Trainer:
    config = make_config("redcrl", {**SMALL, "dsr_window": 1, "learning_starts": 10**6, **overrides})
    return Trainer(config, TINY, seed=0, device=torch.device("cpu"))


def test_the_trainer_relabels_at_the_switch_and_moves_lambda_with_the_stage() -> None:
    trainer = switching_trainer(stage_switch="relabel", mfte_lambda_mode="stage")
    try:
        assert trainer.curriculum.stages == (4000.0, 1000.0) and trainer.replay.curriculum_factor == 0.5
        obs = np.zeros((4, 11), np.float32)
        for t in range(3):
            info = {"reason": "success" if t == 2 else None, "distance_to_target_m": 3000.0}
            trainer._learning._obs = obs[t]
            trainer._learning.on_step(trainer.env, np.zeros(1, np.float32), obs[t + 1], 12.0, t == 2, False, info)
        assert trainer.replay.state_dict()["success_position"].tolist() == [2]
        trainer.finish_episode(success(0, 4000.0, 3000.0, 3), 4000.0, 0, 0)
        assert trainer.curriculum.r_det == 1000.0 and trainer.replay.curriculum_factor == 2.0
        assert not trainer.replay._terminated[2] and trainer.replay._reward[2] == 2.0
    finally:
        trainer.close()


class StandInPool:
    """A worker pool whose 'workers' deliver prepared episodes, one per poll."""

    def __init__(self, episodes: list[EpisodeData]) -> None:
        self.episodes, self.published = episodes, []

    def publish(self, state) -> None:
        self.published.append(state.r_det)

    def poll(self, timeout: float) -> list[EpisodeData]:
        return [self.episodes.pop(0)] if self.episodes else []

    def close(self) -> None:
        """Nothing runs."""


@pytest.mark.parametrize("mode", ["relabel", "retire", "keep"])
def test_worker_episodes_played_under_the_old_r_det_are_settled_when_they_arrive(mode: str) -> None:
    trainer = switching_trainer(stage_switch=mode)
    try:
        obs, actions = np.zeros((4, 11), np.float32), np.zeros((3, 1), np.float32)
        episodes = [EpisodeData(0, obs, actions, np.array([1.0, 1.0, 11.0], np.float32), True, False,
                                success(e, 4000.0, 3000.0, 3), 4000.0, 0, 0) for e in range(2)]
        pool = StandInPool(episodes)
        feed = WorkerFeed(trainer, 1, lambda n, spec, report: pool)
        feed.run_episode()  # the switch to 1000 m
        feed.run_episode()  # played at 4000 m before the workers heard of it
        assert pool.published == [4000.0, 1000.0]
        ends = np.array([2, 6])
        if mode == "relabel":
            assert not trainer.replay._terminated[ends].any() and (trainer.replay._reward[ends] == 1.0).all()
        else:
            assert trainer.replay._terminated[ends].all() and (trainer.replay._reward[ends] == 11.0).all()
        assert len(trainer.replay) == (0 if mode == "retire" else 6)  # n_step 10 reaches every step
    finally:
        trainer.close()
