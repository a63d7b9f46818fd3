"""Property-based tests of every public constructor and analysis: nothing gets past the checks.

Every generated input either gives a result with the physical properties below, or raises a
``TypeError`` (a value of the wrong kind) or ``ValueError`` (a number out of range) whose
message names the parameter; never another exception, a NaN in a result, or a hang (each
call is bounded by a SIGALRM time limit).  Profiles: ``fast`` (default, derandomized) and
``long`` (``HYPOTHESIS_PROFILE=long``), see ``tests/conftest.py``.

Independent sources of the asserted numbers: closed forms of docs/theory.md §2 and §9
(``S_α``, ``I_ea``, ``μ``, the static divergence ``ρU_D² = k_α/(πb²(1+2ε_ea))``), quadrature
of a density (``∫ρ2D b dε = mass``), the indicial limits ``φ(0) = 1 - ΣA``, ``C(k→0) = 1``,
``C(k→∞) = 1 - ΣA``, the direct descriptor against the Laurent pencil, and eigenvalues of
the descriptor against the python-control loop (root locus, ultimate gain) and against the
Lyapunov/spectral variance (gust).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from strategies import (
    JUNK,
    NONFINITE,
    SECTION_BAD,
    check_error,
    corrupt,
    examples,
    floats,
    neg,
    outside,
    section_kwargs,
    time_limit,
)

from aeroservo.errors import DegenerateModelWarning, UnresolvedCrossingWarning
from aeroservo.model.aerodynamics import FLAT_PLATE, JONES, QUASI_STEADY, RISO_B1_18, IndicialSet
from aeroservo.model.controllers import AngleOfAttack, HeavePD, PressureDifference
from aeroservo.model.descriptor import Model
from aeroservo.model.integrals import shape_integrals
from aeroservo.model.section import Flap, Section, typical_section
from aeroservo.model.shapes import (
    FunctionShape,
    PolynomialShape,
    SampledShape,
    cubic_flap,
    hinged_flap,
)
from aeroservo.paper.reference import reference_model, reference_section

LIMIT = 30.0  # seconds for one call

#: The tests of random models run with every warning an error: a random model that makes
#: numpy, scipy or python-control warn is a finding, not noise.  Where a test expects a
#: warning of its own (an unresolved crossing on a coarse grid) it says so in the test.
RANDOM_MODEL_WARNINGS = pytest.mark.filterwarnings("error")


def _call(f, *args, bad=None, kind=None, **kwargs):
    """Call ``f``; if ``bad`` is set, demand ``kind`` naming it; return the result or None."""
    with time_limit(LIMIT):
        if bad is None:
            return f(*args, **kwargs)
        with pytest.raises((TypeError, ValueError)) as info:
            f(*args, **kwargs)
    check_error(info.value, bad, kind)
    return None


def _finite(*arrays):
    for a in arrays:
        a = np.asarray(a)
        assert np.all(np.isfinite(a)), a


# ------------------------------------------------------------------------------ sections
@examples(20)
@given(st.data())
def test_section(data):
    kw, bad, kind = corrupt(data.draw, data.draw(section_kwargs()), SECTION_BAD)
    s = _call(Section, bad=bad, kind=kind, **kw)
    if s is None:
        return
    d = s.eps_cg - s.eps_ea
    assert math.isclose(s.S_alpha, s.m * s.b * d, rel_tol=1e-12)
    assert math.isclose(s.I_ea, s.I_cg + s.m * s.b**2 * d**2, rel_tol=1e-12)
    U_D = s.divergence_speed()
    if s.eps_ea <= -0.5:
        assert U_D is None
    else:
        rhs = s.k_alpha / (math.pi * s.b**2 * (1 + 2 * s.eps_ea))
        assert math.isclose(s.rho * U_D**2, rhs, rel_tol=1e-12, abs_tol=1e-300)


TYPICAL_BAD = {
    "a": outside(-1.0, 1.0),
    "mu": neg(0.0) | st.just(0.0),
    "r_alpha2": neg(0.0) | st.just(0.0),
    "omega_h_ratio": neg(0.0),
    "c": outside(-1.0, 1.0),
    "r_beta2": neg(0.0) | st.just(0.0),
    "omega_beta_ratio": neg(0.0),
    "b": neg(0.0) | st.just(0.0),
    "rho": neg(0.0) | st.just(0.0),
    "omega_alpha": neg(0.0) | st.just(0.0),
    "x_alpha": st.just(5.0),
    "x_beta": st.just(math.nan),
}


@examples(20)
@given(st.data())
def test_typical_section(data):
    a = data.draw(floats(-0.6, 0.2))
    x_alpha = data.draw(floats(-0.2, 0.3))
    kw = dict(
        a=a,
        x_alpha=x_alpha,
        r_alpha2=x_alpha**2 + data.draw(floats(0.01, 0.5)),
        mu=data.draw(floats(0.5, 100.0)),
        omega_h_ratio=data.draw(floats(0.0, 2.0)),
        c=data.draw(floats(0.3, 0.9)),
        x_beta=data.draw(floats(-0.02, 0.05)),
        r_beta2=data.draw(floats(1e-4, 0.01)),
        omega_beta_ratio=data.draw(floats(0.0, 5.0)),
        b=data.draw(floats(0.1, 3.0)),
        omega_alpha=data.draw(floats(0.5, 100.0)),
        rho=data.draw(floats(0.5, 2.0)),
    )
    kw, bad, kind = corrupt(data.draw, kw, TYPICAL_BAD)
    if bad == "c" and kw["c"] is None:  # no hinge: the two-DOF section
        assert typical_section(**kw)[1] is None
        return
    if bad in ("r_beta2", "omega_beta_ratio") and kw[bad] is None:  # flap data missing
        kind = ValueError
    out = _call(typical_section, bad=bad, kind=kind, **kw)
    if out is None:
        return
    s, f = out
    m, b = s.m, s.b
    assert math.isclose(m / (math.pi * s.rho * b**2), kw["mu"], rel_tol=1e-12)
    assert math.isclose(s.S_alpha / (m * b), kw["x_alpha"], rel_tol=1e-9, abs_tol=1e-12)
    assert math.isclose(s.I_ea / (m * b**2), kw["r_alpha2"], rel_tol=1e-9)
    assert math.isclose(f.m_mod, m * kw["r_beta2"] * b**2, rel_tol=1e-12)
    assert math.isclose(f.Ins, -m * kw["x_beta"], rel_tol=1e-12, abs_tol=1e-300)


# ------------------------------------------------------------------------------ shapes
def _shape_properties(shape):
    eps = np.linspace(-1.0, 1.0, 401)
    u, du = shape.u(eps), shape.du(eps)
    _finite(u, du)
    assert np.all(u[eps <= shape.eps_hp] == 0) and np.all(du[eps <= shape.eps_hp] == 0)
    assert abs(float(shape._u_flap(np.array([shape.eps_hp]))[0])) <= 1e-9 * max(
        1.0, np.abs(u).max()
    )
    assert np.any(u != 0)
    # the slope is the derivative of the displacement (central differences, smooth part)
    e = np.linspace(shape.eps_hp + 0.05 * (1 - shape.eps_hp), 0.98, 50)
    h = 1e-6
    fd = (shape.u(e + h) - shape.u(e - h)) / (2 * h)
    assert np.allclose(fd, shape.du(e), rtol=1e-4, atol=1e-6 * np.abs(u).max())
    I = shape_integrals(shape, 0.5)
    _finite([getattr(I, k) for k in ("H_y", "H_dydx", "F_y", "F_dydx", "G_y", "P_yy", "P_xx")])


EPS_HP_BAD = {"eps_hp": outside(-1.0, 1.0)}


@examples(10)
@given(st.data())
def test_hinged_and_cubic(data):
    kw = dict(eps_hp=data.draw(floats(-0.9, 0.95)))
    kw, bad, kind = corrupt(data.draw, kw, EPS_HP_BAD)
    s = _call(hinged_flap, bad=bad, kind=kind, **kw)
    if s is not None:
        _shape_properties(s)
        assert s.kinked
    kw2 = dict(kw, angle_deg=data.draw(floats(0.1, 30.0) | floats(-30.0, -0.1)))
    bad_c = dict(EPS_HP_BAD, angle_deg=st.sampled_from([0.0, 90.0, -95.0]))
    if bad is None:
        kw2, bad, kind = corrupt(data.draw, kw2, bad_c)
    s = _call(cubic_flap, bad=bad, kind=kind, **kw2)
    if s is not None:
        _shape_properties(s)
        assert not s.kinked


@examples(10)
@given(st.data())
def test_polynomial_shape(data):
    n = data.draw(st.integers(1, 4))
    coeffs = [0.0] + [
        data.draw(floats(-2.0, 2.0).filter(lambda x: abs(x) > 1e-6 or x == 0)) for _ in range(n)
    ]
    assume(any(coeffs[1:]))
    kw = dict(eps_hp=data.draw(floats(-0.5, 0.9)), coeffs=tuple(coeffs))
    bad_numbers = dict(EPS_HP_BAD, coeffs=st.sampled_from([(1.0, 1.0), (0.0, 0.0, 0.0), (0.0,)]))
    kw, bad, kind = corrupt(data.draw, kw, bad_numbers)
    s = _call(PolynomialShape, bad=bad, kind=kind, **kw)
    if s is not None:
        _shape_properties(s)


@examples(10)
@given(st.data())
def test_sampled_shape(data):
    hp = data.draw(floats(-0.5, 0.9))
    n = data.draw(st.integers(4, 12))
    e = np.linspace(hp, 1.0, n)
    amp = data.draw(floats(-1.0, 1.0).filter(lambda a: abs(a) > 1e-3))
    v = amp * ((e - hp) / (1 - hp)) ** 2
    kw = dict(eps=tuple(e), values=tuple(v))
    bad_numbers = {
        "values": st.just(tuple(np.zeros(n))),  # the flap that does not move
        "eps": st.just(tuple(e[::-1])),
    }
    kw, bad, kind = corrupt(data.draw, kw, bad_numbers)
    s = _call(SampledShape, bad=bad, kind=kind, **kw)
    if s is not None:
        _shape_properties(s)


@examples(10)
@given(st.data())
def test_function_shape(data):
    hp = data.draw(floats(-0.5, 0.9))
    amp = data.draw(floats(-1.0, 1.0).filter(lambda a: abs(a) > 1e-3))
    p = data.draw(st.integers(2, 4))
    kind_f = data.draw(st.sampled_from(["power", "sine", "zero", "junk", "notcallable"]))
    funcs = {
        "power": lambda x: amp * ((x - hp) / (1 - hp)) ** p,
        "sine": lambda x: amp * np.sin(np.pi * (x - hp) / (1 - hp)) ** 2,
        "zero": lambda x: 0.0 * x,
        "junk": lambda x: np.array(["a"] * np.size(x)),
        "notcallable": 3.0,
    }
    expect = {"zero": ValueError, "junk": TypeError, "notcallable": TypeError}
    bad, kind = ("func", expect[kind_f]) if kind_f in expect else (None, None)
    s = _call(FunctionShape, hp, funcs[kind_f], bad=bad, kind=kind)
    if s is not None:
        _shape_properties(s)


# ------------------------------------------------------------------------------ flaps
FLAP_BAD = {
    "omega_fl": neg(0.0),
    "m_mod": neg(0.0) | st.just(0.0),
    "Ins": st.nothing(),
    "Ims": st.nothing(),
    "zeta_fl": neg(0.0),
}


@examples(15)
@given(st.data())
def test_flap(data):
    kw = dict(
        shape=cubic_flap(data.draw(floats(0.5, 0.9))),
        omega_fl=data.draw(floats(0.0, 500.0)),
        m_mod=data.draw(floats(1e-9, 1e-3)),
        Ins=data.draw(floats(-1e-2, 1e-2)),
        Ims=data.draw(floats(-1e-2, 1e-2)),
        zeta_fl=data.draw(floats(0.0, 0.1)),
    )
    kw, bad, kind = corrupt(data.draw, kw, FLAP_BAD)
    if bad is None and data.draw(st.booleans()):
        kw["shape"], bad, kind = "cubic", "shape", TypeError
    f = _call(Flap, bad=bad, kind=kind, **kw)
    if f is not None:
        assert math.isclose(f.k_fl, f.m_mod * f.omega_fl**2, rel_tol=1e-12)


LD_BAD = {
    "mass": neg(0.0),
    "b": neg(0.0) | st.just(0.0),
    "eps_hp": outside(-1.0, 1.0),
    "ratio_hinge": st.just(-0.5),
    "ratio_te": st.just(5.0),
}


@examples(15)
@given(st.data())
def test_linear_density(data):
    rh = data.draw(floats(0.0, 2.0))
    kw = dict(
        mass=data.draw(floats(0.0, 10.0)),
        b=data.draw(floats(0.05, 3.0)),
        eps_hp=data.draw(floats(-0.5, 0.9)),
        ratio_hinge=rh,
        ratio_te=2.0 - rh,
    )
    kw, bad, kind = corrupt(data.draw, kw, LD_BAD)
    rho2d = _call(Flap.linear_density, bad=bad, kind=kind, **kw)
    if rho2d is None:
        return
    x, w = np.polynomial.legendre.leggauss(8)
    hp = kw["eps_hp"]
    eps = hp + (x + 1) * 0.5 * (1 - hp)
    total = kw["b"] * np.sum(w * 0.5 * (1 - hp) * rho2d(eps))
    assert math.isclose(total, kw["mass"], rel_tol=1e-12, abs_tol=1e-300)
    if kw["mass"] > 1e-300:
        f = Flap.from_mass_distribution(cubic_flap(hp), kw["b"], 100.0, rho2d)
        assert f.m_mod > 0


# ------------------------------------------------------------------------------ indicial sets
@examples(15)
@given(st.data())
def test_indicial_set(data):
    n = data.draw(st.integers(0, 4))
    A = [data.draw(floats(0.0, 1.0 / max(n, 1))) for _ in range(n)]
    b = [data.draw(floats(1e-4, 2.0)) for _ in range(n)]
    kw = dict(A=tuple(A), b=tuple(b))
    bad_numbers = {"A": st.just((0.8, 0.7)), "b": st.just(tuple([-1.0] * n) or (-1.0,))}
    kw, bad, kind = corrupt(data.draw, kw, bad_numbers)
    if bad == "b" and kind is ValueError and n == 0:
        kw["A"] = (0.1,)
    if bad == "A" and kind is ValueError:
        kw["b"] = (0.1, 0.2)
    s = _call(IndicialSet, bad=bad, kind=kind, **kw)
    if s is None:
        return
    assert math.isclose(float(s.phi(0.0)), 1 - sum(A), abs_tol=1e-12)
    if n:
        assert abs(complex(s.C(1e-9)) - 1) < 1e-4
        assert abs(complex(s.C(1e9)) - (1 - sum(A))) < 1e-6


# ------------------------------------------------------------------------------ controllers
@examples(15)
@given(st.data())
def test_controllers(data):
    which = data.draw(st.sampled_from(["heave", "aoa", "dp"]))
    if which == "heave":
        cls, kw = HeavePD, dict(A_y=data.draw(floats(-1e3, 1e3)), B_y=data.draw(floats(-50, 50)))
        bad_numbers = {"A_y": st.nothing(), "B_y": st.nothing()}
    elif which == "aoa":
        cls, kw = AngleOfAttack, dict(A_alpha=data.draw(floats(-3, 3)), eps_ctrl=-2.0)
        bad_numbers = {"A_alpha": st.nothing(), "eps_ctrl": st.nothing()}
    else:
        cls, kw = PressureDifference, dict(A_dp=data.draw(floats(-1, 1)), eps_p=-0.5)
        bad_numbers = {"A_dp": st.nothing(), "eps_p": outside(-1.0, 1.0)}
    kw, bad, kind = corrupt(data.draw, kw, bad_numbers)
    c = _call(cls, bad=bad, kind=kind, **kw)
    if c is None:
        return
    m = reference_model("flap").replace(controller=c.scaled(0.0))
    for g in c.scaled(0.0).gains(m, np.array([10.0, 50.0])).values():
        assert np.all(g == 0)
    for g in c.gains(m, np.array([10.0, 50.0])).values():
        _finite(g)


# ------------------------------------------------------------------------------ models
def _controller(kind):
    return {
        "heave": HeavePD(-500.0, -25.0),
        "aoa": AngleOfAttack(1.0, -2.0),
        "dp": PressureDifference(0.13, -0.8),
        None: None,
    }[kind]


@st.composite
def models(draw, controlled=None):
    """Reference-like models: the reference section with its parameters varied."""
    sec, flap = reference_section(draw(floats(2.0, 8.0)))
    sec = Section(
        b=sec.b * draw(floats(0.7, 1.4)),
        eps_ea=draw(floats(-0.45, -0.3)),
        eps_cg=draw(floats(-0.3, -0.2)),
        m=sec.m * draw(floats(0.7, 1.5)),
        I_cg=sec.I_cg,
        omega_y=sec.omega_y * draw(floats(0.5, 2.0)),
        omega_alpha=sec.omega_alpha * draw(floats(0.7, 1.3)),
        zeta_y=draw(floats(0.0, 0.02)),
        zeta_alpha=draw(floats(0.0, 0.02)),
        rho=sec.rho,
    )
    kind = draw(st.sampled_from(["heave", "aoa", "dp", None] if controlled is None else controlled))
    ctrl = _controller(kind)
    if ctrl is not None:
        ctrl = ctrl.scaled(draw(floats(0.2, 1.2)))
    rigid = kind is None and draw(st.booleans())
    return Model(
        sec,
        None if rigid else flap,
        indicial=draw(st.sampled_from([RISO_B1_18, JONES, FLAT_PLATE, QUASI_STEADY])),
        controller=ctrl,
        t_half=draw(st.sampled_from([0.0, 0.0, 0.005, 0.02])) if ctrl is not None else 0.0,
    )


@RANDOM_MODEL_WARNINGS
@examples(12)
@given(st.data())
def test_model(data):
    m = data.draw(models())
    kw = dict(
        section=m.section,
        flap=m.flap,
        indicial=m.indicial,
        controller=m.controller,
        t_half=m.t_half,
        acceleration_terms=data.draw(st.booleans()),
        name="m",
    )
    bad_numbers = {"t_half": neg(0.0)}
    kw, bad, kind = corrupt(data.draw, kw, bad_numbers)
    if bad is None:
        wrong = data.draw(st.sampled_from([None, "section", "indicial", "controller", "flap"]))
        if wrong is not None:
            kw[wrong], bad, kind = "x", wrong, TypeError
    model = _call(Model, bad=bad, kind=kind, **kw)
    if model is None:
        return
    # speeds across the default range 0.02-10 b ω_α (the pencil is fitted at b ω_α 4^j)
    U = model.section.b * model.section.omega_alpha * np.array([0.02, 0.3, 2.0, 10.0])
    E, A, B = model.descriptor(U)
    _finite(E, A, B)
    for P, D in zip(model.pencil(U), (E, A, B)):
        scale = np.abs(D).max(axis=(1, 2), keepdims=True)
        assert np.all(np.abs(P - D) <= 1e-10 * scale)
    assert E.shape == (4, model.n_states, model.n_states)


# ------------------------------------------------------------------------------ analyses
def _stability_properties(model, r):
    _finite(r.eigenvalues)
    lo, hi = r.U_range
    for c in r.crossings:
        assert lo <= c.U <= hi
        if c.kind in ("flutter", "divergence") and c.resolved:
            assert abs(c.eigenvalue.real) <= 1e-5 * max(abs(c.eigenvalue), 1.0)
    # every stable interval is stable at its midpoint by the direct descriptor
    for iv in r.stable_intervals:
        mid = np.array([0.5 * (iv.lo + iv.hi)])
        E, A, _ = model.descriptor(mid)
        lam = np.linalg.eigvals(np.linalg.solve(E[0], A[0]))
        assert np.all(lam.real <= 1e-9 * np.abs(lam).max()), (iv, lam)


STAB_BAD = {"n": st.sampled_from([2, 1, -5, 2.5])}


@RANDOM_MODEL_WARNINGS
@examples(8)
@given(st.data())
def test_stability(data):
    from aeroservo.analysis.stability import stability

    model = data.draw(models())
    ref = model.section.b * model.section.omega_alpha
    hi = data.draw(floats(3.0, 8.0)) * ref
    kw = dict(U_range=(0.05 * ref, hi), n=data.draw(st.integers(40, 80)))
    bad_numbers = dict(STAB_BAD)
    kw, bad, kind = corrupt(data.draw, kw, bad_numbers)
    if kind is TypeError:  # wrong kinds of n: see test_engine_rejects
        kw["n"], bad, kind = 2, "n", ValueError
    if bad == "n" and isinstance(kw["n"], float) and not math.isfinite(kw["n"]):
        kw["n"] = 2
    if bad is None and data.draw(st.booleans()):
        kw["U_range"] = (1.0, data.draw(JUNK | NONFINITE | st.just(-1.0)))
        bad, kind = "U_max", None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnresolvedCrossingWarning)
        if bad == "U_max":
            with time_limit(LIMIT), pytest.raises((TypeError, ValueError)) as info:
                stability(model, **kw)
            msg = str(info.value)
            assert "U_max" in msg or "speed range" in msg, msg
            return
        r = _call(stability, model, bad=bad, kind=kind, **kw)
    if r is not None:
        _stability_properties(model, r)


@RANDOM_MODEL_WARNINGS
@examples(3)
@given(st.data())
def test_sweep(data):
    from aeroservo.analysis.stability import stability
    from aeroservo.analysis.sweeps import sweep

    model = data.draw(models(controlled=["heave", "aoa"]))
    values = sorted({0.0, data.draw(floats(0.001, 0.02))})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnresolvedCrossingWarning)
        with time_limit(LIMIT):
            res = sweep(model, {"t_half": values}, U_range=(2.0, 300.0), n=60, n_jobs=1, quiet=True)
        assert len(res.points) == len(values)
        for p, v in zip(res.points, values):
            r = stability(model.replace(t_half=v), (2.0, 300.0), 60)
            want = r.critical_speed
            got = p.upper_limit
            if want is None:
                continue
            assert abs(got - want) <= 1e-3, (v, got, want)


@RANDOM_MODEL_WARNINGS
@examples(6)
@given(st.data())
def test_root_locus(data):
    from aeroservo.analysis.loci import root_locus
    from aeroservo.analysis.stability import eigenvalues

    model = data.draw(models(controlled=["heave", "aoa", "dp"]))
    U = data.draw(floats(10.0, 150.0))
    with time_limit(LIMIT):
        r = root_locus(model, U, k_max=2.0)
    _finite(r.poles[np.isfinite(r.poles)])
    # k = 0 is the undeflected flap: its eigenvalues from the descriptor (second formulation)
    p0 = r.poles[np.argmin(np.abs(r.gains))]
    lam = eigenvalues(model.replace(controller=None), U)[0]
    if model.has_lag:
        lam = np.r_[lam, math.log(0.5) / model.t_half]
    dist = np.abs(np.sort_complex(p0)[:, None] - lam[None, :]).min(axis=1)
    assert np.all(dist <= 1e-7 * (np.abs(lam).max() + 1)), dist


@RANDOM_MODEL_WARNINGS
@examples(6)
@given(st.data())
def test_ultimate_gain(data):
    from aeroservo.analysis.stability import eigenvalues
    from aeroservo.analysis.tuning import ultimate_gain

    model = data.draw(models(controlled=["heave", "aoa", "dp"]))
    U = data.draw(floats(10.0, 150.0))
    kw = dict(U=U, k_max=data.draw(floats(2.0, 50.0)), n=data.draw(st.integers(201, 801)))
    bad_numbers = {"U": neg(0.0) | st.just(0.0), "k_max": neg(0.0), "n": st.just(2)}
    kw, bad, kind = corrupt(data.draw, kw, bad_numbers)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", DegenerateModelWarning)
            ug = _call(ultimate_gain, model, bad=bad, kind=kind, **kw)
    except ValueError as exc:
        assert "unstable without control" in str(exc) or "stays stable" in str(exc), exc
        return
    if ug is None:
        return
    assert 0 < ug.k_u <= kw["k_max"] and math.isfinite(ug.omega_u)
    if ug.kind == "singular":
        return
    # the descriptor (second formulation): stable just below K_u, unstable just above
    below = eigenvalues(model.replace(controller=model.controller.scaled(0.98 * ug.k_u)), U)
    above = eigenvalues(model.replace(controller=model.controller.scaled(1.02 * ug.k_u)), U)
    assert below.real.max() < 0 < above.real.max(), (below.real.max(), above.real.max())


@RANDOM_MODEL_WARNINGS
@examples(4)
@given(st.data())
def test_gust(data):
    from aeroservo.analysis.gust import TurbulenceSpectrum, gust_step, load_std

    model = data.draw(models())
    U = data.draw(floats(5.0, 60.0))
    spec = TurbulenceSpectrum(data.draw(floats(0.5, 3.0)), data.draw(floats(10.0, 100.0)), "dryden")
    out = ("L", "M") if model.flap is None else ("L", "M", "GF")
    try:
        with time_limit(LIMIT):
            ly = load_std(model, U, spec, out)
            sp = load_std(model, U, spec, out, method="spectral")
            st1 = gust_step(model, U, w0=1.0, T=0.5, n=101)
            st2 = gust_step(model, U, w0=2.0, T=0.5, n=101)
    except ValueError as exc:
        assert "unstable at U0" in str(exc), exc
        return
    for k in ly:
        assert ly[k] >= 0 and math.isfinite(ly[k])
        assert math.isclose(ly[k], sp[k], rel_tol=2e-2), (k, ly[k], sp[k])
    for k in st1.y:
        _finite(st1.y[k])
        assert np.allclose(st2.y[k], 2 * st1.y[k], rtol=1e-12, atol=1e-12 * np.abs(st2.y[k]).max())
    bad = data.draw(st.sampled_from(["U", "w0", "n"]))
    val = data.draw(JUNK | NONFINITE | (st.just(-1.0) if bad != "w0" else NONFINITE))
    kw = {"U": U, "w0": 1.0, "T": 0.5, "n": 101, bad: val}
    with time_limit(LIMIT), pytest.raises((TypeError, ValueError)) as info:
        gust_step(model, **kw)
    msg = str(info.value)
    assert (bad in msg) or (bad == "U" and "U0" in msg), msg


@RANDOM_MODEL_WARNINGS
@examples(3)
@given(st.data())
def test_march(data):
    from aeroservo.analysis.marching import march

    model = data.draw(models(controlled=[None]))
    U = data.draw(floats(20.0, 120.0))
    with time_limit(LIMIT):
        r = march(model, U, T=2.0)
    _finite(r.y)
    assert math.isfinite(r.measured.real) and math.isfinite(r.measured.imag)
    bad = data.draw(st.sampled_from(["U", "T", "dt", "fit_from"]))
    val = data.draw(JUNK | NONFINITE | st.just(-1.0))
    kw = {"U": U, "T": 2.0, bad: val}
    if val is None and bad != "U":
        return
    with time_limit(LIMIT), pytest.raises((TypeError, ValueError)) as info:
        march(model, **kw)
    msg = str(info.value)
    assert (bad in msg) or (bad == "U" and "U0" in msg), msg


# ------------------------------------------------------------------------------ engine input
def _engine_call(func, param, value):
    from aeroservo.analysis.loci import root_locus
    from aeroservo.analysis.stability import stability
    from aeroservo.analysis.sweeps import sweep

    heave, flap = reference_model("heave"), reference_model("flap")
    if func == "stability":
        kw = {"U_range": (1.0, 300.0), "n": 20, param: value}
        return stability(flap, **kw)
    if func == "sweep":
        if param == "values":
            return sweep(flap, {"flap.omega_fl": [value]}, n=20, n_jobs=1, quiet=True)
        return sweep(flap, {"t_half": [0.0]}, n=value, n_jobs=1, quiet=True)
    kw = {"U": 50.0, param: value}
    return root_locus(heave, **kw)


_OPEN = "the stability engine checks this argument (analysis/stability.py, sweeps.py, loci.py)"


def _case(func, param, value, kind, fails=False):
    marks = [pytest.mark.xfail(strict=False, reason=_OPEN)] if fails else []
    return pytest.param(func, param, value, kind, marks=marks, id=f"{func}-{param}-{value!r}")


ENGINE_CASES = [
    _case("stability", "n", "40", TypeError),
    _case("stability", "n", None, TypeError),
    _case("stability", "n", math.inf, ValueError),
    _case("stability", "n", math.nan, ValueError),
    _case("stability", "n", 2, ValueError),
    _case("stability", "xtol_rel", "1e-8", TypeError),
    _case("stability", "xtol_rel", math.nan, ValueError),
    _case("stability", "xtol_rel", -1.0, ValueError),
    _case("stability", "xtol_rel", 0.0, ValueError),
    _case("stability", "U_range", (1.0, "x"), TypeError),
    _case("stability", "U_range", (1.0, math.nan), ValueError),
    _case("sweep", "n", "20", TypeError),
    _case("sweep", "n", math.inf, ValueError),
    _case("sweep", "values", "x", TypeError),
    _case("sweep", "values", 1j, TypeError),
    _case("sweep", "values", math.nan, ValueError),
    _case("root_locus", "U", "50", TypeError),
    _case("root_locus", "U", True, TypeError),
    _case("root_locus", "U", None, TypeError),
    _case("root_locus", "U", -1.0, ValueError),
    _case("root_locus", "k_max", "2", TypeError),
    _case("root_locus", "k_max", -1.0, ValueError),
    _case("root_locus", "k_max", math.nan, ValueError),
]


@pytest.mark.parametrize("func, param, value, kind", ENGINE_CASES)
def test_engine_rejects(func, param, value, kind):
    """Bad arguments of stability, sweep and root_locus: the error names the parameter."""
    # imports and the reference models outside the time limit: a cold import of
    # python-control (several seconds) is not the engine's argument check, and an import
    # interrupted by the alarm leaves a half-initialized module behind for the next test
    import aeroservo.analysis.loci  # noqa: F401
    import aeroservo.analysis.sweeps  # noqa: F401

    reference_model("heave"), reference_model("flap")
    with time_limit(4), pytest.raises((TypeError, ValueError)) as info:
        _engine_call(func, param, value)
    name = {"values": "flap.omega_fl", "U": "U0", "U_range": "U_max"}.get(param, param)
    check_error(info.value, name, kind)
