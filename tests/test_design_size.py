"""The house's size rules, checked from the source: every module of ``aeroservo`` under 1,000
lines and every function (or method) under 100.

Independent source: the rule as CONTRIBUTING.md states it (its "Size" habit); the sizes are
read with :mod:`ast`.  A function's length is the
whole definition, from its first decorator to its last line, docstring included; a nested
function counts for itself and for the function around it.

:data:`ALLOWED` names the functions that exceed the rule today in files that are being
rewritten elsewhere; each entry says its length when it was listed.  An entry that no
longer exceeds (or no longer exists) fails :func:`test_allow_list_is_current`: delete it,
so that the list only ever shrinks, to empty.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PKG = ROOT / "aeroservo"

MODULE_LIMIT = 1000  # a module has fewer lines than this
FUNCTION_LIMIT = 100  # a function has fewer lines than this

#: ``(path from the repository root, qualified name) -> length when listed``.  Every entry is
#: a function in a file another piece of work owns at the time of listing; empty the list as
#: they are split.
ALLOWED: dict = {}

MODULES = sorted(PKG.rglob("*.py"))


def _rel(path):
    return path.relative_to(ROOT).as_posix()


def _functions(tree):
    """``(qualified name, length)`` of every function and method of a module."""
    out = []

    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                start = min([child.lineno] + [d.lineno for d in child.decorator_list])
                name = prefix + child.name
                out.append((name, child.end_lineno - start + 1))
                visit(child, name + ".")
            elif isinstance(child, ast.ClassDef):
                visit(child, prefix + child.name + ".")
            else:
                visit(child, prefix)

    visit(tree, "")
    return out


def _sizes():
    """``{(path, name): length}`` of every function of the package."""
    sizes = {}
    for path in MODULES:
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for name, n in _functions(tree):
            sizes[(_rel(path), name)] = n
    return sizes


def test_the_measure_counts_decorators_docstrings_and_methods():
    """The length of a known snippet, counted by hand: 6 lines for the decorated method."""
    src = "class A:\n    @property\n    def f(self):\n        '''Doc.\n\n        '''\n        return 1\n"
    assert _functions(ast.parse(src)) == [("A.f", 6)]


@pytest.mark.parametrize("path", MODULES, ids=_rel)
def test_module_is_under_the_limit(path):
    n = len(path.read_text(encoding="utf-8").splitlines())
    assert n < MODULE_LIMIT, f"{_rel(path)} has {n} lines (limit: fewer than {MODULE_LIMIT})"


def test_every_function_is_under_the_limit():
    too_long = {key: n for key, n in _sizes().items() if n >= FUNCTION_LIMIT and key not in ALLOWED}
    assert not too_long, "\n".join(
        f"{path}: {name} has {n} lines (limit: fewer than {FUNCTION_LIMIT}); split it"
        for (path, name), n in sorted(too_long.items())
    )


def test_allow_list_is_current():
    sizes = _sizes()
    stale = [key for key in ALLOWED if sizes.get(key, 0) < FUNCTION_LIMIT]
    assert not stale, "\n".join(
        f"{path}: {name} is now {sizes.get((path, name), 'gone')}; delete it from ALLOWED"
        for path, name in stale
    )
