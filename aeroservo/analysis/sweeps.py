"""Parameter sweeps: stability limits along any parameter, fast (docs/theory.md §10).

A sweep evaluates the stability of a model (docs/theory.md §5) at many values of one or several
parameters (a grid) and, for each value, returns every stable speed interval and every
boundary with its kind (flutter, divergence, singular mass), direction, frequency and mode,
as a :class:`SweepResult` that can be saved (:meth:`SweepResult.to_csv`), reloaded
(:meth:`SweepResult.from_csv`) and plotted like the paper's figures
(:meth:`SweepResult.plot`).

How it is fast
--------------
Every model is analysed by :func:`aeroservo.analysis.stability.stability`: its descriptor is a
Laurent polynomial in the flow speed (:attr:`Model.pencil`), so the matrices of all
speeds are one matrix product and their eigenpairs one batched LAPACK call; modes are
followed by MAC and every crossing is refined by root finding (docs/theory.md §5).  The sweep
adds the parallelism over parameter values.

Parameter values are processed in chunks, in parallel on the machine's cores with
:class:`concurrent.futures.ProcessPoolExecutor` (default ``n_jobs`` = number of cores; small
sweeps run serially), or on a ``dask.distributed`` cluster when a ``client`` is given.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import itertools
import math
import os
import re
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field

import numpy as np

from .._checks import check_positive, check_real
from .._io import ResultMixin
from .continuation import (
    DEFAULT_N,
    XTOL_REL,
    Crossing,
    LimitQueries,
    StableInterval,
    check_xtol_rel,
)
from .progress import Progress
from .stability import _speed_grid, stability_many

__all__ = ["sweep", "analyse", "set_parameter", "SweepPoint", "SweepResult", "Progress"]

#: Below this number of models a sweep runs in the calling process (no pool start-up).
SERIAL_BELOW = 48
#: Models per chunk of parallel work (vectorized inside a chunk).
CHUNK = 32


# ============================================================================ parameters
def set_parameter(obj, path, value):
    """A copy of the frozen dataclass ``obj`` with the field at ``path`` set to ``value``.

    ``path`` is a dotted chain of dataclass fields, e.g. ``'t_half'``, ``'flap.omega_fl'``,
    ``'section.omega_alpha'``, ``'controller.A_dp'``; an element of a tuple field is
    ``name[i]``, e.g. ``'flap.modes[1].omega_fl'``, ``'controller[0].A_dp'``, ``'t_half[1]'``
    (several flap modes or controllers).  Each level is rebuilt with
    :func:`dataclasses.replace`, so every dataclass validates its new value.

    Raises
    ------
    ValueError
        If a name along the path is not a field of the object there, or the object there
        is ``None`` (e.g. ``'flap.omega_fl'`` on the rigid airfoil).

    Parameters
    ----------
    obj : dataclass instance
        A frozen dataclass, e.g. a :class:`~aeroservo.model.descriptor.Model`.
    path : str
        Dotted chain of field names, e.g. ``'flap.omega_fl'``.
    value : object
        The new value, in the field's own unit (SI: rad/s for ``omega_*``, s for
        ``t_half``; the controller's gains in β units as in docs/theory.md (T.41)-(T.45)).

    Returns
    -------
    dataclass instance
        A new object of the type of ``obj``; ``obj`` is unchanged.
    """
    if not isinstance(path, str) or not path:
        raise ValueError(
            f"parameter path must be a non-empty string like 'flap.omega_fl', got {path!r}"
        )
    head, _, rest = path.partition(".")
    if not dataclasses.is_dataclass(obj):
        raise ValueError(f"cannot set {path!r} on {type(obj).__name__} (not a dataclass)")
    head, index = _indexed(head, path)
    names = [f.name for f in dataclasses.fields(obj)]
    if head not in names:
        raise ValueError(
            f"{head!r} is not a field of {type(obj).__name__}; fields: {', '.join(names)}"
        )
    sub = getattr(obj, head)
    if index is not None:  # one element of a tuple field: 'modes[1]', 'controller[0]'
        if not isinstance(sub, tuple) or not -len(sub) <= index < len(sub):
            held = f"a tuple of {len(sub)}" if isinstance(sub, tuple) else type(sub).__name__
            raise ValueError(
                f"cannot set {path!r}: {type(obj).__name__}.{head} is {held}, "
                f"it has no element [{index}]"
            )
        new = list(sub)
        new[index] = value if not rest else set_parameter(sub[index], rest, value)
        return dataclasses.replace(obj, **{head: tuple(new)})
    if not rest:
        return dataclasses.replace(obj, **{head: value})
    if sub is None:
        raise ValueError(f"cannot set {path!r}: {type(obj).__name__}.{head} is None")
    return dataclasses.replace(obj, **{head: set_parameter(sub, rest, value)})


def _indexed(name, path):
    """``('modes', 1)`` of ``'modes[1]'``, ``(name, None)`` without an index."""
    if "[" not in name:
        return name, None
    m = re.fullmatch(r"(\w+)\[(-?\d+)\]", name)
    if m is None:
        raise ValueError(f"bad element {name!r} in parameter path {path!r}: use name[index]")
    return m.group(1), int(m.group(2))


# ============================================================================ engine
def _tolerance(xtol_rel, xtol, U_max):
    """One relative tolerance from ``xtol_rel`` or the absolute ``xtol`` [m/s]."""
    if xtol is not None:
        if xtol_rel is not None:
            raise ValueError("give xtol_rel or xtol (absolute, m/s), not both")
        check_positive("xtol", xtol)
        return check_xtol_rel(min(float(xtol) / U_max, 0.5))
    return check_xtol_rel(XTOL_REL if xtol_rel is None else xtol_rel)


def analyse(models, U_range=(1.0, 300.0), n=DEFAULT_N, *, speeds=None, xtol_rel=None, xtol=None):
    """Stability of many models: stable intervals, crossings, unstable-at-start.

    The models go through :func:`aeroservo.analysis.stability.stability_many` (the
    continuation engine in lockstep: batched pencil eigenpairs of all the models, MAC
    tracking, subdivision of the cells that are not continuable, Newton refinement) on the
    same starting grid, each with the result :func:`~aeroservo.analysis.stability.stability`
    gives it alone; this function only packs the results for the sweep.

    Parameters
    ----------
    models : sequence of Model
        Or any object :func:`~aeroservo.analysis.stability.stability` accepts.
    U_range : (float, float)
        Lowest and highest flow speed [m/s].
    n : int
        Speeds of the starting grid (uniform); only a start, the answer does not depend
        on it.
    speeds : array_like, optional
        Explicit increasing speed grid instead of ``U_range``/``n``.
    xtol_rel : float, optional
        Relative tolerance of every crossing speed (default
        :data:`~aeroservo.analysis.continuation.XTOL_REL`).
    xtol : float, optional
        The same as an absolute tolerance [m/s]: ``xtol_rel = xtol / U_max``.

    Returns
    -------
    list of (stable_intervals, crossings, unstable_at_start)
        One triple per model, in order, with the types of
        :mod:`aeroservo.analysis.continuation`.
    """
    U = _speed_grid(U_range, n, speeds)[0]
    tol = _tolerance(xtol_rel, xtol, U[-1])
    out = []
    for r in stability_many(models, speeds=U, xtol_rel=tol, stacklevel=3):
        out.append((tuple(r.stable_intervals), tuple(r.crossings), tuple(r.unstable_at_start)))
    return out


class _PointError(ValueError):
    """The analysis of model ``index`` of a batch failed with ``message`` (pickles, so
    that a worker process can report which one)."""

    def __init__(self, index, message):
        super().__init__(index, message)
        self.index, self.message = index, message


def _work(models, U, xtol_rel):
    """Worker entry point (module level, so it pickles by reference).

    If the batch fails, the models are analysed one by one to find the first that fails:
    a :class:`_PointError` with its index and the cause.
    """
    try:
        return analyse(models, speeds=U, xtol_rel=xtol_rel)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        for i, m in enumerate(models):
            try:
                analyse([m], speeds=U, xtol_rel=xtol_rel)
            except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
                raise _PointError(i, str(exc)) from None
        raise


def _one_thread():
    """Pool initializer: one BLAS thread per worker (the workers are the parallelism)."""
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"
    try:  # threadpoolctl, where installed, also limits an already loaded BLAS
        from threadpoolctl import threadpool_limits
    except ImportError:
        return
    threadpool_limits(1)


# ============================================================================ results
@dataclass(frozen=True)
class SweepPoint(LimitQueries, ResultMixin):
    """Stability of one configuration at one parameter value.

    The queries (:meth:`first`, :attr:`upper_limit`, :attr:`lower_limit`, ...) are those
    of every result (:class:`~aeroservo.analysis.continuation.LimitQueries`), over the
    speed [m/s].

    Attributes
    ----------
    configuration : str
    values : tuple of float
        The parameter values, in the order of :attr:`SweepResult.parameters`.
    stable_intervals : tuple of StableInterval
    crossings : tuple of Crossing
    unstable_at_start : tuple of (kind, mode, eigenvalue)
    """

    configuration: str
    values: tuple
    stable_intervals: tuple
    crossings: tuple
    unstable_at_start: tuple


@dataclass
class SweepResult(ResultMixin):
    """Stability limits along one or several parameters, for one or several configurations.

    Attributes
    ----------
    parameters : tuple of str
        Parameter names (labels of the x axis; e.g. ``'omega_ratio'``, ``'t_half'``).
    configurations : tuple of str
        Configuration keys, in the order given.
    labels : dict
        ``{configuration: label}`` for legends.
    points : list of SweepPoint
        One per (configuration, parameter values).
    U_range : (float, float)
        Speeds of the sweep [m/s].
    reference : dict
        ``{parameter: reference value}`` marked on the plots.
    lines : dict
        ``{label: speed}`` horizontal reference lines (e.g. the rigid airfoil's flutter).
    title, units : str, dict
        Figure title and ``{parameter: axis label}``.
    timing : dict
        Wall times of the run [s] (not saved).
    """

    parameters: tuple
    configurations: tuple
    labels: dict
    points: list
    U_range: tuple
    reference: dict = field(default_factory=dict)
    lines: dict = field(default_factory=dict)
    title: str = ""
    units: dict = field(default_factory=dict)
    timing: dict = field(default_factory=dict, compare=False)

    # ----------------------------------------------------------------- access
    def select(self, configuration, **fixed):
        """Points of one configuration (sorted by parameter values), optionally with some
        parameters fixed (``name=value``, matched within 1e-12 relative).

        Parameters
        ----------
        configuration : str
            A key of :attr:`configurations`.
        **fixed
            ``{parameter: value}`` held fixed, each value in the parameter's own unit.

        Returns
        -------
        list of SweepPoint
        """
        if configuration not in self.configurations:
            raise ValueError(
                f"configuration {configuration!r} not in the sweep; "
                f"have {', '.join(self.configurations)}"
            )
        for k in fixed:
            if k not in self.parameters:
                raise ValueError(f"{k!r} is not a parameter of the sweep {self.parameters}")
        pts = [p for p in self.points if p.configuration == configuration]
        for k, v in fixed.items():
            i = self.parameters.index(k)
            pts = [p for p in pts if math.isclose(p.values[i], v, rel_tol=1e-12, abs_tol=1e-15)]
        return sorted(pts, key=lambda p: p.values)

    def values(self, configuration, parameter=None, **fixed):
        """Parameter values of the points of ``configuration`` (first parameter by default).

        Parameters
        ----------
        configuration : str
            A key of :attr:`configurations`.
        parameter : str, optional
            One of :attr:`parameters` (default the first).
        **fixed
            Parameters held at a value (see :meth:`select`).

        Returns
        -------
        ndarray of float
            In the parameter's own unit, one per point of :meth:`select`.
        """
        i = self.parameters.index(parameter or self.parameters[0])
        return np.array([p.values[i] for p in self.select(configuration, **fixed)])

    def upper_limit(self, configuration, **fixed):
        """:attr:`SweepPoint.upper_limit` of every point of ``configuration`` [m/s].

        Parameters
        ----------
        configuration : str
        **fixed
            Parameters held at a value (see :meth:`select`).
        """
        return np.array([p.upper_limit for p in self.select(configuration, **fixed)])

    def lower_limit(self, configuration, **fixed):
        """:attr:`SweepPoint.lower_limit` of every point of ``configuration`` [m/s].

        Parameters
        ----------
        configuration : str
        **fixed
            Parameters held at a value (see :meth:`select`).
        """
        return np.array([p.lower_limit for p in self.select(configuration, **fixed)])

    def boundary(self, configuration, kind="flutter", direction=1, attribute="U", **fixed):
        """First crossing of ``kind``/``direction`` at every point; ``attribute`` of it
        (``'U'``, ``'frequency_hz'``, ``'mode'``, ``'dominant'``); ``nan``/``''`` where
        there is none.

        Parameters
        ----------
        configuration : str
            A key of :attr:`configurations`.
        kind : str
            ``'flutter'``, ``'divergence'`` or ``'singular'`` (docs/theory.md §5.3).
        direction : int
            ``+1`` (stability lost) or ``-1`` (regained).
        attribute : str
            Attribute of the :class:`~aeroservo.analysis.continuation.Crossing`:
            ``'U'`` [m/s], ``'frequency'`` [rad/s], ``'frequency_hz'`` [Hz], ``'mode'``
            (the branch's name where it starts), ``'dominant'`` (the group dominant at the
            crossing).
        **fixed
            Parameters held at a value (see :meth:`select`).

        Returns
        -------
        ndarray
            One value per point of :meth:`select` (``object`` dtype for the names).
        """
        named = attribute in ("mode", "dominant")
        out = []
        for p in self.select(configuration, **fixed):
            c = p.first(kind, direction)
            if c is None:
                out.append("" if named else math.nan)
            else:
                out.append(getattr(c, attribute))
        return np.array(out, dtype=object if named else float)

    def point(self, configuration, **values):
        """The single point of ``configuration`` at the given parameter values.

        Parameters
        ----------
        configuration : str
            A key of :attr:`configurations`.
        **values
            ``{parameter: value}`` that select exactly one point (see :meth:`select`).

        Returns
        -------
        SweepPoint

        Raises
        ------
        ValueError
            If no point or more than one matches.
        """
        pts = self.select(configuration, **values)
        if len(pts) != 1:
            raise ValueError(f"{len(pts)} points of {configuration!r} match {values}")
        return pts[0]

    def table(self, **fixed):
        """A text table of every configuration at the given parameter values."""
        lines = [
            f"{'configuration':<20} {'stable intervals [m/s]':<36} {'limit':>9} "
            f"{'f [Hz]':>7} {'mode':>6} {'diverg.':>9}"
        ]
        for cfg in self.configurations:
            for p in self.select(cfg, **fixed):
                ivs = ", ".join(str(i) for i in p.stable_intervals) or "none"
                up = p.stable_intervals[0].upper if p.stable_intervals else None
                d = p.first("divergence")
                lines.append(
                    f"{self.labels.get(cfg, cfg):<20} {ivs:<36} "
                    f"{(f'{up.U:9.3f}' if up else '        -')} "
                    f"{(f'{up.frequency_hz:7.2f}' if up and up.kind == 'flutter' else '      -')} "
                    f"{(up.mode if up else '-'):>6} {(f'{d.U:9.3f}' if d else '        -')}"
                )
        return "\n".join(lines)

    # ----------------------------------------------------------------- CSV
    _COLUMNS = (
        "record",
        "U",
        "U_hi",
        "kind",
        "direction",
        "frequency",
        "frequency_hz",
        "mode",
        "eig_re",
        "eig_im",
        "branch",
        "resolved",
    )

    def to_csv(self, path=None):
        """Write the sweep as CSV; returns the text when ``path`` is ``None``.

        Format: ``#``-comment header lines with the metadata (JSON), then one row per
        record, columns ``configuration, <parameters>, record, U, U_hi, kind, direction,
        frequency (rad/s), frequency_hz, mode, eig_re, eig_im, branch, resolved``.  Records: ``point`` (one per
        configuration and parameter values), ``crossing`` (every stability change),
        ``stable`` (a stable interval ``[U, U_hi]``; its ends are the crossings at those
        speeds, or the sweep's ends), ``start`` (a mode unstable at the lowest speed).
        Floats are written with ``repr`` (exact round trip).

        Parameters
        ----------
        path : str or path-like, optional
            File to write (UTF-8); ``None`` returns the text instead.

        Returns
        -------
        str or None
            The CSV text when ``path`` is ``None``, else ``None``.
        """
        import json

        buf = io.StringIO()
        meta = dict(
            parameters=list(self.parameters),
            configurations=list(self.configurations),
            labels=self.labels,
            U_range=list(self.U_range),
            reference=self.reference,
            lines=self.lines,
            title=self.title,
            units=self.units,
        )
        buf.write("# aeroservo sweep v1\n")
        buf.write("# " + json.dumps(meta, ensure_ascii=False) + "\n")
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(("configuration",) + tuple(self.parameters) + self._COLUMNS)
        r = repr
        for p in self.points:
            head = (p.configuration,) + tuple(r(float(v)) for v in p.values)
            w.writerow(head + ("point",) + ("",) * (len(self._COLUMNS) - 1))
            for c in p.crossings:
                lam = complex(c.eigenvalue)
                w.writerow(
                    head
                    + (
                        "crossing",
                        r(c.U),
                        "",
                        c.kind,
                        c.direction,
                        r(c.frequency),
                        f"{c.frequency_hz:.6g}",
                        c.mode,
                        r(lam.real),
                        r(lam.imag),
                        c.branch,
                        int(c.resolved),
                    )
                )
            for iv in p.stable_intervals:
                w.writerow(head + ("stable", r(iv.lo), r(iv.hi)) + ("",) * 9)
            for kind, mode, lam in p.unstable_at_start:
                lam = complex(lam)
                w.writerow(
                    head
                    + ("start", "", "", kind, "", "", "", mode, r(lam.real), r(lam.imag), "", "")
                )
        text = buf.getvalue()
        if path is None:
            return text
        with open(path, "w", encoding="utf-8", newline="") as f:
            f.write(text)
        return None

    @classmethod
    def from_csv(cls, source):
        """Read a sweep written by :meth:`to_csv` (a path, or the CSV text itself)."""
        import json

        if isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source):
            with open(source, encoding="utf-8") as f:
                text = f.read()
        else:
            text = str(source)
        lines = text.splitlines()
        if not lines or not lines[0].startswith("# aeroservo sweep"):
            raise ValueError("not an aeroservo sweep CSV (missing '# aeroservo sweep' header)")
        meta = json.loads(lines[1][2:])
        params = tuple(meta["parameters"])
        rows = list(csv.reader(lines[2:]))
        header = rows[0]
        npar = len(params)
        if tuple(header[1 : 1 + npar]) != params:
            raise ValueError(f"CSV columns {header[1 : 1 + npar]} do not match parameters {params}")
        order, data = [], {}
        for row in rows[1:]:
            key = (row[0], tuple(float(v) for v in row[1 : 1 + npar]))
            rec = dict(zip(cls._COLUMNS, row[1 + npar :]))
            if rec["record"] == "point":
                order.append(key)
                data[key] = dict(crossings=[], stable=[], start=[])
            elif rec["record"] == "crossing":
                data[key]["crossings"].append(
                    Crossing(
                        float(rec["U"]),
                        rec["kind"],
                        int(rec["direction"]),
                        float(rec["frequency"]),
                        rec["mode"],
                        complex(float(rec["eig_re"]), float(rec["eig_im"])),
                        int(rec["branch"]),
                        bool(int(rec["resolved"])),
                    )
                )
            elif rec["record"] == "stable":
                data[key]["stable"].append((float(rec["U"]), float(rec["U_hi"])))
            elif rec["record"] == "start":
                data[key]["start"].append(
                    (rec["kind"], rec["mode"], complex(float(rec["eig_re"]), float(rec["eig_im"])))
                )
            else:
                raise ValueError(f"unknown record {rec['record']!r} in sweep CSV")
        points = []
        for key in order:
            d = data[key]
            byU = {c.U: c for c in d["crossings"]}
            ivs = tuple(StableInterval(lo, hi, byU.get(lo), byU.get(hi)) for lo, hi in d["stable"])
            points.append(SweepPoint(key[0], key[1], ivs, tuple(d["crossings"]), tuple(d["start"])))
        return cls(
            params,
            tuple(meta["configurations"]),
            meta["labels"],
            points,
            tuple(meta["U_range"]),
            meta.get("reference", {}),
            meta.get("lines", {}),
            meta.get("title", ""),
            meta.get("units", {}),
        )

    # ----------------------------------------------------------------- plot
    def plot(self, ax=None, parameter=None, configurations=None, quantity="limit", **kw):
        """Limit speed against the parameter, one curve per configuration (paper Figs 5-7).

        See :func:`aeroservo.plotting.sweeps.plot_sweep` for the options.

        Parameters
        ----------
        ax : matplotlib axes, optional
            Axes to draw on; default a new figure.
        parameter : str, optional
            The x-axis parameter (default the first of :attr:`parameters`).
        configurations : sequence of str, optional
            Which configurations to draw (default all).
        quantity : {'limit', 'divergence', 'flutter'}
            The speed drawn [m/s]: the upper end of the lowest stable interval, or the
            first onset of that kind.
        **kw
            Further options of :func:`~aeroservo.plotting.sweeps.plot_sweep`.

        Returns
        -------
        matplotlib.axes.Axes or ndarray of Axes
            The axes drawn on (an array of axes with ``panels=True``), as
            :func:`~aeroservo.plotting.sweeps.plot_sweep`.
        """
        from ..plotting.sweeps import plot_sweep

        return plot_sweep(
            self, ax=ax, parameter=parameter, configurations=configurations, quantity=quantity, **kw
        )


# ============================================================================ sweep
def _point_name(configuration, names, vals) -> str:
    """``"configuration 'x' at flap.omega_fl = 300"``: one point of a sweep in words."""
    at = ", ".join(f"{n} = {float(v):g}" for n, v in zip(names, vals))
    return f"configuration {configuration!r} at {at}"


def _models_for(spec, names, combos, configuration="model"):
    """Build one model per parameter combination from a Model or a callable; a value
    the model refuses is named in the error (parameter, value, cause)."""
    out = []
    for vals in combos:
        try:
            if callable(spec) and not dataclasses.is_dataclass(spec):
                mdl = spec(*vals)
            else:
                mdl = spec
                for name, v in zip(names, vals):
                    mdl = set_parameter(mdl, name, v)
        except (ValueError, TypeError) as exc:
            raise type(exc)(f"sweep, {_point_name(configuration, names, vals)}: {exc}") from exc
        out.append(mdl)
    return out


def _normalise_parameters(parameters):
    if isinstance(parameters, tuple) and len(parameters) == 2 and isinstance(parameters[0], str):
        parameters = {parameters[0]: parameters[1]}
    if not isinstance(parameters, dict) or not parameters:
        raise ValueError(
            "parameters must be {name: values, ...} (several names make a grid) "
            f"or (name, values); got {parameters!r}"
        )
    names, grids = [], []
    for name, vals in parameters.items():
        arr = np.atleast_1d(check_real(str(name), vals)).astype(float)
        if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
            raise ValueError(
                f"values of parameter {name!r} must be a non-empty 1-D array of "
                f"finite numbers, got {vals!r}"
            )
        names.append(str(name))
        grids.append(arr)
    return tuple(names), list(itertools.product(*grids))


def _run(models, U, xtol_rel, n_jobs, client, quiet, label):
    """Analyse ``models`` serially, on a process pool or on a dask client, in chunks."""
    nm = len(models)
    chunks = [models[s : s + CHUNK] for s in range(0, nm, CHUNK)]
    results = [None] * len(chunks)
    with Progress(nm, label, quiet=quiet) as bar:
        if client is not None:
            futures = [client.submit(_work, ch, U, xtol_rel, pure=False) for ch in chunks]
            for q, fut in enumerate(futures):
                results[q] = _chunk_result(fut.result, chunks, q)
                bar.update(len(chunks[q]))
        elif n_jobs == 1 or nm < SERIAL_BELOW:
            for q, ch in enumerate(chunks):
                results[q] = _chunk_result(lambda c=ch: _work(c, U, xtol_rel), chunks, q)
                bar.update(len(ch))
        else:
            # Balance: at least one chunk per worker, at most CHUNK models per chunk.
            size = max(1, min(CHUNK, math.ceil(nm / n_jobs)))
            chunks = [models[s : s + size] for s in range(0, nm, size)]
            results = [None] * len(chunks)
            pool = _pool(n_jobs)
            futs = {pool.submit(_work, ch, U, xtol_rel): q for q, ch in enumerate(chunks)}
            for fut in as_completed(futs):
                q = futs[fut]
                results[q] = _chunk_result(fut.result, chunks, q)
                bar.update(len(chunks[q]))
    return [r for res in results for r in res]


def _chunk_result(get, chunks, q):
    """``get()``, a chunk's results; its :class:`_PointError` indexed in the whole run."""
    try:
        return get()
    except _PointError as exc:
        raise _PointError(sum(len(c) for c in chunks[:q]) + exc.index, exc.message) from None


_POOLS = {}


def _pool(n_jobs):
    """A process pool of ``n_jobs`` workers, kept warm for later sweeps in this process."""
    pool = _POOLS.get(n_jobs)
    if pool is None:
        pool = _POOLS[n_jobs] = ProcessPoolExecutor(max_workers=n_jobs, initializer=_one_thread)
    return pool


def shutdown_pools():
    """Shut down the process pools kept by :func:`sweep` (they also end at exit)."""
    for pool in _POOLS.values():
        pool.shutdown(wait=True)
    _POOLS.clear()


def sweep(
    model,
    parameters,
    *,
    configurations=None,
    U_range=(1.0, 300.0),
    n=DEFAULT_N,
    speeds=None,
    xtol_rel=None,
    xtol=None,
    n_jobs=None,
    client=None,
    quiet=False,
    reference=None,
    lines=None,
    title="",
    units=None,
    labels=None,
) -> SweepResult:
    """Stability limits of one or several configurations along one or several parameters.

    Parameters
    ----------
    model : Model, callable, or dict of them
        A base :class:`~aeroservo.model.descriptor.Model` whose fields the parameter names address as
        dotted paths (``'flap.omega_fl'``, ``'t_half'``, ``'controller.A_dp'``; see
        :func:`set_parameter`), or a callable ``build(*values) -> Model`` taking the values
        in the order of ``parameters``; a dict ``{configuration: Model or callable}``
        sweeps several configurations (one curve each).
    parameters : dict or (str, array_like)
        ``{name: values}``; several names make the Cartesian grid of their values.
    configurations : sequence of str, optional
        Order of the dict's keys to use (default: all, in the dict's order).
    U_range, n, speeds, xtol_rel, xtol
        Starting speed grid [m/s] and the tolerance of every crossing, relative
        (``xtol_rel``) or absolute in m/s (``xtol``) (see :func:`analyse`).
    n_jobs : int, optional
        Worker processes (default: the machine's cores, ``os.cpu_count()``); 1 = serial.
        Sweeps of fewer than :data:`SERIAL_BELOW` models run serially.  The pool is kept
        warm for later sweeps (:func:`shutdown_pools` ends it).
    client : dask.distributed.Client, optional
        Run the chunks on this cluster instead (``client.submit``).
    quiet : bool
        No progress bar (it is only drawn on a terminal anyway, on stderr).
    reference, lines, title, units, labels
        Stored on the result for the plot: ``{parameter: reference value}``,
        ``{label: speed}`` horizontal lines, title, ``{parameter: axis label}``,
        ``{configuration: legend label}``.

    Returns
    -------
    SweepResult
    """
    t0 = time.perf_counter()
    names, combos = _normalise_parameters(parameters)
    specs = model if isinstance(model, dict) else {"model": model}
    if not specs:
        raise ValueError("model dict is empty: give at least one configuration")
    cfgs = tuple(configurations) if configurations is not None else tuple(specs)
    for c in cfgs:
        if c not in specs:
            raise ValueError(f"configuration {c!r} not in the model dict ({', '.join(specs)})")
    if n_jobs is None:
        n_jobs = os.cpu_count() or 1
    if int(n_jobs) != n_jobs or n_jobs < 1:
        raise ValueError(f"n_jobs={n_jobs!r} must be a positive integer (worker processes)")
    U = _speed_grid(U_range, n, speeds)[0]
    tol = _tolerance(xtol_rel, xtol, U[-1])
    models, keys = [], []
    for c in cfgs:
        built = _models_for(specs[c], names, combos, c)
        models += built
        keys += [(c, tuple(float(v) for v in vals)) for vals in combos]
    t1 = time.perf_counter()
    try:
        res = _run(models, U, tol, int(n_jobs), client, quiet, title or "sweep")
    except _PointError as exc:
        c, vals = keys[exc.index]
        raise ValueError(f"sweep, {_point_name(c, names, vals)}: {exc.message}") from None
    t2 = time.perf_counter()
    points = [SweepPoint(c, vals, *r) for (c, vals), r in zip(keys, res)]
    lab = {
        c: (labels or {}).get(c) or getattr(models[i * len(combos)], "label", c)
        for i, c in enumerate(cfgs)
    }
    return SweepResult(
        names,
        cfgs,
        lab,
        points,
        (float(U[0]), float(U[-1])),
        dict(reference or {}),
        dict(lines or {}),
        title,
        dict(units or {}),
        timing=dict(build=t1 - t0, analyse=t2 - t1, total=t2 - t0, models=len(models)),
    )
