"""``docs/api.md`` is the generator's output for the code as it is (it cannot drift).

Independent source: the docstrings and ``__all__`` lists of the package, read by
``docs/gen_api.py``; the committed page must equal what the generator renders now.
"""

from __future__ import annotations

import importlib.util
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _generator():
    spec = importlib.util.spec_from_file_location("gen_api", ROOT / "docs" / "gen_api.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_api_page_is_current():
    text = _generator().render()
    assert "## `aeroservo.analysis.stability`" in text and "* `stability` (function)" in text
    assert (ROOT / "docs" / "api.md").read_text(encoding="utf-8") == text, (
        "docs/api.md is out of date: run python docs/gen_api.py"
    )


def test_every_public_name_has_a_summary():
    assert "(no docstring)" not in _generator().render()


def test_files_page_key_table_is_current():
    gen = _generator()
    page = (ROOT / "docs" / "files.md").read_text(encoding="utf-8")
    assert gen.files_page(page) == page, "docs/files.md is out of date: run python docs/gen_api.py"
    assert "| `f_alpha_Hz` |" in page and "only a label" in page


def test_key_table_holds_every_key_the_reader_reads():
    # independent source: the key names the reader's own code asks its tables for
    import ast

    from aeroservo.files.schema import ALLOWED, KEYS

    read = set()
    for name in ("reader.py", "_flaps.py"):
        tree = ast.parse((ROOT / "aeroservo" / "files" / name).read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr
                in ("number", "integer", "string", "boolean", "numbers", "matrix", "sub", "has")
                and node.args
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)
            ):
                read.add(node.args[0].value)
    listed = {k.name for k in KEYS}
    assert read - listed == set()
    for stem in ("y", "alpha", "fl"):  # the frequency(stem) pairs
        assert {f"f_{stem}_Hz", f"omega_{stem}_rad_s"} <= listed
    assert set().union(*ALLOWED.values()) | {"name", "format"} == listed
