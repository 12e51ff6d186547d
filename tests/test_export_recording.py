"""Episode recordings from real evaluations: content, events, file format, bad files, atomic writes."""

from __future__ import annotations

import hashlib
import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from export_support import SHORT_SCENARIO, record_episodes
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.events import SECTOR_NAMES
from redcrl_jsbsim.export.observers import EpisodeRecorder
from redcrl_jsbsim.export.recording import load_recording, save_recording
from redcrl_jsbsim.scenario import load_scenario

SEED = 10


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> list[Path]:
    """Episodes 0 and 1 of a scripted run (seeds 10, 11), then one flown into a threat (seed 12)."""
    run = record_episodes(tmp_path_factory.mktemp("run"), 2, seed=SEED)
    return run + record_episodes(tmp_path_factory.mktemp("fail"), 1, seed=SEED + 2, seek_threat=True)


def test_header_holds_what_resimulation_needs(recorded):
    rec = load_recording(recorded[1])
    h = rec.header
    assert (h.seed, h.episode_index, h.aircraft, h.env_id) == (SEED + 1, 1, "f16", "redcrl_jsbsim/LRGDE-v0")
    text = SHORT_SCENARIO.read_text()
    assert Path(h.scenario.path) == SHORT_SCENARIO
    assert h.scenario.text == text and h.scenario.sha256 == hashlib.sha256(text.encode()).hexdigest()
    # resolved = the file with its base merged in, exactly what the env ran
    assert h.scenario.resolved == load_scenario(SHORT_SCENARIO).model_dump(mode="json")
    assert h.scenario.resolved["zone"]["size_m"] == [20000.0, 20000.0]  # from the base file
    assert (h.ref_lat_deg, h.ref_lon_deg, h.decision_period_s, h.r_det_m) == (40.0, 20.0, 0.1, 1000.0)
    assert h.software["jsbsim"] == "1.3.3"


def test_tables_are_per_decision_step(recorded):
    rec = load_recording(recorded[0])
    n = rec.n_steps
    assert n > 50 and rec.n_threats == 2
    np.testing.assert_allclose(np.diff(rec["t_s"]), 0.1, atol=1e-12)
    assert rec["t_s"][0] == 0.0
    assert rec["actions"].shape == (n - 1, 1) and rec["actions"].dtype == np.float32
    assert rec["threat_east_m"].shape == (n, 2) and rec["threat_radii"].shape == (2, 2)
    assert np.all(rec["threat_cutoff_m"] <= rec["threat_radius_m"])
    assert np.ptp(rec["threat_east_m"], axis=0).max() > 1.0  # moving threats move in the record
    assert rec["nz_cmd_g"][0] == 0.0 and np.any(rec["nz_cmd_g"][1:] != 0.0)
    # commanded n_z is the action times the f16's 4 g bound, achieved n_z is measured
    np.testing.assert_allclose(rec["nz_cmd_g"][1:], np.clip(rec["actions"][:, 0], -1, 1) * 4.0, rtol=1e-6)
    assert np.abs(rec["nz_g"][1:] - rec["nz_cmd_g"][1:]).max() > 0.0
    assert rec["reward"][0] == 0.0 and np.any(rec["reward"][1:] != 0.0)


def test_outcome_event_closes_the_episode(recorded):
    failure = load_recording(recorded[2])
    assert failure.header.reason == "threat"
    last = failure.events[-1]
    assert last.kind == "failure" and last.threat == failure.header.threat_index >= 0
    assert last.step == failure.n_steps - 1 and "cutoff radius of Threat" in last.text
    k = last.threat
    d = np.hypot(failure["east_m"][-1] - failure["threat_east_m"][-1, k],
                 failure["north_m"][-1] - failure["threat_north_m"][-1, k])
    assert d <= failure["threat_cutoff_m"][k]
    successes = [r for r in map(load_recording, recorded[:2]) if r.header.reason == "success"]
    assert successes, "the scripted guidance should reach the target on this short scenario"
    for rec in successes:
        assert rec.events[-1].kind == "success" and rec.events[-1].step == rec.n_steps - 1
        assert rec["distance_to_target_m"][-1] <= rec.header.r_det_m


def test_sector_events_are_the_diff_of_the_sectors(recorded):
    """Rebuilding the sector contents from the events gives the recorded sectors at every step."""
    rec = load_recording(recorded[1])
    assert rec.events[0].kind == "stage" and "R_det = 1000 m" in rec.events[0].text
    contents = [-1, -1, -1]
    by_step: dict[int, list] = {}
    for event in rec.events:
        by_step.setdefault(event.step, []).append(event)
    changes = 0
    for i in range(rec.n_steps):
        for event in by_step.get(i, ()):
            if event.kind in ("sector_enter", "sector_leave"):
                slot = SECTOR_NAMES.index(event.sector)
                if event.kind == "sector_leave":
                    assert contents[slot] == event.threat
                    contents[slot] = -1
                else:
                    assert contents[slot] == -1
                    contents[slot] = event.threat
                changes += 1
        assert tuple(contents) == tuple(rec["sectors"][i]), f"step {i}"
    assert changes >= 2


def test_stage_set_by_a_trainer_is_recorded(tmp_path):
    rec = load_recording(record_episodes(tmp_path, 1, seed=3, stage=2)[0])
    assert rec.header.stage == 2 and rec.events[0].text == "Curriculum stage 2: R_det = 1000 m"


def test_file_is_plain_numpy_with_a_json_header(recorded):
    with np.load(recorded[0], allow_pickle=False) as data:
        header = json.loads(str(data["header"]))
        assert header["format"] == "redcrl-episode" and header["version"] == 2
        assert header["columns"]["uav"][:3] == ["t_s", "lat_deg", "lon_deg"]
        assert data["uav"].shape == (header["n_steps"], len(header["columns"]["uav"]))
    assert sorted(p.name for p in recorded[0].parent.iterdir()) == [p.name for p in recorded[:2]]  # no temp files


def test_save_load_round_trip_is_exact(recorded, tmp_path):
    rec = load_recording(recorded[1])
    again = load_recording(save_recording(rec, tmp_path / "copy.npz"))
    assert again.header == rec.header and again.events == rec.events
    for name, table in rec.tables.items():
        assert table.dtype == again.tables[name].dtype and np.array_equal(table, again.tables[name])


def test_bad_files_are_config_errors_naming_the_file(recorded, tmp_path):
    good = recorded[1].read_bytes()
    cases = {
        "missing.npz": None,
        "text.npz": b"not a zip at all",
        "truncated.npz": good[: len(good) // 2],
    }
    for name, content in cases.items():
        path = tmp_path / name
        if content is not None:
            path.write_bytes(content)
        with pytest.raises(ConfigError, match=name):
            load_recording(path)
    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, x=np.zeros(3))
    with pytest.raises(ConfigError, match="header"):
        load_recording(foreign)
    wrong_format = tmp_path / "wrong_format.npz"
    with zipfile.ZipFile(recorded[1]) as src, zipfile.ZipFile(wrong_format, "w") as dst:
        for item in src.namelist():
            data = src.read(item)
            if item == "header.npy":
                with np.load(recorded[1]) as npz:
                    header = json.loads(str(npz["header"]))
                header["version"] = 99
                buf = __import__("io").BytesIO()
                np.lib.format.write_array(buf, np.array(json.dumps(header)))
                data = buf.getvalue()
            dst.writestr(item, data)
    with pytest.raises(ConfigError, match=r"header.version: one of \(1, 2\), got 99"):
        load_recording(wrong_format)


def test_failed_write_leaves_the_old_file_and_no_temp(tmp_path):
    target = tmp_path / "out.bin"
    target.write_bytes(b"old")

    def half_then_fail(handle):
        handle.write(b"new partial")
        raise OSError("disk full")

    with pytest.raises(OSError):
        write_atomically(target, half_then_fail)
    assert target.read_bytes() == b"old" and [p.name for p in tmp_path.iterdir()] == ["out.bin"]


def test_record_directory_that_is_a_file(tmp_path):
    not_a_dir = tmp_path / "file"
    not_a_dir.write_text("x")
    with pytest.raises(ConfigError, match="--record: a directory"):
        EpisodeRecorder(not_a_dir)
