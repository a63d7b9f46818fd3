"""The paper's parameter studies of the reference section (docs/theory.md §10).

1. :func:`flap_stiffness` — undeflected elastic flap against ``ω_fl/ω_α`` with the model
   variants (quasi-steady, Jones' flat plate, no acceleration terms) and the rigid-airfoil
   line (paper Fig. 5).
2. :func:`controllers` — the five controllers of Table 1 against ``ω_fl/ω_α`` at zero lag,
   with the undeflected flap and the rigid airfoil (paper Fig. 6).
3. :func:`control_lag` — the five controllers against the actuator half time ``t½`` at the
   reference ratio (paper Fig. 7).
4. :func:`divergence_reversal` — divergence speed of every configuration (against
   ``ω_fl/ω_α``, and tabulated at the reference ratio), with the closed-form static
   divergence and control reversal speeds of docs/theory.md §5.

Each returns a :class:`~aeroservo.analysis.sweeps.SweepResult` (study 4: a
:class:`DivergenceReversal`) with ``.plot()`` and ``.to_csv()``.  The command line
``aeroservo study NAME --out DIR`` writes ``DIR/NAME.png`` and ``DIR/NAME.csv``.
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, replace

import numpy as np

from ..analysis.continuation import DEFAULT_N
from ..analysis.sweeps import analyse, sweep
from ..model.aerodynamics import JONES, QUASI_STEADY
from .reference import CONFIGURATIONS, LABELS, reference_model

__all__ = [
    "static_divergence",
    "flap_stiffness",
    "controllers",
    "control_lag",
    "divergence_reversal",
    "DivergenceReversal",
    "STUDIES",
    "CONTROLLERS",
    "RATIOS",
    "T_HALVES",
    "U_RANGE",
    "rigid_flutter_speed",
    "run_study",
]

#: The five controllers of Table 1.
CONTROLLERS = ("heave", "aoa_le", "aoa_34", "dp_029", "dp_08")
#: Default grid of flap-to-torsion frequency ratios ``ω_fl/ω_α`` (91 values, 1 to 10).
RATIOS = np.linspace(1.0, 10.0, 91)
#: Default actuator half times [s]: 0 to 1 ms every 0.05 ms (the linear part of the lag
#: axis), then 81 values in geometric progression to 0.1 s (5.9 % apart) and the round
#: values 2, 5, 10, 20, 50 ms; refined further where a boundary changes between samples.
T_HALVES = np.unique(
    np.round(
        np.r_[np.linspace(0, 1e-3, 21), np.geomspace(1e-3, 0.1, 81), 2e-3, 5e-3, 0.01, 0.02, 0.05],
        12,
    )
)
#: Speed range of the studies [m/s]: the reference section's crossings all lie below 300.
U_RANGE = (1.0, 300.0)
_RATIO_LABEL = "flap-to-torsion frequency ratio  ω_fl/ω_α"

#: Model variants of study 1 (docs/theory.md §3), as keyword arguments of reference_model.
VARIANTS = {
    "flap": dict(),
    "quasi_steady": dict(indicial=QUASI_STEADY),
    "jones": dict(indicial=JONES),
    "no_acceleration": dict(acceleration_terms=False),
}
VARIANT_LABELS = {
    "flap": "full model (Risø B1-18)",
    "quasi_steady": "quasi-steady",
    "jones": "Jones flat plate",
    "no_acceleration": "no acceleration terms",
}


def _builder(name, **fixed):
    """``omega_ratio -> reference_model(name, omega_ratio, **fixed)`` (one per config)."""
    return lambda ratio: reference_model(name, omega_ratio=ratio, **fixed)


def rigid_flutter_speed(U_range=U_RANGE, n=DEFAULT_N, xtol=1e-4):
    """Flutter (stability-limit) speed of the rigid airfoil [m/s]; no flap, so one value.

    Parameters
    ----------
    U_range : (float, float), optional
        Lowest and highest flow speed searched [m/s].
    n : int, optional
        Speeds of the uniform bracketing grid.
    xtol : float, optional
        Absolute tolerance of the crossing speed [m/s].

    Returns
    -------
    float
        The upper end of the first stable interval [m/s]; ``nan`` if there is none.
    """
    ivs, _, _ = analyse([reference_model("rigid")], U_range, n, xtol=xtol)[0]
    return ivs[0].hi if ivs and ivs[0].upper is not None else math.nan


def _kw(kw):
    kw.setdefault("U_range", U_RANGE)
    return kw


#: Rounds of refinement of a study's grid where the stable intervals change between samples.
REFINE = 2


def _rounds(refine, values, default):
    """Rounds of refinement: ``refine`` if given, else :data:`REFINE` on the default grid."""
    if refine is not None:
        if int(refine) != refine or refine < 0:
            raise ValueError(f"refine={refine!r} must be an integer >= 0")
        return int(refine)
    v = np.asarray(values, dtype=float)
    return REFINE if v.shape == default.shape and np.array_equal(v, default) else 0


def _signature(point):
    """What a boundary change is: the number of stable intervals and the kinds of their ends."""
    return tuple(
        (
            None if iv.lower is None else iv.lower.kind,
            None if iv.upper is None else iv.upper.kind,
        )
        for iv in point.stable_intervals
    )


def _refined(run, values, rounds=REFINE):
    """``run(values)`` (a :class:`SweepResult` over one parameter), then up to ``rounds``
    times: midpoints added between neighbouring values where a configuration's stable
    intervals change in number or in the kind of an end, and run there.

    The midpoint is geometric between two positive values that differ by more than a factor
    of 2 (the lag axis is logarithmic there), arithmetic otherwise.  Bounded: at most
    ``rounds`` extra runs, each over at most one new value per interval of the grid.
    """
    res = run(np.asarray(values, dtype=float))
    n0 = len(res.points)
    for _ in range(int(rounds)):
        have = {p.values[0] for p in res.points}
        new = set()
        for cfg in res.configurations:
            pts = sorted(
                (p for p in res.points if p.configuration == cfg), key=lambda p: p.values[0]
            )
            for a, b in zip(pts, pts[1:]):
                if _signature(a) != _signature(b):
                    x, y = a.values[0], b.values[0]
                    m = math.sqrt(x * y) if x > 0 and y > 2 * x else 0.5 * (x + y)
                    if m not in have:
                        new.add(m)
        if not new:
            break
        more = run(np.array(sorted(new)))
        res = replace(res, points=list(res.points) + list(more.points))
    if len(res.points) == n0:
        return res
    order = {c: k for k, c in enumerate(res.configurations)}
    points = sorted(res.points, key=lambda p: (order[p.configuration], p.values))
    return replace(res, points=points)


def _ratio_study(models, labels, title, ratios, refine, kw):
    """A sweep of ``models`` over ``ω_fl/ω_α`` (reference 5), refined where the stable
    intervals change between ratios, the rigid airfoil's flutter speed as a line."""
    rigid = rigid_flutter_speed(kw["U_range"], kw.get("n", 100), kw.get("xtol", 1e-4))
    return _refined(
        lambda v: sweep(
            models,
            {"omega_ratio": v},
            reference={"omega_ratio": 5.0},
            lines={"rigid airfoil": rigid},
            labels=labels,
            title=title,
            units={"omega_ratio": _RATIO_LABEL},
            **kw,
        ),
        ratios,
        _rounds(refine, ratios, RATIOS),
    )


def flap_stiffness(ratios=RATIOS, variants=tuple(VARIANTS), refine=None, **kw):
    """Study 1: undeflected elastic flap against ``ω_fl/ω_α`` (paper Fig. 5).

    Parameters
    ----------
    ratios : array_like
        Flap-to-torsion frequency ratios.
    variants : sequence of str
        Keys of :data:`VARIANTS`: ``'flap'`` (full model), ``'quasi_steady'``, ``'jones'``,
        ``'no_acceleration'``.
    refine : int, optional
        Rounds of refinement where the stable intervals change between ratios (0: none;
        default :data:`REFINE` on the default grid, none on a grid given).
    **kw
        Passed to :func:`aeroservo.analysis.sweeps.sweep` (``n``, ``xtol``, ``n_jobs``, ``client``,
        ``quiet``, ...).

    Returns
    -------
    SweepResult
        Parameter ``omega_ratio``; the rigid airfoil's flutter speed as a horizontal line.
    """
    for v in variants:
        if v not in VARIANTS:
            raise ValueError(f"variant {v!r} unknown; choose from {', '.join(VARIANTS)}")
    kw = _kw(kw)
    models = {v: _builder("flap", **VARIANTS[v]) for v in variants}
    title = "Paper Fig. 5: undeflected elastic flap, stability limit and model variants"
    return _ratio_study(models, VARIANT_LABELS, title, ratios, refine, kw)


def controllers(
    ratios=RATIOS, configurations=CONTROLLERS + ("flap",), gain_scale=1.0, refine=None, **kw
):
    """Study 2: the controllers at zero lag against ``ω_fl/ω_α`` (paper Fig. 6).

    Parameters
    ----------
    ratios : array_like
    configurations : sequence of str
        Names of :data:`aeroservo.paper.reference.CONFIGURATIONS` with a flap (default: the five
        controllers and the undeflected flap).
    gain_scale : float
        Multiplies every controller gain (1 = Table 1, 0 = no control).
    refine : int, optional
        Rounds of refinement where the stable intervals change between ratios (0: none;
        default :data:`REFINE` on the default grid, none on a grid given).
    **kw
        Passed to :func:`aeroservo.analysis.sweeps.sweep`.
    """
    for c in configurations:
        if c not in CONFIGURATIONS or c == "rigid":
            raise ValueError(
                f"configuration {c!r}: choose flap configurations of "
                f"{', '.join(CONFIGURATIONS[1:])}"
            )
    kw = _kw(kw)
    models = {c: _builder(c, gain_scale=gain_scale) for c in configurations}
    title = "Paper Fig. 6: stable speeds of the controlled flap, no control lag"
    if gain_scale != 1.0:
        title += f", gains × {gain_scale:g}"
    labels = {c: LABELS[c] for c in configurations}
    return _ratio_study(models, labels, title, ratios, refine, kw)


def control_lag(t_halves=T_HALVES, configurations=CONTROLLERS, omega_ratio=5.0, refine=None, **kw):
    """Study 3: the controllers against the actuator half time ``t½`` [s] (paper Fig. 7).

    ``t½ = 0`` is the exact zero-lag loop; the undeflected flap's and the rigid airfoil's
    limits are drawn as horizontal lines.  The lag is docs/theory.md (T.47) (P.21).

    Parameters
    ----------
    t_halves : array_like
        Actuator half times ``t½`` [s], >= 0, a non-empty 1-D array.
    configurations : sequence of str
        Controller configurations of :data:`aeroservo.paper.reference.CONFIGURATIONS`.
    omega_ratio : float
        Flap-to-torsion frequency ratio ``ω_fl/ω_α``.
    refine : int, optional
        Rounds of refinement where the stable intervals change between half times (0: none;
        default :data:`REFINE` on the default grid, none on a grid given).
    **kw
        Passed to :func:`aeroservo.analysis.sweeps.sweep`.

    Returns
    -------
    SweepResult
        Parameter ``t_half``.
    """
    t = np.asarray(t_halves, dtype=float)
    if t.ndim != 1 or t.size == 0 or np.any(t < 0) or not np.all(np.isfinite(t)):
        raise ValueError(
            f"t_halves must be a non-empty 1-D array of half times >= 0 s, got {t_halves!r}"
        )
    kw = _kw(kw)
    models = {
        c: (lambda th, c=c: reference_model(c, omega_ratio=omega_ratio, t_half=th))
        for c in configurations
    }
    n, xtol = kw.get("n", 100), kw.get("xtol", 1e-4)
    rigid = rigid_flutter_speed(kw["U_range"], n, xtol)
    fl = analyse([reference_model("flap", omega_ratio=omega_ratio)], kw["U_range"], n, xtol=xtol)[
        0
    ][0][0].hi
    title = (
        r"Paper Fig. 7: stable speeds against the control lag "
        rf"($\omega_{{fl}}/\omega_\alpha$ = {omega_ratio:g})"
    )
    return _refined(
        lambda v: sweep(
            models,
            {"t_half": v},
            reference={"t_half": 0.0},
            lines={"undeflected flap": fl, "rigid airfoil": rigid},
            labels={c: LABELS[c] for c in configurations},
            title=title,
            units={"t_half": "actuator half time  t½ [s]"},
            **kw,
        ),
        t,
        _rounds(refine, t, T_HALVES),
    )


def static_divergence(model, U_range=U_RANGE, n=None, xtol=1e-4):
    """Speeds [m/s] where a real eigenvalue passes through zero: static divergence.

    A query on the stability result (:func:`aeroservo.analysis.stability.stability`):
    every ``'divergence'`` crossing of every branch, in either direction, also where the
    diverging root appears inside an already-unstable region (where ``det A`` changes
    sign with ``E`` regular).  An empty list when there is none.

    Parameters
    ----------
    model : Model
    U_range : (float, float)
        Speeds [m/s].
    n : int, optional
        Starting grid (default :data:`~aeroservo.analysis.continuation.DEFAULT_N`).
    xtol : float
        Absolute tolerance [m/s].
    """
    from ..analysis.stability import stability

    U_min, U_max = U_range
    res = stability(model, U_range, n or DEFAULT_N, xtol_rel=min(xtol / U_max, 0.5))
    return [c.U for c in res.crossings if c.kind == "divergence"]


@dataclass
class DivergenceReversal:
    """Study 4: divergence of every configuration and the control reversal speed.

    Attributes
    ----------
    sweep : SweepResult
        All seven configurations against ``ω_fl/ω_α``.
    reversal : float
        Control reversal speed of the reference section [m/s] (docs/theory.md §5, closed form;
        independent of ``ω_fl``).
    static_divergence : float
        Closed-form divergence speed of the rigid section [m/s] (docs/theory.md §5).
    omega_ratio : float
        The ratio of :meth:`rows`.
    """

    sweep: object
    reversal: float
    static_divergence: float
    omega_ratio: float = 5.0
    det_divergence: dict = None

    def divergence(self, configuration):
        """First ``det A = 0`` speed at every ratio of the sweep (``nan`` if none) [m/s].

        Parameters
        ----------
        configuration : str
            A configuration name of the sweep.

        Returns
        -------
        numpy.ndarray
            One speed [m/s] per ``ω_fl/ω_α`` ratio.
        """
        return np.array(self.det_divergence[configuration])

    def rows(self):
        """Per configuration at :attr:`omega_ratio`: limit, divergence, their ratio."""
        out = []
        for cfg in self.sweep.configurations:
            p = self.sweep.point(cfg, omega_ratio=self.omega_ratio)
            d = p.first("divergence")
            ivs = p.stable_intervals
            x = self.sweep.values(cfg)
            ddet = self.divergence(cfg)[np.argmin(np.abs(x - self.omega_ratio))]
            out.append(
                dict(
                    configuration=cfg,
                    label=self.sweep.labels[cfg],
                    stable=", ".join(str(i) for i in ivs) or "none",
                    limit=p.upper_limit,
                    lower=p.lower_limit,
                    divergence=d.U if d else math.nan,
                    divergence_mode=d.mode if d else "",
                    det_A_zero=ddet,
                    margin=(d.U / p.upper_limit) if d and p.upper_limit > 0 else math.nan,
                )
            )
        return out

    def table(self) -> str:
        lines = [
            f"ω_fl/ω_α = {self.omega_ratio:g}: control reversal {self.reversal:.2f} m/s, "
            f"static divergence of the rigid section {self.static_divergence:.2f} m/s",
            f"{'configuration':<18} {'stable [m/s]':<22} {'limit':>8} {'diverg.':>8} "
            f"{'ratio':>6} {'mode':>6} {'det A=0':>8}",
        ]
        for r in self.rows():
            lines.append(
                f"{r['label']:<18} {r['stable']:<22} {r['limit']:8.2f} "
                f"{r['divergence']:8.2f} {r['margin']:6.2f} {r['divergence_mode']:>6} "
                f"{r['det_A_zero']:8.2f}"
            )
        return "\n".join(lines)

    def to_csv(self, path=None):
        """The table (one row per configuration) as CSV; text if ``path`` is ``None``.

        Parameters
        ----------
        path : str or path-like, optional
            File to write; ``None`` returns the text.

        Returns
        -------
        str or None
        """
        buf = io.StringIO()
        rows = self.rows()
        w = csv.DictWriter(
            buf, fieldnames=list(rows[0]) + ["reversal", "static_divergence"], lineterminator="\n"
        )
        w.writeheader()
        for r in rows:
            w.writerow(dict(r, reversal=self.reversal, static_divergence=self.static_divergence))
        if path is None:
            return buf.getvalue()
        with open(path, "w", encoding="utf-8", newline="") as f:
            f.write(buf.getvalue())
        return None

    def plot(self, axes=None, fig=None):
        """Divergence speed against ``ω_fl/ω_α`` (left) and the stable intervals at the
        reference ratio as floating bars with the divergence speed, the reversal and the
        static divergence speed (right).

        See :func:`aeroservo.plotting.sweeps.plot_divergence_reversal`.

        Parameters
        ----------
        axes : pair of matplotlib axes, optional
        fig : matplotlib Figure, optional
            Drawn into when ``axes`` is not given.
        """
        from ..plotting.sweeps import plot_divergence_reversal

        return plot_divergence_reversal(self, axes=axes, fig=fig)


def divergence_reversal(ratios=RATIOS, configurations=CONFIGURATIONS, omega_ratio=5.0, **kw):
    """Study 4: divergence and control reversal for each configuration.

    The rigid airfoil does not depend on ``ω_fl`` (computed at every ratio all the same).
    Reversal and divergence speeds in closed form: docs/theory.md (T.56), (T.57).

    Parameters
    ----------
    ratios : array_like
        Flap-to-torsion frequency ratios ``ω_fl/ω_α`` (``omega_ratio`` is added).
    configurations : sequence of str
        Names of :data:`aeroservo.paper.reference.CONFIGURATIONS`.
    omega_ratio : float
        The reference ratio of the table.
    **kw
        Passed to :func:`aeroservo.analysis.sweeps.sweep`.

    Returns
    -------
    DivergenceReversal
    """

    ratios = np.unique(np.r_[np.asarray(ratios, dtype=float), omega_ratio])
    kw = _kw(kw)
    models = {c: _builder(c) for c in configurations}
    sw = sweep(
        models,
        {"omega_ratio": ratios},
        reference={"omega_ratio": omega_ratio},
        labels={c: LABELS[c] for c in configurations},
        title="Divergence and control reversal",
        units={"omega_ratio": _RATIO_LABEL},
        **kw,
    )
    ref = reference_model("flap", omega_ratio=omega_ratio)
    det = {}
    for c in configurations:
        det[c] = []
        for x in sw.values(c):
            roots = static_divergence(reference_model(c, omega_ratio=x), sw.U_range)
            det[c].append(roots[0] if roots else math.nan)
    return DivergenceReversal(sw, ref.reversal_speed(), ref.divergence_speed(), omega_ratio, det)


#: The studies by command-line name.
STUDIES = {
    "flap_stiffness": flap_stiffness,
    "controllers": controllers,
    "control_lag": control_lag,
    "divergence_reversal": divergence_reversal,
}
_ALIASES = {
    "1": "flap_stiffness",
    "2": "controllers",
    "3": "control_lag",
    "4": "divergence_reversal",
}


def run_study(name, out, n_values=None, **kw):
    """Run study ``name`` and write ``out/name.png`` and ``out/name.csv``; returns the result.

    The figure is a :class:`matplotlib.figure.Figure` drawn without pyplot, so the
    caller's backend is left alone: paper Fig. 5 for ``flap_stiffness``, Figs 6 and 7 as
    small multiples for ``controllers`` and ``control_lag`` (the lag in ms on a
    symmetric-log axis), floating bars for ``divergence_reversal``.

    Parameters
    ----------
    name : str
        A key of :data:`STUDIES` or ``'1'`` to ``'4'``.
    out : str
        Output directory (created if needed).
    n_values : int, optional
        Coarsens the parameter grid (e.g. 10 values) for a quick look.
    **kw
        Passed to the study function.
    """
    from matplotlib.figure import Figure

    name = _ALIASES.get(name, name)
    if name not in STUDIES:
        raise ValueError(f"study {name!r} unknown; choose from {', '.join(STUDIES)} or 1-4")
    if n_values is not None:
        if int(n_values) != n_values or n_values < 2:
            raise ValueError(f"n_values={n_values!r} must be an integer >= 2")
        if name == "control_lag":
            kw["t_halves"] = np.r_[0.0, np.geomspace(1e-4, 0.1, int(n_values) - 1)]
        else:
            kw["ratios"] = np.linspace(1.0, 10.0, int(n_values))
    res = STUDIES[name](**kw)
    os.makedirs(out, exist_ok=True)
    fig = Figure(layout="constrained")
    if isinstance(res, DivergenceReversal):
        res.plot(fig=fig)
        res.to_csv(os.path.join(out, f"{name}.csv"))
        res.sweep.to_csv(os.path.join(out, f"{name}_sweep.csv"))
    elif name == "flap_stiffness":
        fig.set_size_inches(8.5, 6.8)
        res.plot(ax=fig.subplots())
        res.to_csv(os.path.join(out, f"{name}.csv"))
    else:
        res.plot(panels=True, fig=fig, scale=1000.0 if name == "control_lag" else None)
        res.to_csv(os.path.join(out, f"{name}.csv"))
    fig.savefig(os.path.join(out, f"{name}.png"), dpi=150)
    return res
