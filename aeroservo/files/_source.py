"""The text of a section file and its typed tables: every error points at the file's line,
table and key (used by :mod:`aeroservo.files.reader`)."""

from __future__ import annotations

import math
import os
import re

import numpy as np

from ..errors import SectionFileError, plain
from .schema import ALLOWED

TWO_PI = 2.0 * math.pi
POS = (lambda v: v > 0, "> 0")
NONNEG = (lambda v: v >= 0, ">= 0")
CHORD = (lambda v: -1 < v < 1, "inside the chord, -1 < value < 1")


def file_name(name, value):
    """``value`` as a ``str`` file name; ``TypeError`` naming the parameter if it is none."""
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if not isinstance(value, str):
        raise TypeError(
            f"{name} must be a file name (a str or os.PathLike), got {type(value).__name__} "
            f"{plain(value)}"
        )
    return value


def parse_toml(text, path):
    """The TOML tables of ``text`` (a dict); a syntax error is a ``SectionFileError`` naming
    the file and line."""
    try:
        import tomllib
    except ModuleNotFoundError:  # pragma: no cover - Python 3.10
        try:
            import tomli as tomllib
        except ModuleNotFoundError:
            raise ImportError(
                "reading section files on Python 3.10 needs tomli: pip install tomli"
            ) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        m = re.search(r"line (\d+)", str(exc))
        where = f"{path}:{m.group(1)}" if m else str(path)
        raise SectionFileError(
            f"{where}: not valid TOML: {exc}", path=str(path), line=int(m.group(1)) if m else None
        ) from None
    return data


class Src:
    """The text of a file, to point errors at a line."""

    def __init__(self, path, text):
        self.path = path
        self.lines = text.splitlines()

    def line(self, table, key=None):
        """Line number of ``key`` inside ``[table]`` (or of the table header), or None.

        ``table`` names the ``k``-th table of an array ``[[name]]`` as ``name[k]``, counted
        from 1 (``flap[2]``, ``flap[2].shape``: the sub-table after the second ``[[flap]]``).
        """
        current, header, counts = "", None, {}
        for i, raw in enumerate(self.lines, 1):
            s = raw.strip()
            m = re.match(r"^(\[\[?)\s*([A-Za-z_][A-Za-z0-9_.\- ]*?)\s*\]\]?\s*(#.*)?$", s)
            if m:
                name = m.group(2).replace(" ", "")
                if m.group(1) == "[[":
                    counts[name] = counts.get(name, 0) + 1
                    current = f"{name}[{counts[name]}]"
                else:
                    head, _, rest = name.partition(".")
                    current = f"{head}[{counts[head]}]" if head in counts else head
                    current += "." + rest if rest else ""
                if current == table and header is None:
                    header = i
                continue
            if key is not None and current == table:
                if re.match(rf"^{re.escape(key)}\s*=", s) or re.match(
                    rf'^"{re.escape(key)}"\s*=', s
                ):
                    return i
        if key is not None and table and "." in key:
            return self.line(table + "." + key.rsplit(".", 1)[0], key.rsplit(".", 1)[1])
        return header

    def error(self, table, key, message, value=None, *, has_value=True):
        line = self.line(table, key)
        where = self.path + (f":{line}" if line else "")
        what = f"[{table}]" if table else "top level"
        if key is not None:
            what += f" {key}"
            if has_value:
                what += f" = {_show(value)}"
        return SectionFileError(
            f"{where}: {what}: {message}", path=self.path, line=line, table=table, key=key
        )


def _show(value):
    if isinstance(value, dict):
        return "(a table)"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    return (
        repr(value)
        if not isinstance(value, list)
        else "[" + ", ".join(_show(v) for v in value) + "]"
    )


class Table:
    """One table of the file: typed access, unknown keys refused at the end."""

    def __init__(self, src, name, data):
        self.src, self.name = src, name
        if not isinstance(data, dict):
            raise src.error("", name, "must be a table ([" + name + "])", data)
        self.data = data
        self.used = set()
        allowed = ALLOWED.get(re.sub(r"\[\d+\]", "", name))
        if allowed is not None:
            for k in data:
                if k not in allowed:
                    raise self.err(k, f"unknown key; allowed here: {', '.join(sorted(allowed))}")

    def has(self, key):
        return key in self.data

    def err(self, key, message, *, has_value=True):
        return self.src.error(self.name, key, message, self.data.get(key), has_value=has_value)

    def number(self, key, default=None, *, required=False, check=None, what=None):
        if key not in self.data:
            if required:
                raise self.err(key, f"missing ({what or 'a number'})", has_value=False)
            return default
        self.used.add(key)
        v = self.data[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.err(key, f"must be a number{f' ({what})' if what else ''}")
        v = float(v)
        if not math.isfinite(v):
            raise self.err(key, "must be finite")
        if check is not None:
            ok, allowed = check
            if not ok(v):
                raise self.err(key, f"must be {allowed}")
        return v

    def integer(self, key, default, *, minimum):
        if key not in self.data:
            return default
        self.used.add(key)
        v = self.data[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
            raise self.err(key, f"must be an integer >= {minimum}")
        return v

    def string(self, key, default=None, *, choices=None, required=False):
        if key not in self.data:
            if required:
                allowed = f": one of {', '.join(choices)}" if choices else ""
                raise self.err(key, f"missing{allowed}", has_value=False)
            return default
        self.used.add(key)
        v = self.data[key]
        if not isinstance(v, str):
            raise self.err(key, "must be a string")
        if choices is not None and v not in choices:
            raise self.err(key, f"unknown; allowed: {', '.join(choices)}")
        return v

    def boolean(self, key, default):
        if key not in self.data:
            return default
        self.used.add(key)
        v = self.data[key]
        if not isinstance(v, bool):
            raise self.err(key, "must be true or false")
        return v

    def numbers(self, key, *, required=True, what="an array of numbers"):
        if key not in self.data:
            if required:
                raise self.err(key, f"missing ({what})", has_value=False)
            return None
        self.used.add(key)
        v = self.data[key]
        if not isinstance(v, list) or any(
            isinstance(x, bool) or not isinstance(x, (int, float)) for x in v
        ):
            raise self.err(key, f"must be {what}")
        return tuple(float(x) for x in v)

    def matrix(self, key, n, what):
        """``key`` as an ``n × n`` symmetric array of numbers (``None`` if absent)."""
        if key not in self.data:
            return None
        self.used.add(key)
        v = self.data[key]
        rows = f"{n} rows of {n} {what}, one row and column per [flap] mode"
        if (
            not isinstance(v, list)
            or len(v) != n
            or any(not isinstance(r, list) or len(r) != n for r in v)
            or any(isinstance(x, bool) or not isinstance(x, (int, float)) for r in v for x in r)
        ):
            raise self.err(key, f"must be an array of {rows}")
        a = np.array(v, dtype=float)
        if not np.all(np.isfinite(a)):
            raise self.err(key, "must be finite")
        if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
            i, j = np.argwhere(~np.isclose(a, a.T, rtol=1e-12, atol=0.0))[0]
            raise self.err(
                key,
                f"must be symmetric: row {i + 1} column {j + 1} is {float(a[i, j])!r}, "
                f"row {j + 1} column {i + 1} is {float(a[j, i])!r} (the modes, from 1)",
            )
        return tuple(tuple(float(x) for x in r) for r in v)

    def sub(self, key):
        if key not in self.data:
            return None
        self.used.add(key)
        return Table(self.src, f"{self.name}.{key}", self.data[key])

    def frequency(self, stem, *, required=True, what=""):
        """``f_<stem>_Hz`` or ``omega_<stem>_rad_s`` (one of them) in rad/s."""
        kh, kr = f"f_{stem}_Hz", f"omega_{stem}_rad_s"
        if kh in self.data and kr in self.data:
            raise self.err(kr, f"give either {kh} or {kr}, not both")
        if kr in self.data:
            return self.number(kr, check=NONNEG, what="rad/s")
        if kh in self.data:
            return TWO_PI * self.number(kh, check=NONNEG, what="Hz")
        if required:
            raise self.src.error(
                self.name, kh, f"missing: give {kh} or {kr}{what}", has_value=False
            )
        return None

    def finish(self, allowed=None, what=None):
        """Refuse the keys no reader used (``allowed``: what the variant ``what`` takes)."""
        extra = [k for k in self.data if k not in self.used]
        if extra:
            k = extra[0]
            allowed = sorted(allowed if allowed is not None else self.used)
            head = f"not used with {what}" if what else "unknown key"
            raise self.err(k, f"{head}; allowed here: {', '.join(allowed) or 'none'}")


def wrap(tbl, keymap, func, *args, **kwargs):
    """Call a constructor; a ValueError/TypeError it raises names the file key."""
    try:
        return func(*args, **kwargs)
    except (ValueError, TypeError) as exc:
        if isinstance(exc, SectionFileError):
            raise
        msg = str(exc)
        m = re.match(r"^([A-Za-z_][A-Za-z0-9_]*)", msg)
        key = keymap.get(m.group(1)) if m else None
        if key is None:
            for field_name, k in keymap.items():
                if re.search(rf"\b{re.escape(field_name)}\b", msg):
                    key = k
                    break
        raise tbl.src.error(
            tbl.name,
            key,
            msg,
            tbl.data.get(key) if key else None,
            has_value=key is not None and key in tbl.data,
        ) from None
