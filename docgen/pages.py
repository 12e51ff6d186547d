"""The generated reference pages (Markdown), one per topic: scenario, aircraft, agent config, command line."""

from __future__ import annotations

import ast
import dataclasses
import re
from collections.abc import Callable, Iterable
from pathlib import Path

from docgen.flags import commands
from docgen.keys import Key, dataclass_keys, model_keys

_RST_ROLE = re.compile(r":(?:mod|class|func|meth|attr|data):`~?([^`]+)`")


def cell(text: str) -> str:
    """``text`` as one Markdown table cell: RST roles and double backticks made plain code, ``|`` escaped, and
    ``<`` / ``>`` outside code spans made entities (so ``runs/<algo>`` is not read as an HTML tag)."""
    text = _RST_ROLE.sub(r"`\1`", text).replace("``", "`")
    parts = text.split("`")
    for i in range(0, len(parts), 2):
        parts[i] = parts[i].replace("<", "&lt;").replace(">", "&gt;")
    return "`".join(parts).replace("|", "\\|").replace("\n", " ")


def key_table(keys: Iterable[Key]) -> str:
    """A table of keys: key, type, default, allowed, description."""
    rows = ["| key | type | default | allowed | description |", "|---|---|---|---|---|"]
    rows += [f"| `{k.path}` | {cell(k.type)} | {cell(k.default)} | {cell(k.allowed)} | {cell(k.description)} |"
             for k in keys]
    return "\n".join(rows) + "\n"


def scenario_keys() -> list[Key]:
    """Every key of a scenario file."""
    from redcrl_jsbsim.scenario.schema import Scenario

    return model_keys(Scenario)


def aircraft_keys() -> list[Key]:
    """Every key of an aircraft file."""
    from redcrl_jsbsim.flight.aircraft import AircraftSpec

    return model_keys(AircraftSpec)


def agent_keys() -> list[Key]:
    """Every hyper-parameter of ``AgentConfig`` with the range ``validate`` accepts."""
    from redcrl_jsbsim.agent import config
    from redcrl_jsbsim.agent.presets import PRESETS

    names = [f.name for f in dataclasses.fields(config.AgentConfig)]
    ranges = {name: config.range_text(name) for name in names}
    return dataclass_keys(config.AgentConfig, ranges, {"algo": " | ".join(f"`{p}`" for p in PRESETS)})


def _page(title: str, intro: str, body: str) -> str:
    """A reference page; its tables take the width of the table of contents too."""
    return f"---\nhide:\n  - toc\n---\n\n# {title}\n\n{intro.strip()}\n\n{body}"


_GENERATED = ("*Generated from the code at every `mkdocs build` (`docgen/`); edit the docstrings and "
              "`Field(description=...)`s there, not this page.*")
_GENERATED_CLI = ("*Generated from the code at every `mkdocs build` (`docgen/`); edit the parsers' help texts, "
                  "not this page.*")


def scenario_page() -> str:
    """The scenario reference page."""
    return _page("Scenario file reference", f"""
Every key of a scenario YAML file (`scenarios/*.yaml`), read from the pydantic models in
`redcrl_jsbsim/scenario/` (`schema.py`, `realism.py`). Keys are dotted paths into the file; a key whose type is
*section* is a mapping of the keys below it. A `[lo, hi]` range is drawn uniformly at every reset and one number
stands for a fixed value. A file may start with `base: OTHER.yaml` and change only some keys. Unknown keys, wrong
types and values outside *allowed* are one-line errors naming the file and the key; cross-field checks (launch
area inside the zone, cutoff within the influence radius, ...) are in `scenario/checks.py`.

{_GENERATED}
""", key_table(scenario_keys()))


def aircraft_page() -> str:
    """The aircraft reference page."""
    return _page("Aircraft file reference", f"""
Every key of an aircraft YAML file (`aircraft/*.yaml`), read from `redcrl_jsbsim/flight/aircraft.py`. Cross-field
checks: envelope ordered, `alpha_protect_deg` below `alpha_max_deg`, `n_max_g` at least sqrt(1 + nz_max_g^2), the
initial conditions inside the envelope, the JSBSim model found.

{_GENERATED}
""", key_table(aircraft_keys()))


def agent_page() -> str:
    """The agent config reference page."""
    return _page("Agent config reference", f"""
Every hyper-parameter of `AgentConfig` (`redcrl_jsbsim/agent/config.py`): keys of a `--config` file and of
`train.py --set NAME=VALUE`. *Default* is the dataclass default; a preset (`--algo`) changes some of them
([Agents and presets](../guide/agents.md)). Paper or authors' values are in brackets. *Allowed* is what
`validate` accepts (an integer range `a..b`; a number range with `(` for an open and `[` for a closed end).

{_GENERATED}
""", key_table(agent_keys()))


def cli_page() -> str:
    """The command-line reference page."""
    sections = []
    for command in commands():
        rows = ["| flag | value | default | description |", "|---|---|---|---|"]
        rows += [f"| {f.names} | {cell(f.value)} | {cell(f.default)} | {cell(f.help)} |" for f in command.flags]
        runs = ", ".join(f"`{i}`" for i in command.invocations)
        sections.append(f"## {command.module}\n\nRun as {runs}. {cell(command.description)}\n\n" + "\n".join(rows))
    return _page("Command-line reference", f"""
Every flag of every command, read from its argparse parser (a module of the package with a `build_parser()`).
Bad values exit with status 2 and one line naming the flag.

{_GENERATED_CLI}
""", "\n\n".join(sections) + "\n")


PACKAGE_DIR = Path(__file__).resolve().parents[1] / "redcrl_jsbsim"


def _modules(folder: Path, recursive: bool) -> list[str]:
    """Dotted names of the modules in ``folder`` (its ``__init__`` first), sub-packages too if ``recursive``."""
    root = PACKAGE_DIR.parent
    files = sorted(folder.rglob("*.py") if recursive else folder.glob("*.py"),
                   key=lambda p: (p.parent != folder, p.parent, p.name != "__init__.py", p.name))
    return [".".join(p.relative_to(root).with_suffix("").parts).removesuffix(".__init__") for p in files]


def _block(module: str) -> str:
    """The mkdocstrings block of one module; a package that only re-exports shows just its docstring (its
    objects are documented once, in the module that defines them)."""
    path = PACKAGE_DIR.parent.joinpath(*module.split("."))
    init = path / "__init__.py"
    if init.is_file() and not any(isinstance(node, (ast.FunctionDef, ast.ClassDef))
                                  for node in ast.parse(init.read_text(encoding="utf-8")).body):
        return f"::: {module}\n    options:\n      members: false"
    return f"::: {module}"


def api_page(folder: Path, recursive: bool = True) -> Callable[[], str]:
    """A function writing the API page of one sub-package (or, not recursive, of the package's own modules):
    one mkdocstrings block per module, so a new module is documented without editing a list."""
    def page() -> str:
        modules = _modules(folder, recursive)
        blocks = "\n\n".join(_block(m) for m in modules)
        return f"# API: `{modules[0]}`\n\nFrom the docstrings of the code.\n\n{blocks}\n"
    return page


def api_pages() -> dict[str, Callable[[], str]]:
    """One API page per sub-package (``api/<name>.md``) and ``api/package.md`` for the top-level modules."""
    pages = {"api/package.md": api_page(PACKAGE_DIR, recursive=False)}
    for folder in sorted(p.parent for p in PACKAGE_DIR.glob("*/__init__.py")):
        pages[f"api/{folder.name}.md"] = api_page(folder)
    return pages


PAGES: dict[str, Callable[[], str]] = {
    "reference/scenario.md": scenario_page,
    "reference/aircraft.md": aircraft_page,
    "reference/agent-config.md": agent_page,
    "reference/cli.md": cli_page,
    **api_pages(),
}
"""Generated page path (inside the site) -> the function that writes it."""
