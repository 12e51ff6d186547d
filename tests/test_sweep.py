"""python -m redcrl_jsbsim.sweep: runs in parallel processes, finished runs skipped, interrupted ones resumed."""

from __future__ import annotations

from pathlib import Path

import pytest

from agent_support import SMALL, TINY, load_script, set_flags
from redcrl_jsbsim.agent.checkpoint import load_checkpoint
from redcrl_jsbsim.commands import sweep
from redcrl_jsbsim.training.run_dir import RunDir

train_py = load_script("train")


def sweep_twice(out: Path, capsys: pytest.CaptureFixture[str], *extra: str) -> str:
    """td3_seed0 trained for 1 of 2 episodes, then the sweep of seeds 0..1 (flags ``extra``) run twice, checked:
    the first resumed seed 0, started seed 1, finished both and wrote the comparison, the second skipped both;
    the first one's output."""
    flags = set_flags(SMALL)
    assert train_py.main(["--algo", "td3", "--seed", "0", "--scenario", str(TINY), "--episodes", "1", "--device",
                          "cpu", "--no-progress", "--run-dir", str(out / "td3_seed0"), *flags]) == 0
    capsys.readouterr()
    argv = ["--algos", "td3", "--seeds", "0..1", "--scenario", str(TINY), "--episodes", "2", "--out", str(out),
            *extra, *flags]
    assert sweep.main(argv) == 0
    first = capsys.readouterr().out
    assert "td3_seed0: interrupted" in first and "td3_seed1: new" in first
    for seed in (0, 1):
        assert f"td3_seed{seed}: done" in first
        assert load_checkpoint(out / f"td3_seed{seed}")["progress"]["episode"] == 2
        assert [r["episode"] for r in RunDir(out / f"td3_seed{seed}").read_csv()] == ["1", "2"]
    assert (out / "comparison.md").is_file() and (out / "dsr.png").is_file()
    assert sweep.main(argv) == 0
    again = capsys.readouterr().out
    assert "td3_seed0: finished (skipped)" in again and "td3_seed1: finished (skipped)" in again
    assert "started" not in again
    return first


def test_a_sweep_resumes_skips_and_writes_the_comparison(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "compare"
    first = sweep_twice(out, capsys, "--parallel", "2")
    assert f"started td3_seed1 (log {out}/td3_seed1.log)" in first


@pytest.mark.parametrize("extra, field", [(["--seeds", "a..b"], "--seeds"), (["--set", "batch_size=0"], "batch_size"),
                                          (["--scenario", "no_such_scenario"], "scenario"),
                                          (["--backend", "ray"], "--workers"),
                                          (["--ray-address", "127.0.0.1:1"], "--ray-address"),
                                          (["--runs-on", "ray", "--workers", "1", "--backend", "ray"], "--runs-on"),
                                          (["--runs-on", "ray", "--ray-address", "not an address"], "--ray-address")])
def test_bad_sweep_input_exits_2_before_any_run(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                extra: list[str], field: str) -> None:
    argv = ["--algos", "td3", "--scenario", str(TINY), "--out", str(tmp_path / "out"), *extra]
    assert sweep.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and field in err and not (tmp_path / "out").exists()
