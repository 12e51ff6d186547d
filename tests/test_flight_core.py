"""FlightCore mechanics on real JSBSim: determinism, state, status flags, bad input, side effects."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import jsbsim
import numpy as np
import pytest
import yaml

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.flight import FlightCore, FlightStatus, InitialConditions, load_aircraft
from redcrl_jsbsim.flight.autopilot import INPUT_PROPERTIES, gain_properties
from redcrl_jsbsim.flight.response import fly
from redcrl_jsbsim.flight.status import classify
from redcrl_jsbsim.paths import AIRCRAFT_DIR

COMMANDS = [0.0] * 5 + [2.5] * 40 + [-3.0] * 40 + [1.0] * 30 + [-0.5] * 35


def _ic(spec, **change) -> InitialConditions:
    return InitialConditions(**{**spec.initial.model_dump(), **change})


@pytest.mark.parametrize("name", ["f16", "c172x"])
def test_reset_is_bit_identical_to_a_fresh_instance(name: str) -> None:
    core = FlightCore(name)
    ic = _ic(core.spec, heading_deg=37.0)
    first = fly(core, COMMANDS, ic)
    fly(core, COMMANDS[::-1], _ic(core.spec, heading_deg=200.0))  # something else in between
    again = fly(core, COMMANDS, ic)
    fresh = fly(FlightCore(name), COMMANDS, ic)
    assert np.array_equal(first.states, again.states)
    assert np.array_equal(first.states, fresh.states)


def test_state_is_consistent_with_initial_conditions() -> None:
    core = FlightCore("f16")
    ic = InitialConditions(lat_deg=45.5, lon_deg=-73.6, alt_m=3000.0, tas_mps=230.0, heading_deg=90.0)
    s = core.reset(ic)
    assert (s.t_s, round(s.lat_deg, 9), round(s.lon_deg, 9)) == (0.0, 45.5, -73.6)
    assert s.alt_m == pytest.approx(3000.0, abs=0.01) and s.tas_mps == pytest.approx(230.0, rel=1e-6)
    assert s.yaw_rad == pytest.approx(math.pi / 2, abs=1e-3)
    assert s.v_east_mps == pytest.approx(230.0, rel=1e-3) and abs(s.v_north_mps) < 1.0
    assert abs(s.nz_g) < 0.01 and 0.0 < s.throttle <= 1.0
    s = core.step(0.0)
    assert s.t_s == pytest.approx(0.1) and s.lon_deg > -73.6  # flying east
    assert core.state is s and core.status is FlightStatus.OK


def test_command_is_clipped_to_the_limit() -> None:
    core = FlightCore("f16")
    limit = core.spec.limits.nz_max_g
    assert np.array_equal(fly(core, [50.0] * 20).states, fly(core, [limit] * 20).states)
    with pytest.raises(ValueError, match="finite"):
        core.step(float("nan"))


def test_leaving_the_envelope_is_a_flag_not_an_exception() -> None:
    core = FlightCore("f16")
    top = core.spec.envelope.alt_max_m
    core.reset(_ic(core.spec, alt_m=top - 30.0))
    core.set_targets(alt_m=top + 500.0)
    states = [core.step(0.0) for _ in range(100)]
    assert states[-1].alt_m > top and core.status is FlightStatus.OUT_OF_ENVELOPE


def test_divergence_is_flagged_and_a_reset_recovers() -> None:
    core = FlightCore("f16")
    reference = fly(core, COMMANDS[:20])
    core.reset()
    core._session.fdm["nzap/gain/kp-nz"] = math.nan  # break the simulation from inside JSBSim
    core.step(0.0)
    assert core.status is FlightStatus.DIVERGED
    assert core.step(1.0) is core.state  # no further stepping of a diverged model
    assert np.array_equal(fly(core, COMMANDS[:20]).states, reference.states)
    assert classify(core.state._replace(alt_m=math.inf), core.spec.envelope) is FlightStatus.DIVERGED


def test_autopilot_gains_reach_jsbsim() -> None:
    """Every gain is a declared input of the staged system and holds the aircraft's value after a reset."""
    core = FlightCore("c172x")
    core.reset()
    gains = gain_properties(core.spec)
    assert set(gains) <= set(INPUT_PROPERTIES)
    assert all(core._session.fdm[name] == value for name, value in gains.items())
    assert core._session.fdm["gear/gear-pos-norm"] == 1.0  # fixed gear stays down (retract_gear: false)


# ---------------------------------------------------------------- bad input


def test_unknown_aircraft_lists_the_available_ones() -> None:
    with pytest.raises(ConfigError) as err:
        FlightCore("b52")
    assert "unknown aircraft 'b52'" in str(err.value)
    assert "c172x" in str(err.value) and "f16" in str(err.value)


def test_decision_period_must_be_a_whole_number_of_physics_steps() -> None:
    with pytest.raises(ConfigError, match=r"decision_period_s: a whole multiple of the physics step 1/120 s"):
        FlightCore("f16", physics_hz=120.0, decision_period_s=0.105)
    assert FlightCore("f16", physics_hz=60.0, decision_period_s=0.05).steps_per_decision == 3


def test_initial_conditions_outside_the_envelope() -> None:
    core = FlightCore("f16")
    with pytest.raises(ConfigError) as err:
        core.reset(_ic(core.spec, alt_m=20000.0, tas_mps=90.0))
    text = str(err.value)
    assert "f16.yaml: initial conditions: aircraft 'f16' cannot start there" in text
    assert "alt_m = 20000 outside 100..12500 m" in text and "tas_mps = 90 outside 150..400 m/s" in text
    with pytest.raises(RuntimeError, match="before a successful reset"):
        core.step(0.0)


def test_trim_failure_names_aircraft_values_and_envelope() -> None:
    spec = load_aircraft("c172x")
    wide = spec.model_copy(update={"envelope": spec.envelope.model_copy(update={"tas_max_mps": 300.0})})
    core = FlightCore(wide)
    with pytest.raises(ConfigError) as err:
        core.reset(_ic(spec, tas_mps=200.0))
    text = str(err.value)
    assert "aircraft 'c172x' does not trim at alt_m = 1500, tas_mps = 200" in text
    assert "envelope: alt 100..4000 m, tas 35..300 m/s" in text
    assert core.reset().tas_mps == pytest.approx(spec.initial.tas_mps)  # still usable


def _write_definition(folder: Path, name: str, **change) -> Path:
    data = yaml.safe_load((AIRCRAFT_DIR / "f16.yaml").read_text())
    data.update(name=name, **change)
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_malformed_definition_names_file_and_field(tmp_path: Path) -> None:
    path = _write_definition(tmp_path, "typo", limits={"nz_max_g": 4.0, "roll_rate_max_dps": 90, "n_max_g": 6,
                                                       "n_min_g": -1, "alpha_protect_deg": 15,
                                                       "alpha_max_deg": 25, "nz_limit": 3})
    with pytest.raises(ConfigError) as err:
        load_aircraft("typo", tmp_path)
    assert str(err.value).startswith(f"{path}: limits.nz_limit: Extra inputs are not permitted")
    path = _write_definition(tmp_path, "badtype", envelope={"alt_min_m": "low", "alt_max_m": 1000,
                                                            "tas_min_mps": 100, "tas_max_mps": 200})
    with pytest.raises(ConfigError, match=r"badtype.yaml: envelope.alt_min_m: Input should be a valid number"):
        load_aircraft("badtype", tmp_path)
    (tmp_path / "broken.yaml").write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match=r"broken.yaml: valid YAML"):
        load_aircraft("broken", tmp_path)
    _write_definition(tmp_path, "nomodel", model="no_such_model")
    with pytest.raises(ConfigError, match=r"nomodel.yaml: model: no JSBSim model 'no_such_model'"):
        load_aircraft("nomodel", tmp_path)


def test_project_model_is_found_before_the_bundled_one(tmp_path: Path) -> None:
    """A user adds an aircraft with files only; a model under models/ shadows the bundled one."""
    _write_definition(tmp_path, "myjet")
    assert FlightCore(load_aircraft("myjet", tmp_path)).reset().alt_m == pytest.approx(5000.0, abs=0.01)
    (tmp_path / "models" / "f16").mkdir(parents=True)
    broken = tmp_path / "models" / "f16" / "f16.xml"
    broken.write_text("<fdm_config><unclosed></fdm_config>")
    with pytest.raises(ConfigError, match=f"{broken}: JSBSim model is not valid XML"):
        FlightCore(load_aircraft("myjet", tmp_path))


# ---------------------------------------------------------------- side effects

_QUIET_RUN = """
import sys
from redcrl_jsbsim.flight import FlightCore, load_aircraft
spec = load_aircraft(sys.argv[1], sys.argv[2])
core = FlightCore(spec)
core.reset()
for _ in range(50):
    core.step(0.5)
core.reset()
core.close()
"""


def test_silent_and_writes_nothing_to_the_working_directory(tmp_path: Path) -> None:
    """Even the bundled c172x, whose <output> block writes a CSV file, runs silently and leaves cwd empty."""
    definitions = tmp_path / "defs"
    definitions.mkdir()
    shutil.copy(AIRCRAFT_DIR / "c172x.yaml", definitions)  # no models/ here: the bundled c172x is used
    assert (Path(jsbsim.get_default_root_dir()) / "aircraft" / "c172x" / "c172x.xml").read_text().count(
        '<output name="JSBout172B.csv"') == 1
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    for name, folder in (("c172x", definitions), ("f16", AIRCRAFT_DIR)):
        done = subprocess.run([sys.executable, "-c", _QUIET_RUN, name, str(folder)], cwd=cwd,
                              capture_output=True, text=True, timeout=120, env={**os.environ})
        assert done.returncode == 0, done.stderr
        assert done.stdout == "" and done.stderr == ""
    assert list(cwd.iterdir()) == []
