"""Several flap modes (docs/theory.md §2-§3).

Independent sources:
* the pressure difference Δp(ε) of every mode, integrated over the chord by Gauss-Legendre
  quadrature, gives L, M and every generalized force GF_j term by term (the loads and the
  pressure are two separately written expressions; the cross-mode terms of the loads come
  from the double P integrals, those of Δp from the single sensor integrals);
* limits: a second mode made stiff and light converges to the one-mode model; one mode
  split into two modes over adjacent chord segments, tied by a stiff spring, converges to
  the unsplit mode (flutter speeds from the stability sweep);
* one mode given as a one-mode ``Flaps`` equals the ``Flap`` model;
* the modal mass matrix of two hinged flaps in a uniform mass distribution against its
  closed form, and each mode's own terms against ``Flap.from_mass_distribution``.
"""

import math

import numpy as np
import pytest

from aeroservo.analysis.stability import stability
from aeroservo.model.aerodynamics import pressure_coefficients
from aeroservo.model.controllers import HeavePD
from aeroservo.model.descriptor import Model
from aeroservo.model.integrals import mode_sensor_integrals
from aeroservo.model.section import Flap, Flaps
from aeroservo.model.shapes import (
    CombinedShape,
    FunctionShape,
    PolynomialShape,
    cubic_flap,
    hinged_flap,
)
from aeroservo.paper.reference import reference_section


def _chord_nodes(cuts, n=60):
    """Gauss-Legendre in θ (ε = cos θ) split at every hinge; weights include dε."""
    th = np.unique(np.r_[0.0, np.arccos(np.asarray(cuts)), math.pi])
    x, w = np.polynomial.legendre.leggauss(n)
    t = np.concatenate([a + (x + 1) * (c - a) / 2 for a, c in zip(th[:-1], th[1:])])
    wt = np.concatenate([w * (c - a) / 2 for a, c in zip(th[:-1], th[1:])])
    return np.cos(t), wt * np.sin(t)


def _tail(poly, d):
    """``u(ε) - u(d)`` for ``ε > d`` as a PolynomialShape hinged at ``d`` (Taylor shift)."""
    c = np.polynomial.polynomial.Polynomial(poly.coeffs)
    shifted = c(np.polynomial.polynomial.Polynomial([d - poly.eps_hp, 1.0]))
    coef = shifted.coef.copy()
    coef[0] = 0.0
    return PolynomialShape(d, tuple(coef), unit=poly.unit)


def _rho2d(eps):
    return 2.0 + 0.5 * np.asarray(eps)


def three_modes():
    sec, _ = reference_section()
    shapes = (
        cubic_flap(0.6),
        PolynomialShape(0.85, (0.0, 0.0, -0.3)),
        FunctionShape(0.7, lambda e: -(np.sin(np.pi * (e - 0.7)) ** 2), unit="user"),
    )
    fl = Flaps.from_mass_distribution(shapes, sec.b, (300.0, 500.0, 700.0), _rho2d, 0.01)
    return sec, fl


def test_pressure_integrates_to_every_generalized_force():
    sec, fl = three_modes()
    m = Model(sec, fl, controller=HeavePD(-3.0, -0.5, flap=(1.0, -0.5, 0.2)), t_half=0.01)
    b = sec.b
    eps, w = _chord_nodes([s.eps_hp for s in fl.shapes], n=120)
    U_shape = np.array([s.u(eps) for s in fl.shapes])
    pcs = [
        pressure_coefficients(sec, m.integrals, mode_sensor_integrals(fl.shapes, e)) for e in eps
    ]
    for U in (17.0, 80.0):
        rows = m.rows([U])
        F = rows["F"][0]
        acc = np.zeros_like(F)
        for i, (e, wi) in enumerate(zip(eps, w)):
            r = m.dp_row([U], pcs[i], rows["w34"], rows["w_eff"])[0]
            wts = np.r_[b, -b * b * (e - sec.eps_ea), b * b * U_shape[:, i]]
            acc += wi * np.outer(wts, r)
        scale = np.abs(F).max(axis=1, keepdims=True)
        assert np.all(np.abs(acc - F) <= 1e-9 * scale)
        # the cross-mode terms are really there (the check is not trivially of one mode)
        Bs = m.basis
        assert abs(F[2, Bs.q.start + 3]) > 1e-3 * abs(F[2, Bs.q.start + 2])
        assert abs(F[3, Bs.qd.start + 4]) > 0


def test_one_mode_flaps_is_the_flap_model():
    ref = Model(*reference_section(), t_half=0.01, controller=HeavePD(-500.0, -25.0))
    one = ref.replace(flap=Flaps((ref.flap,)))
    U = np.array([10.0, 60.0, 200.0])
    for a, c in zip(one.descriptor(U), ref.descriptor(U)):
        assert np.abs(a - c).max() <= 1e-13 * np.abs(c).max()
    assert one.state_names == ref.state_names
    assert one.reversal_speed() == pytest.approx(ref.reversal_speed(), rel=1e-14)
    assert one.reversal_speed(flap=(2.0,)) == pytest.approx(ref.reversal_speed(), rel=1e-14)


def _flutter(m, U_range=(5.0, 400.0), n=200, near=None):
    """Lowest flutter onset; with ``near`` (Hz), of the mode whose frequency is within 10 %."""
    r = stability(m, U_range, n)
    if near is None:
        return r.flutter_speed
    on = [c for c in r.crossings if c.kind == "flutter" and c.direction > 0]
    return min(c.U for c in on if abs(c.frequency - near) < 0.1 * near)


STIFF_FACTORS = (1e1, 1e2, 1e3, 1e4)


# the stiff second mode is meant to be far outside the lag fit's range of k (it is warned)
@pytest.mark.filterwarnings(
    "ignore:.*out of range..the flap mode 2 frequency:aeroservo.errors.DegenerateModelWarning"
)
def test_stiff_light_second_mode_converges_to_one_mode():
    sec, flap = reference_section()
    U1 = _flutter(Model(sec, flap))
    tab = PolynomialShape(0.9, (0.0, 0.0, -0.2), unit="user")
    diffs = []
    for f in STIFF_FACTORS:
        light = Flap(tab, omega_fl=flap.omega_fl * f, m_mod=flap.m_mod / f, Ins=0.0, Ims=0.0)
        U2 = _flutter(Model(sec, (flap, light)))
        diffs.append(abs(U2 - U1) / U1)
    assert all(d2 < d1 for d1, d2 in zip(diffs, diffs[1:]))
    assert diffs[-1] < 1e-5


def split_models(k_factor):
    sec, _ = reference_section()
    cubic = cubic_flap(0.8)
    d = 0.9
    tail = _tail(cubic, d)
    seg1 = CombinedShape(((1.0, cubic), (-1.0, tail)), unit="deg")
    omega = 5 * sec.omega_alpha
    whole = Flap.from_mass_distribution(cubic, sec.b, omega, _rho2d)
    split = Flaps.from_mass_distribution((seg1, tail), sec.b, 0.0, _rho2d)
    k = whole.k_fl
    K = k / 4 * np.ones((2, 2)) + k_factor * k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return Model(sec, whole), Model(sec, split.replace(stiffness=K))


def test_split_mode_tied_by_stiff_spring_converges_to_the_unsplit_mode():
    # The tie adds a fast mode (β1 - β2) that may flutter on its own at some kHz; the
    # section's flutter mode is the one near the unsplit flutter frequency.
    whole, _ = split_models(1.0)
    r = stability(whole, (5.0, 400.0), 200)
    U1, f1 = r.flutter_speed, r.flutter.frequency
    diffs = []
    for kf in (1e0, 1e2, 1e4):
        diffs.append(abs(_flutter(split_models(kf)[1], near=f1) - U1) / U1)
    assert diffs[1] < 0.2 * diffs[0] and diffs[2] < 0.2 * diffs[1]
    assert diffs[-1] < 1e-7


def test_segments_add_up_to_the_shape():
    cubic = cubic_flap(0.8)
    tail = _tail(cubic, 0.9)
    seg1 = CombinedShape(((1.0, cubic), (-1.0, tail)))
    e = np.linspace(-1, 1, 401)
    assert np.allclose(seg1.u(e) + tail.u(e), cubic.u(e), atol=1e-15)
    assert np.all(seg1.u(e[e > 0.9]) == pytest.approx(cubic.u(np.array([0.9]))[0]))


def test_state_names_and_bad_input():
    sec, fl = three_modes()
    m = Model(sec, fl, t_half=(0.01, 0.0, 0.02))
    assert m.dof_names == ("y", "alpha", "beta1", "beta2", "beta3")
    assert m.state_names[-2:] == ["beta_ctrl1", "beta_ctrl3"]
    assert m.input_names == ("beta_off[0]", "beta_off[1]", "beta_off[2]", "w_g")
    with pytest.raises(ValueError, match="t_half"):
        Model(sec, fl, t_half=(0.01, 0.0))
    with pytest.raises(ValueError, match="flap=3"):
        Model(sec, fl, controller=HeavePD(1.0, 1.0, flap=3))
    with pytest.raises(ValueError, match="weights"):
        Model(sec, fl, controller=HeavePD(1.0, 1.0, flap=(1.0, 2.0)))
    with pytest.raises(TypeError, match="modes"):
        Flaps(())
    with pytest.raises(ValueError, match="symmetric"):
        Flaps(fl.modes[:2], stiffness=[[0.0, 1.0], [0.0, 0.0]])


def test_modal_mass_matrix_closed_form():
    b, rho, c, d = 0.5, 3.0, 0.6, 0.85
    shapes = (hinged_flap(c), hinged_flap(d))
    fl = Flaps.from_mass_distribution(shapes, b, (100.0, 200.0), lambda e: rho + 0 * e)

    # ū_i = -(ε - c_i) aft of c_i: M_ij = b³ ρ ∫_max(c_i, c_j)^1 (ε - c_i)(ε - c_j) dε
    def m_ij(ci, cj):
        lo = max(ci, cj)
        F = lambda e: e**3 / 3 - (ci + cj) * e**2 / 2 + ci * cj * e
        return b**3 * rho * (F(1.0) - F(lo))

    ref = np.array([[m_ij(c, c), m_ij(c, d)], [m_ij(d, c), m_ij(d, d)]])
    assert np.allclose(fl.M, ref, rtol=1e-13, atol=0)
    for f, s, om in zip(fl.modes, shapes, (100.0, 200.0)):
        one = Flap.from_mass_distribution(s, b, om, lambda e: rho + 0 * e)
        assert f.m_mod == pytest.approx(one.m_mod, rel=1e-13)
        assert f.Ins == pytest.approx(one.Ins, rel=1e-13)
        assert f.Ims == pytest.approx(one.Ims, rel=1e-13)


# the stiff second mode is meant to be far outside the lag fit's range of k (it is warned)
@pytest.mark.filterwarnings(
    "ignore:.*out of range..the flap mode 2 frequency:aeroservo.errors.DegenerateModelWarning"
)
def test_flutter_mode_of_two_modes_tends_to_the_one_mode_shape():
    """Second formulation: a stiff, light second mode leaves the flutter eigenvector of the
    one-mode model (heave, pitch, flap 1 as before; flap 2 vanishing)."""
    from aeroservo.analysis.modes import flutter_mode

    sec, flap = reference_section()
    one = Model(sec, flap)
    tab = PolynomialShape(0.9, (0.0, 0.0, -0.2), unit="user")
    light = Flap(tab, omega_fl=flap.omega_fl * 1e4, m_mod=flap.m_mod / 1e4, Ins=0.0, Ims=0.0)
    two = Model(sec, (flap, light))
    m1 = flutter_mode(one, stability(one, (5.0, 400.0), 100))
    m2 = flutter_mode(two, stability(two, (5.0, 400.0), 100))
    assert m2.dofs == ("y/b", "alpha", "beta1", "beta2")
    assert np.abs(m2.amplitude[:3] - m1.amplitude).max() < 1e-4
    assert m2.amplitude[3] < 1e-4 * m2.amplitude.max()
    z1, z2 = m1.displacement([0.0, 1.0]), m2.displacement([0.0, 1.0])
    assert np.abs(z2 - z1).max() < 1e-3 * np.abs(z1).max()


def _two_flap_file():
    from aeroservo.files import example_path, load_case

    return load_case(example_path("two_flap_modes")).model


def _closed_loop_cases():
    from aeroservo.model.controllers import AngleOfAttack, PressureDifference

    m = _two_flap_file()
    three = (
        HeavePD(-2.0, -0.4, flap=0),
        PressureDifference(0.1, -0.5, flap=1),
        AngleOfAttack(0.1, -1.5, flap=(0.5, 1.0)),
    )
    two_dp = (PressureDifference(0.13, -0.8, flap=0), PressureDifference(0.05, -0.3, flap=1))
    return [
        ("file, lags", m),
        ("file, zero lag (algebraic Δp loop)", m.replace(t_half=0.0)),
        ("heave + Δp + weighted AoA, mixed lags", m.replace(controller=three, t_half=(0.0, 0.003))),
        ("two Δp points, zero lag", m.replace(controller=two_dp, t_half=0.0)),
    ]


@pytest.mark.parametrize("case", range(4))
def test_block_closed_loop_with_several_controllers_is_the_descriptor(case):
    """The literal python-control blocks joined by control.interconnect (and the zero-lag
    pressure loops closed by control.feedback) against the descriptor pencil, an
    independent formulation of the same equations: eigenvalues to 1e-9."""
    from scipy.optimize import linear_sum_assignment

    from aeroservo.analysis.stability import eigenvalues
    from aeroservo.model.blocks import closed_loop

    name, m = _closed_loop_cases()[case]
    for U in (40.0, 120.0):
        cl = closed_loop(m, U)
        a, b = np.linalg.eigvals(cl.A), eigenvalues(m, U)[0]
        b = b[np.isfinite(b)]
        assert a.size == b.size, name
        r, c = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
        assert np.max(np.abs(a[r] - b[c]) / np.maximum(np.abs(b[c]), 1.0)) < 1e-9, name
        assert cl.input_labels == ["beta_off[0]", "beta_off[1]", "w_g"]
