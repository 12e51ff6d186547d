"""Trainer owns its state: outside training/training.py nothing in the package assigns an attribute of the
Trainer's or grows its lists; observers, warm starts, feeds and validation call its methods."""

from __future__ import annotations

import ast
from pathlib import Path

import redcrl_jsbsim

PACKAGE = Path(redcrl_jsbsim.__file__).parent
TRAINING = PACKAGE / "training" / "training.py"


def trainer_attributes() -> set[str]:
    """Every ``self.X`` that Trainer.__init__ assigns."""
    tree = ast.parse(TRAINING.read_text())
    init = next(f for c in tree.body if isinstance(c, ast.ClassDef) and c.name == "Trainer"
                for f in c.body if isinstance(f, ast.FunctionDef) and f.name == "__init__")
    return {t.attr for node in ast.walk(init) if isinstance(node, (ast.Assign, ast.AnnAssign))
            for t in (node.targets if isinstance(node, ast.Assign) else [node.target])
            if isinstance(t, ast.Attribute) and isinstance(t.value, ast.Name) and t.value.id == "self"}


def foreign_changes(tree: ast.AST, names: set[str]) -> list[str]:
    """``x.attr = / += ...`` and ``x.attr.append(...)`` with ``attr`` a Trainer attribute and ``x`` neither ``self``
    nor ``args`` (argparse results share some names: ``args.config``)."""
    found = []
    for node in ast.walk(tree):
        targets: list[ast.expr] = []
        if isinstance(node, ast.Assign):
            targets = node.targets
        elif isinstance(node, (ast.AugAssign, ast.AnnAssign)):
            targets = [node.target]
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr in ("append", "extend", "insert")):
            targets = [node.func.value]
        for t in targets:
            if (isinstance(t, ast.Attribute) and t.attr in names
                    and not (isinstance(t.value, ast.Name) and t.value.id in ("self", "args"))):
                found.append(f"line {node.lineno}: {ast.unparse(node)[:80]}")
    return found


def test_the_scan_finds_what_it_looks_for() -> None:
    names = trainer_attributes()
    assert {"observers", "init_from", "env_steps", "wall_s", "worker_starts", "episode"} <= names
    bad = ast.parse("trainer.init_from = 'x'\nt.wall_s += 1\ntrainer.observers.append(o)\nself.episode = 1\n")
    assert len(foreign_changes(bad, names)) == 3


def test_nothing_outside_training_py_changes_the_trainer() -> None:
    names = trainer_attributes()
    found = {str(p.relative_to(PACKAGE)): hits for p in sorted(PACKAGE.rglob("*.py")) if p != TRAINING
             if (hits := foreign_changes(ast.parse(p.read_text()), names))}
    assert found == {}
