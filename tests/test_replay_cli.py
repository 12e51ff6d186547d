"""python -m redcrl_jsbsim.playback: verification by re-simulation, exports, and clean errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from export_support import record_episodes, synthetic_recording
from redcrl_jsbsim import playback
from redcrl_jsbsim.export.recording import load_recording, save_recording
from redcrl_jsbsim.paths import PROJECT_ROOT


@pytest.fixture(scope="module")
def episodes(tmp_path_factory):
    """Episodes 0..2 of one evaluation: later ones ran on an env that had flown before."""
    return record_episodes(tmp_path_factory.mktemp("rec"), 3, seed=20)


@pytest.mark.parametrize("index", [0, 2])
def test_verify_reports_zero_deviation(episodes, capsys, index):
    assert playback.main([str(episodes[index]), "--verify"]) == 0
    out = capsys.readouterr().out
    steps = load_recording(episodes[index]).n_steps
    assert out.strip() == (f"verify: largest deviation 0 over {steps} steps; events identical, outcome identical")


def test_verify_with_stationary_threats(tmp_path, capsys):
    """lrgde_quick's threats do not move: the env hands out one threats tuple, the recorder fills it forward."""
    paths = record_episodes(tmp_path, 2, seed=3, scenario="lrgde_quick")
    rec = load_recording(paths[1])
    assert rec.n_steps > 100 and rec.n_threats == 2
    assert (rec["threat_east_m"] == rec["threat_east_m"][0]).all()
    assert playback.main([str(paths[1]), "--verify"]) == 0
    assert "largest deviation 0 over" in capsys.readouterr().out


def test_verify_catches_a_changed_action(episodes, tmp_path, capsys):
    rec = load_recording(episodes[1])
    rec.tables["actions"][20, 0] = -rec.tables["actions"][20, 0] + 0.5
    tampered = save_recording(rec, tmp_path / "tampered.npz")
    assert playback.main([str(tampered), "--verify"]) == 1
    out = capsys.readouterr().out
    deviation = float(out.split("largest deviation ")[1].split(" ")[0])
    assert deviation > 0 and "first difference at step 21" in out  # the first row the changed action reached


def test_exports_in_one_call(episodes, tmp_path, capsys):
    out_dir = tmp_path / "out"
    args = [str(episodes[0]), "--acmi", str(out_dir / "ep.zip.acmi"), "--csv", str(out_dir / "csv"),
            "--plot", str(out_dir / "ep.png")]
    assert playback.main(args) == 0
    written = [line.removeprefix("wrote ") for line in capsys.readouterr().out.splitlines()]
    assert len(written) == 1 + 4 + 1 and all(Path(p).is_file() for p in written)
    assert sorted(p.name for p in out_dir.iterdir()) == ["csv", "ep.png", "ep.zip.acmi"]


def test_without_flags_it_describes_the_episode(episodes, capsys):
    assert playback.main([str(episodes[0])]) == 0
    out = capsys.readouterr().out
    rec = load_recording(episodes[0])
    assert "seed 20, f16" in out and f"{rec.n_steps} steps" in out and rec.events[-1].text in out


@pytest.mark.parametrize("extra, message", [
    (["--acmi", "OUT/ep.acmi"], "error: OUT/ep.acmi: --acmi: a file name ending in .txt.acmi or .zip.acmi"),
    (["--plot", "OUT/ep.jpg"], "error: OUT/ep.jpg: --plot: a file name ending in .png"),
    (["--mavlink", "udp:127.0.0.1:14550"], "error: --mavlink: kind: one of udpout, udpin, tcpin"),
    (["--mavlink", "udpout:127.0.0.1:14550", "--speed", "0"], "error: --speed: a positive, finite playback speed"),
    (["--mavlink", "udpout:127.0.0.1:14550", "--speed", "nan"], "error: --speed: a positive, finite playback speed"),
    (["--speed", "4"], "error: --speed: --mavlink or --tacview-live as well"),
])
def test_bad_arguments_fail_before_any_output(episodes, tmp_path, capsys, extra, message):
    out_dir = tmp_path / "OUT"
    args = [str(episodes[0]), "--csv", str(out_dir / "csv")] + [a.replace("OUT", str(out_dir)) for a in extra]
    assert playback.main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith(message.replace("OUT", str(out_dir))) and not out_dir.exists()


def test_errors_exit_2_without_a_traceback(tmp_path):
    broken = tmp_path / "broken.npz"
    broken.write_bytes(b"PK\x03\x04 truncated")
    for args in ([str(tmp_path / "missing.npz")], [str(broken), "--verify"], [str(broken), "--acmi", "x.txt"]):
        run = subprocess.run([sys.executable, "-m", "redcrl_jsbsim.playback", *args], cwd=PROJECT_ROOT,
                             capture_output=True, text=True, timeout=60)
        assert run.returncode == 2 and run.stderr.startswith("error: ") and "Traceback" not in run.stderr


def test_an_episode_without_seed_cannot_be_verified(tmp_path, capsys):
    rec = synthetic_recording()
    rec.header.seed = None
    path = save_recording(rec, tmp_path / "no_seed.npz")
    assert playback.main([str(path), "--verify"]) == 2
    assert "header.seed: a seed" in capsys.readouterr().err
