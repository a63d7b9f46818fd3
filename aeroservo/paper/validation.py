"""Cross-validation of the state-space tool against Theodorsen's method, and convergence.

The state-space model of :mod:`aeroservo.model.descriptor` (time domain, indicial lag states) and the
frequency-domain solution of :mod:`aeroservo.paper.theodorsen` (Theodorsen & Garrick, NACA Report
685, 1940) share no code.  This module runs both on the studies of docs/theory.md §9 ("Studies
the paper validates with") and tabulates their disagreement:

* **Same lag terms, exact equivalence.**  The harmonic response of the lag states
  ``ż_i = (U/b) b_i (A_i w_3/4 - z_i)``, ``w_eff = (1 - ΣA_i) w_3/4 + Σ z_i`` is

      w_eff / w_3/4 = 1 - Σ_i A_i ik / (ik + b_i) = C_lag(k),      k = ωb/U

  (:meth:`aeroservo.model.aerodynamics.IndicialSet.C`), so an eigenvalue ``λ = iω`` of the
  state-space pencil at speed ``U`` is exactly a root of Theodorsen's flutter determinant
  with ``C = C_lag``.  Both tools must then find the same neutral points (flutter onsets *and*
  the ends of unstable bands) to the root-finding tolerance (~1e-9 relative): any sign slip
  in a load term, a conjugated ``C(k)`` or a wrong T-function breaks this.
* **Exact C(k).**  Against Theodorsen's exact function the lag model differs by the lag
  approximation only (docs/theory.md §9.5: ``C_lag`` itself is off by about 2.3 % for
  Jones' two terms and about 1 % for the three-term flat-plate set at the flutter
  frequency; a steep flutter curve magnifies it, up to 20 % for Jones), and the Theodorsen
  module itself reproduces the published curves of NACA 685.

The convergence study (:func:`convergence`) recomputes the flutter speed with the shape
integrals done the paper's way, on an ``N``-point chord discretization
(:func:`aeroservo.model.integrals.discretized_integrals`), through :class:`DiscretizedModel`, a
:class:`~aeroservo.model.descriptor.Model` whose ``integrals`` (and sensor integrals) come from that
discretization instead of the exact quadrature.

With ``b = 1``, ``ω_α = 1`` and ``ρ = 1`` (as :func:`aeroservo.model.section.typical_section` builds
the section by default) the state-space speed in m/s *is* Theodorsen's ``U/(bω_α)`` and the
frequency in rad/s is ``ω/ω_α``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..analysis.marching import march
from ..analysis.stability import stability
from ..model.aerodynamics import FLAT_PLATE, JONES, IndicialSet
from ..model.descriptor import Model
from ..model.section import typical_section
from . import theodorsen as th
from .discretized import DiscretizedModel
from .reference import reference_model

__all__ = [
    "TWO_DOF_BASE",
    "THREE_DOF_BASE",
    "PUBLISHED_TWO_DOF",
    "PUBLISHED_CASES",
    "state_space_model",
    "CasePoint",
    "compare_case",
    "CrossValidationCurve",
    "cross_validate_two_dof",
    "cross_validate_three_dof",
    "CrossValidationStudy",
    "cross_validation",
    "published_cases",
    "DiscretizedModel",
    "ConvergenceResult",
    "convergence",
    "convergence_study",
]

#: Two-DOF study of docs/theory.md §9 (paper Fig. 1); ``x_alpha``, ``mu``, ``omega_h_ratio`` vary.
TWO_DOF_BASE = dict(a=-0.4, r_alpha2=0.25)

#: Three-DOF study of docs/theory.md §9 (paper Fig. 4); ``mu`` and ``omega_beta_ratio`` vary.
THREE_DOF_BASE = dict(
    a=-0.4, c=0.6, x_alpha=0.2, x_beta=0.0, r_alpha2=0.25, r_beta2=0.0012, omega_h_ratio=0.2
)

#: Published exact-``C(k)`` flutter speeds ``U/(bω_α)`` of the two-DOF set ``a = -0.4,
#: x_α = 0.2, r_α² = 0.25`` against ``ω_h/ω_α`` (docs/theory.md §9), keyed by ``μ = 1/κ``.
PUBLISHED_TWO_DOF = {
    4.0: {
        0.0: 1.6144,
        0.2: 1.5690,
        0.4: 1.4503,
        0.6: 1.2947,
        0.8: 1.1296,
        1.0: 0.9654,
        1.2: 0.8021,
    },
    10.0: {
        0.0: 2.1620,
        0.2: 2.0752,
        0.4: 1.8602,
        0.6: 1.6037,
        0.8: 1.3571,
        1.0: 1.1264,
        1.2: 0.8986,
    },
}

#: The two published cases of docs/theory.md §9: parameters, exact ``(U/(bω_α), ω/ω_α)`` and
#: the value with Jones' two lag states (``ω/ω_α`` of the Jones value where published).
PUBLISHED_CASES = {
    "Hodges & Pierce": dict(
        params=dict(a=-0.2, x_alpha=0.1, r_alpha2=0.24, mu=20.0, omega_h_ratio=0.4),
        exact=(2.1839, 0.6490),
        jones=(2.1704, 0.6443),
        divergence=math.sqrt(8.0),
    ),
    "NACA 685 two-DOF": dict(
        params=dict(a=-0.4, x_alpha=0.2, r_alpha2=0.25, mu=4.0, omega_h_ratio=0.25),
        exact=(1.5448, None),
        k=0.4065,
        jones=(1.5299, None),
        divergence=2.2361,
    ),
}

#: Sweep settings per study: speeds of the state-space sweep (geometric, dense at low speed
#: where a high-k branch lives) and the reduced-frequency window of Theodorsen's method.
_SPEEDS = {2: (0.05, 8.0, 200), 3: (0.02, 6.0, 300)}
_K_RANGE = (0.02, 60.0)
_N_K = 250


def _grid(study, quick):
    if study == 2:
        return (0.0, 0.4, 0.8, 1.2, 1.5) if quick else tuple(np.round(np.arange(0, 1.51, 0.1), 10))
    if quick:
        return (0.2, 0.6, 0.8, 0.9, 1.0, 1.4, 2.0, 3.0)
    return tuple(np.round(np.arange(0.2, 3.01, 0.1), 10))


# --------------------------------------------------------------------------------------------
# One parameter set: both tools
# --------------------------------------------------------------------------------------------


def state_space_model(params, indicial=FLAT_PLATE, name="") -> Model:
    """The state-space :class:`~aeroservo.model.descriptor.Model` of a Theodorsen typical section.

    ``params`` are :func:`aeroservo.model.section.typical_section`'s (Theodorsen's nondimensional
    set; ``b = ω_α = ρ = 1`` so speeds are ``U/(bω_α)``).  Two DOF without ``c``.  The rigid
    hinged flap's inertia terms follow docs/theory.md (T.19).

    Parameters
    ----------
    params : dict
        Keywords of :func:`aeroservo.model.section.typical_section`: ``a``, ``x_alpha``,
        ``r_alpha2``, ``mu``, ``omega_h_ratio`` and, for three DOF, ``c``, ``x_beta``,
        ``r_beta2``, ``omega_beta_ratio`` (all nondimensional).
    indicial : IndicialSet
        Wake lag terms (docs/theory.md (T.22)-(T.23)); default the three-term flat plate.
    name : str
        Label of tables and plots.

    Returns
    -------
    Model
        With ``b = 1`` m, ``ω_α = 1`` rad/s, ``ρ = 1`` kg/m³: speeds in m/s equal
        ``U/(bω_α)``, frequencies in rad/s equal ``ω/ω_α``.
    """
    section, flap = typical_section(**params)
    return Model(section, flap, indicial=indicial, name=name)


@dataclass(frozen=True)
class CasePoint:
    """Both tools on one parameter set.

    Attributes
    ----------
    params : dict
        Theodorsen parameters (``typical_section`` / ``TypicalSection`` keywords).
    indicial : str
        Name of the lag set of the state-space model (and of ``C_lag`` in Theodorsen's method).
    U_range : (float, float)
        Speeds ``U/(bω_α)`` swept by the state-space tool; Theodorsen's neutral points are
        kept inside it.
    ss : tuple of (U, direction, ω)
        Flutter crossings of the state-space tool (``direction`` +1 onset, -1 end of an
        unstable band), ``ω/ω_α``.
    ss_divergence : float or None
        Lowest divergence onset of the state-space sweep.
    lag : tuple of (U, ω)
        Theodorsen & Garrick neutral points with ``C = C_lag`` (the same lag terms).
    exact : tuple of (U, ω)
        Neutral points with Theodorsen's exact ``C(k)``.
    published : float or None
        Published exact flutter speed (docs/theory.md §9) where there is one.
    divergence : float or None
        Theodorsen module's static divergence speed (closed form / 2x2 eigenproblem).
    c_error : float or None
        ``|C_lag(k_f) - C(k_f)| / |C(k_f)|``, the lag approximation's own error at the exact
        flutter point's reduced frequency: the scale the speed error should be judged by
        (the flutter speed can amplify it where the damping curve is flat).
    """

    params: dict
    indicial: str
    U_range: tuple
    ss: tuple
    ss_divergence: float | None
    lag: tuple
    exact: tuple
    published: float | None = None
    divergence: float | None = None
    c_error: float | None = None

    # -------------------------------------------------------------- onsets
    @property
    def ss_onset(self) -> float | None:
        """Lowest flutter onset of the state-space tool."""
        on = [u for u, d, _ in self.ss if d > 0]
        return min(on) if on else None

    @property
    def lag_onset(self) -> float | None:
        """Lowest neutral point of Theodorsen's method with ``C_lag``."""
        return self.lag[0][0] if self.lag else None

    @property
    def exact_onset(self) -> float | None:
        """Lowest neutral point with exact ``C(k)``."""
        return self.exact[0][0] if self.exact else None

    @property
    def n_boundaries(self) -> tuple:
        """``(state space, Theodorsen C_lag, Theodorsen exact)`` numbers of flutter boundaries."""
        return len(self.ss), len(self.lag), len(self.exact)

    @property
    def branches_agree(self) -> bool:
        """Both tools (same lags) find the same number of flutter boundaries."""
        return len(self.ss) == len(self.lag)

    @staticmethod
    def _match(a, b):
        """Max relative speed and frequency difference of boundaries matched in order."""
        if not a or len(a) != len(b):
            return (math.nan, math.nan) if (a or b) else (0.0, 0.0)
        du = max(abs(x[0] - y[0]) / abs(y[0]) for x, y in zip(a, b))
        dw = max(abs(x[-1] - y[-1]) / abs(y[-1]) for x, y in zip(a, b))
        return du, dw

    @property
    def equivalence(self) -> tuple:
        """Max relative ``(ΔU, Δω)`` of every boundary, state space vs Theodorsen, same lags.

        NaN if the two found different numbers of boundaries (see :attr:`branches_agree`).
        """
        return self._match(self.ss, self.lag)

    @property
    def lag_error(self) -> float | None:
        """Relative difference of the lowest flutter onset, state space (lags) vs exact C(k)."""
        if self.ss_onset is None or self.exact_onset is None:
            return None
        return abs(self.ss_onset - self.exact_onset) / self.exact_onset

    @property
    def boundary_lag_error(self) -> float:
        """Max relative difference of every boundary, state space vs exact (NaN if counts differ)."""
        return self._match(self.ss, self.exact)[0]

    @property
    def published_error(self) -> float | None:
        """Relative difference of the exact Theodorsen onset from the published value."""
        if self.published is None or self.exact_onset is None:
            return None
        return abs(self.exact_onset - self.published) / self.published


def _neutral_points(section, C, U_range, k_range, n_k):
    res = th.flutter(section, k_range=k_range, n_k=n_k, C=C)
    lo, hi = U_range
    return tuple((p.U_reduced, p.omega_ratio) for p in res.points if lo <= p.U_reduced <= hi)


def compare_case(
    params, indicial=FLAT_PLATE, *, speeds=None, k_range=None, n_k=None, published=None, exact=None
) -> CasePoint:
    """Run the state-space tool and Theodorsen's method (same lags, exact ``C``) on one case.

    Parameters
    ----------
    params : dict
        Theodorsen parameters (keywords of :func:`aeroservo.model.section.typical_section`).
    indicial : IndicialSet
        Lag terms of the state-space model; Theodorsen's method runs with
        ``C = indicial.C`` (exact equivalence) and with the exact ``C(k)``.
    speeds : array_like, optional
        Speeds ``U/(bω_α)`` of the state-space sweep (default: geometric, 0.05..8 for two
        DOF, 0.02..6 with a flap).
    k_range, n_k
        Reduced-frequency window and grid of :func:`aeroservo.paper.theodorsen.flutter` (default
        0.02..60, 250 points: the grid only brackets the roots, which are refined by root
        finding; a missed bracket would show as a boundary-count mismatch).
    published : float, optional
        Published exact flutter speed, carried into the table.
    exact : tuple, optional
        Precomputed exact-``C(k)`` neutral points (shared between lag sets).

    Returns
    -------
    CasePoint
        Speeds ``U/(bω_α)``, frequencies ``ω/ω_α`` (nondimensional).
    """
    if not isinstance(indicial, IndicialSet) or indicial.n == 0:
        raise ValueError(f"indicial must be an IndicialSet with lag terms, got {indicial!r}")
    params = dict(params)
    n_dof = 3 if params.get("c") is not None else 2
    if speeds is None:
        lo, hi, n = _SPEEDS[n_dof]
        speeds = np.geomspace(lo, hi, n)
    speeds = np.asarray(speeds, dtype=float)
    k_range = _K_RANGE if k_range is None else k_range
    n_k = _N_K if n_k is None else n_k
    U_range = (float(speeds[0]), float(speeds[-1]))
    r = stability(state_space_model(params, indicial), speeds=speeds)
    ss = tuple((c.U, c.direction, c.frequency) for c in r.crossings if c.kind == "flutter")
    section = th.TypicalSection(**params)
    lag = _neutral_points(section, indicial.C, U_range, k_range, n_k)
    if exact is None:
        exact = _neutral_points(section, th.theodorsen_function, U_range, k_range, n_k)
    c_err = None
    if exact:
        k_f = exact[0][1] / exact[0][0]
        c_err = float(
            abs(indicial.C(k_f) - th.theodorsen_function(k_f)) / abs(th.theodorsen_function(k_f))
        )
    return CasePoint(
        params,
        indicial.name,
        U_range,
        ss,
        r.divergence_speed,
        lag,
        exact,
        published,
        th.divergence_speed(section),
        c_err,
    )


# --------------------------------------------------------------------------------------------
# Curves
# --------------------------------------------------------------------------------------------


def _f(x, spec=".5f"):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return format(x, spec)


@dataclass(frozen=True, eq=False)
class CrossValidationCurve:
    """A curve of the cross-validation: flutter speed against a frequency ratio.

    Attributes
    ----------
    study : int
        2 (two DOF against ``ω_h/ω_α``) or 3 (three DOF against ``ω_β/ω_α``).
    label : str
    parameter : str
        Name of the swept parameter (``omega_h_ratio`` or ``omega_beta_ratio``).
    values : ndarray
    points : list of CasePoint
    """

    study: int
    label: str
    parameter: str
    values: np.ndarray
    points: list

    @staticmethod
    def _max(vals):
        vals = [v for v in vals if v is not None and not math.isnan(v)]
        return max(vals) if vals else None

    @property
    def max_equivalence(self) -> float | None:
        """Largest relative speed difference of any boundary, same lag terms."""
        return self._max([p.equivalence[0] for p in self.points])

    @property
    def max_equivalence_frequency(self) -> float | None:
        return self._max([p.equivalence[1] for p in self.points])

    @property
    def max_lag_error(self) -> float | None:
        """Largest relative difference of the lowest onset, lag model vs exact ``C(k)``."""
        return self._max([p.lag_error for p in self.points])

    @property
    def max_boundary_lag_error(self) -> float | None:
        return self._max([p.boundary_lag_error for p in self.points])

    @property
    def max_c_error(self) -> float | None:
        """Largest error of ``C_lag`` itself at the exact flutter frequencies of the curve."""
        return self._max([p.c_error for p in self.points])

    @property
    def max_published_error(self) -> float | None:
        """Largest relative difference of Theodorsen's exact onset from the published curve."""
        return self._max([p.published_error for p in self.points])

    @property
    def branch_mismatches(self) -> list:
        """Parameter values where the two tools (same lags) found different boundary counts."""
        return [v for v, p in zip(self.values, self.points) if not p.branches_agree]

    @property
    def exact_branch_mismatches(self) -> list:
        """Values where the lag model and exact ``C(k)`` have different boundary counts."""
        return [v for v, p in zip(self.values, self.points) if len(p.ss) != len(p.exact)]

    def table(self) -> str:
        """One line per parameter value: both tools, the differences, the boundaries."""
        sym = "ω_h/ω_α" if self.parameter == "omega_h_ratio" else "ω_β/ω_α"
        head = (
            f"{sym:>7} {'state space':>11} {'Th. C_lag':>10} {'Δ same lags':>11} "
            f"{'Th. exact':>10} {'published':>9} {'Δ vs exact':>10} {'ΔC(k_f)':>7}  boundaries "
            "(state space; +onset/-end)"
        )
        lines = [self.label, head, "-" * len(head)]
        for v, p in zip(self.values, self.points):
            eq = p.equivalence[0]
            eqs = "mismatch" if math.isnan(eq) else f"{eq:.1e}"
            bnd = " ".join(f"{'+' if d > 0 else '-'}{u:.4f}" for u, d, _ in p.ss) or "none"
            if len(p.ss) != len(p.exact):
                bnd += "   exact C: " + (" ".join(f"{u:.4f}" for u, _ in p.exact) or "none")
            lines.append(
                f"{v:7.2f} {_f(p.ss_onset):>11} {_f(p.lag_onset):>10} {eqs:>11} "
                f"{_f(p.exact_onset):>10} {_f(p.published, '.4f'):>9} "
                f"{_f(p.lag_error and 100 * p.lag_error, '.2f') + ' %':>10} "
                f"{_f(p.c_error and 100 * p.c_error, '.2f') + ' %':>7}  {bnd}"
            )
        lines.append(self.summary_line())
        return "\n".join(lines)

    def summary_line(self) -> str:
        mm = self.branch_mismatches
        s = (
            f"  max: same lags ΔU {_f(self.max_equivalence, '.1e')}, Δω "
            f"{_f(self.max_equivalence_frequency, '.1e')}; lag model vs exact C(k) "
            f"{_f(self.max_lag_error and 100 * self.max_lag_error, '.2f')} % (lowest onset)"
        )
        if self.max_published_error is not None:
            s += f"; Theodorsen exact vs published {100 * self.max_published_error:.3f} %"
        if mm:
            s += f"; BRANCH COUNT DIFFERS at {sym_join(mm)}"
        return s

    def plot(self, ax=None):
        """Flutter boundaries of both tools against the frequency ratio (see plotting).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure if None.

        Returns
        -------
        matplotlib.axes.Axes
            Boundaries ``U/(bω_α)`` against ``ω_h/ω_α`` or ``ω_β/ω_α``.
        """
        from ..plotting.validation import plot_cross_validation

        return plot_cross_validation([self], ax=ax)


def sym_join(vals):
    return ", ".join(f"{v:g}" for v in vals)


def _curve(study, label, parameter, values, base, indicial, published=None, exact_cache=None, **kw):
    points = []
    for v in values:
        params = dict(base, **{parameter: float(v)})
        key = tuple(sorted(params.items()))
        ex = None if exact_cache is None else exact_cache.get(key)
        pub = None if published is None else published.get(round(float(v), 10))
        p = compare_case(params, indicial, published=pub, exact=ex, **kw)
        if exact_cache is not None:
            exact_cache[key] = p.exact
        points.append(p)
    return CrossValidationCurve(study, label, parameter, np.asarray(values, dtype=float), points)


def cross_validate_two_dof(
    x_alpha, mu, indicial=FLAT_PLATE, ratios=None, *, quick=False, exact_cache=None, **kw
) -> CrossValidationCurve:
    """Two-DOF curve of docs/theory.md §9: flutter speed against ``ω_h/ω_α`` (paper Fig. 1).

    ``a = -0.4``, ``r_α² = 0.25``; ``x_α`` and ``μ = 1/κ`` given.  Published values are
    attached for ``x_α = 0.2``, ``μ = 4, 10``.

    Parameters
    ----------
    x_alpha : float
        ``x_α = S_α/(mb)``, centre of gravity aft of the elastic axis (half chords).
    mu : float
        Mass ratio ``μ = m/(πρb²) = 1/κ`` (nondimensional).
    indicial : IndicialSet
        Lag terms of the state-space model (with at least one term).
    ratios : sequence of float, optional
        Values of ``ω_h/ω_α`` (nondimensional); default 0 to 1.5 in steps of 0.1.
    quick : bool
        With ``ratios`` not given: five ratios only (0, 0.4, 0.8, 1.2, 1.5).
    exact_cache : dict, optional
        Exact-``C(k)`` neutral points by parameter set, read and filled in (shared between
        lag sets).
    **kw
        ``speeds``, ``k_range``, ``n_k`` of :func:`compare_case`.

    Returns
    -------
    CrossValidationCurve
        Speeds are ``U/(bω_α)`` (nondimensional).
    """
    ratios = _grid(2, quick) if ratios is None else ratios
    pub = PUBLISHED_TWO_DOF.get(float(mu)) if abs(x_alpha - 0.2) < 1e-12 else None
    base = dict(TWO_DOF_BASE, x_alpha=float(x_alpha), mu=float(mu))
    label = f"two DOF, x_α={x_alpha:g}, 1/κ={mu:g}, {indicial.name} lags"
    return _curve(2, label, "omega_h_ratio", ratios, base, indicial, pub, exact_cache, **kw)


def cross_validate_three_dof(
    mu, indicial=FLAT_PLATE, ratios=None, *, quick=False, exact_cache=None, **kw
) -> CrossValidationCurve:
    """Three-DOF curve of docs/theory.md §9: flutter boundaries against ``ω_β/ω_α`` (paper Fig. 4).

    ``a = -0.4, c = 0.6, x_α = 0.2, x_β = 0, r_α² = 0.25, r_β² = 0.0012, ω_h/ω_α = 0.2``;
    ``μ = 1/κ`` given.  Every flutter boundary is compared, including the weakly unstable
    low-speed high-``k`` band near ``ω_β ≈ ω_α``.

    Parameters
    ----------
    mu : float
        Mass ratio ``μ = m/(πρb²) = 1/κ`` (nondimensional).
    indicial : IndicialSet
        Lag terms of the state-space model (with at least one term).
    ratios : sequence of float, optional
        Values of ``ω_β/ω_α`` (nondimensional); default 0.2 to 3 in steps of 0.1.
    quick : bool
        With ``ratios`` not given: eight ratios only (0.2 to 3, dense near 0.9).
    exact_cache : dict, optional
        Exact-``C(k)`` neutral points by parameter set, read and filled in (shared between
        lag sets).
    **kw
        ``speeds``, ``k_range``, ``n_k`` of :func:`compare_case`.

    Returns
    -------
    CrossValidationCurve
        Speeds are ``U/(bω_α)`` (nondimensional).
    """
    ratios = _grid(3, quick) if ratios is None else ratios
    base = dict(THREE_DOF_BASE, mu=float(mu))
    label = f"three DOF, 1/κ={mu:g}, {indicial.name} lags"
    return _curve(3, label, "omega_beta_ratio", ratios, base, indicial, None, exact_cache, **kw)


@dataclass(frozen=True, eq=False)
class CrossValidationStudy:
    """All curves of the cross-validation, with tables and a figure."""

    curves: list
    seconds: float = 0.0

    def table(self) -> str:
        return "\n\n".join(c.table() for c in self.curves)

    def summary_table(self) -> str:
        """Largest disagreement per curve."""
        head = (
            f"{'curve':<40} {'pts':>3} {'ΔU same lags':>12} {'Δω same lags':>12} "
            f"{'lag vs exact':>12} {'ΔC(k_f)':>8} {'all bnd. vs exact':>17} {'exact vs publ.':>14} "
            f"{'branch count':>12}"
        )
        lines = [head, "-" * len(head)]
        for c in self.curves:
            mm = c.branch_mismatches
            bl = c.max_boundary_lag_error
            lines.append(
                f"{c.label:<40} {len(c.points):>3} {_f(c.max_equivalence, '.1e'):>12} "
                f"{_f(c.max_equivalence_frequency, '.1e'):>12} "
                f"{_f(c.max_lag_error and 100 * c.max_lag_error, '.2f') + ' %':>12} "
                f"{_f(c.max_c_error and 100 * c.max_c_error, '.2f') + ' %':>8} "
                f"{_f(bl and 100 * bl, '.2f') + ' %':>17} "
                f"{_f(c.max_published_error and 100 * c.max_published_error, '.3f') + ' %':>14} "
                f"{'agree' if not mm else 'DIFFER ' + sym_join(mm):>12}"
            )
        return "\n".join(lines)

    def curve(self, study, mu, indicial, x_alpha=None):
        """The curve of a study (2 or 3), ``μ``, lag set name (and ``x_α`` for two DOF).

        Parameters
        ----------
        study : int
            2 (two DOF against ``ω_h/ω_α``) or 3 (three DOF against ``ω_β/ω_α``).
        mu : float
            Mass ratio ``μ = 1/κ`` (nondimensional), compared exactly.
        indicial : str or IndicialSet
            Lag set, or its name (e.g. ``'Jones'``).
        x_alpha : float, optional
            ``x_α`` (half chords); None matches any.

        Returns
        -------
        CrossValidationCurve
            The first matching curve.

        Raises
        ------
        KeyError
            If no curve matches.
        """
        name = indicial if isinstance(indicial, str) else indicial.name
        for c in self.curves:
            p = c.points[0]
            if (
                c.study == study
                and p.params["mu"] == mu
                and p.indicial == name
                and (x_alpha is None or p.params["x_alpha"] == x_alpha)
            ):
                return c
        raise KeyError(f"no curve study={study}, mu={mu}, indicial={name}, x_alpha={x_alpha}")

    def plot(self, axes=None):
        """The two-DOF and the three-DOF comparison figures (see plotting.validation).

        Parameters
        ----------
        axes : sequence of matplotlib.axes.Axes, optional
            One per study present, two DOF first; a new figure if None.

        Returns
        -------
        list of matplotlib.axes.Axes
        """
        from ..plotting.validation import plot_cross_validation_study

        return plot_cross_validation_study(self, axes=axes)


def cross_validation(quick=False, indicials=(FLAT_PLATE, JONES), studies=(2, 3)):
    """Every curve of docs/theory.md §9's two studies, with both lag sets.

    Two DOF: ``x_α ∈ {0.1, 0.2}`` × ``1/κ ∈ {4, 10}`` against ``ω_h/ω_α`` from 0 to 1.5; three
    DOF: ``1/κ ∈ {4, 10}`` against ``ω_β/ω_α`` from 0.2 to 3.  ``quick`` uses a few points per
    curve.  The exact-``C(k)`` solution of each parameter set is computed once and shared
    between the lag sets.

    Parameters
    ----------
    quick : bool
        A few ratios per curve instead of steps of 0.1.
    indicials : sequence of IndicialSet
        Lag sets of the state-space model (each with at least one term).
    studies : sequence of int
        Which studies to run: 2 (two DOF), 3 (three DOF) or both.

    Returns
    -------
    CrossValidationStudy
    """
    t0 = time.perf_counter()
    curves = []
    cache = {}
    if 2 in studies:
        for x_alpha in (0.1, 0.2):
            for mu in (4.0, 10.0):
                for ind in indicials:
                    curves.append(
                        cross_validate_two_dof(x_alpha, mu, ind, quick=quick, exact_cache=cache)
                    )
    if 3 in studies:
        for mu in (4.0, 10.0):
            for ind in indicials:
                curves.append(cross_validate_three_dof(mu, ind, quick=quick, exact_cache=cache))
    return CrossValidationStudy(curves, time.perf_counter() - t0)


def published_cases() -> str:
    """Table of docs/theory.md §9's published cases: both tools, exact and with Jones' lags."""
    head = (
        f"{'case':<18} {'Th. exact':>9} {'publ.':>7} {'Th. Jones':>9} {'SS Jones':>9} "
        f"{'publ. Jones':>11} {'SS flat plate':>13} {'ω/ω_α SS Jones':>14} "
        f"{'div. SS':>8} {'div. publ.':>10}"
    )
    lines = [head, "-" * len(head)]
    for name, case in PUBLISHED_CASES.items():
        p = case["params"]
        sec = th.TypicalSection(**p)
        ex = th.flutter(sec).reduced_flutter_speed
        tj = th.flutter(sec, C=JONES.C).reduced_flutter_speed
        rj = stability(state_space_model(p, JONES), (0.05, 5), 300)
        rf = stability(state_space_model(p, FLAT_PLATE), (0.05, 5), 300)
        lines.append(
            f"{name:<18} {ex:9.4f} {case['exact'][0]:7.4f} {tj:9.4f} {rj.flutter_speed:9.4f} "
            f"{case['jones'][0]:11.4f} {rf.flutter_speed:13.4f} {rj.flutter.frequency:14.4f} "
            f"{_f(rj.divergence_speed, '.4f'):>8} {case['divergence']:10.4f}"
        )
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# Convergence with the number of chord points
# --------------------------------------------------------------------------------------------


def _onset(result):
    """Lowest flutter onset (+1) of a stability result."""
    on = [c.U for c in result.crossings if c.kind == "flutter" and c.direction > 0]
    return min(on) if on else None


@dataclass(frozen=True, eq=False)
class ConvergenceResult:
    """Flutter speed against the number of chord points of the shape integrals.

    Attributes
    ----------
    label : str
    n_points : ndarray of int
    speeds : ndarray
        Lowest flutter onset with the N-point integrals (NaN if none found).
    exact : float
        The same with the exact integrals.
    unit : str
    """

    label: str
    n_points: np.ndarray
    speeds: np.ndarray
    exact: float
    unit: str = "m/s"

    @property
    def rel_error(self) -> np.ndarray:
        """``(U_N - U_exact) / U_exact``."""
        return (self.speeds - self.exact) / self.exact

    def table(self) -> str:
        lines = [
            f"{self.label}: exact integrals {self.exact:.6g} {self.unit}",
            f"{'N':>6} {'U_f':>12} {'rel. error':>11}",
        ]
        for n, u, e in zip(self.n_points, self.speeds, self.rel_error):
            lines.append(f"{n:6d} {u:12.6g} {100 * e:10.4f} %")
        return "\n".join(lines)

    def plot(self, ax=None):
        """Relative error of the flutter speed against ``N`` (log-log).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure if None.

        Returns
        -------
        matplotlib.axes.Axes
        """
        from ..plotting.validation import plot_convergence

        return plot_convergence([self], ax=ax)


def convergence(
    model: Model,
    n_points=(50, 100, 200, 500, 1000, 2000),
    *,
    U_range=None,
    n=300,
    speeds=None,
    label=None,
    unit="m/s",
) -> ConvergenceResult:
    """Lowest flutter onset with N-point shape integrals (:class:`DiscretizedModel`).

    Parameters
    ----------
    model : Model
        A model with a flap (exact integrals); its N-point twins are swept the same way.
    n_points : sequence of int
        Numbers of chord points ``N`` (>= 2 each).
    U_range : (float, float), optional
        Speed range [m/s] of the sweep (or give ``speeds``).
    n : int
        Number of speeds (geometric) when ``U_range`` is given.
    speeds : array_like, optional
        Explicit speeds [m/s] of the sweep.
    label, unit : str
        For tables and figures.

    Returns
    -------
    ConvergenceResult

    Notes
    -----
    The N-point sums converge slowly, ``O(N^-1/2)`` for ``H_y`` and ``H_dydx`` (the midpoint
    rule on the ``√((1+ε)/(1-ε))`` trailing-edge singularity), and the flutter speed can
    amplify that: for a flap close to the trailing edge the circulatory generalized force
    ``ρU0 b (H_y + 2bF_dydx/π) w_eff`` is a small difference of large terms (the
    ``√((1-ε)/(1+ε))`` pressure weight vanishes at the TE).
    """
    if speeds is None:
        if U_range is None:
            raise ValueError("give U_range=(U_min, U_max) or speeds for the convergence sweep")
        speeds = np.geomspace(U_range[0], U_range[1], int(n))
    speeds = np.asarray(speeds, dtype=float)
    exact = _onset(stability(model, speeds=speeds))
    if exact is None:
        raise ValueError(f"{model.label}: no flutter onset in {speeds[0]:g}..{speeds[-1]:g}")
    vals = []
    for N in n_points:
        u = _onset(stability(DiscretizedModel.from_model(model, int(N)), speeds=speeds))
        vals.append(math.nan if u is None else u)
    return ConvergenceResult(
        label or model.label, np.asarray(n_points, dtype=int), np.asarray(vals), exact, unit
    )


def convergence_study(n_points=(50, 100, 200, 500, 1000, 2000, 8000)) -> list:
    """The convergence cases: rigid hinged flap (three-DOF Theodorsen section) and cubic flap.

    * rigid hinged flap, ``1/κ = 10``, ``ω_β/ω_α = 1.5`` (classic flutter, U/(bω_α));
    * rigid hinged flap, ``1/κ = 10``, ``ω_β/ω_α = 0.9`` (the low-speed high-k flap branch);
    * cubic flap of the reference section, undeflected (m/s);
    * cubic flap with the Δp controller at ``ε_p = -0.8`` (sensor integrals discretized too),
      the flutter onset that ends its stable interval (m/s).

    Parameters
    ----------
    n_points : sequence of int
        Numbers of chord points ``N`` of the discretized shape integrals (>= 2 each).

    Returns
    -------
    list of ConvergenceResult
        The four cases above, in that order.
    """
    from .reference import reference_model

    out = []
    for wb in (1.5, 0.9):
        p = dict(THREE_DOF_BASE, mu=10.0, omega_beta_ratio=wb)
        out.append(
            convergence(
                state_space_model(p, FLAT_PLATE),
                n_points,
                speeds=np.geomspace(0.02, 3.0, 250),
                unit="U/(bω_α)",
                label=f"rigid hinged flap c=0.6, 1/κ=10, ω_β/ω_α={wb:g}",
            )
        )
    out.append(
        convergence(
            reference_model("flap"),
            n_points,
            U_range=(1, 300),
            n=150,
            label="cubic flap, reference section, undeflected",
        )
    )
    out.append(
        convergence(
            reference_model("dp_08"),
            n_points,
            U_range=(1, 300),
            n=150,
            label="cubic flap, reference section, Δp at ε=-0.8",
        )
    )
    return out


# ------------------------------------------------------------------ time marching
@dataclass(frozen=True, eq=False)
class MarchingStudy:
    """Runs below and above the limits of several configurations."""

    runs: list

    def table(self) -> str:
        head = (
            f"{'configuration':<18} {'limit':>8} {'U':>8} {'σ eig.':>9} {'σ march':>9} "
            f"{'Δσ':>8} {'ω eig.':>9} {'ω march':>9} {'Δω':>8} {'Δσ env.':>8} {'Δω env.':>8}"
        )
        lines = [head, "-" * len(head)]
        for r in self.runs:
            es, ew = r.envelope_errors
            lines.append(
                f"{r.label:<18} {r.U_limit:8.2f} {r.U:8.2f} {r.eigenvalue.real:9.4f} "
                f"{r.measured.real:9.4f} {r.sigma_error:8.1e} {r.eigenvalue.imag:9.3f} "
                f"{r.measured.imag:9.3f} {r.omega_error:8.1e} {es:8.1e} {ew:8.1e}"
            )
        lines.append(
            "σ [1/s], ω [rad/s]; Δ relative to the eigenvalue of the descriptor pencil; "
            "'march': matrix pencil on the time series, 'env.': zero crossings + peaks"
        )
        return "\n".join(lines)

    @property
    def max_sigma_error(self) -> float:
        return max(r.sigma_error for r in self.runs)

    @property
    def max_omega_error(self) -> float:
        return max(r.omega_error for r in self.runs)

    def plot(self, axes=None):
        from ..plotting.validation import plot_marching

        return plot_marching(self.runs, axes=axes)


def marching_study(
    configs=("flap", "heave", "dp_08"), margin=0.03, U_range=(1.0, 300.0), n=300, **kw
) -> MarchingStudy:
    """Time marching at ``(1 ∓ margin)`` times the flutter onset of reference configurations.

    For each configuration of :func:`aeroservo.paper.reference.reference_model` the lowest flutter
    onset (``direction = +1``) of :func:`aeroservo.analysis.stability.stability` is taken (undeflected
    flap ≈ 158.9 m/s, heave PD ≈ 75.3 m/s, Δp at ε = -0.8 ≈ 143.4 m/s, the upper end of its
    stable interval) and :func:`march` runs just below and just above it.
    """
    if not 0 < margin < 0.5:
        raise ValueError(f"margin={margin!r} must lie in (0, 0.5)")
    runs = []
    for name in configs:
        model = reference_model(name)
        res = stability(model, U_range, n)
        onset = [c for c in res.crossings if c.kind == "flutter" and c.direction > 0]
        if not onset:
            raise ValueError(f"{name}: no flutter onset in {U_range} m/s")
        c = onset[0]
        for f in (1 - margin, 1 + margin):
            runs.append(march(model, c.U * f, U_limit=c.U, near=c.eigenvalue, **kw))
    return MarchingStudy(runs)
