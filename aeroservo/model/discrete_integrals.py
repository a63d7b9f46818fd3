"""The shape integrals on the paper's ``N``-point chord discretization (docs/theory.md §3).

The 2010 paper evaluated the integrals of :mod:`aeroservo.model.integrals` on 500-2000
chord points; :func:`discretized_integrals` and :func:`discretized_sensor_integrals`
reconstruct such a discretization (the scheme is not published) for the convergence study
of how far it is from the exact values of :func:`~aeroservo.model.integrals.shape_integrals`
and :func:`~aeroservo.model.integrals.sensor_integrals`.  Both are also importable from
:mod:`aeroservo.model.integrals`.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import check_positive
from .integral_results import SensorIntegrals, ShapeIntegrals, check_eps_p, check_shape

__all__ = ["discretized_integrals", "discretized_sensor_integrals"]


def _log_model_panel(eps, lo, hi):
    """``∫_lo^hi [2 ln|ξ - ε| - 2 ln(2(1-ε²))] dξ`` for ``lo <= ε <= hi`` (self-panel of Λ)."""

    def F(z):
        return z * np.log(z) - z if z > 0.0 else 0.0

    return 2.0 * (F(hi - eps) + F(eps - lo)) - 2.0 * (hi - lo) * math.log(2.0 * (1.0 - eps * eps))


def _kernel(eps, xi):
    """``Λ(ε, ξ)`` (docs/theory.md §3), broadcasting; ``-inf`` at ``ξ = ε``."""
    a = 1.0 - eps * xi
    r = np.sqrt(1.0 - eps * eps) * np.sqrt(1.0 - xi * xi)
    # (a - r)(a + r) = (ε - ξ)²: no cancellation in the numerator near ξ = ε
    return 2.0 * np.log(np.abs(eps - xi)) - 2.0 * np.log(a + r)


def _panels(n_points):
    if not (isinstance(n_points, (int, np.integer)) and n_points >= 2):
        raise ValueError(f"n_points must be an integer >= 2, got {n_points!r}")
    n = int(n_points)
    delta = 2.0 / n
    centres = -1.0 + delta * (np.arange(n) + 0.5)
    return centres, delta


def discretized_integrals(shape, b, n_points) -> ShapeIntegrals:
    """The shape integrals on an ``N``-point chord discretization (the paper's way).

    Scheme (a plausible reconstruction of what the 2010 paper did; it states only that 500-2000
    chord points were needed): the chord ``[-1, 1]`` is cut into ``N = n_points`` equal panels
    of width ``Δ = 2/N`` with collocation points at the panel centres ``ε_i`` (the midpoint
    rule, which never samples the ``1/√(1∓ε)`` end singularities).  ``ū`` and ``u_x`` are taken
    at the centres, so a hinge inside a panel is not resolved.

    * single integrals: ``Σ_i g(ε_i) W_i`` with the weights ``√((1+ε)/(1-ε))``,
      ``√(1-ε²)``, ``ε√(1-ε²)`` of docs/theory.md §3 integrated exactly over each panel
      (product midpoint rule, so that the trailing-edge ``1/√(1-ε)`` singularity is
      integrated, not sampled: antiderivatives ``arcsin ε - √(1-ε²)``,
      ``(ε√(1-ε²) + arcsin ε)/2`` and ``-(1-ε²)^{3/2}/3``);
    * ``P = Σ_i Σ_j g1(ε_i) g2(ε_j) K_ij`` with ``K_ij = Δ² Λ(ε_i, ε_j)`` off the diagonal and,
      on the (log-singular) diagonal, ``K_ii = Δ ∫_panel [2 ln|ξ-ε_i| - 2 ln(2(1-ε_i²))] dξ =
      Δ² [2 ln(Δ/2) - 2 - 2 ln(2(1-ε_i²))]``: the local logarithmic model of ``Λ`` integrated
      analytically over the self-panel (``Λ(ε, ξ) → 2 ln|ξ-ε| - 2 ln(2(1-ε²))`` as ``ξ → ε``).

    Parameters
    ----------
    shape : ModeShape
    b : float
        Half chord [m], > 0.
    n_points : int
        Number of chord points ``N`` (the paper: 50 ... 2000).

    Returns
    -------
    ShapeIntegrals
    """
    check_shape(shape)
    check_positive("b", b)
    e, delta = _panels(n_points)
    ub, ux = shape.u(e), shape.du(e)
    edges = np.clip(np.r_[e - 0.5 * delta, 1.0], -1.0, 1.0)
    root = np.sqrt(1.0 - edges**2)
    wH = np.diff(np.arcsin(edges) - root)
    wF = np.diff(0.5 * (edges * root + np.arcsin(edges)))
    wG = np.diff(-(root**3) / 3.0)
    on = e > shape.eps_hp
    ef, ubf, uxf = e[on], ub[on], ux[on]
    with np.errstate(divide="ignore"):  # the diagonal is -inf; replaced below
        K = _kernel(ef[:, None], ef[None, :])
    np.fill_diagonal(K, 2.0 * math.log(0.5 * delta) - 2.0 - 2.0 * np.log(2.0 * (1.0 - ef * ef)))
    K *= delta * delta
    return ShapeIntegrals(
        H_y=float(2.0 * b * ub @ wH),
        H_dydx=float(2.0 * ux @ wH),
        F_dydx=float(-2.0 * math.pi * ux @ wF),
        F_y=float(-2.0 * math.pi * ub @ wF),
        G_dydx=float(-math.pi * ux @ wG),
        G_y=float(-math.pi * ub @ wG),
        P_yy=float(ubf @ K @ ubf),
        P_xx=float(uxf @ K @ uxf),
    )


def discretized_sensor_integrals(shape, eps_p, n_points) -> SensorIntegrals:
    """Sensor integrals on the ``N``-point chord discretization (the paper's way).

    Same panels and centres ``ε_j`` as :func:`discretized_integrals`, ``g = ū`` or ``u_x``:

    * ``f_g(ε_p) = Σ_j g(ε_j) Λ(ε_p, ε_j) Δ``, except that for the panel ``j*`` whose centre
      is nearest to ``ε_p`` the analytic integral of the local log model
      ``2 ln|ξ-ε_p| - 2 ln(2(1-ε_p²))`` over the panel replaces ``Λ Δ``;
    * ``∂f_g/∂ε = (2/√(1-ε_p²)) PV ∫ h(ξ)/(ε_p-ξ) dξ``, ``h = g √(1-ξ²)``, by singularity
      subtraction over the flap ``[ε_hp, 1]``:
      ``Σ_{j on flap, j ≠ j*} (h_j - h(ε_p)) Δ/(ε_p - ε_j) + h(ε_p) ln|(ε_p - ε_hp)/(ε_p - 1)|``
      (``h(ε_p) = 0`` off the flap, where it is a plain midpoint sum).

    Parameters
    ----------
    shape : ModeShape
    eps_p : float
        ``-1 < ε_p < 1``; for a kinked shape not within 1e-9 of the hinge.
    n_points : int

    Returns
    -------
    SensorIntegrals
    """
    check_shape(shape)
    eps_p = check_eps_p(shape, eps_p)
    e, delta = _panels(n_points)
    ub, ux = shape.u(e), shape.du(e)
    with np.errstate(divide="ignore"):  # a centre at eps_p: replaced below
        lam = _kernel(eps_p, e) * delta
    j = int(np.argmin(np.abs(e - eps_p)))  # the (log-singular) self panel
    lo, hi = e[j] - 0.5 * delta, e[j] + 0.5 * delta
    lam[j] = _log_model_panel(min(max(eps_p, lo), hi), lo, hi)
    on = e > shape.eps_hp  # flap panels, without the self panel
    on[j] = False
    c = np.zeros_like(e)
    c[on] = delta / (eps_p - e[on])  # midpoint weights of 1/(eps_p - xi)
    s = math.sqrt(1.0 - eps_p * eps_p)
    log_term = math.log(abs((eps_p - shape.eps_hp) / (eps_p - 1.0)))
    df = []
    for g, g_p in ((ub, shape.u(np.array([eps_p]))[0]), (ux, shape.du(np.array([eps_p]))[0])):
        h, h_p = g * np.sqrt(1.0 - e * e), g_p * s  # h_p = 0 off the flap
        pv = c @ (h - h_p) + (h_p * log_term if h_p != 0.0 else 0.0)
        df.append(2.0 / s * pv)
    return SensorIntegrals(
        eps_p=eps_p,
        f_y=float(ub @ lam),
        f_dydx=float(ux @ lam),
        df_y=float(df[0]),
        df_dydx=float(df[1]),
    )
