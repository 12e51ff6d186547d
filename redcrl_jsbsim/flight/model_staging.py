"""Prepare a JSBSim model for the flight core: no output directives, our autopilot inside.

JSBSim offers no way to add a <system> to a loaded model, and some bundled models
write CSV files or open sockets through <output> blocks. So each model is staged
once per process into a private temporary folder: its folder is copied, the
top-level <output> elements are removed and the n_z autopilot system is inserted
ahead of the model's own flight control (so its commands reach the FCS in the
same physics step). The original files are never touched.
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from redcrl_jsbsim.atomic import pid_alive
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.flight.autopilot import INPUT_PROPERTIES

AUTOPILOT_TEMPLATE = Path(__file__).with_name("nz_autopilot.xml")
_THROTTLE_MARK = "<!-- THROTTLE_OUTPUTS -->"
_THROTTLE_SWITCH = """<switch name="nzap/throttle-out-{i}">
      <default value="fcs/throttle-cmd-norm[{i}]"/>
      <test value="nzap/throttle-cmd">nzap/engage ge 0.5</test>
      <output>fcs/throttle-cmd-norm[{i}]</output>
    </switch>"""

class _Stage:
    """This process's staging folder and the models staged into it (source folder -> aircraft path)."""

    pid: int | None = None
    root: Path
    models: dict[Path, Path]


def autopilot_system(engine_count: int) -> ET.Element:
    """The autopilot <system> element with one throttle output per engine."""
    text = AUTOPILOT_TEMPLATE.read_text()
    outputs = "\n    ".join(_THROTTLE_SWITCH.format(i=i) for i in range(engine_count))
    system = ET.fromstring(text.replace(_THROTTLE_MARK, outputs).split("?>", 1)[1])
    for at, name in enumerate(INPUT_PROPERTIES):
        declaration = ET.Element("property", value="0")
        declaration.text = name
        system.insert(at, declaration)
    return system


STAGE_PREFIX = "redcrl-jsbsim-models-"


def remove_stale_stages(temp_dir: str | Path | None = None) -> list[Path]:
    """Delete staging folders of processes that died without their atexit clean-up (SIGKILL, a crash).

    A folder is named ``redcrl-jsbsim-models-<pid>-<random>``; those of live processes stay.
    """
    removed = []
    for folder in Path(temp_dir or tempfile.gettempdir()).glob(f"{STAGE_PREFIX}*-*"):
        pid = folder.name[len(STAGE_PREFIX):].split("-", 1)[0]
        if pid.isdigit() and folder.is_dir() and not pid_alive(int(pid)):
            shutil.rmtree(folder, ignore_errors=True)
            removed.append(folder)
    return removed


def _stage() -> type[_Stage]:
    if _Stage.pid != os.getpid():  # a forked child gets its own folder
        remove_stale_stages()
        _Stage.root = Path(tempfile.mkdtemp(prefix=f"{STAGE_PREFIX}{os.getpid()}-"))
        atexit.register(shutil.rmtree, _Stage.root, True)
        _Stage.pid, _Stage.models = os.getpid(), {}
    return _Stage


def staged_aircraft_path(model: str, source_dir: Path) -> Path:
    """Aircraft path (parent folder) holding the staged copy of ``source_dir/<model>.xml``."""
    stage = _stage()
    root, models = stage.root, stage.models
    key = source_dir.resolve()
    if key in models:
        return models[key]
    source = source_dir / f"{model}.xml"
    try:
        tree = ET.parse(source)
    except ET.ParseError as exc:
        raise ConfigError(source, None, f"JSBSim model is not valid XML ({exc})") from None
    fdm = tree.getroot()
    for output in fdm.findall("output"):
        fdm.remove(output)
    engines = fdm.findall("propulsion/engine")
    children = list(fdm)
    fcs_at = next((i for i, el in enumerate(children) if el.tag == "flight_control"), len(children))
    fdm.insert(fcs_at, autopilot_system(len(engines)))
    dest_parent = root / str(len(models))
    shutil.copytree(source_dir, dest_parent / model)
    tree.write(dest_parent / model / f"{model}.xml", encoding="utf-8", xml_declaration=True)
    models[key] = dest_parent
    return dest_parent
