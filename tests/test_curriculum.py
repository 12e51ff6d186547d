"""ADT: the switch happens exactly when the stage DSR over the last 50 episodes reaches CSR."""

from __future__ import annotations

import numpy as np
import pytest

from redcrl_jsbsim.agent.curriculum import DetectionCurriculum
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.experiments.metrics import dsr_curve


def test_stages_run_from_easy_to_the_final_range() -> None:
    c = DetectionCurriculum(r_det_final=2000.0, r_det_start=8000.0, n_stages=4)
    assert c.stages == (8000.0, 6000.0, 4000.0, 2000.0)
    assert c.r_det == 8000.0 and c.stage == 0 and c.difficulty == 0.0


def test_switch_exactly_at_csr_and_not_one_episode_earlier() -> None:
    c = DetectionCurriculum(1000.0, 3000.0, n_stages=2)
    for _ in range(10):
        assert not c.record(False).switched
    for i in range(39):  # 39 successes in the window: DSR 0.78
        assert not c.record(True).switched, i
    assert c.stage_dsr == 0.78 and c.stage == 0
    record = c.record(True)  # the 40th success in the last 50 episodes: DSR = 0.8 = CSR
    assert record.switched and not record.reported_success  # it ran at the easier stage
    assert c.stage == 1 and c.r_det == 1000.0 and c.difficulty == 1.0
    assert c.stage_dsr == 0.0  # the window restarted


def test_the_window_slides_over_the_last_50_episodes() -> None:
    c = DetectionCurriculum(1000.0, 3000.0, n_stages=3)
    outcomes = [True] * 39 + [False] * 11  # 39/50
    for o in outcomes:
        c.record(o)
    assert c.stage == 0
    assert not c.record(True).switched  # the oldest success falls out: still 39/50
    for _ in range(10):
        assert c.stage_dsr < 0.8
        assert not c.record(False).switched
    # Window now: 28 T, 11 F, 1 T, 10 F = 29/50. Each new success first pushes out one of the 28 old
    # successes (29 stays 29), then the 11 failures (+1 each): 40/50 after 28 + 11 = 39 successes.
    assert c.stage_dsr == 0.58
    switched_at = next(k for k in range(1, 60) if c.record(True).switched)
    assert switched_at == 39
    assert c.stage == 1


def test_reported_dsr_counts_only_the_final_stage_and_never_restarts() -> None:
    c = DetectionCurriculum(1000.0, 2000.0, n_stages=2, window=10, csr=0.5)
    reported = []
    for o in [True] * 5 + [True, False, True, True, False, True]:
        reported.append(c.record(o).reported_success)
    assert reported == [False] * 5 + [True, False, True, True, False, True]
    np.testing.assert_allclose(c.reported_dsr, dsr_curve(reported, 10)[-1])
    assert c.reported_dsr == 0.4 and c.stage_dsr == 0.4


def test_fixed_variant_has_one_stage_and_reports_every_success() -> None:
    c = DetectionCurriculum.fixed(1500.0)
    assert c.n_stages == 1 and c.at_final_stage and c.difficulty == 1.0
    outcomes = [bool(x) for x in np.random.default_rng(0).random(120) < 0.85]
    records = [c.record(o) for o in outcomes]
    assert [r.reported_success for r in records] == outcomes
    assert not any(r.switched for r in records)
    assert c.r_det == 1500.0 and c.reported_dsr == c.stage_dsr == dsr_curve(outcomes)[-1]


def test_state_dict_round_trip_resumes_the_same_decisions() -> None:
    rng = np.random.default_rng(1)
    a = DetectionCurriculum(1000.0, 4000.0, n_stages=4)
    outcomes = list(rng.random(400) < 0.9)
    for o in outcomes[:90]:
        a.record(o)
    b = DetectionCurriculum(1000.0, 4000.0, n_stages=4)
    b.load_state_dict(a.state_dict())
    for o in outcomes[90:]:
        assert a.record(o) == b.record(o)
        assert (a.stage, a.stage_dsr, a.reported_dsr) == (b.stage, b.stage_dsr, b.reported_dsr)
    assert a.stage == 3


def test_bad_settings_and_foreign_states_are_refused() -> None:
    with pytest.raises(ConfigError, match="r_det_start"):
        DetectionCurriculum(2000.0, 1000.0, n_stages=3)
    with pytest.raises(ConfigError, match="n_stages"):
        DetectionCurriculum(2000.0, 2000.0, n_stages=3)
    with pytest.raises(ConfigError, match="csr"):
        DetectionCurriculum(2000.0, csr=1.5)
    state = DetectionCurriculum(1000.0, 3000.0, n_stages=3).state_dict()
    other = DetectionCurriculum(1000.0, 3000.0, n_stages=2)
    with pytest.raises(ConfigError, match="stages"):
        other.load_state_dict(state)
