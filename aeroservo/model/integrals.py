"""Shape integrals of a deformable trailing-edge flap (docs/theory.md §3).

The thin-airfoil loads of a camberline mode shape ``u(ε)`` (Bergami & Gaunaa 2010, eqs.
P.9-P.16; Gaunaa, Risø-R-1478, 2004) need a handful of chordwise integrals of the shape.
Shapes are stored nondimensionally (``aeroservo.model.shapes``): ``ū = u/b`` and its slope
``u_x = dū/dε`` (the paper's ``du/dx``), both zero ahead of the hinge ``ε_hp``.  In these
variables (docs/theory.md §3, every integral over ``ε ∈ [-1, 1]``, in practice over the flap only)::

    H_y    = 2 b ∫ ū  √((1+ε)/(1-ε)) dε      [m]
    H_dydx = 2   ∫ u_x √((1+ε)/(1-ε)) dε
    F_y    = -2π ∫ ū  √(1-ε²) dε              F_dydx = -2π ∫ u_x √(1-ε²) dε
    G_y    = -π  ∫ ū  ε √(1-ε²) dε            G_dydx = -π  ∫ u_x ε √(1-ε²) dε
    f_y(ε_p)    = ∫ ū(ξ)  Λ(ε_p, ξ) dξ         f_dydx(ε_p) = ∫ u_x(ξ) Λ(ε_p, ξ) dξ
    P_yy = ∫ ū f_y dε                         P_xx = ∫ u_x f_dydx dε
    Λ(ε, ξ) = ln[(1 - εξ - √(1-ε²)√(1-ξ²)) / (1 - εξ + √(1-ε²)√(1-ξ²))]
    ∂f_g/∂ε (ε_p) = (2/√(1-ε_p²)) PV ∫ g(ξ) √(1-ξ²) / (ε_p - ξ) dξ

Two evaluations are offered:

* :func:`shape_integrals`, :func:`sensor_integrals` -- exact to rounding for polynomial shapes
  and spectrally (or double-exponentially) accurate for smooth ones (method below);
* :func:`discretized_integrals`, :func:`discretized_sensor_integrals` (defined in
  :mod:`~aeroservo.model.discrete_integrals`) -- the integrals on
  an ``N``-point chord discretization in the manner of the 2010 paper (which needed 500-2000
  points; the exact scheme is not published), for the convergence study of how far such a
  discretization is from the exact values.

Method of the exact evaluation
------------------------------
Substitute ``ε = cos θ``; the flap is ``θ ∈ [0, Θ]`` with ``Θ = arccos ε_hp``, and
``√((1+ε)/(1-ε)) dε → (1 + cos θ) dθ``, ``√(1-ε²) dε → sin²θ dθ``.  The single integrals
then have smooth integrands (trigonometric polynomials for polynomial shapes) on ``[0, Θ]``:
Gauss-Legendre, node count doubled until two rules agree to 1e-14 (split at the samples of a
:class:`~aeroservo.model.shapes.SampledShape`, so spline pieces are integrated exactly).

With ``ε = cos φ``, ``ξ = cos θ`` the kernel is ``Λ = 2 ln|sin((φ-θ)/2) / sin((φ+θ)/2)|``.
Extending ``G(t) = g(cos t) sin t`` oddly to ``t ∈ [-Θ, Θ]`` folds the two logarithms into one::

    f_g(cos φ)      = 2 ∫_{-Θ}^{Θ} G(t) ln|2 sin((φ - t)/2)| dt
    ∂f_g/∂ε(cos φ) = -(1/sin φ) PV ∫_{-Θ}^{Θ} G(t) cot((φ - t)/2) dt
    P_{g1 g2}       = ∫_0^Θ G1(φ) f_{g2}(cos φ) dφ

``G`` is smooth on ``[-Θ, Θ]``, so the only singularity is the logarithm (or the pole) at
``t = φ`` when the sensor is on the flap.  The log integrals are split at ``t = φ`` and
integrated by tanh-sinh (double-exponential) quadrature, which converges like
``exp(-c N / ln N)`` despite logarithmic end-point singularities; node distances to the
singular point are carried exactly (not as differences of rounded abscissae).  The principal
value is done by singularity subtraction: ``G(t) - G(φ)`` (sensor on the flap) or
``G(t) - G(Θ)`` (sensor ahead of the hinge) times the kernel, plus the analytic
``∫_{-Θ}^{Θ} cot((φ-t)/2) dt = 2 ln|sin((φ+Θ)/2) / sin((φ-Θ)/2)|``.  The outer ``P``
integral (whose integrand has ``(Θ-φ) ln(Θ-φ)``-type end behaviour at the hinge) is tanh-sinh
on ``[0, Θ]``.  The tanh-sinh level (step ``2^-level``) is raised until two successive levels
agree to 1e-14.  Several modes on one hinge share the nodes, ``cos``, ``sin`` and kernel
values, so ``n`` modes cost ``n`` evaluations of ``f`` per level, not ``n²/2``; each mode and
each pair still stops at its own level (the digits of the pair alone).
"""

from __future__ import annotations

import collections
import functools
import math
from dataclasses import dataclass

import numpy as np

from .._checks import check_positive
from ..errors import SingularSensorError
from .discrete_integrals import discretized_integrals, discretized_sensor_integrals
from .integral_results import SensorIntegrals, ShapeIntegrals, check_eps_p, check_shape
from .shapes import CombinedShape, SampledShape

__all__ = [
    "ShapeIntegrals",
    "SensorIntegrals",
    "SingularSensorError",
    "shape_integrals",
    "sensor_integrals",
    "discretized_integrals",
    "discretized_sensor_integrals",
    "ModeIntegrals",
    "mode_integrals",
    "mode_sensor_integrals",
]

_GL_START = 64  # first Gauss-Legendre rule for the single integrals
_GL_MAX = 4096
_TS_START = 4  # first tanh-sinh level (step 2**-level)
_TS_MAX = 8
_TOL_SINGLE = 1e-14
_TOL_LOG = 1e-14
_TOL_LOG_SAMPLED = 1e-9  # spline kinks at the samples cap the tanh-sinh accuracy (see below)
_TS_MAX_SAMPLED = 7


def _cached(func):
    """``functools.lru_cache`` on the (hashable) shape; unhashable shapes are just computed."""
    cached = functools.lru_cache(maxsize=256)(func)

    @functools.wraps(func)
    def wrapper(shape, *args):
        try:
            hash(shape)
        except TypeError:
            return func(shape, *args)
        return cached(shape, *args)

    wrapper.cache_clear = cached.cache_clear
    wrapper.cache_info = cached.cache_info
    return wrapper


# --------------------------------------------------------------------------------------------
# Shape values on the flap, in the angle variable
# --------------------------------------------------------------------------------------------


def _flap_g(shape, which, t):
    """``G(t) = g(cos t) sin t`` for ``g = ū`` (which='y') or ``u_x`` (which='x').

    ``t`` lies in ``[-Θ, Θ]`` (on the flap); ``cos t`` is clipped to just aft of the hinge so
    that rounding of ``cos Θ`` never turns a flap value into the zero ahead of the hinge.
    """
    eps = np.maximum(np.cos(t), np.nextafter(shape.eps_hp, 2.0))
    g = shape.u(eps) if which == "y" else shape.du(eps)
    return g * np.sin(t)


def _theta_breaks(shape):
    """Break points in ``θ`` on ``[0, Θ]``: the ends, plus the samples of a SampledShape."""
    theta_hp = math.acos(shape.eps_hp)
    if isinstance(shape, SampledShape):
        br = np.arccos(np.clip(np.asarray(shape.eps, dtype=float), -1.0, 1.0))
        br = np.unique(np.concatenate(([0.0, theta_hp], br)))
        return br[(br >= 0.0) & (br <= theta_hp)]
    return np.array([0.0, theta_hp])


# --------------------------------------------------------------------------------------------
# Quadrature rules
# --------------------------------------------------------------------------------------------


@functools.cache
def _gauss(n):
    x, w = np.polynomial.legendre.leggauss(n)
    x.flags.writeable = False
    w.flags.writeable = False
    return x, w


@functools.cache
def _tanh_sinh(level):
    """Tanh-sinh rule on ``[-1, 1]`` with step ``h = 2^-level``.

    Returns ``(x, 1 + x, 1 - x, w)``; the complements are computed without cancellation
    (``1 ∓ tanh u = e^{∓u}/cosh u``), so distances to the ends are exact to rounding even
    for nodes 1e-25 from an end.  Truncated at ``|k h| = 3.6`` where ``w < 1e-21``.
    """
    h = 2.0**-level
    k = np.arange(-int(round(3.6 / h)), int(round(3.6 / h)) + 1)
    s = k * h
    u = 0.5 * math.pi * np.sinh(s)
    ch = np.cosh(u)
    x = np.tanh(u)
    onep = np.exp(u) / ch
    onem = np.exp(-u) / ch
    w = h * 0.5 * math.pi * np.cosh(s) / ch**2
    out = (x, onep, onem, w)
    for a in out:
        a.flags.writeable = False
    return out


# --------------------------------------------------------------------------------------------
# Single integrals
# --------------------------------------------------------------------------------------------


def _single_integrals_gl(shape, n):
    """``[∫ū w_H, ∫u_x w_H, ∫ū w_F, ∫u_x w_F, ∫ū w_G, ∫u_x w_G]`` with an ``n``-point
    Gauss-Legendre rule per ``θ`` panel; ``w_H = (1 + cos θ)``, ``w_F = sin²θ``,
    ``w_G = cos θ sin²θ`` (the ``dε`` weights after ``ε = cos θ``)."""
    x, w = _gauss(n)
    br = _theta_breaks(shape)
    lo, hi = br[:-1, None], br[1:, None]
    th = (0.5 * (lo + hi) + 0.5 * (hi - lo) * x).ravel()
    wt = (0.5 * (hi - lo) * w).ravel()
    c, s2 = np.cos(th), np.sin(th) ** 2
    eps = np.maximum(c, np.nextafter(shape.eps_hp, 2.0))
    ub, ux = shape.u(eps), shape.du(eps)
    out = []
    for weight in (1.0 + c, s2, c * s2):
        out += [np.dot(wt, ub * weight), np.dot(wt, ux * weight)]
    return np.array(out)


def _single_integrals(shape):
    n = _GL_START
    prev = _single_integrals_gl(shape, n)
    while True:
        n *= 2
        cur = _single_integrals_gl(shape, n)
        scale = max(np.max(np.abs(cur)), 1e-300)
        if np.max(np.abs(cur - prev)) <= _TOL_SINGLE * scale or n >= _GL_MAX:
            return cur
        prev = cur


# --------------------------------------------------------------------------------------------
# Log-kernel integrals: f_g, ∂f_g/∂ε, P
# --------------------------------------------------------------------------------------------


def _log_kernel(d):
    """``ln(2 sin(d/2))`` for the distance ``0 < d = |φ - t| < 2π``."""
    return np.log(2.0 * np.sin(0.5 * d))


def _shape_g(shape, which, eps, sin_t):
    """``G = g(ε) sin t`` from precomputed ``ε = max(cos t, ε_hp+)`` and ``sin t`` (as
    :func:`_flap_g`)."""
    g = shape.u(eps) if which == "y" else shape.du(eps)
    return g * sin_t


_ROWS = 64  # outer nodes per block of the log integrals (bounds the memory)


def _f_many(shapes, whiches, phi, dist_hp, level):
    """``f_g(cos φ) = 2 ∫_{-Θ}^{Θ} G(t) ln(2 sin(|φ-t|/2)) dt`` for each shape and ``g``.

    ``shapes`` share one hinge ``Θ``; ``whiches`` are ``'y'`` (``g = ū``) and/or ``'x'``
    (``u_x``); ``dist_hp`` is ``Θ - φ`` given exactly (positive on the flap, negative ahead
    of the hinge).  On the flap the integral is split at ``t = φ``; each side is tanh-sinh
    with the exact node distance ``d = |φ - t|`` in the kernel.  The nodes, ``cos``, ``sin``
    and kernel values depend on the hinge only, so they are computed once for all shapes,
    in blocks of :data:`_ROWS` outer nodes.  Returns ``(len(shapes), len(whiches), n_φ)``.
    """
    eps_hp = shapes[0].eps_hp
    theta_hp = math.acos(eps_hp)
    lo = np.nextafter(eps_hp, 2.0)
    x, onep, onem, w = _tanh_sinh(level)
    phi = np.asarray(phi, dtype=float)[:, None]
    dist_hp = np.asarray(dist_hp, dtype=float)[:, None]
    out = np.empty((len(shapes), len(whiches), phi.shape[0]))
    on = np.flatnonzero(dist_hp[:, 0] > 0.0)
    for start in range(0, on.size, _ROWS):
        rows = on[start : start + _ROWS]
        p, dh = phi[rows], dist_hp[rows]
        # left [-Θ, φ]: length L = Θ + φ = 2Θ - dh, d = L (1 - x)/2, t = φ - d;
        # right [φ, Θ]: length dh, d = dh (1 + x)/2, t = φ + d
        L = 2.0 * theta_hp - dh
        d_left, d_right = 0.5 * L * onem, 0.5 * dh * onep
        sides = [
            (0.5 * length * w, np.maximum(np.cos(t), lo), np.sin(t), _log_kernel(d))
            for length, d, t in ((L, d_left, p - d_left), (dh, d_right, p + d_right))
        ]
        for i, shape in enumerate(shapes):
            for j, which in enumerate(whiches):
                (a1, e1, s1, k1), (a2, e2, s2, k2) = sides
                total = (a1 * _shape_g(shape, which, e1, s1) * k1).sum(1)
                total += (a2 * _shape_g(shape, which, e2, s2) * k2).sum(1)
                out[i, j, rows] = 2.0 * total
    off = np.flatnonzero(~(dist_hp[:, 0] > 0.0))
    if off.size:
        dh = -dist_hp[off]
        t = theta_hp * x
        d = dh + theta_hp * onem  # φ - t, exact near the hinge
        tw, kern = theta_hp * w, _log_kernel(d)
        e, st = np.maximum(np.cos(t), lo), np.sin(t)
        for i, shape in enumerate(shapes):
            for j, which in enumerate(whiches):
                out[i, j, off] = 2.0 * (tw * _shape_g(shape, which, e, st) * kern).sum(1)
    return out


def _f_angle(shape, which, phi, dist_hp, level):
    """``f_g(cos φ)`` of one shape for an array of ``φ`` (:func:`_f_many`)."""
    return _f_many((shape,), (which,), phi, dist_hp, level)[0, 0]


def _df_angle(shape, which, phi, dist_hp, level):
    """``∂f_g/∂ε(cos φ) = -(1/sin φ) PV ∫_{-Θ}^{Θ} G(t) cot((φ-t)/2) dt`` (scalar ``φ``).

    Singularity subtraction of ``G(φ)`` (sensor on the flap, integral split at ``t = φ``) or of
    ``G(Θ)`` (sensor ahead of the hinge), plus the analytic
    ``∫ cot((φ-t)/2) dt = 2 ln|sin((φ+Θ)/2) / sin((φ-Θ)/2)|``.
    """
    theta_hp = math.acos(shape.eps_hp)
    x, onep, onem, w = _tanh_sinh(level)
    if dist_hp > 0.0:  # on the flap: PV
        G0 = float(_flap_g(shape, which, np.array([phi]))[0])
        L = 2.0 * theta_hp - dist_hp
        d = 0.5 * L * onem
        val = np.sum(0.5 * L * w * (_flap_g(shape, which, phi - d) - G0) / np.tan(0.5 * d))
        d = 0.5 * dist_hp * onep
        val -= np.sum(0.5 * dist_hp * w * (_flap_g(shape, which, phi + d) - G0) / np.tan(0.5 * d))
        if G0 != 0.0:
            val += 2.0 * G0 * math.log(math.sin(0.5 * (phi + theta_hp)) / math.sin(0.5 * dist_hp))
    else:  # ahead of the hinge: regular
        dh = -dist_hp
        # G(Θ) = g(ε_hp+) sin Θ is nonzero only for the slope of a kinked shape
        kink = which == "x" and shape.kinked
        GT = float(_flap_g(shape, which, np.array([theta_hp]))[0]) if kink else 0.0
        t = theta_hp * x
        d = dh + theta_hp * onem  # φ - t
        val = np.sum(theta_hp * w * (_flap_g(shape, which, t) - GT) / np.tan(0.5 * d))
        if GT != 0.0:
            val += 2.0 * GT * math.log(math.sin(0.5 * (phi + theta_hp)) / math.sin(0.5 * dh))
    return -val / math.sin(phi)


def _P_level(shape, level):
    """``[P_yy, P_xx, P_yx, P_xy]`` with ``P_{g1 g2} = ∫_0^Θ G1(φ) f_{g2}(cos φ) dφ``."""
    return _P_levels((shape,), level)[0]


def _P_levels(shapes, level):
    """:func:`_P_level` of shapes sharing one hinge, ``(n, 4)``: the outer nodes and the
    kernel are computed once (the pair rule of :func:`_cross_panels` with ``Θ_l = Θ_k``)."""
    theta_hp = math.acos(shapes[0].eps_hp)
    panels = _cross_panels(theta_hp, theta_hp, level)
    f = _f_many(shapes, "yx", panels[0][0], panels[0][1], level)
    return np.array(
        [
            _pair_value(
                panels,
                [(_flap_g(sh, "y", panels[0][0]), _flap_g(sh, "x", panels[0][0]))],
                [(f[i, 0], f[i, 1])],
            )
            for i, sh in enumerate(shapes)
        ]
    )


def _converge_many(keys, evaluate, sampled):
    """Per key, :func:`_converged`'s level loop, all keys at once.

    ``evaluate(level, active)`` returns ``{key: value}`` for the still active keys (so the
    work shared between keys is done once per level); ``sampled(key)`` says whether the key
    involves a :class:`~aeroservo.model.shapes.SampledShape` (tolerance 1e-9, level <= 7).
    Each key stops at its own level, as it would alone.
    """
    out, prev, active = {}, {}, list(keys)
    for level in range(_TS_START, _TS_MAX + 1):
        values = evaluate(level, active)
        still = []
        for key in active:
            cur = values[key]
            tol = _TOL_LOG_SAMPLED if sampled(key) else _TOL_LOG
            max_level = _TS_MAX_SAMPLED if sampled(key) else _TS_MAX
            if level > _TS_START and (
                np.max(np.abs(cur - prev[key])) <= tol * max(np.max(np.abs(cur)), 1e-300)
                or level >= max_level
            ):
                out[key] = cur
            else:
                prev[key] = cur
                still.append(key)
        active = still
        if not active:
            break
    return out


def _converged(shape, func):
    """Run ``func(level)`` at increasing tanh-sinh levels until two agree to the tolerance.

    The tolerance is 1e-14 relative, except for a :class:`~aeroservo.model.shapes.SampledShape`:
    the log-kernel integrals are not split at its samples, where the spline's ``u_x`` has
    kinks, so tanh-sinh converges only algebraically there; it stops at 1e-9 (level <= 7),
    which is about the interpolation error of a spline through ~100 samples anyway.
    """
    sampled = isinstance(shape, SampledShape)
    return _converge_many([0], lambda level, _: {0: func(level)}, lambda _: sampled)[0]


# --------------------------------------------------------------------------------------------
# Public: exact integrals
# --------------------------------------------------------------------------------------------


def _nondimensional_uncached(shapes):
    """``[(single integrals, [P_yy, P_xx])]`` of shapes sharing one hinge (the ``P`` of all
    of them at once, each converged at its own level)."""

    def evaluate(level, active):
        return dict(zip(active, _P_levels([shapes[i] for i in active], level)[:, :2]))

    P = _converge_many(range(len(shapes)), evaluate, lambda i: isinstance(shapes[i], SampledShape))
    return [(_single_integrals(sh), P[i]) for i, sh in enumerate(shapes)]


#: Nondimensional integrals by (hashable, frozen) shape, oldest first; at most 512 shapes.
_ND_CACHE = collections.OrderedDict()
_ND_MAX = 512


def _nondimensional_many(shapes):
    """:func:`_nondimensional` of several shapes; those not cached are computed together,
    grouped by hinge (:func:`_nondimensional_uncached`)."""
    found, todo = {}, {}
    for i, sh in enumerate(shapes):
        try:
            hit = _ND_CACHE.get(sh)
        except TypeError:  # unhashable: computed, not kept
            hit = None
        if hit is not None:
            found[i] = hit
        else:
            todo.setdefault(sh.eps_hp, []).append(i)
    for group in todo.values():
        for i, value in zip(group, _nondimensional_uncached([shapes[i] for i in group])):
            found[i] = value
            try:
                _ND_CACHE[shapes[i]] = value
            except TypeError:
                continue
            while len(_ND_CACHE) > _ND_MAX:
                _ND_CACHE.popitem(last=False)
    return [found[i] for i in range(len(shapes))]


def _nondimensional(shape):
    """``(single integrals, [P_yy, P_xx])`` of one shape, cached."""
    return _nondimensional_many([shape])[0]


def shape_integrals(shape, b) -> ShapeIntegrals:
    """The shape integrals of ``shape`` for half chord ``b`` (docs/theory.md §3), exactly.

    Parameters
    ----------
    shape : aeroservo.model.shapes.ModeShape
        The flap mode shape ``ū = u/b`` per unit flap coordinate.
    b : float
        Half chord [m], ``> 0``; only ``H_y`` (in metres) depends on it.

    Returns
    -------
    ShapeIntegrals

    Notes
    -----
    Rounding-level accuracy for polynomial shapes (about 1e-14 relative, 1e-13 for the
    ``P`` integrals), spectral for smooth :class:`~aeroservo.model.shapes.FunctionShape`; a
    :class:`~aeroservo.model.shapes.SampledShape` spline is integrated exactly in the single
    integrals and to the spline's own (algebraic) smoothness in ``P``.  Method: see the module
    docstring.  Results are cached on the (hashable, frozen) shape.
    """
    check_shape(shape)
    check_positive("b", b)
    if isinstance(shape, CombinedShape):  # by linearity from its parts
        mi = mode_integrals([shape], b)
        return ShapeIntegrals(
            **{f: float(getattr(mi, f)[0]) for f in _SINGLE_FIELDS},
            P_yy=float(mi.P_yy[0, 0]),
            P_xx=float(mi.P_xx[0, 0]),
        )
    (Hy, Hx, Fy, Fx, Gy, Gx), (Pyy, Pxx) = _nondimensional(shape)
    return ShapeIntegrals(
        H_y=float(2.0 * b * Hy),
        H_dydx=float(2.0 * Hx),
        F_dydx=float(-2.0 * math.pi * Fx),
        F_y=float(-2.0 * math.pi * Fy),
        G_dydx=float(-math.pi * Gx),
        G_y=float(-math.pi * Gy),
        P_yy=float(Pyy),
        P_xx=float(Pxx),
    )


@_cached
def _sensor(shape, eps_p):
    phi = math.acos(eps_p)
    theta_hp = math.acos(shape.eps_hp)
    dist = theta_hp - phi

    def f_both(level):
        return np.concatenate(
            [_f_angle(shape, "y", [phi], [dist], level), _f_angle(shape, "x", [phi], [dist], level)]
        )

    def df_both(level):
        return np.array(
            [_df_angle(shape, "y", phi, dist, level), _df_angle(shape, "x", phi, dist, level)]
        )

    fy, fx = _converged(shape, f_both)
    dfy, dfx = _converged(shape, df_both)
    return SensorIntegrals(
        eps_p=eps_p, f_y=float(fy), f_dydx=float(fx), df_y=float(dfy), df_dydx=float(dfx)
    )


def sensor_integrals(shape, eps_p) -> SensorIntegrals:
    """Sensor integrals ``f_y, f_dydx, ∂f_y/∂ε, ∂f_dydx/∂ε`` at ``ε_p`` (docs/theory.md §3).

    Parameters
    ----------
    shape : aeroservo.model.shapes.ModeShape
    eps_p : float
        Sensor position in half chords from mid-chord, ``-1 < ε_p < 1`` (the ``1/√(1-ε_p²)``
        of the derivative is singular at the edges).  Sensors on the flap are allowed (the
        derivative is then a Cauchy principal value).

    Returns
    -------
    SensorIntegrals

    Raises
    ------
    ValueError
        If ``ε_p`` is not inside ``(-1, 1)``.
    SingularSensorError
        (a ``ValueError``) if the shape is kinked and ``|ε_p - ε_hp| <= 1e-9``: ``∂f_dydx/∂ε``
        is logarithmically infinite at the hinge of a shape whose slope jumps there.

    Notes
    -----
    ``∂f_g/∂ε`` is evaluated from ``-(1/sin φ) PV ∫ G(t) cot((φ-t)/2) dt`` (module
    docstring), which equals the docs/theory.md formula
    ``(2/√(1-ε_p²)) PV ∫ g √(1-ξ²)/(ε_p-ξ) dξ`` (identity
    ``cot((φ-θ)/2) - cot((φ+θ)/2) = 2 sin θ / (cos θ - cos φ)``); the test suite checks both
    forms against finite differences of ``f_g``.
    """
    check_shape(shape)
    eps_p = check_eps_p(shape, eps_p)
    if isinstance(shape, CombinedShape):  # by linearity from its parts
        si = mode_sensor_integrals([shape], eps_p)
        return SensorIntegrals(
            eps_p, float(si.f_y[0]), float(si.f_dydx[0]), float(si.df_y[0]), float(si.df_dydx[0])
        )
    return _sensor(shape, eps_p)


# --------------------------------------------------------------------------------------------
# Several modes: cross integrals
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ModeIntegrals:
    """The shape integrals of several flap modes (docs/theory.md §3), per unit ``β_j``.

    Attributes
    ----------
    H_y, H_dydx, F_dydx, F_y, G_dydx, G_y : ndarray, shape (n,)
        One value per mode, as in :class:`ShapeIntegrals`.
    P_yy, P_xx : ndarray, shape (n, n)
        ``P_yy[i, j] = ∫ ū_i f_{y,j} dε``, ``P_xx[i, j] = ∫ u_{x,i} f_{dydx,j} dε``
        (symmetric: the kernel ``Λ`` is).
    Q : ndarray, shape (n, n)
        ``∫ ū_i f_{dydx,j} dε - ∫ u_{x,i} f_{y,j} dε``, antisymmetric (zero for one mode); it
        is the cross-mode rate term of the generalized forces.
    """

    H_y: np.ndarray
    H_dydx: np.ndarray
    F_dydx: np.ndarray
    F_y: np.ndarray
    G_dydx: np.ndarray
    G_y: np.ndarray
    P_yy: np.ndarray
    P_xx: np.ndarray
    Q: np.ndarray

    @property
    def n(self) -> int:
        return self.H_y.size

    @classmethod
    def from_single(cls, I: ShapeIntegrals) -> ModeIntegrals:
        """The one-mode integrals as ``(1,)`` and ``(1, 1)`` arrays."""
        v = {f: np.array([getattr(I, f)]) for f in ("H_y", "H_dydx", "F_dydx", "F_y")}
        v.update({f: np.array([getattr(I, f)]) for f in ("G_dydx", "G_y")})
        return cls(**v, P_yy=np.array([[I.P_yy]]), P_xx=np.array([[I.P_xx]]), Q=np.zeros((1, 1)))


def _parts(shape, coef=1.0):
    """``[(c_k, base_k)]``: a :class:`CombinedShape` expanded into its (recursive) parts."""
    if isinstance(shape, CombinedShape):
        return [p for c, s in shape.terms for p in _parts(s, coef * c)]
    return [(coef, shape)]


def _bases(shapes):
    """Distinct base shapes and the ``(n_modes, n_bases)`` combination matrix."""
    bases, rows = [], []
    for shape in shapes:
        check_shape(shape)
        row = {}
        for c, base in _parts(shape):
            k = next((i for i, o in enumerate(bases) if o is base or o == base), None)
            if k is None:
                bases.append(base)
                k = len(bases) - 1
            row[k] = row.get(k, 0.0) + c
        rows.append(row)
    T = np.zeros((len(shapes), len(bases)))
    for i, row in enumerate(rows):
        for k, c in row.items():
            T[i, k] = c
    return bases, T


def _cross_panels(tk, tl, level):
    """Outer nodes ``(φ, Θ_l - φ, weight)`` of the pair integral on ``[0, Θ_k]``, by panel.

    The outer integral is split at the inner hinge ``Θ_l`` when it lies on the outer flap
    (where ``f_l`` has its logarithmic point), with the distance ``Θ_l - φ`` carried exactly.
    The nodes depend on the two hinges only, so every pair of modes with these hinges
    shares them (and each inner mode's ``f`` at them).
    """
    x, onep, onem, w = _tanh_sinh(level)
    if tl >= tk:
        dist = 0.5 * tk * onem if tl == tk else tl - 0.5 * tk * onep
        return [(0.5 * tk * onep, dist, 0.5 * tk * w)]
    L = tk - tl
    return [
        (0.5 * tl * onep, 0.5 * tl * onem, 0.5 * tl * w),
        (tl + 0.5 * L * onep, -0.5 * L * onep, 0.5 * L * w),
    ]


def _pair_value(panels, g, f):
    """``[P_yy, P_xx, P_yx, P_xy]`` of one pair from the outer mode's ``G`` and the inner
    mode's ``f`` at the shared nodes (``P_{g1 g2} = ∫_0^{Θ_k} G1_k(φ) f_{g2, l}(cos φ) dφ``)."""
    out = np.zeros(4)
    for (_, _, wt), (Gy, Gx), (fy, fx) in zip(panels, g, f):
        out += [wt @ (Gy * fy), wt @ (Gx * fx), wt @ (Gy * fx), wt @ (Gx * fy)]
    return out


def _cross_group(bases, tk, tl, pairs):
    """``{(k, l): [P_yy, P_xx, P_yx, P_xy]}`` of the pairs (outer ``k``, inner ``l``) whose
    hinges are ``Θ_k = tk``, ``Θ_l = tl``.

    Each inner mode's ``f`` and each outer mode's ``G`` is evaluated once per tanh-sinh level
    for all pairs (the cost grows with the number of modes, not of pairs); each pair stops at
    its own level (:func:`_converge_many`).
    """

    def evaluate(level, active):
        panels = _cross_panels(tk, tl, level)
        inner = sorted({l for _, l in active})
        fs = [_f_many([bases[l] for l in inner], "yx", phi, d, level) for phi, d, _ in panels]
        f = {l: [(fp[i, 0], fp[i, 1]) for fp in fs] for i, l in enumerate(inner)}
        g = {
            k: [(_flap_g(bases[k], "y", phi), _flap_g(bases[k], "x", phi)) for phi, _, _ in panels]
            for k in sorted({k for k, _ in active})
        }
        return {(k, l): _pair_value(panels, g[k], f[l]) for k, l in active}

    def sampled(pair):
        return any(isinstance(bases[i], SampledShape) for i in pair)

    return _converge_many(pairs, evaluate, sampled)


def _cross_uncached(bases):
    """The cross integrals of every pair ``k < l`` of ``bases``: ``(4, nb, nb)`` with
    ``[P_yy, P_xx, P_yx, P_xy][k, l]`` (outer mode ``k``) above the diagonal, zeros elsewhere.
    Pairs are grouped by their two hinges (:func:`_cross_group`)."""
    nb = len(bases)
    theta = [math.acos(s.eps_hp) for s in bases]
    groups = {}
    for k in range(nb):
        for l in range(k + 1, nb):
            groups.setdefault((theta[k], theta[l]), []).append((k, l))
    out = np.zeros((4, nb, nb))
    for (tk, tl), pairs in groups.items():
        for (k, l), v in _cross_group(bases, tk, tl, pairs).items():
            out[:, k, l] = v
    out.flags.writeable = False
    return out


_cross_cached = functools.lru_cache(maxsize=32)(_cross_uncached)


def _cross_all(bases):
    """:func:`_cross_uncached`, kept per (hashable) tuple of shapes: a sweep shares them."""
    bases = tuple(bases)
    try:
        hash(bases)
    except TypeError:
        return _cross_uncached(bases)
    return _cross_cached(bases)


def _cross(sk, sl):
    """``[P_yy, P_xx, P_yx, P_xy]`` of one pair (outer ``sk``, inner ``sl``)."""
    return _cross_all((sk, sl))[:, 0, 1]


def mode_integrals(shapes, b) -> ModeIntegrals:
    """The shape integrals of several modes, with their cross terms (docs/theory.md §3).

    Each mode's own integrals are :func:`shape_integrals` (the same digits as one mode);
    the cross ``P`` integrals are evaluated like the self ones, with the outer integral split
    at the other mode's hinge.  :class:`~aeroservo.model.shapes.CombinedShape` modes are
    expanded into their parts (linearity), so a split flap is integrated exactly.

    Parameters
    ----------
    shapes : sequence of ModeShape
    b : float
        Half chord [m].
    """
    check_positive("b", b)
    shapes = tuple(shapes)
    bases, T = _bases(shapes)
    nb = len(bases)
    _nondimensional_many(bases)  # the bases' own integrals, computed together (cached)
    single = np.array(
        [[getattr(shape_integrals(s, b), f) for f in _SINGLE_FIELDS] for s in bases]
    )  # (nb, 6)
    yy, xx, yx, xy = _cross_all(bases) if nb > 1 else np.zeros((4, nb, nb))
    Pyy, Pxx, Q = yy + yy.T, xx + xx.T, (yx - xy) - (yx - xy).T
    for k, sk in enumerate(bases):
        I = shape_integrals(sk, b)
        Pyy[k, k], Pxx[k, k] = I.P_yy, I.P_xx
    if nb == len(shapes) and np.array_equal(T, np.eye(nb)):
        vals = single.T
        P = (Pyy, Pxx, Q)
    else:
        vals = (T @ single).T
        P = tuple(T @ X @ T.T for X in (Pyy, Pxx, Q))
    return ModeIntegrals(*[np.array(v) for v in vals], P_yy=P[0], P_xx=P[1], Q=P[2])


_SINGLE_FIELDS = ("H_y", "H_dydx", "F_dydx", "F_y", "G_dydx", "G_y")


def mode_sensor_integrals(shapes, eps_p) -> SensorIntegrals:
    """:class:`SensorIntegrals` of several modes at ``ε_p``: fields are arrays ``(n,)``.

    Parameters
    ----------
    shapes : sequence of ModeShape
        The flap mode shapes.
    eps_p : float
        Pressure sensor point (half chords from mid-chord), inside the chord.

    Returns
    -------
    SensorIntegrals
        ``f_y, f_dydx`` and their ``ε``-derivatives (T.26) at ``ε_p``, one entry per mode.
    """
    bases, T = _bases(tuple(shapes))
    vals = np.array(
        [
            [getattr(sensor_integrals(s, eps_p), f) for f in ("f_y", "f_dydx", "df_y", "df_dydx")]
            for s in bases
        ]
    )
    v = T @ vals
    return SensorIntegrals(float(eps_p), v[:, 0], v[:, 1], v[:, 2], v[:, 3])
