"""Paper metrics against hand-computed values; tables and the DSR plot."""

from __future__ import annotations

import numpy as np
import pytest

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.experiments.metrics import (
    aggregate,
    dsr_curve,
    learning_time,
    training_metrics,
)
from redcrl_jsbsim.experiments.plots import plot_dsr_curves
from redcrl_jsbsim.experiments.report import AblationCase, ablation_table, sr_table, training_table


def test_dsr_curve_by_hand_with_a_short_window() -> None:
    s = [1, 0, 1, 1, 0, 1]
    # window 3: partial windows count missing episodes as failures
    np.testing.assert_allclose(dsr_curve(s, window=3), [1 / 3, 1 / 3, 2 / 3, 2 / 3, 2 / 3, 2 / 3])


def test_dsr_curve_default_window_is_50() -> None:
    s = np.zeros(120, bool)
    s[10:60] = True  # 50 successes in a row, episodes 11..60
    dsr = dsr_curve(s)
    assert dsr[59] == 1.0 and dsr[58] == 49 / 50 and dsr[109] == 0.0 and dsr[100] == 9 / 50


def test_training_metrics_by_hand() -> None:
    s = [0, 1, 1, 1, 1, 0, 1, 1, 0, 0]
    # window 5: DSR = .0 .2 .4 .6 .8 .8 .8 .8 .6 .4 -> LT = 5 (1-based)
    m = training_metrics(s, window=5, csr=0.8)
    after = np.array([0.8, 0.8, 0.8, 0.8, 0.6, 0.4])
    assert m.lt == 5 and m.episodes == 10
    assert m.cpp == pytest.approx(after.mean()) and m.cps == pytest.approx(after.std())
    assert m.psr == pytest.approx(0.8) and m.vsr == pytest.approx(0.4) and m.final_dsr == pytest.approx(0.4)
    assert m.lt_minutes is None and m.lt_updates is None  # no wall times or update counts given
    timed = training_metrics(s, window=5, csr=0.8, wall_s=[30.0 * (i + 1) for i in range(10)],
                             updates=[100 * i for i in range(10)])
    assert timed.lt_minutes == pytest.approx(2.5) and timed.lt_updates == 400  # at the end of episode 5
    assert training_metrics([1, 0] * 60, wall_s=[1.0] * 120, updates=[1] * 120).lt_minutes is None


def test_a_run_that_never_converges_has_no_lt_cpp_cps_vsr() -> None:
    m = training_metrics([1, 0] * 60)
    assert m.lt is None and m.cpp is None and m.cps is None and m.vsr is None
    assert m.psr == 0.5
    assert learning_time(np.array([0.79, 0.8])) == 2


def test_aggregate_skips_runs_without_the_figure() -> None:
    a = aggregate([100, None, 300])
    assert (a.mean, a.std, a.n, a.of) == (200.0, 100.0, 2, 3)
    assert aggregate([None]).mean is None


def converged(lt: int) -> list[bool]:
    return [False] * (lt - 40) + [True] * 60


def test_training_table_shape_and_cells() -> None:
    minutes = [6.0 * (i + 1) for i in range(220)]  # 0.1 min per episode, in seconds
    redcrl = [training_metrics(converged(100), wall_s=minutes, updates=range(220)),
              training_metrics(converged(120), wall_s=minutes, updates=range(220))]
    td3 = [training_metrics(converged(200)), training_metrics([False] * 160)]
    table = training_table({"REDCRL": redcrl, "TD3": td3}, ait_ms={"REDCRL": [0.5, 0.7], "TD3": [0.2, 0.2]})
    lines = table.strip().splitlines()
    assert lines[0] == "|  | REDCRL | TD3 |"
    rows = {line.split(" | ")[0].lstrip("| "): line for line in lines[2:]}
    assert list(rows) == ["LT (episodes)", "minutes to LT", "updates to LT", "CPP", "CPS", "PSR", "VSR", "AIT",
                          "seeds", "episodes"]
    assert "| 110 ± 10 |" in rows["LT (episodes)"]
    assert "| 11.0 ± 1.0 |" in rows["minutes to LT"] and "| 109 ± 10 |" in rows["updates to LT"]
    assert rows["minutes to LT"].endswith("| – |")  # TD3's runs carry no wall times here
    assert "200 ± 0 (1/2 reached CSR)" in rows["LT (episodes)"]
    assert "0.60 ± 0.10 ms" in rows["AIT"]
    assert "100% ± 0%" in rows["PSR"]


def test_sr_and_ablation_tables() -> None:
    sr = sr_table({"REDCRL": [0.9, 0.8], "TD3": [0.7]}, episodes=100)
    assert "| SR (100 test episodes) | 85% ± 5% | 70% ± 0% |" in sr
    cases = [AblationCase("TD3", False, False, [training_metrics([False] * 80)]),
             AblationCase("REDCRL", True, True, [training_metrics(converged(90))])]
    table = ablation_table(cases)
    lines = table.strip().splitlines()
    assert lines[0] == "| NO. | configuration | BLPN | AMFER | LT (episodes) | CPP | CPS | PSR |"
    assert lines[2].startswith("| 1 | TD3 | × | × | not reached | not reached | not reached |")
    assert lines[3].startswith("| 2 | REDCRL | ✓ | ✓ | 90 ± 0 |")


def test_plot_dsr_curves_writes_a_png_atomically(tmp_path) -> None:
    runs = {"REDCRL": [dsr_curve(converged(100)), dsr_curve(converged(120))], "TD3": dsr_curve(converged(150))}
    path = plot_dsr_curves(runs, tmp_path / "plots" / "dsr.png", title="LRGDE quick")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in path.parent.iterdir()] == ["dsr.png"]  # no temporary left behind
    with pytest.raises(ConfigError, match="runs"):
        plot_dsr_curves({}, tmp_path / "x.png")
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(ConfigError, match="writable"):
        plot_dsr_curves(runs, blocker / "dsr.png")
