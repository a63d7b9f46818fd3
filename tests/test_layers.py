"""The package's layers, checked from its source: no upward import, no import cycle.

Independent source: the layer order written in ``CONTRIBUTING.md`` (base < model < analysis
< paper < plotting < cli).  Every ``import`` statement of every module, at module level or
inside a function, is read with :mod:`ast`; the one allowed upward import is the lazy
``aeroservo.plotting`` import inside a result's ``plot`` method (python-control's
``*_response(...).plot()`` pattern), and plotting itself may import no numerics.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

PKG = pathlib.Path(__file__).resolve().parents[1] / "aeroservo"
LAYERS = {"base": 0, "model": 1, "analysis": 2, "paper": 3, "plotting": 4, "cli": 5}
BASE = {"_version", "_checks", "errors", "_compat", "_io", "_assign", "_linalg"}


def _module_name(path):
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _layer(name):
    parts = name.split(".")
    if len(parts) == 1:
        return None  # the package namespace itself
    head = parts[1]
    if head == "__main__":
        return "cli"
    if head in BASE:
        return "base"
    return head if head in LAYERS else None


def _imports(path):
    """``(imported module, inside a 'plot' function?)`` for every import in ``path``."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text())
    out = []

    def visit(node, in_plot):
        for child in ast.iter_child_nodes(node):
            plot = in_plot or (isinstance(child, ast.FunctionDef) and child.name == "plot")
            if isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")
                    base = base[: len(base) - (child.level - 1)]
                    mod = ".".join(base + ([child.module] if child.module else []))
                else:
                    mod = child.module or ""
                targets = [mod] if child.module else [f"{mod}.{a.name}" for a in child.names]
                out.extend((t, plot) for t in targets)
            elif isinstance(child, ast.Import):
                out.extend((a.name, plot) for a in child.names)
            visit(child, plot)

    visit(tree, False)
    return [(m, p) for m, p in out if m.split(".")[0] == "aeroservo"]


MODULES = sorted(PKG.rglob("*.py"))


def test_every_module_has_a_layer():
    assert len(MODULES) > 30
    unplaced = [
        m for m in MODULES if _layer(_module_name(m)) is None and _module_name(m) != "aeroservo"
    ]
    assert unplaced == []


@pytest.mark.parametrize("path", MODULES, ids=lambda p: _module_name(p))
def test_no_upward_import(path):
    name = _module_name(path)
    here = _layer(name)
    if here is None:
        return  # aeroservo/__init__.py: the lazy namespace of every layer
    bad = []
    for target, in_plot in _imports(path):
        there = _layer(target)
        if there is None:
            bad.append(target)
        elif here == "plotting" and there in ("model", "analysis", "paper"):
            bad.append(target)  # the leaf imports no numerics
        elif LAYERS[there] > LAYERS[here] and not (there == "plotting" and in_plot):
            bad.append(target)
    assert bad == [], f"{name} ({here}) imports from above: {bad}"


def test_no_import_cycle_between_modules():
    graph = {}
    names = {_module_name(p) for p in MODULES}
    for p in MODULES:
        deps = set()
        for target, _ in _imports(p):
            while target and target not in names:
                target = target.rpartition(".")[0]
            if target and target != _module_name(p):
                deps.add(target)
        graph[_module_name(p)] = deps
    # Only module-to-module edges within one layer or downward can form a cycle; find any.
    state, cycle = {}, []

    def dfs(u, stack):
        state[u] = 1
        for v in graph.get(u, ()):
            if v == "aeroservo" or u == "aeroservo":
                continue
            if state.get(v) == 1:
                cycle.append(stack[stack.index(v) :] + [v])
            elif not state.get(v):
                dfs(v, stack + [v])
        state[u] = 2

    for u in graph:
        if not state.get(u):
            dfs(u, [u])
    # A lazy 'plot' import back into plotting is not a load-time cycle; drop those.
    cycles = [c for c in cycle if not any(x.startswith("aeroservo.plotting") for x in c)]
    assert cycles == []
