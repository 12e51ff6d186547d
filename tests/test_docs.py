"""The documentation site: ``mkdocs build --strict`` passes, and the references generated from the code name
every scenario / aircraft / agent-config key and every command-line flag with a description."""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from pydantic import BaseModel

from docgen import flags, pages
from redcrl_jsbsim import __version__
from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.flight.aircraft import AircraftSpec
from redcrl_jsbsim.scenario.schema import Scenario

ROOT = Path(__file__).resolve().parents[1]


def test_mkdocs_build_strict(tmp_path):
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    out = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)], cwd=ROOT,
                         capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stderr[-4000:]
    for page in ("index.html", "guide/environment.html", "results/index.html", "reference/scenario.html",
                 "reference/agent-config.html", "reference/cli.html", "api/env.html", "changelog.html"):
        assert (site / page).is_file(), page
    assert "atmosphere.turbulence.severity" in (site / "reference/scenario.html").read_text(encoding="utf-8")
    assert "LRGDEEnv" in (site / "api/env.html").read_text(encoding="utf-8")  # mkdocstrings rendered the class
    assert 'src="results/dsr.png"' in (site / "index.html").read_text(encoding="utf-8")  # README's links rewritten


def _schema_fields(model: type[BaseModel]) -> set[tuple[str, str]]:
    """(model title, field) for every model of the JSON schema: pydantic's own view of the file format."""
    schema = model.model_json_schema()
    models = [schema, *schema.get("$defs", {}).values()]
    return {(m["title"], name) for m in models for name in m.get("properties", {})}


@pytest.mark.parametrize("model, keys", [(Scenario, pages.scenario_keys), (AircraftSpec, pages.aircraft_keys)])
def test_every_schema_field_is_documented(model, keys):
    documented = keys()
    assert all(k.description.strip() for k in documented), [k.path for k in documented if not k.description.strip()]
    last = {k.path.rsplit(".", 1)[-1] for k in documented}
    missing = {field for _, field in _schema_fields(model)} - last
    assert not missing
    page = pages.scenario_page() if model is Scenario else pages.aircraft_page()
    assert all(f"`{k.path}`" in page for k in documented)


def test_every_config_key_is_documented_with_its_range():
    documented = {k.path: k for k in pages.agent_keys()}
    page = pages.agent_page()
    for field in dataclasses.fields(AgentConfig):
        key = documented[field.name]
        assert key.description.strip(), field.name
        assert f"`{field.name}`" in page
        if re.search(r"\b(int|float)\b", str(field.type)) or field.name == "algo":  # numbers need a range
            assert key.allowed.strip(), f"{field.name}: no range (agent.config.INT_RANGES / FLOAT_RANGES / RULES)"


def _parsers() -> dict[str, argparse.ArgumentParser]:
    return {m: importlib.import_module(m).build_parser() for m in flags.command_modules()}


def test_every_cli_flag_is_documented():
    parsers = _parsers()
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    expected = {t.split(":")[0] for t in scripts.values()} | {"redcrl_jsbsim.commands.sweep"}
    assert expected <= set(parsers)
    page = pages.cli_page()
    documented = {c.module: c for c in flags.commands()}
    for module, parser in parsers.items():
        assert f"## {module}" in page
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            for name in action.option_strings or [action.dest]:
                assert f"`{name}`" in page, (module, name)
        rows = documented[module].flags
        assert len(rows) == len(parser._actions) - 1  # all but --help
        assert all(f.help.strip() for f in rows), [(module, f.names) for f in rows if not f.help.strip()]


def test_version_is_semver_with_a_changelog_section_and_printed_by_every_command(capsys):
    assert re.fullmatch(r"\d+\.\d+\.\d+", __version__)
    assert f"\n## {__version__} " in (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    for module, parser in _parsers().items():
        with pytest.raises(SystemExit) as stop:
            parser.parse_args(["--version"])
        assert stop.value.code == 0
        assert capsys.readouterr().out.strip().endswith(f" {__version__}"), module
