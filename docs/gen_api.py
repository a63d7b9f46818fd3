"""Generate ``docs/api.md``, the API reference of ``aeroservo``, from its docstrings.

Usage (from the repository root)::

    python docs/gen_api.py            # writes docs/api.md
    python docs/gen_api.py OUT.md     # writes OUT.md
    python docs/gen_api.py --check    # exit status 1 if docs/api.md is out of date

The reference has one section for the package itself (``aeroservo.__all__``) and one for
each public subpackage of :data:`SUBPACKAGES` that can be imported and defines
``__all__``; a subpackage that does not exist (yet) is skipped.  Each public name is one
line::

    `name` (kind) — summary

``kind`` is ``class``, ``function``, ``module`` or ``constant``; the summary is the first
paragraph of the object's docstring (its summary line), for a constant the ``#:`` comment
above its assignment in the source, or else its value (short reprs) or type.  reStructuredText markup
(````code````, ``:role:`~a.b.name```) is turned into Markdown code spans.  Names are sorted
within each section (case-insensitively, ties by exact name), so the output depends only
on the code: a test can check that the committed ``docs/api.md`` equals :func:`render`.

Only the standard library and ``aeroservo`` itself are used.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import re
import sys
from pathlib import Path

#: Public subpackages documented after the top-level namespace, in this order.
SUBPACKAGES = ("model", "analysis", "paper", "plotting")

PACKAGE = "aeroservo"
DEFAULT_OUTPUT = Path(__file__).resolve().parent / "api.md"

HEADER = """\
# API reference

Generated from the docstrings by `python docs/gen_api.py`; do not edit by hand (a test
compares this file with the generator's output).  One section per (sub)package, one line
per public name (`__all__`): the name, its kind and the summary line of its docstring.
The theory behind the names is in [theory.md](theory.md).
"""

_ROLE = re.compile(r":[\w:.-]+:`~?([^`<]*?)(?:\s*<([^`>]*)>)?`")
_LITERAL = re.compile(r"``(.+?)``")
_MAX_REPR = 100
_MISSING = object()


def _markdown(text: str) -> str:
    """reStructuredText inline markup to Markdown code spans, whitespace collapsed."""

    def role(m):
        target = (m.group(2) or m.group(1)).strip()
        shown = m.group(1).strip() if m.group(2) else target
        if m.group(0).split("`", 1)[1].startswith("~"):
            shown = shown.rsplit(".", 1)[-1]
        return f"`{shown}`"

    text = _ROLE.sub(role, text)
    text = _LITERAL.sub(lambda m: f"`{m.group(1)}`", text)
    return " ".join(text.split())


def _summary(doc: str | None) -> str:
    """The first paragraph of a docstring, on one line ('' if there is none)."""
    if not doc:
        return ""
    lines = inspect.cleandoc(doc).splitlines()
    para = []
    for line in lines:
        if not line.strip():
            if para:
                break
            continue
        para.append(line.strip())
    return _markdown(" ".join(para))


def _own_doc(obj) -> str | None:
    """``obj``'s own docstring: not one inherited from its type or base class, and not
    the signature a dataclass writes when the class has none."""
    if inspect.isclass(obj):
        doc = obj.__dict__.get("__doc__")
        if doc and doc.startswith(obj.__name__ + "("):  # dataclass default
            return None
        return doc
    doc = getattr(obj, "__doc__", None)
    if not (
        inspect.isfunction(obj)
        or inspect.ismodule(obj)
        or inspect.isbuiltin(obj)
        or inspect.ismethod(obj)
    ):
        if doc is not None and doc == getattr(type(obj), "__doc__", None):
            return None
    return doc


def _kind(obj) -> str:
    if inspect.isclass(obj):
        return "class"
    if inspect.ismodule(obj):
        return "module"
    if callable(obj):
        return "function"
    return "constant"


def _comment_doc(name: str, value, namespace) -> str:
    """The ``#:`` comment above ``name = ...`` in the module that defines ``value``.

    Looked for in ``namespace`` and in every loaded ``aeroservo`` module holding the
    same object under the same name (sorted by module name, so the choice is stable).
    """
    candidates = [namespace] + [
        sys.modules[m]
        for m in sorted(sys.modules)
        if m.startswith(PACKAGE + ".")
        and sys.modules[m] is not None
        and sys.modules[m] is not namespace
    ]
    pattern = re.compile(rf"^{re.escape(name)}\s*(?::[^=]*)?=")
    for mod in candidates:
        if getattr(mod, name, _MISSING) is not value:
            continue
        try:
            source = inspect.getsource(mod).splitlines()
        except (OSError, TypeError):
            continue
        for i, line in enumerate(source):
            if not pattern.match(line):
                continue
            comment = []
            j = i - 1
            while j >= 0 and source[j].lstrip().startswith("#:"):
                comment.insert(0, source[j].lstrip()[2:].strip())
                j -= 1
            if comment:
                return _markdown(" ".join(comment))
    return ""


def _constant_summary(value) -> str:
    """The value itself when its repr is short and stable, else its type."""
    r = repr(value)
    if " at 0x" not in r and "\n" not in r and "`" not in r and len(r) <= _MAX_REPR:
        return f"`{r}`"
    return f"`{type(value).__name__}` instance"


def _entry(name: str, namespace) -> str:
    try:
        obj = getattr(namespace, name)
    except Exception as exc:  # a name in __all__ that does not resolve is a bug: say so
        raise RuntimeError(
            f"{namespace.__name__}.__all__ lists {name!r}, which cannot be resolved: "
            f"{type(exc).__name__}: {exc}"
        ) from exc
    kind = _kind(obj)
    if kind == "constant":
        summary = _comment_doc(name, obj, namespace) or _constant_summary(obj)
    else:
        summary = _summary(_own_doc(obj)) or "(no docstring)"
    return f"* `{name}` ({kind}) — {summary}"


def _section(module) -> str:
    names = sorted(set(module.__all__), key=lambda n: (n.lower(), n))
    lines = [f"## `{module.__name__}`", ""]
    intro = _summary(module.__doc__)
    if intro:
        lines += [intro, ""]
    lines += [_entry(n, module) for n in names]
    return "\n".join(lines) + "\n"


def _subpackage(name: str):
    """The subpackage ``aeroservo.<name>``, or ``None`` if it does not exist (yet) or
    declares no ``__all__``."""
    full = f"{PACKAGE}.{name}"
    try:
        module = importlib.import_module(full)
    except ModuleNotFoundError as exc:
        if exc.name in (full, PACKAGE) or (exc.name and full.startswith(exc.name + ".")):
            return None
        raise
    if not hasattr(module, "__all__"):
        return None
    return module


def _modules_of(subpackage) -> list:
    """The public modules of a subpackage (files and packages not starting with ``_``),
    sorted."""
    folder = Path(subpackage.__file__).parent
    out = []
    paths = list(folder.glob("*.py")) + [p.parent for p in folder.glob("*/__init__.py")]
    for path in sorted(paths, key=lambda p: p.stem):
        if path.name.startswith("_"):
            continue
        module = importlib.import_module(f"{subpackage.__name__}.{path.stem}")
        if hasattr(module, "__all__"):
            out.append(module)
    return out


def render() -> str:
    """The text of ``docs/api.md`` for the installed/importable ``aeroservo``.

    The package namespace, then each subpackage's own namespace and each of its public
    modules (every name of their ``__all__``).
    """
    package = importlib.import_module(PACKAGE)
    sections = [HEADER, _section(package)]
    for name in SUBPACKAGES:
        module = _subpackage(name)
        if module is not None:
            sections.append(_section(module))
            sections += [_section(m) for m in _modules_of(module)]
    return "\n".join(sections)


def main(argv=None) -> int:
    """Write :func:`render` to a file (default ``docs/api.md``), or ``--check`` it."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "output",
        nargs="?",
        default=str(DEFAULT_OUTPUT),
        help="file to write (default: docs/api.md beside this script)",
    )
    parser.add_argument(
        "--check", action="store_true", help="do not write; exit with status 1 if the file differs"
    )
    args = parser.parse_args(argv)
    text = render()
    path = Path(args.output)
    if args.check:
        current = path.read_text(encoding="utf-8") if path.exists() else None
        if current != text:
            print(f"{path} is out of date; run: python docs/gen_api.py", file=sys.stderr)
            return 1
        return 0
    path.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    # Document the working tree this script sits in, not some other installed copy.
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    raise SystemExit(main())
