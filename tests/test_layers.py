"""The package's layers, checked from its source: no import outside the allowed ones, no
import cycle.

Independent source: the layer table of ``CONTRIBUTING.md`` (its "may import" column), read
here, so the written rule and the checked one cannot drift.  Every ``import`` statement of
every module, at module level or inside a function, is read with :mod:`ast`.  Plotting is
the leaf at the bottom: it imports nothing of the package, and every layer may import it
(a result's ``plot()`` method imports its figure lazily, python-control's pattern) — an
ordinary downward import, no exception.  The ``files`` layer (``aeroservo/files/``) sits
beside the model: it may import base and model, and the analyses may not import it; the
check holds whether or not the folder exists yet.
"""

from __future__ import annotations

import ast
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PKG = ROOT / "aeroservo"
BASE = {"_version", "_checks", "errors", "_compat", "_io", "_assign", "_linalg"}


def _table():
    """``{layer: set of layers it may import}`` from CONTRIBUTING.md's layer table."""
    text = (ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8")
    rows = [r for r in text.splitlines() if r.startswith("| ") and r.count("|") == 5]
    cells = [[c.strip() for c in r.strip("|").split("|")] for r in rows]
    cells = [c for c in cells if c[0] not in ("layer",)]
    names = [c[0] for c in cells]
    allowed = {}
    for name, _, _, may in cells:
        if may == "everything":
            allowed[name] = set(names)
        else:
            words = set(re.findall(r"[a-z]+", may))
            allowed[name] = {n for n in names if n in words} | {name}
    return allowed


ALLOWED = _table()
LAYERS = tuple(ALLOWED)


def test_the_table_has_every_layer_and_plotting_is_the_leaf():
    assert set(LAYERS) == {"plotting", "base", "model", "files", "analysis", "paper", "cli"}
    assert ALLOWED["plotting"] == {"plotting"}  # imports nothing of the package
    assert all("plotting" in a for a in ALLOWED.values())  # everything may import it
    assert "files" not in ALLOWED["analysis"] and "files" not in ALLOWED["model"]
    assert ALLOWED["files"] == {"base", "model", "files", "plotting"}
    assert ALLOWED["analysis"] == {"base", "model", "analysis", "plotting"}
    assert ALLOWED["cli"] == set(LAYERS)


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
    """Every ``aeroservo`` module imported by ``path`` (module level or in a function)."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out += [mod] if node.module else [f"{mod}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            out += [a.name for a in node.names]
    return [m for m in out if m.split(".")[0] == "aeroservo"]


MODULES = sorted(PKG.rglob("*.py"))


def test_every_module_has_a_layer():
    assert len(MODULES) > 30
    unplaced = [
        m for m in MODULES if _layer(_module_name(m)) is None and _module_name(m) != "aeroservo"
    ]
    assert unplaced == []


@pytest.mark.parametrize("path", MODULES, ids=lambda p: _module_name(p))
def test_imports_only_allowed_layers(path):
    name = _module_name(path)
    here = _layer(name)
    if here is None:
        return  # aeroservo/__init__.py: the lazy namespace of every layer
    bad = [t for t in _imports(path) if _layer(t) not in ALLOWED[here]]
    assert bad == [], f"{name} ({here}) imports outside {sorted(ALLOWED[here])}: {bad}"


def test_no_import_cycle_between_modules():
    graph = {}
    names = {_module_name(p) for p in MODULES}
    for p in MODULES:
        deps = set()
        for target in _imports(p):
            while target and target not in names:
                target = target.rpartition(".")[0]
            if target and target != _module_name(p):
                deps.add(target)
        graph[_module_name(p)] = deps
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
    assert cycle == []
