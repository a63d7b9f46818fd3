"""What the subcommands share: the section-file argument, output paths, result tables.

Registering the subcommands' arguments (:func:`aeroservo.cli.build_parser`, on every
command) needs only this module and the standard library: the names offered as choices are
the light constants below, not imports of :mod:`aeroservo.paper` (tests check that they
equal the paper's), and the argument types are plain ``float`` checks.

Output paths are checked before anything is computed (:func:`check_outputs`); all files of
one run are written under temporary names and renamed into place together at the end
(:class:`Outputs`), so a failed or interrupted run leaves no partial file.
"""

from __future__ import annotations

import contextlib
import math
import os

#: :data:`aeroservo.paper.reference.CONFIGURATIONS`, for ``--config`` (no numerics loaded).
CONFIGURATIONS = ("rigid", "flap", "heave", "aoa_le", "aoa_34", "dp_029", "dp_08")
#: :data:`aeroservo.paper.reference.CONTROLLERS`, for ``--controller``.
CONTROLLERS = CONFIGURATIONS[2:]
#: The keys of :data:`aeroservo.paper.studies.STUDIES`, for ``aeroservo study NAME``.
STUDIES = ("flap_stiffness", "controllers", "control_lag", "divergence_reversal")
#: The studies' numbers 1-4 as names (the aliases of :func:`aeroservo.paper.studies.run_study`).
STUDY_ALIASES = {str(i + 1): name for i, name in enumerate(STUDIES)}

#: Figure formats matplotlib writes without extra packages.
FIGURE_SUFFIXES = (".png", ".pdf", ".svg", ".eps", ".ps", ".jpg", ".jpeg", ".tif", ".tiff")


def _number_arg(text, ok, allowed):
    """argparse type: a float for which ``ok(value)`` holds (``allowed`` says what)."""
    import argparse

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not ok(v):
        raise argparse.ArgumentTypeError(f"must be {allowed}, got {text}")
    return v


def positive_arg(text):
    """argparse type: a float > 0."""
    return _number_arg(text, lambda v: v > 0, "> 0")


def nonnegative_arg(text):
    """argparse type: a float >= 0."""
    return _number_arg(text, lambda v: v >= 0, ">= 0")


def add_file_argument(p, required=True):
    """The section file (TOML) of a subcommand."""
    p.add_argument(
        "file",
        nargs=None if required else "?",
        metavar="FILE",
        help="section file (TOML; 'aeroservo init FILE' writes a commented template)"
        + ("" if required else "; default: the paper's reference section"),
    )


def add_output_arguments(p, *, plot=True, tables=True):
    """``--plot FILE``, ``--json FILE``, ``--csv FILE``."""
    if plot:
        p.add_argument(
            "--plot",
            metavar="FILE",
            help="write the figure (.png, .pdf, .svg, ...; no suffix: .png is appended)",
        )
    if tables:
        p.add_argument("--json", metavar="FILE", help="write the results as JSON")
        p.add_argument("--csv", metavar="FILE", help="write the result table as CSV")


def _check_path(option, path, suffixes=None, default_suffix=None):
    if path is None:
        return None
    if not isinstance(path, str) or not path.strip():
        raise ValueError(f"{option} needs a file name, got {path!r}")
    root, ext = os.path.splitext(path)
    if suffixes is not None:
        if not ext:
            path = path + default_suffix
        elif ext.lower() not in suffixes:
            raise ValueError(
                f"{option} {path!r}: unknown figure format {ext!r}; use one of "
                + ", ".join(suffixes)
            )
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ValueError(f"{option} {path!r} is a directory, not a file")
    if not os.path.isdir(folder):
        raise ValueError(f"{option} {path!r}: directory {folder!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"{option} {path!r}: directory {folder!r} is not writable")
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise ValueError(f"{option} {path!r}: the file exists and is not writable")
    return path


def check_outputs(args) -> dict:
    """``{kind: checked path}`` for ``--plot``, ``--json``, ``--csv`` (before computing).

    A figure name without suffix gets ``.png``; an empty name, a missing or unwritable
    directory, or two outputs on one file are a :class:`ValueError` (one line).
    """
    out = {}
    if getattr(args, "plot", None) is not None:
        out["plot"] = _check_path("--plot", args.plot, FIGURE_SUFFIXES, ".png")
    for kind in ("json", "csv"):
        if getattr(args, kind, None) is not None:
            out[kind] = _check_path(f"--{kind}", getattr(args, kind))
    paths = [os.path.abspath(p) for p in out.values()]
    if len(set(paths)) != len(paths):
        raise ValueError("--plot, --json and --csv must name different files")
    return out


class Outputs:
    """Files of one run: written to temporary names, renamed into place together.

    ``add(path, writer)`` registers ``writer(tmp_path)``; :meth:`commit` runs every writer
    and renames the files only if all succeeded (on any exception, Ctrl-C included, the
    temporary files are removed and nothing is left behind).
    """

    def __init__(self):
        self._items = []

    def add(self, path, writer):
        if path is not None:
            self._items.append((path, writer))

    def add_text(self, path, text):
        def write(tmp):
            with open(tmp, "w", encoding="utf-8", newline="") as fh:
                fh.write(text)

        self.add(path, write)

    def commit(self) -> list:
        """Write everything; return the paths written."""
        if not self._items:
            return []
        from .._io import temporary_beside

        temps = []
        try:
            for path, writer in self._items:
                tmp = temporary_beside(path)
                temps.append(tmp)
                writer(tmp)
            for (path, _), tmp in zip(self._items, temps):
                os.replace(tmp, path)
        except BaseException:
            for tmp in temps:
                with contextlib.suppress(OSError):
                    os.remove(tmp)
            raise
        return [p for p, _ in self._items]


def figure_writer(fig, dpi=120):
    """A writer that saves ``fig`` (the format from the final name, not the temporary one)."""

    def write(tmp):
        fmt = os.path.splitext(tmp)[1].lstrip(".").lower() or "png"
        fig.savefig(tmp, dpi=dpi, format={"jpg": "jpeg", "tif": "tiff"}.get(fmt, fmt))

    return write


def csv_text(rows, columns=None) -> str:
    """CSV text of a list of dicts (columns: the union of their keys, in order)."""
    if columns is None:
        columns = []
        for r in rows:
            columns += [k for k in r if k not in columns]
    import csv
    import io

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in columns})
    return buf.getvalue()


def json_text(data) -> str:
    import json

    from .._io import to_jsonable

    return json.dumps(to_jsonable(data), indent=2, ensure_ascii=False) + "\n"


def load_file_case(path):
    """The :class:`~aeroservo.files.Case` of ``path``, or the
    :class:`~aeroservo.files.wing.WingCase` of a wing file (one with a ``[wing]`` table)."""
    from ..files import load_case
    from ..files.wing import is_wing_file, load_wing

    if is_wing_file(path):
        return load_wing(path)
    return load_case(path)


def stability_rows(results, labels=None) -> list:
    """Long table of stability results: crossings, stable intervals, static limits."""
    labels = labels or {}
    rows = []
    for name, r in results.items():
        lab = labels.get(name, name)
        base = {"configuration": name, "label": lab}
        for c in r.crossings:
            rows.append(
                dict(
                    base,
                    record="crossing",
                    kind=c.kind,
                    U_m_s=c.U,
                    frequency_Hz=c.frequency_hz,
                    mode=c.mode,
                    direction=c.direction,
                    resolved=c.resolved,
                )
            )
        for iv in r.stable_intervals:
            rows.append(
                dict(
                    base,
                    record="stable_interval",
                    U_m_s=iv.lo,
                    U_hi_m_s=iv.hi,
                    lower_kind=iv.lower.kind if iv.lower else "sweep_end",
                    upper_kind=iv.upper.kind if iv.upper else "sweep_end",
                )
            )
        for kind, mode, lam in r.unstable_at_start:
            rows.append(
                dict(
                    base,
                    record="unstable_at_start",
                    kind=kind,
                    mode=mode,
                    U_m_s=r.U_range[0],
                    frequency_Hz=abs(lam.imag) / (2 * math.pi),
                )
            )
        if r.divergence_static is not None:
            rows.append(
                dict(base, record="static_limit", kind="divergence", U_m_s=r.divergence_static)
            )
        if r.reversal is not None:
            rows.append(dict(base, record="static_limit", kind="reversal", U_m_s=r.reversal))
    return rows


STABILITY_COLUMNS = (
    "configuration",
    "label",
    "record",
    "kind",
    "U_m_s",
    "U_hi_m_s",
    "frequency_Hz",
    "mode",
    "direction",
    "resolved",
    "lower_kind",
    "upper_kind",
)


def crossing_dict(c) -> dict:
    """A speed crossing as JSON data, with the units in the keys."""
    return {
        "U_m_s": c.U,
        "kind": c.kind,
        "direction": c.direction,
        "frequency_Hz": c.frequency / (2 * math.pi),
        "mode": c.mode,
        "eigenvalue": complex(c.eigenvalue),
        "resolved": getattr(c, "resolved", True),
    }


def interval_dict(iv) -> dict:
    """A stable interval as JSON data (``None`` ends: the sweep's end)."""
    return {
        "lo_m_s": iv.lo,
        "hi_m_s": iv.hi,
        "lower": None if iv.lower is None else crossing_dict(iv.lower),
        "upper": None if iv.upper is None else crossing_dict(iv.upper),
    }


def stability_json(results, labels=None, **meta) -> dict:
    """JSON data of stability results (without the eigenvalue arrays)."""
    labels = labels or {}
    out = dict(meta)
    out["results"] = {
        name: {
            "label": labels.get(name, name),
            "U_range_m_s": list(r.U_range),
            "crossings": [crossing_dict(c) for c in r.crossings],
            "stable_intervals": [interval_dict(iv) for iv in r.stable_intervals],
            "unstable_at_start": [
                {"kind": k, "mode": m, "eigenvalue": complex(lam)}
                for k, m, lam in r.unstable_at_start
            ],
            "flutter_speed_m_s": r.flutter_speed,
            "divergence_speed_m_s": r.divergence_speed,
            "divergence_static_m_s": r.divergence_static,
            "reversal_m_s": r.reversal,
        }
        for name, r in results.items()
    }
    return out


def report(paths):
    for p in paths:
        print(f"wrote {p}")
