"""Sequence storage: one frame per step, windows by index, episode boundaries, FIFO overwrite, checkpoints."""

from __future__ import annotations

import numpy as np
import pytest

from redcrl_jsbsim.agent.replay import REPLAY_KINDS, MFTEReplay, SequenceReplay
from redcrl_jsbsim.errors import ConfigError


def obs_of(episode: int, t: int) -> np.ndarray:
    """Observation that encodes its own episode and step, so windows can be checked by value."""
    return np.array([episode, t, episode * 1000 + t], dtype=np.float32)


def act_of(episode: int, t: int) -> np.ndarray:
    return np.array([episode + t / 100.0], dtype=np.float32)


def add_episode(buffer: SequenceReplay, episode: int, length: int, end: str = "terminated") -> None:
    for t in range(length):
        last = t == length - 1
        buffer.add(obs_of(episode, t), act_of(episode, t), float(10 * episode + t), obs_of(episode, t + 1),
                   terminated=last and end == "terminated", truncated=last and end == "truncated")


def expected_window(episode: int, t: int, length: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The window at step t of an episode, written out directly from the definition."""
    obs = np.zeros((length, 3), np.float32)
    act = np.zeros((length, 1), np.float32)
    mask = np.zeros(length, bool)
    for j in range(length):
        step = t - (length - 1) + j
        if step >= 0:
            obs[j], mask[j] = obs_of(episode, step), True
            if j > 0 and step > 0:
                act[j] = act_of(episode, step - 1)
    return obs, act, mask


def all_transitions(buffer: SequenceReplay):
    slots = np.flatnonzero(buffer._sampleable)
    return buffer._assemble(slots, np.ones(slots.size, np.float32))


def test_each_step_is_stored_once_with_one_final_frame_per_episode() -> None:
    buffer = SequenceReplay(100, obs_dim=3, act_dim=1, history=4)
    add_episode(buffer, 1, 5)
    add_episode(buffer, 2, 3, end="truncated")
    assert len(buffer) == 8
    assert buffer._head == 8 + 2  # 8 steps + one final observation per episode


@pytest.mark.parametrize("length", [1, 4])
def test_sampled_windows_equal_the_definition_including_padding(length: int) -> None:
    buffer = SequenceReplay(200, obs_dim=3, act_dim=1, history=length)
    for episode, steps in enumerate([6, 2, 9], start=1):
        add_episode(buffer, episode, steps)
    batch = all_transitions(buffer)
    assert batch.obs_hist.shape == (17, length, 3) and batch.act_hist.shape == (17, length, 1)
    for b in range(17):
        episode, t = int(batch.obs_hist[b, -1, 0]), int(batch.obs_hist[b, -1, 1])
        obs, act, mask = expected_window(episode, t, length)
        np.testing.assert_array_equal(batch.obs_hist[b], obs)
        np.testing.assert_array_equal(batch.act_hist[b], act)
        np.testing.assert_array_equal(batch.mask[b], mask)
        nobs, nact, nmask = expected_window(episode, t + 1, length)
        np.testing.assert_array_equal(batch.next_obs_hist[b], nobs)
        np.testing.assert_array_equal(batch.next_act_hist[b], nact)
        np.testing.assert_array_equal(batch.next_mask[b], nmask)
        np.testing.assert_array_equal(batch.action[b], act_of(episode, t))
        assert batch.reward[b] == 10 * episode + t
    # L = 1 (MLP): the action history is all zeros, the mask all real.
    if length == 1:
        assert not batch.act_hist.any() and batch.mask.all()


def test_terminated_and_truncated_are_stored_apart() -> None:
    buffer = SequenceReplay(100, obs_dim=3, act_dim=1, history=2)
    add_episode(buffer, 1, 3, end="terminated")
    add_episode(buffer, 2, 3, end="truncated")
    batch = all_transitions(buffer)
    now = batch.obs_hist[:, -1]
    key = {(int(e), int(t)): (bool(te), bool(tr))
           for e, t, te, tr in zip(now[:, 0], now[:, 1], batch.terminated, batch.truncated)}
    assert key[(1, 2)] == (True, False)
    assert key[(2, 2)] == (False, True)
    assert sum(te or tr for te, tr in key.values()) == 2


def test_a_step_that_does_not_continue_the_episode_is_refused() -> None:
    buffer = SequenceReplay(100, obs_dim=3, act_dim=1, history=2)
    buffer.add(obs_of(1, 0), act_of(1, 0), 0.0, obs_of(1, 1), False, False)
    with pytest.raises(ValueError, match="does not continue the episode"):
        buffer.add(obs_of(2, 0), act_of(2, 0), 0.0, obs_of(2, 1), False, False)
    with pytest.raises(ValueError, match="shape"):
        buffer.add(np.zeros(4), act_of(1, 1), 0.0, obs_of(1, 2), False, False)
    with pytest.raises(ValueError, match="finite"):
        buffer.add(obs_of(1, 1), np.array([np.nan]), 0.0, obs_of(1, 2), False, False)
    assert len(buffer) == 1


def check_every_window(buffer: SequenceReplay) -> None:
    """Each sampleable window equals the definition, and every transition with an intact window is sampleable."""
    history, c = buffer.history, buffer.capacity
    batch = all_transitions(buffer)
    for b in range(batch.indices.size):
        episode, t = int(batch.obs_hist[b, -1, 0]), int(batch.obs_hist[b, -1, 1])
        obs, act, mask = expected_window(episode, t, history)
        np.testing.assert_array_equal(batch.obs_hist[b], obs)
        np.testing.assert_array_equal(batch.act_hist[b], act)
        np.testing.assert_array_equal(batch.mask[b], mask)
    oldest = max(buffer._head - c, 0)
    for position in range(oldest, buffer._head):
        slot = position % c
        start = int(buffer._episode_start[slot])
        is_transition = position + 1 < buffer._head and buffer._episode_start[(position + 1) % c] == start
        intact = max(start, position - history + 1) >= oldest
        assert buffer._sampleable[slot] == (is_transition and intact), position
    assert len(buffer) == int(buffer._sampleable.sum())


def test_fifo_overwrite_retires_windows_that_lost_their_start() -> None:
    buffer = SequenceReplay(13, obs_dim=3, act_dim=1, history=4)
    for episode, length in enumerate([5, 3, 7, 2, 1, 6, 4, 9, 3, 5, 20, 2], start=1):
        for t in range(length):
            buffer.add(obs_of(episode, t), act_of(episode, t), 0.0, obs_of(episode, t + 1), t == length - 1, False)
            check_every_window(buffer)


def test_uniform_sampling_is_uniform_over_transitions() -> None:
    buffer = SequenceReplay(50, obs_dim=3, act_dim=1, history=3)
    for episode in range(1, 6):
        add_episode(buffer, episode, 2 + episode)  # short episodes: many final frames to reject
    rng = np.random.default_rng(0)
    n = len(buffer)
    draws = np.concatenate([buffer.sample(256, rng).indices for _ in range(200)])
    counts = np.bincount(draws, minlength=buffer.capacity)
    assert set(np.flatnonzero(counts)) == set(np.flatnonzero(buffer._sampleable))
    expected = draws.size / n
    chi2 = float(((counts[buffer._sampleable] - expected) ** 2 / expected).sum())
    assert chi2 < n + 5 * np.sqrt(2 * n)  # chi-square with n-1 dof, ~5 sigma


def fill(buffer: SequenceReplay, rng: np.random.Generator, episodes: int) -> None:
    for e in range(episodes):
        obs = rng.standard_normal(3).astype(np.float32)
        steps = int(rng.integers(1, 12))
        for t in range(steps):
            nxt = rng.standard_normal(3).astype(np.float32)
            buffer.add(obs, rng.uniform(-1, 1, 1), float(rng.normal()), nxt, t == steps - 1 and e % 2 == 0,
                       t == steps - 1 and e % 2 == 1)
            obs = nxt


@pytest.mark.parametrize("kind", sorted(REPLAY_KINDS))
def test_state_dict_round_trip_gives_identical_subsequent_samples(kind: str) -> None:
    rng = np.random.default_rng(7)
    original = REPLAY_KINDS[kind](60, 3, 1, 4)
    fill(original, rng, 15)  # wraps the ring
    for _ in range(3):
        b = original.sample(16, rng)
        original.update_priorities(b.indices, rng.standard_normal(16))
    fill(original, rng, 2)  # leaves deferred priority writes pending
    state = original.state_dict()
    assert all(isinstance(v, (np.ndarray, int, float, bool, str, list)) for v in state.values())
    restored = REPLAY_KINDS[kind](60, 3, 1, 4)
    restored.load_state_dict(state)
    rng_a, rng_b = np.random.default_rng(11), np.random.default_rng(11)
    for _ in range(5):
        a, b = original.sample(16, rng_a), restored.sample(16, rng_b)
        for field, x, y in zip(a._fields, a, b):
            np.testing.assert_array_equal(x, y, err_msg=field)
        td = rng_a.standard_normal(16)
        rng_b.standard_normal(16)
        original.update_priorities(a.indices, td)
        restored.update_priorities(b.indices, td)
        fill(original, np.random.default_rng(5), 1)
        fill(restored, np.random.default_rng(5), 1)
    assert len(original) == len(restored)


def test_load_state_dict_refuses_another_buffer_and_changes_nothing() -> None:
    rng = np.random.default_rng(0)
    source = MFTEReplay(60, 3, 1, 4)
    fill(source, rng, 5)
    target = MFTEReplay(60, 4, 1, 4)
    with pytest.raises(ConfigError, match="obs_dim"):
        target.load_state_dict(source.state_dict())
    uniform = SequenceReplay(60, 3, 1, 4)
    with pytest.raises(ConfigError, match="kind"):
        uniform.load_state_dict(source.state_dict())
    broken = source.state_dict()
    broken["counts"] = broken["counts"][:-1]
    same = MFTEReplay(60, 3, 1, 4)
    with pytest.raises(ConfigError, match="counts"):
        same.load_state_dict(broken)
    assert len(same) == 0 and same._head == 0


def test_bad_construction_names_the_field() -> None:
    with pytest.raises(ConfigError, match="capacity"):
        SequenceReplay(5, 3, 1, history=15)
    with pytest.raises(ConfigError, match="history"):
        SequenceReplay(100, 3, 1, history=0)
    with pytest.raises(ValueError, match="no transitions"):
        SequenceReplay(100, 3, 1).sample(4, np.random.default_rng(0))


@pytest.mark.parametrize("kind", sorted(REPLAY_KINDS))
def test_n_step_returns_sum_the_episode_and_stop_at_its_end(kind: str) -> None:
    """n = 3, gamma = 0.5, written out by hand: sums stop at termination, truncation and the newest stored step."""
    n, gamma, length = 3, 0.5, 4
    buffer = REPLAY_KINDS[kind](100, 3, 1, history=length, n_step=n, gamma=gamma)
    add_episode(buffer, 1, 5, end="terminated")
    add_episode(buffer, 2, 4, end="truncated")
    for t in range(3):  # episode 3 is still running: its newest stored step is t = 2
        buffer.add(obs_of(3, t), act_of(3, t), float(30 + t), obs_of(3, t + 1), terminated=False, truncated=False)
    ends = {1: (5, "terminated"), 2: (4, "truncated"), 3: (3, "running")}
    batch = all_transitions(buffer)
    assert len(batch.reward) == 12
    for b in range(12):
        episode, t = int(batch.obs_hist[b, -1, 0]), int(batch.obs_hist[b, -1, 1])
        steps_stored, end = ends[episode]
        k = min(n, steps_stored - t)
        assert batch.n_steps[b] == k
        assert batch.reward[b] == pytest.approx(sum(gamma**j * (10 * episode + t + j) for j in range(k)), abs=1e-5)
        nobs, nact, nmask = expected_window(episode, t + k, length)
        np.testing.assert_array_equal(batch.next_obs_hist[b], nobs)
        np.testing.assert_array_equal(batch.next_act_hist[b], nact)
        np.testing.assert_array_equal(batch.next_mask[b], nmask)
        at_end = t + k == steps_stored
        assert bool(batch.terminated[b]) == (at_end and end == "terminated")
        assert bool(batch.truncated[b]) == (at_end and end == "truncated")
        assert batch.reward.dtype == np.float32


def test_one_step_returns_are_the_stored_step() -> None:
    buffer = SequenceReplay(100, 3, 1, history=2)
    add_episode(buffer, 1, 4)
    batch = all_transitions(buffer)
    assert (batch.n_steps == 1).all()
    np.testing.assert_array_equal(batch.reward, 10 + batch.obs_hist[:, -1, 1])


def test_n_step_returns_need_a_discount() -> None:
    with pytest.raises(ConfigError, match="gamma"):
        SequenceReplay(100, 3, 1, n_step=3)
    with pytest.raises(ConfigError, match="n_step"):
        SequenceReplay(100, 3, 1, n_step=0, gamma=0.9)


@pytest.mark.parametrize("kind", sorted(REPLAY_KINDS))
def test_a_whole_episode_add_stores_what_step_by_step_adds_store(kind: str) -> None:
    make = lambda: REPLAY_KINDS[kind](64, 3, 1, history=4, n_step=3, gamma=0.9)  # noqa: E731
    steps, whole = make(), make()
    for episode, (length, end) in enumerate([(5, "terminated"), (7, "truncated"), (3, "terminated")]):
        add_episode(steps, episode, length, end)
        whole.add_episode(np.stack([obs_of(episode, t) for t in range(length + 1)]),
                          np.stack([act_of(episode, t) for t in range(length)]),
                          np.array([10 * episode + t for t in range(length)], dtype=float),
                          terminated=end == "terminated", truncated=end == "truncated")
    a, b = steps.state_dict(), whole.state_dict()
    assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    steps.add(obs_of(9, 0), act_of(9, 0), 0.0, obs_of(9, 1), False, False)  # an open episode
    with pytest.raises(ValueError, match="still open"):
        steps.add_episode(np.zeros((2, 3)), np.zeros((1, 1)), np.zeros(1), True, False)
    with pytest.raises(ValueError, match="ended"):
        whole.add_episode(np.zeros((2, 3)), np.zeros((1, 1)), np.zeros(1), False, False)
