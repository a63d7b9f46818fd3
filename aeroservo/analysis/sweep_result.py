"""The result of a parameter sweep: :class:`SweepResult` and its points (docs/theory.md §10).

:func:`aeroservo.analysis.sweeps.sweep` builds it; it is saved and reloaded as CSV
(:meth:`SweepResult.to_csv`, :meth:`SweepResult.from_csv`) and plotted like the paper's
figures (:meth:`SweepResult.plot`).  Both names are also importable from
:mod:`aeroservo.analysis.sweeps`.
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, field

import numpy as np

from .._io import ResultMixin
from .continuation import Crossing, LimitQueries, StableInterval

__all__ = ["SweepPoint", "SweepResult"]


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
        "U_m_s",
        "U_hi_m_s",
        "kind",
        "direction",
        "frequency_Hz",
        "mode",
        "eig_re",
        "eig_im",
        "branch",
        "resolved",
        "metadata",
    )

    def to_csv(self, path=None):
        """Write the sweep as CSV; returns the text when ``path`` is ``None``.

        Format: the convention of the command line's tables (no comment lines): one row
        per record, columns ``configuration, <parameters>, record, U_m_s, U_hi_m_s, kind,
        direction, frequency_Hz, mode, eig_re, eig_im, branch, resolved, metadata``, the
        parameters by their names.  Records: ``sweep`` (the first row: ``U_m_s``,
        ``U_hi_m_s`` the sweep's speeds and ``metadata`` the labels, reference values,
        lines, title and units as JSON), ``point`` (one per configuration and parameter
        values), ``crossing`` (every stability change), ``stable`` (a stable interval
        ``[U_m_s, U_hi_m_s]``; its ends are the crossings at those speeds, or the sweep's
        ends), ``start`` (a mode unstable at the lowest speed).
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
            format="aeroservo sweep v2",
            configurations=list(self.configurations),
            labels=self.labels,
            reference=self.reference,
            lines=self.lines,
            title=self.title,
            units=self.units,
        )
        w = csv.writer(buf, lineterminator="\n")
        n = len(self._COLUMNS)
        w.writerow(("configuration",) + tuple(self.parameters) + self._COLUMNS)
        r = repr
        U0, U1 = (r(float(u)) for u in self.U_range)
        empty = ("",) * len(self.parameters)
        w.writerow(("",) + empty + ("sweep", U0, U1) + ("",) * (n - 4) + (json.dumps(meta),))
        for p in self.points:
            head = (p.configuration,) + tuple(r(float(v)) for v in p.values)
            w.writerow(head + ("point",) + ("",) * (n - 1))
            for c in p.crossings:
                lam = complex(c.eigenvalue)
                hz = f"{c.frequency / (2 * math.pi):.6g}"
                row = ("crossing", r(c.U), "", c.kind, c.direction, hz, c.mode)
                row += (r(lam.real), r(lam.imag), c.branch, int(c.resolved), "")
                w.writerow(head + row)
            for iv in p.stable_intervals:
                w.writerow(head + ("stable", r(iv.lo), r(iv.hi)) + ("",) * (n - 3))
            for kind, mode, lam in p.unstable_at_start:
                lam = complex(lam)
                row = ("start", "", "", kind, "", "", mode, r(lam.real), r(lam.imag))
                w.writerow(head + row + ("",) * (n - len(row)))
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
        rows = list(csv.reader(text.splitlines()))
        ok = len(rows) >= 2 and rows[0][:1] == ["configuration"] and "record" in rows[0]
        if ok:
            npar = rows[0].index("record") - 1
            ok = rows[1][1 + npar : 2 + npar] == ["sweep"] and rows[0][1 + npar :] == list(
                cls._COLUMNS
            )
        if not ok:
            raise ValueError(
                "not an aeroservo sweep CSV (the header must be 'configuration, <parameters>, "
                f"{', '.join(cls._COLUMNS)}' and the first row the 'sweep' record)"
            )
        params = tuple(rows[0][1 : 1 + npar])
        first = dict(zip(cls._COLUMNS, rows[1][1 + npar :]))
        meta = json.loads(first["metadata"])
        U_range = (float(first["U_m_s"]), float(first["U_hi_m_s"]))
        order, data = [], {}
        for row in rows[2:]:
            key = (row[0], tuple(float(v) for v in row[1 : 1 + npar]))
            rec = dict(zip(cls._COLUMNS, row[1 + npar :]))
            lam = None
            if rec["eig_re"]:
                lam = complex(float(rec["eig_re"]), float(rec["eig_im"]))
            if rec["record"] == "point":
                order.append(key)
                data[key] = dict(crossings=[], stable=[], start=[])
            elif rec["record"] == "crossing":
                data[key]["crossings"].append(
                    Crossing(
                        float(rec["U_m_s"]),
                        rec["kind"],
                        int(rec["direction"]),
                        abs(lam.imag),  # Im λ [rad/s]; frequency_Hz is it over 2π, rounded
                        rec["mode"],
                        lam,
                        int(rec["branch"]),
                        bool(int(rec["resolved"])),
                    )
                )
            elif rec["record"] == "stable":
                data[key]["stable"].append((float(rec["U_m_s"]), float(rec["U_hi_m_s"])))
            elif rec["record"] == "start":
                data[key]["start"].append((rec["kind"], rec["mode"], lam))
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
            U_range,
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
