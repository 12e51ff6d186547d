"""Every flag of every command, read from the argparse parsers.

A command is a module of the package with a top-level ``build_parser()`` (found by reading the sources, so a
new command is picked up without a list to keep). How it is invoked comes from ``pyproject.toml``'s console
scripts, the checkout's top-level scripts that import it, and ``python -m`` for modules with a ``__main__``.
"""

from __future__ import annotations

import argparse
import ast
import importlib
import tomllib
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "redcrl_jsbsim"


@dataclass(frozen=True)
class Flag:
    """One argument of a command: its spellings, value, default and help text."""

    names: str
    value: str
    default: str
    help: str


@dataclass(frozen=True)
class Command:
    """One command: its module, the ways to invoke it, its description and flags."""

    module: str
    invocations: tuple[str, ...]
    description: str
    flags: tuple[Flag, ...]


def _module_name(path: Path) -> str:
    return ".".join(path.relative_to(ROOT).with_suffix("").parts)


def _defines(path: Path, name: str) -> bool:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return any(isinstance(node, ast.FunctionDef) and node.name == name for node in tree.body)


def command_modules() -> list[str]:
    """Modules of the package that define ``build_parser`` at top level, sorted."""
    return sorted(_module_name(p) for p in (ROOT / PACKAGE).rglob("*.py") if _defines(p, "build_parser"))


def _runs(path: Path, module: str) -> bool:
    """Whether the file at ``path`` runs ``module``'s command as a script: it is that module, or imports its
    ``cli`` entry (a thin wrapper such as the checkout's train.py), and has a ``__main__`` block."""
    source = path.read_text(encoding="utf-8")
    if "__main__" not in source:
        return False
    if path.suffix == ".py" and path.is_relative_to(ROOT / PACKAGE) and _module_name(path) == module:
        return True
    return any(isinstance(node, ast.ImportFrom) and node.module == module and any(a.name == "cli" for a in node.names)
               for node in ast.walk(ast.parse(source)))


def invocations(module: str) -> tuple[str, ...]:
    """Console scripts of ``module`` (pyproject.toml), then the checkout's scripts and ``python -m`` modules
    that run it."""
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"].get("scripts", {})
    out = [name for name, target in scripts.items() if target.split(":")[0] == module]
    out += [f"python {p.name}" for p in sorted(ROOT.glob("*.py")) if _runs(p, module)]
    out += [f"python -m {_module_name(p)}" for p in sorted((ROOT / PACKAGE).rglob("*.py")) if _runs(p, module)]
    return tuple(out)


def _value(action: argparse.Action) -> str:
    if action.nargs == 0:
        return ""
    if action.choices is not None:
        return " | ".join(f"`{c}`" for c in action.choices)
    metavar = action.metavar or (action.dest.upper() if action.option_strings else action.dest)
    kind = getattr(action.type, "__name__", "")
    text = f"`{metavar}`" + (f" ({kind.replace('_', ' ')})" if kind and kind != "str" else "")
    return text + (" ..." if action.nargs in ("+", "*") else "")


def _default(action: argparse.Action) -> str:
    if action.default in (None, argparse.SUPPRESS, False, []) or action.nargs == 0:
        return ""
    return f"`{action.default}`"


def command(module: str) -> Command:
    """The command of ``module``: its parser's description and every argument but ``--help``."""
    parser = importlib.import_module(module).build_parser()
    formatter = parser._get_formatter()
    flags = []
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        names = ", ".join(f"`{o}`" for o in action.option_strings) or f"`{action.dest}` (positional)"
        help_text = formatter._expand_help(action) if action.help else ""
        flags.append(Flag(names, _value(action), _default(action), " ".join(help_text.split())))
    return Command(module, invocations(module), parser.description or "", tuple(flags))


def commands() -> list[Command]:
    """Every command of the package."""
    return [command(m) for m in command_modules()]
