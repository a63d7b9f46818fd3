"""Every ``asv.`` name the README and the docs use exists in the package namespace.

Independent source: the text of ``README.md`` and ``docs/*.md`` (what a user reads and
types after ``import aeroservo as asv``); each attribute path in a code span or a code block
is resolved on the imported package, attribute by attribute.
"""

from __future__ import annotations

import functools
import pathlib
import re

import pytest

import aeroservo as asv

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
_BLOCK = re.compile(r"^```[^\n]*\n(.*?)^```", re.S | re.M)
_SPAN = re.compile(r"`([^`\n]+)`")
_NAME = re.compile(r"(?<![\w.])asv\.([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*)")


def _code(text):
    """The code blocks of a Markdown page, then its inline code spans."""
    blocks = _BLOCK.findall(text)
    rest = _BLOCK.sub("", text)
    return blocks + _SPAN.findall(rest)


def _paths():
    out = set()
    for page in PAGES:
        for code in _code(page.read_text(encoding="utf-8")):
            for m in _NAME.finditer(code):
                out.add((page.name, m.group(1)))
    return sorted(out)


PATHS = _paths()


def test_the_pages_use_the_file_api():
    used = {p for _, p in PATHS}
    assert {"load_case", "dump_case", "stability"} <= used


@pytest.mark.parametrize(("page", "path"), PATHS, ids=[f"{pg}:{p}" for pg, p in PATHS])
def test_name_resolves(page, path):
    head = path.split(".")[0]
    assert head in asv.__all__, f"{page} uses asv.{path}; {head!r} is not in aeroservo.__all__"
    functools.reduce(getattr, path.split("."), asv)  # AttributeError names what is missing


def test_the_file_api_and_several_flap_modes_are_top_level():
    from aeroservo.files import dump_case, load_case
    from aeroservo.model.section import Flaps

    assert asv.load_case is load_case and asv.dump_case is dump_case and asv.Flaps is Flaps
    assert {"load_case", "dump_case", "Flaps"} <= set(dir(asv))
