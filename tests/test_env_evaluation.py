"""The evaluation loop and evaluate.py: seeds per episode, observers, summary figures, CLI output."""

from __future__ import annotations

import math

import pytest

from redcrl_jsbsim.commands import evaluate
from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.episodes import EpisodeResult, format_summary, run_episodes, summarize


class CountingObserver:
    def __init__(self) -> None:
        self.calls: list[tuple] = []
        self.options: list[tuple] = []
        self.closed = False

    def on_reset(self, env, obs, info, start) -> None:
        self.calls.append(("reset", start.seed, start.episode))
        self.options.append((start.options, start.stage))

    def on_step(self, env, action, obs, reward, terminated, truncated, info) -> None:
        self.calls.append(("step", terminated or truncated))

    def on_episode_end(self, env, info) -> None:
        self.calls.append(("end", info["reason"]))

    def close(self) -> None:
        self.closed = True


def test_run_episodes_seeds_each_episode_and_tells_observers() -> None:
    env = LRGDEEnv("lrgde_quick")
    observer = CountingObserver()
    results = run_episodes(env, ScriptedGuidance.for_env(env), 3, seed=10, observers=[observer], progress=False)
    assert [r.seed for r in results] == [10, 11, 12] and [r.episode for r in results] == [0, 1, 2]
    assert [c for c in observer.calls if c[0] == "reset"] == [("reset", 10, 0), ("reset", 11, 1), ("reset", 12, 2)]
    assert sum(1 for c in observer.calls if c[0] == "step") == sum(r.steps for r in results)
    assert [c[1] for c in observer.calls if c[0] == "end"] == [r.reason for r in results]
    assert observer.closed
    for r in results:
        assert r.sim_time_s == pytest.approx(r.steps * 0.1) and r.success == (r.reason == "success")
    again = run_episodes(env, ScriptedGuidance.for_env(env), 1, seed=11, progress=False)
    assert again[0]._replace(episode=1, act_time_s=0.0) == results[1]._replace(act_time_s=0.0)
    env.close()


def _result(reason: str, steps: int, ret: float) -> EpisodeResult:
    return EpisodeResult(0, 0, reason, reason == "success", -1, steps, steps * 0.1, ret, 0.0, 1000.0, steps * 1e-5)


def test_summary_figures() -> None:
    s = summarize([_result("success", 100, 5.0), _result("success", 300, 7.0), _result("threat", 50, -2.0),
                   _result("left_zone", 20, -1.0), _result("threat", 60, -3.0)])
    assert s.episodes == 5 and s.successes == 2 and s.success_rate == 0.4
    assert s.reasons == {"threat": 2, "left_zone": 1}
    assert s.mean_time_to_success_s == pytest.approx(20.0)
    assert s.mean_return == pytest.approx(1.2) and s.ait_ms == pytest.approx(0.01)
    text = format_summary(s)
    assert "SR: 40.0% (2/5)" in text and "failure reasons: threat 2, left_zone 1" in text
    assert "mean time to success: 20.0 s" in text
    assert math.isnan(summarize([_result("threat", 5, -1.0)]).mean_time_to_success_s)


def test_evaluate_main_prints_the_figures(capsys: pytest.CaptureFixture[str]) -> None:
    code = evaluate.main(["--policy", "scripted", "--scenario", "scenarios/lrgde_quick.yaml", "--episodes", "2",
                          "--seed", "0", "--no-progress"])
    out = capsys.readouterr().out
    assert code == 0
    for words in ("policy scripted on lrgde_quick", "SR: ", "failure reasons: ", "mean time to success: ", "AIT: "):
        assert words in out


def test_evaluate_parser_is_extensible() -> None:
    parser = evaluate.build_parser()
    parser.add_argument("--my-new-flag")
    args = parser.parse_args(["--policy", "random", "--my-new-flag", "x", "--n-threats", "7", "--r-det-m", "1500"])
    assert evaluate.reset_options(args) == {"n_threats": 7, "r_det_m": 1500.0}
    with pytest.raises(SystemExit):
        parser.parse_args(["--episodes", "0"])


def test_evaluate_reports_bad_options_as_errors(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:  # argparse: before the env is built
        evaluate.main(["--scenario", "lrgde_quick", "--episodes", "1", "--n-threats", "-2", "--no-progress"])
    assert exit_.value.code == 2 and "--n-threats: an integer >= 0, got -2" in capsys.readouterr().err
