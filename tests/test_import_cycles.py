"""No import circle in the package, type-only ones included: every ``import`` / ``from ... import`` of a
package module at module level, ``if TYPE_CHECKING:`` and ``try:`` blocks included, is an edge; a strongly
connected component of more than one module (or a module importing itself) is a circle. Imports deferred into
a function body (``redcrl_jsbsim.load_policy`` imports :mod:`redcrl_jsbsim.policy` on first call) run after
every module is loaded and are not edges."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path


from redcrl_jsbsim.paths import PROJECT_ROOT

PACKAGE = "redcrl_jsbsim"
ROOT = PROJECT_ROOT / PACKAGE
LAYERS = (("scenario", "world", "flight", "env", "guidance", "agent"), ("episodes",), ("training",), ("experiments",))
"""Sub-packages by layer, lowest first: a module of one imports only from its own layer and those before it
(the package's top-level modules, ``export`` and ``commands`` are outside this order)."""


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def module_level(body: list[ast.stmt]) -> Iterator[ast.stmt]:
    """The statements run when the module is imported: the body, into ``if`` / ``try`` / ``with`` blocks."""
    for node in body:
        yield node
        if isinstance(node, (ast.If, ast.Try, ast.With)):
            for child in ast.iter_child_nodes(node):
                if isinstance(child, ast.ExceptHandler):
                    yield from module_level(child.body)
                elif isinstance(child, ast.stmt):
                    yield from module_level([child])


def imports(path: Path, modules: set[str]) -> set[str]:
    """The package modules ``path`` imports at module level."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in module_level(ast.parse(path.read_text(), str(path)).body):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            found |= {f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base for alias in node.names}
    return {m for m in found if m in modules}


def graph() -> dict[str, set[str]]:
    paths = sorted(ROOT.rglob("*.py"))
    modules = {module_name(p) for p in paths}
    return {module_name(p): imports(p, modules) for p in paths}


def circles(edges: dict[str, set[str]]) -> list[frozenset[str]]:
    """Strongly connected components with a circle in them (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in edges[v]:
                found.append(frozenset(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def test_the_graph_sees_type_only_and_function_imports() -> None:
    """The parser is not blind: a TYPE_CHECKING-only import is an edge, a cycle of three is found."""
    edges = graph()
    assert "redcrl_jsbsim.training.training" in edges["redcrl_jsbsim.training.warm_start"]  # under TYPE_CHECKING
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [frozenset("abc")]


def test_no_import_circle() -> None:
    found = [sorted(c) for c in circles(graph())]
    assert not found, f"import circles: {found}"


def layer(module: str) -> int | None:
    """The index in :data:`LAYERS` of ``module``'s sub-package (None outside them)."""
    parts = module.split(".")
    return next((i for i, names in enumerate(LAYERS) if len(parts) > 1 and parts[1] in names), None)


def test_layers_import_one_way() -> None:
    """episodes <- training <- experiments, all above env and agent: no import goes up the order."""
    edges = graph()
    upward = sorted(f"{a} -> {b}" for a, targets in edges.items() for b in targets
                    if layer(a) is not None and layer(b) is not None and layer(b) > layer(a))
    assert not upward, f"imports against the layer order: {upward}"
    assert any(layer(a) == 3 and layer(b) == 2 for a, targets in edges.items() for b in targets)  # the test sees edges
