"""Tests of aeroservo.model.integrals (docs/theory.md §3).

Every reference number comes from an independent source: Theodorsen's closed-form
T-functions (NACA 496, docs/theory.md §9), scipy's QUADPACK with algebraic / Cauchy weight
functions on the original variable ``ε``, nested adaptive quadrature for the log kernel, and
finite differences.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad

from aeroservo.model import integrals as I
from aeroservo.model.integrals import (
    SensorIntegrals,
    ShapeIntegrals,
    SingularSensorError,
    discretized_integrals,
    discretized_sensor_integrals,
    mode_integrals,
    sensor_integrals,
    shape_integrals,
)
from aeroservo.model.shapes import (
    FunctionShape,
    PolynomialShape,
    SampledShape,
    cubic_flap,
    hinged_flap,
)

SHAPE_FIELDS = ("H_y", "H_dydx", "F_dydx", "F_y", "G_dydx", "G_y", "P_yy", "P_xx")
SENSOR_FIELDS = ("f_y", "f_dydx", "df_y", "df_dydx")

try:  # the package's own module, if present
    from aeroservo.paper.theodorsen import T_functions as _package_T
except ImportError:  # pragma: no cover - depends on the other module
    _package_T = None


def T_functions(c):
    """Theodorsen's T-functions (docs/theory.md §9); the package's module when it exists."""
    if _package_T is not None:
        return _package_T(0.0, c)
    s, th = math.sqrt(1 - c * c), math.acos(c)

    class T:
        T1 = -s * (2 + c * c) / 3 + c * th
        T3 = (
            -(1 / 8 + c * c) * th**2
            + c * s * th * (7 + 2 * c * c) / 4
            - (1 - c * c) * (5 * c * c + 4) / 8
        )
        T4 = -th + c * s
        T5 = -(1 - c * c) - th**2 + 2 * c * s * th
        T7 = -(1 / 8 + c * c) * th + c * s * (7 + 2 * c * c) / 8
        T10 = s + th
        T11 = th * (1 - 2 * c) + s * (2 - c)

    return T


def close(a, b, rtol, atol=0.0):
    return abs(a - b) <= rtol * abs(b) + atol


def Lam(e, x):
    """Λ(ε, ξ) of docs/theory.md §3, with the numerator (a - r) = (ε-ξ)²/(a + r) (no cancellation)."""
    a = 1.0 - e * x
    r = math.sqrt(1.0 - e * e) * math.sqrt(1.0 - x * x)
    return math.log((e - x) ** 2 / (a + r) ** 2)


def g_fun(shape, which):
    """Scalar ``ū`` or ``u_x``; pure-Python Horner for polynomial shapes (fast in quad)."""
    p = shape.polynomial()
    if p is None:
        f = shape.u if which == "y" else shape.du
        return lambda x: float(f(np.array([x]))[0])
    c = [float(v) for v in (p if which == "y" else np.polynomial.polynomial.polyder(p))][::-1]
    hp = shape.eps_hp

    def g(x):
        if x <= hp:
            return 0.0
        z, acc = x - hp, 0.0
        for ck in c:
            acc = acc * z + ck
        return acc

    return g


def quad_f(shape, which, eps_p, tol=1e-12):
    """f_g(ε_p) = ∫ g Λ(ε_p, ·) dξ by adaptive QUADPACK, break point at the log singularity."""
    g = g_fun(shape, which)
    pts = [eps_p] if shape.eps_hp < eps_p < 1 else None
    return quad(
        lambda x: g(x) * Lam(eps_p, x),
        shape.eps_hp,
        1.0,
        points=pts,
        limit=400,
        epsabs=tol * 1e-2,
        epsrel=tol,
    )[0]


def quad_df(shape, which, eps_p):
    """Spec formula (2/√(1-ε_p²)) PV∫ g √(1-ξ²)/(ε_p-ξ) dξ by QUADPACK's Cauchy weight."""
    g = g_fun(shape, which)
    h = lambda x: g(x) * math.sqrt(1.0 - x * x)  # noqa: E731
    if shape.eps_hp < eps_p < 1.0:
        pv = -quad(
            h, shape.eps_hp, 1.0, weight="cauchy", wvar=eps_p, limit=400, epsabs=1e-13, epsrel=1e-11
        )[0]
    else:
        pv = quad(
            lambda x: h(x) / (eps_p - x), shape.eps_hp, 1.0, limit=400, epsabs=1e-13, epsrel=1e-11
        )[0]
    return 2.0 / math.sqrt(1.0 - eps_p**2) * pv


# --------------------------------------------------------------------------------------------
# Rigid hinged flap -> Theodorsen
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("c", [0.6, 0.0, -0.3, 0.8, 0.95, -0.9])
def test_rigid_flap_reduces_to_theodorsen(c):
    b = 0.7
    I_ = shape_integrals(hinged_flap(c), b)
    T = T_functions(c)
    ref = dict(
        H_y=-b * T.T11,
        H_dydx=-2 * T.T10,
        F_y=-math.pi * T.T1,
        F_dydx=-math.pi * T.T4,
        G_y=-math.pi * (T.T7 + c * T.T1),
        G_dydx=math.pi / 3 * (1 - c * c) ** 1.5,
        P_xx=T.T5,
        P_yy=T.T3,
    )
    for k, v in ref.items():
        assert close(getattr(I_, k), v, 1e-12, 1e-13), (k, getattr(I_, k), v)


def test_theodorsen_values_of_validation_md():
    """The fallback closed forms reproduce docs/theory.md §9's printed numbers (c = 0.6)."""
    T = T_functions(0.6)
    for name, v in (("T1", -0.0729562), ("T4", -0.4472952), ("T10", 1.7272952), ("T11", 0.9345410)):
        assert abs(getattr(T, name) - v) < 6e-8


def test_degree_units_scale_linearly():
    r, d = shape_integrals(hinged_flap(0.6), 1.0), shape_integrals(hinged_flap(0.6, "deg"), 1.0)
    k = math.pi / 180
    for f in ("H_y", "H_dydx", "F_dydx", "F_y", "G_dydx", "G_y"):
        assert close(getattr(d, f), k * getattr(r, f), 1e-14)
    for f in ("P_yy", "P_xx"):
        assert close(getattr(d, f), k * k * getattr(r, f), 1e-13)


# --------------------------------------------------------------------------------------------
# Polynomial shapes: single integrals against QUADPACK with algebraic weights
# --------------------------------------------------------------------------------------------


def quad_single(shape, b):
    """The six single integrals by QAWS: weight (1-ε)^(∓1/2) handled analytically."""
    c = shape.eps_hp
    ub, ux = g_fun(shape, "y"), g_fun(shape, "x")

    def q(f, beta):
        return quad(f, c, 1.0, weight="alg", wvar=(0.0, beta), epsabs=0, epsrel=1e-13, limit=200)[0]

    sq = lambda x: math.sqrt(1.0 + x)  # noqa: E731
    return dict(
        H_y=2 * b * q(lambda x: ub(x) * sq(x), -0.5),
        H_dydx=2 * q(lambda x: ux(x) * sq(x), -0.5),
        F_y=-2 * math.pi * q(lambda x: ub(x) * sq(x), 0.5),
        F_dydx=-2 * math.pi * q(lambda x: ux(x) * sq(x), 0.5),
        G_y=-math.pi * q(lambda x: ub(x) * x * sq(x), 0.5),
        G_dydx=-math.pi * q(lambda x: ux(x) * x * sq(x), 0.5),
    )


@pytest.mark.parametrize("k", [2, 3, 5])
@pytest.mark.parametrize("c", [0.8, 0.1, -0.6])
def test_pure_powers_single_integrals(k, c):
    shape = PolynomialShape(c, tuple([0.0] * k + [-1.0]))
    got, ref = shape_integrals(shape, 0.5), quad_single(shape, 0.5)
    for name, v in ref.items():
        assert close(getattr(got, name), v, 1e-12, 1e-15), (name, getattr(got, name), v)


def test_pure_square_closed_form():
    """ū = (ε-c)² at c = 0: F_y = -2π ∫_0^1 ε² √(1-ε²) dε = -2π·π/16 (a table integral)."""
    got = shape_integrals(PolynomialShape(0.0, (0.0, 0.0, 1.0)), 1.0)
    assert close(got.F_y, -2 * math.pi * math.pi / 16, 1e-14)
    # H_dydx = 2 ∫_0^1 2ε √((1+ε)/(1-ε)) dε = 4 (1 + π/4)
    assert close(got.H_dydx, 4 * (1 + math.pi / 4), 1e-14)


def test_general_polynomial_all_integrals():
    shape = PolynomialShape(0.2, (0.0, 0.3, -1.0, 0.5))
    got, ref = shape_integrals(shape, 1.3), quad_single(shape, 1.3)
    for name, v in ref.items():
        assert close(getattr(got, name), v, 1e-12, 1e-15), name


# --------------------------------------------------------------------------------------------
# Log-kernel integrals P and f against nested adaptive quadrature; symmetry
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "shape",
    [cubic_flap(0.8), PolynomialShape(0.2, (0.0, 0.3, -1.0, 0.5))],
    ids=["cubic", "kinked-cubic"],
)
def test_P_against_nested_quad(shape):
    got = shape_integrals(shape, 1.0)
    for which, name in (("y", "P_yy"), ("x", "P_xx")):
        g = g_fun(shape, which)
        ref = quad(
            lambda e: g(e) * quad_f(shape, which, e, tol=1e-10),
            shape.eps_hp,
            1.0,
            epsabs=0,
            epsrel=1e-8,
            limit=100,
        )[0]
        assert close(getattr(got, name), ref, 1e-8), (name, getattr(got, name), ref)


@pytest.mark.parametrize(
    "shape",
    [hinged_flap(0.6), cubic_flap(0.8), PolynomialShape(0.2, (0.0, 0.3, -1.0, 0.5))],
    ids=["rigid", "cubic", "kinked-cubic"],
)
def test_P_symmetry(shape):
    """∫ ū f_dydx = ∫ u_x f_y (Λ is symmetric), with the two roles swapped in the method."""
    for level in (4, 5):
        _, _, Pyx, Pxy = I._P_level(shape, level)
        assert close(Pyx, Pxy, 1e-13, 1e-16)


@pytest.mark.parametrize("eps_p", [-0.8, -0.029, 0.59, 0.61, 0.75, 0.95, 0.999])
def test_f_against_quad(eps_p):
    for shape in (hinged_flap(0.6), PolynomialShape(0.6, (0.0, 0.3, -1.0, 0.5))):
        s = sensor_integrals(shape, eps_p)
        for which, name in (("y", "f_y"), ("x", "f_dydx")):
            assert close(getattr(s, name), quad_f(shape, which, eps_p), 1e-10, 1e-13), name


def test_f_series_form():
    """Λ = -4 Σ sin nφ sin nθ / n: for the rigid flap, f_y from the (slowly converging,
    smooth-integrand) sine series with 2000 terms agrees to the truncation level (~n^-2)."""
    c, eps_p = 0.6, -0.3
    shape = hinged_flap(c)
    th_hp, phi = math.acos(c), math.acos(eps_p)
    x, w = np.polynomial.legendre.leggauss(1500)
    th = 0.5 * th_hp * (x + 1)
    wt = 0.5 * th_hp * w
    G = shape.u(np.cos(th)) * np.sin(th)
    n = np.arange(1, 2001)
    a_n = (np.sin(np.outer(n, th)) * (wt * G)).sum(1)
    f_series = -4 * np.sum(np.sin(n * phi) / n * a_n)
    assert close(sensor_integrals(shape, eps_p).f_y, f_series, 1e-6)


# --------------------------------------------------------------------------------------------
# The ∂f/∂ε formula of docs/theory.md §3: finite differences and QUADPACK's Cauchy weight
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("eps_p", [-0.8, -0.029, 0.3, 0.59, 0.62, 0.7, 0.9, 0.99])
@pytest.mark.parametrize(
    "shape",
    [hinged_flap(0.6), cubic_flap(0.6), PolynomialShape(0.6, (0.0, 0.3, -1.0, 0.5))],
    ids=["rigid", "cubic", "kinked-cubic"],
)
def test_df_is_derivative_of_f(shape, eps_p):
    h = 1e-5 * min(1.0, 10 * (1 - eps_p))
    sp, sm = sensor_integrals(shape, eps_p + h), sensor_integrals(shape, eps_p - h)
    s = sensor_integrals(shape, eps_p)
    for f, df in (("f_y", "df_y"), ("f_dydx", "df_dydx")):
        fd = (getattr(sp, f) - getattr(sm, f)) / (2 * h)
        assert close(getattr(s, df), fd, 1e-6, 1e-9), (df, getattr(s, df), fd)


@pytest.mark.parametrize("eps_p", [-0.8, -0.029, 0.62, 0.8, 0.97])
def test_df_against_cauchy_quad(eps_p):
    """The docs/theory.md §3 formula, evaluated independently (QAWC), equals the method's
    angle form."""
    for shape in (hinged_flap(0.6), PolynomialShape(0.6, (0.0, 0.3, -1.0, 0.5))):
        s = sensor_integrals(shape, eps_p)
        for which, name in (("y", "df_y"), ("x", "df_dydx")):
            assert close(getattr(s, name), quad_df(shape, which, eps_p), 1e-8, 1e-12), name


def test_df_near_hinge_is_log_singular():
    """Kinked shape (rigid flap, u_x = -1): near the hinge the subtracted term of the angle
    form, -(1/sin φ) 2 G(Θ) ln(1/sin(|φ-Θ|/2)) with G(Θ) = u_x sin Θ, gives
    df_dydx ≈ 2 ln(1/|ε_p - ε_hp|) + const on both sides: each factor 100 closer adds 2 ln 100."""
    shape = hinged_flap(0.6)
    d = [sensor_integrals(shape, 0.6 + s * 10.0**-k).df_dydx for k in (4, 6, 8) for s in (-1, 1)]
    # each factor 100 closer adds the same amount (a logarithm), on both sides
    steps = np.diff(d[::2]), np.diff(d[1::2])
    for st in steps:
        assert close(st[0], st[1], 1e-4)
    # coefficient: -(1/sinφ)·2G(Θ)·(-ln δ) with G(Θ) = u_x sinΘ, δ ≈ |Δε|/sinΘ -> 2 ln(100)
    assert close(steps[0][0], 2 * math.log(100.0), 1e-4)


# --------------------------------------------------------------------------------------------
# General shapes
# --------------------------------------------------------------------------------------------


def test_function_shape_equals_polynomial_cubic():
    cub = cubic_flap(0.8)
    c3 = cub.coeffs[3]
    fs = FunctionShape(0.8, lambda e: c3 * (e - 0.8) ** 3)
    a, b = shape_integrals(cub, 0.5), shape_integrals(fs, 0.5)
    for k in SHAPE_FIELDS:
        assert close(getattr(b, k), getattr(a, k), 1e-12), k
    for eps_p in (-0.8, -0.029, 0.9):
        sa, sb = sensor_integrals(cub, eps_p), sensor_integrals(fs, eps_p)
        for k in SENSOR_FIELDS:
            assert close(getattr(sb, k), getattr(sa, k), 1e-12), (eps_p, k)


def test_kinked_function_shape_equals_polynomial():
    p = PolynomialShape(0.2, (0.0, 0.3, -1.0, 0.5))
    fs = FunctionShape(0.2, lambda e: 0.3 * (e - 0.2) - (e - 0.2) ** 2 + 0.5 * (e - 0.2) ** 3)
    assert fs.kinked
    a, b = shape_integrals(p, 1.0), shape_integrals(fs, 1.0)
    for k in SHAPE_FIELDS:
        assert close(getattr(b, k), getattr(a, k), 1e-12), k


def _smooth(e):
    return -np.sin(2.0 * (e - 0.3)) * np.exp(e)


def test_smooth_function_shape_spectral_and_against_quad():
    fs = FunctionShape(0.3, _smooth)
    got, ref = shape_integrals(fs, 1.0), quad_single(fs, 1.0)
    for name, v in ref.items():
        assert close(getattr(got, name), v, 1e-12, 1e-15), name


def test_sampled_shape_converges():
    exact = shape_integrals(FunctionShape(0.3, _smooth), 1.0)
    errors = []
    for n in (10, 40, 160):
        e = np.linspace(0.3, 1.0, n + 1)
        got = shape_integrals(SampledShape(tuple(e), tuple(_smooth(e))), 1.0)
        errors.append(max(abs(getattr(got, k) / getattr(exact, k) - 1) for k in SHAPE_FIELDS))
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 1e-7


def test_sampled_cubic_is_exact():
    """A not-a-knot spline through samples of a cubic is that cubic."""
    cub = cubic_flap(0.8)
    e = np.linspace(0.8, 1.0, 9)
    ss = SampledShape(tuple(e), tuple(cub.u(e) * (e > 0.8)))
    a, b = shape_integrals(cub, 0.5), shape_integrals(ss, 0.5)
    for k in SHAPE_FIELDS:
        assert close(getattr(b, k), getattr(a, k), 1e-8), k


# --------------------------------------------------------------------------------------------
# Convergence of the quadratures themselves
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "shape",
    [hinged_flap(0.6), cubic_flap(0.8), hinged_flap(-0.9), FunctionShape(0.3, _smooth)],
    ids=["rigid", "cubic", "rigid-long", "smooth"],
)
def test_doubling_nodes_changes_nothing(shape):
    for n in (64, 128):
        a, b = I._single_integrals_gl(shape, n), I._single_integrals_gl(shape, 2 * n)
        assert np.max(np.abs(a - b)) <= 1e-13 * np.max(np.abs(b))
    for level in (4, 5):
        a, b = I._P_level(shape, level), I._P_level(shape, level + 1)
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))
    th_hp = math.acos(shape.eps_hp)
    for eps_p in (-0.8, -0.029, 0.5 * (shape.eps_hp + 1)):
        phi = math.acos(eps_p)
        for which in ("y", "x"):
            a = I._f_angle(shape, which, [phi], [th_hp - phi], 4)[0]
            b = I._f_angle(shape, which, [phi], [th_hp - phi], 5)[0]
            assert abs(a - b) <= 1e-12 * abs(b)
            a = I._df_angle(shape, which, phi, th_hp - phi, 4)
            b = I._df_angle(shape, which, phi, th_hp - phi, 5)
            assert abs(a - b) <= 1e-12 * abs(b)


# --------------------------------------------------------------------------------------------
# The paper's discretization
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [hinged_flap(0.6), cubic_flap(0.8)], ids=["rigid", "cubic"])
def test_discretized_converges_to_exact(shape):
    exact = shape_integrals(shape, 0.5)
    err = {n: discretized_integrals(shape, 0.5, n) for n in (50, 2000)}
    for k in SHAPE_FIELDS:
        e50 = abs(getattr(err[50], k) / getattr(exact, k) - 1)
        e2000 = abs(getattr(err[2000], k) / getattr(exact, k) - 1)
        # (exact to rounding where the panel rule integrates a constant slope exactly)
        assert e2000 <= max(e50, 1e-12) and e2000 < 0.05, k
    # O(1/N) at N = 2000: 2e-4 ahead of the flap, a few 1e-3 for the PV on the flap
    for eps_p, rtol in ((-0.8, 1e-3), (-0.029, 1e-3), (0.9, 2e-2)):
        ex = sensor_integrals(shape, eps_p)
        d = discretized_sensor_integrals(shape, eps_p, 2000)
        for k in SENSOR_FIELDS:
            assert close(getattr(d, k), getattr(ex, k), rtol), (eps_p, k)


def test_discretized_sensor_at_panel_centre_and_edge():
    shape = cubic_flap(0.8)
    ex = sensor_integrals(shape, 0.905)
    for eps_p in (0.905, 0.9):  # N = 200: a panel centre, then a panel edge
        d = discretized_sensor_integrals(shape, eps_p, 200)
        assert all(math.isfinite(getattr(d, k)) for k in SENSOR_FIELDS)
    assert close(discretized_sensor_integrals(shape, 0.905, 2000).f_y, ex.f_y, 1e-3)


# --------------------------------------------------------------------------------------------
# API, caching, bad input
# --------------------------------------------------------------------------------------------


def test_results_are_frozen_and_b_scales_H_y():
    a, b = shape_integrals(cubic_flap(0.8), 0.5), shape_integrals(cubic_flap(0.8), 1.0)
    assert isinstance(a, ShapeIntegrals) and a == shape_integrals(cubic_flap(0.8), 0.5)
    assert close(b.H_y, 2 * a.H_y, 1e-15) and a.P_xx == b.P_xx
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.H_y = 0.0
    s = sensor_integrals(cubic_flap(0.8), -0.5)
    assert isinstance(s, SensorIntegrals) and s.eps_p == -0.5


@pytest.mark.parametrize("b", [0.0, -0.5, float("nan"), float("inf")])
def test_bad_b(b):
    with pytest.raises(ValueError, match="b"):
        shape_integrals(cubic_flap(0.8), b)
    with pytest.raises(ValueError, match="b"):
        discretized_integrals(cubic_flap(0.8), b, 100)


@pytest.mark.parametrize("eps_p", [1.0, -1.0, 1.5, -2.0, float("nan")])
def test_bad_eps_p(eps_p):
    with pytest.raises(ValueError, match="eps_p"):
        sensor_integrals(cubic_flap(0.8), eps_p)
    with pytest.raises(ValueError, match="eps_p"):
        discretized_sensor_integrals(cubic_flap(0.8), eps_p, 100)


@pytest.mark.parametrize("offset", [0.0, 1e-10, -5e-10])
def test_sensor_at_hinge_of_kinked_shape(offset):
    with pytest.raises(SingularSensorError, match="hinge"):
        sensor_integrals(hinged_flap(0.6), 0.6 + offset)
    with pytest.raises(ValueError, match="kinked"):
        discretized_sensor_integrals(hinged_flap(0.6), 0.6 + offset, 100)


def test_sensor_at_hinge_of_smooth_shape_is_fine():
    s0 = sensor_integrals(cubic_flap(0.8), 0.8)
    s1 = sensor_integrals(cubic_flap(0.8), 0.8 + 1e-9)
    for k in SENSOR_FIELDS:
        assert close(getattr(s0, k), getattr(s1, k), 1e-7)


def test_bad_shape_and_n_points():
    with pytest.raises(TypeError):
        shape_integrals("flap", 0.5)
    for n in (1, 0, 10.5):
        with pytest.raises(ValueError, match="n_points"):
            discretized_integrals(cubic_flap(0.8), 0.5, n)


# --------------------------------------------------------------------------------------------
# Many modes: cross integrals against nested quadrature, independent of the other modes
# --------------------------------------------------------------------------------------------


def _many_modes(n, hinges=(0.6, 0.75, 0.4)):
    """``n`` polynomial modes of degree 1-4 with random coefficients, on a few hinges."""
    rng = np.random.default_rng(7)
    return [
        PolynomialShape(hinges[j % len(hinges)], (0.0,) + tuple(rng.uniform(-1, 1, 1 + j % 4)))
        for j in range(n)
    ]


@pytest.mark.parametrize(
    ("pairs", "tol"),
    [(((1, 2),), 1e-9), pytest.param(((0, 1), (0, 2), (1, 2)), 1e-11, marks=pytest.mark.slow)],
    ids=["one pair", "all pairs"],
)
def test_cross_integrals_against_nested_quad(pairs, tol):
    # P_{g1 g2}[k, l] = ∫ g1_k(ε) f_{g2,l}(ε) dε by QUADPACK, inner f_l by quad_f (break
    # point at the log singularity), outer split at the inner hinge: the same integrand
    shapes = _many_modes(3)  # hinges 0.6, 0.75, 0.4: both orders of the split
    mi = mode_integrals(shapes, 1.0)
    for k, l in pairs:
        sk, sl = shapes[k], shapes[l]
        pts = [sl.eps_hp] if sk.eps_hp < sl.eps_hp < 1.0 else None

        def P(w1, w2):
            g = g_fun(sk, w1)
            return quad(
                lambda e: g(e) * quad_f(sl, w2, e, tol=tol),
                sk.eps_hp,
                1.0,
                points=pts,
                epsabs=0,
                epsrel=10 * tol,
                limit=100,
            )[0]

        rtol = 100 * tol
        yy, yx, xy = P("y", "y"), P("y", "x"), P("x", "y")
        assert close(mi.P_yy[k, l], yy, rtol, 1e-13) and mi.P_yy[l, k] == mi.P_yy[k, l]
        assert close(mi.Q[k, l], yx - xy, rtol, 1e-12) and mi.Q[l, k] == -mi.Q[k, l]
        if len(pairs) > 1:
            assert close(mi.P_xx[k, l], P("x", "x"), rtol, 1e-13)


def test_many_modes_give_the_digits_of_each_pair_alone():
    # every pair (and every mode's own P) stops at its own level, whatever else is computed
    # with it: the 12-mode matrices equal, entry by entry, those of the modes two at a time
    shapes = _many_modes(12)
    mi = mode_integrals(shapes, 0.5)
    for k, l in ((0, 1), (0, 5), (3, 4), (2, 11), (7, 9)):
        I._cross_cached.cache_clear()
        I._ND_CACHE.clear()
        two = mode_integrals([shapes[k], shapes[l]], 0.5)
        for f in ("P_yy", "P_xx", "Q"):
            got = getattr(mi, f)[np.ix_([k, l], [k, l])]
            np.testing.assert_allclose(got, getattr(two, f), rtol=1e-12, atol=1e-15)
        one = shape_integrals(shapes[l], 0.5)
        assert (mi.P_yy[l, l], mi.P_xx[l, l]) == (one.P_yy, one.P_xx)
