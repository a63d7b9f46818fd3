"""Frequency-domain flutter (aeroservo.analysis.frequency, docs/theory.md §9.2).

Independent sources: with the rational C(k) of the indicial set, the neutral points of the
frequency-domain flutter equation (no lag states, no descriptor) are the flutter crossings
of the state-space stability sweep (to ~1e-9) for two- and three-flap sections; with
Theodorsen's exact C(k) (Hankel functions), a rigid hinged flap reproduces the independent
Theodorsen-Garrick determinant solution of ``aeroservo.paper.theodorsen`` to rounding.
With controllers (each one's transfer at s = iω in D(s; U0), aeroservo.model.frequency_form)
and the same rational C(k) as the lag states, the neutral points and divergence speeds
are the state-space sweep's crossings, and D(λ; U0) is singular at every eigenvalue λ of the
descriptor pencil (two formulations of the same equations).
"""

import numpy as np
import pytest

from aeroservo.analysis.frequency import aerodynamic_matrix, frequency_flutter, theodorsen_C
from aeroservo.analysis.stability import stability
from aeroservo.model.aerodynamics import JONES
from aeroservo.model.descriptor import Model
from aeroservo.model.section import Flap, Flaps, typical_section
from aeroservo.model.shapes import PolynomialShape, cubic_flap, hinged_flap
from aeroservo.paper import theodorsen as th
from aeroservo.paper.reference import reference_model, reference_section


def flap_and_tab(n=2):
    sec, flap = reference_section()
    tab = Flap(hinged_flap(0.92, unit="rad"), 900.0, 2e-4, -0.02, -0.019)
    third = Flap(PolynomialShape(0.6, (0.0, 0.0, 0.0, -0.5)), 400.0, 1e-3, -0.05, -0.04)
    modes = (flap, tab, third)[:n]
    M = np.zeros((n, n))
    M[0, 1] = M[1, 0] = 1e-6
    return Model(sec, Flaps(modes, mass=M))


@pytest.mark.parametrize("n", [2, 3])
def test_rational_C_matches_state_space_sweep(n):
    m = flap_and_tab(n)
    fd = frequency_flutter(m, C=m.indicial, U_max=300.0)
    r = stability(m, (5.0, 300.0), 300)
    ss = sorted(c.U for c in r.crossings if c.kind == "flutter")
    assert len(fd.points) == len(ss) >= 1
    for p, U in zip(fd.points, ss):
        assert p.U == pytest.approx(U, rel=3e-9)


def test_reference_flap_rational_and_jones():
    m = reference_model("flap")
    fd = frequency_flutter(m, C=m.indicial, U_max=400.0)
    assert fd.flutter_speed == pytest.approx(stability(m, (5, 400), 200).flutter_speed, rel=1e-9)
    mj = m.replace(indicial=JONES)
    fj = frequency_flutter(mj, C=JONES, U_max=400.0)
    assert fj.flutter_speed == pytest.approx(stability(mj, (5, 400), 200).flutter_speed, rel=1e-9)


def test_rigid_hinged_flap_exact_C_matches_theodorsen():
    kw = dict(c=0.6, x_beta=0.0125, r_beta2=0.00125, omega_beta_ratio=1.5)
    ts = th.TypicalSection(a=-0.4, x_alpha=0.2, r_alpha2=0.25, mu=4.0, omega_h_ratio=0.2, **kw)
    ref = th.flutter(ts).points[0]
    sec, fl = typical_section(-0.4, 0.2, 0.25, 4.0, 0.2, **kw)
    fd = frequency_flutter(Model(sec, fl), k_range=(0.05, 20.0), n_k=800)
    p = fd.points[0]
    assert p.U / (sec.b * sec.omega_alpha) == pytest.approx(ref.U_reduced, rel=1e-12)
    assert p.omega / sec.omega_alpha == pytest.approx(ref.omega_ratio, rel=1e-12)


def test_theodorsen_function_and_aerodynamic_matrix():
    # C(k) -> 1 as k -> 0 and 1/2 as k -> oo; the rational set approaches it
    assert theodorsen_C(1e-6) == pytest.approx(1.0, abs=1e-4)
    assert theodorsen_C(1e4) == pytest.approx(0.5, abs=1e-4)
    assert abs(JONES.C(0.3) - theodorsen_C(0.3)) < 0.02
    m = reference_model("flap")
    Q0 = aerodynamic_matrix(m, 1e-9, C=m.indicial)
    # steady lift per unit α: F = U0² Q q, L = 2πρ b U0² α
    assert Q0[0, 1].real == pytest.approx(2 * np.pi * m.section.rho * m.section.b, rel=1e-6)
    with pytest.raises(ValueError, match="k_range"):
        frequency_flutter(reference_model("heave"), k_range=(1.0, 0.5))
    with pytest.raises(TypeError, match="C="):
        aerodynamic_matrix(m, 0.1, C=3)
    assert cubic_flap(0.8).eps_hp == 0.8


def _two_flap_file():
    from aeroservo.files import example_path, load_case

    return load_case(example_path("two_flap_modes")).model


def _sweep_limits(m, U_max):
    r = stability(m, (1.0, U_max), 300)
    flutter = sorted(c.U for c in r.crossings if c.kind == "flutter")
    div = sorted(c.U for c in r.crossings if c.kind == "divergence")
    return flutter, div


@pytest.mark.parametrize(
    "case",
    ["dp_08 Jones", "dp_08 Jones 10 ms lag", "dp_029 Jones", "two flaps (Δp + AoA)"],
)
def test_controlled_section_frequency_domain_equals_the_sweep(case):
    """The frequency-domain solution with a Δp controller, the wake as Jones' two-lag C(k)
    in both, against the state-space sweep (lag states, descriptor pencil) to 1e-9: flutter
    points and divergence speeds."""
    if case.startswith("two"):
        m = _two_flap_file()
    else:
        name = case.split()[0]
        th = 0.01 if "lag" in case else 0.0
        m = reference_model(name, t_half=th).replace(indicial=JONES)
    fd = frequency_flutter(m, C=m.indicial, k_range=(0.01, 100.0), n_k=1000, U_max=300.0)
    flutter, div = _sweep_limits(m, 300.0)
    got = [p.U for p in fd.points if p.U >= 1.0]
    assert len(got) == len(flutter) >= 1
    for a, b in zip(got, flutter):
        assert a == pytest.approx(b, rel=1e-9)
    assert len(fd.divergence) == len(div)
    for a, b in zip(fd.divergence, div):
        assert a == pytest.approx(b, rel=1e-9)


@pytest.mark.parametrize("name", ["heave", "aoa_le", "dp_029", "two"])
def test_frequency_matrix_is_singular_at_the_descriptor_eigenvalues(name):
    """D(λ; U0) with the model's own rational C(k) (continued to complex k = λb/(iU0)) is
    singular at every structural eigenvalue λ of the descriptor pencil."""
    from aeroservo.analysis.stability import eigenvalues
    from aeroservo.model.frequency_form import FrequencyForm, section_frequency_matrix

    m = _two_flap_file() if name == "two" else reference_model(name, t_half=0.005)
    U = 70.0
    lam = eigenvalues(m, U)[0]
    form = FrequencyForm(m)
    lam = lam[np.isfinite(lam) & (np.abs(lam) < 2e3)]
    singular = 0
    for x in lam:
        D = form.matrix(U, x, C=m.indicial)
        sv = np.linalg.svd(D, compute_uv=False)
        singular += sv[-1] < 1e-10 * sv[0]
    assert singular >= 2 * m.nq - 2  # the structural modes; lag/wake poles are not roots of D
    D = section_frequency_matrix(m, U, 3j, C=m.indicial)
    assert D.shape == (m.nq, m.nq) and np.allclose(D, form.matrix(U, 3j, C=m.indicial))
    with pytest.raises(ValueError, match="U="):
        section_frequency_matrix(m, -1.0, 3j)


def test_divergence_of_the_uncontrolled_section_is_the_sweeps():
    """det D(0; U0) = 0 against the sweep's divergence crossings for one and two flap
    modes, with the exact C(k) (C(0) = 1 for every wake model)."""
    for m in (reference_model("flap"), flap_and_tab(2)):
        fd = frequency_flutter(m, n_k=50, U_max=300.0)
        div = _sweep_limits(m, 300.0)[1]
        assert len(div) == len(fd.divergence) >= 1
        assert fd.divergence == pytest.approx(tuple(div), rel=1e-9)


def test_user_state_space_controller_frequency_domain_equals_the_sweep():
    """Any control.StateSpace closed around the plant (ControlledModel): a first-order
    filtered pressure law, its transfer K(s) in D(s; U0), Jones' C(k) in both; the neutral
    point and the divergence speed against the ControlledModel sweep (descriptor of the
    closed loop) to 1e-9."""
    import control as ct

    from aeroservo.model.plant import ControlledModel

    m = reference_model("dp_08", t_half=0.01).replace(indicial=JONES)
    g = m.controller.gains(m, [60.0])["dp"][0]
    K = ct.ss(ct.tf([40.0 * g], [1.0, 40.0]))
    K = ct.ss(K.A, K.B, K.C, K.D, inputs=["dp"], outputs=["beta_set"])
    cm = ControlledModel(m.replace(controller=None), K, eps_p=-0.8)
    fd = frequency_flutter(cm, C=JONES, k_range=(0.01, 100.0), n_k=1000, U_max=300.0)
    flutter, div = _sweep_limits(cm, 300.0)
    assert len(fd.points) == len(flutter) >= 1 and len(fd.divergence) == len(div) >= 1
    assert [p.U for p in fd.points] == pytest.approx(flutter, rel=1e-9)
    assert list(fd.divergence) == pytest.approx(div, rel=1e-9)
    # the static user law g·Δp is the built-in controller at 60 m/s
    static = ControlledModel(
        m.replace(controller=None),
        ct.ss([], [], [], [[g]], inputs=["dp"], outputs=["beta_set"]),
        eps_p=-0.8,
    )
    s = 40j
    assert np.allclose(static.frequency_matrix(60.0, s), m.frequency_matrix(60.0, s), rtol=1e-12)


def _rational_fit(n, k_min=1e-3, k_max=1e2):
    """A least-squares n-lag fit of Theodorsen's C(k) (poles b_i geometric over the k range,
    ΣA_i = 1/2 so that C(∞) = 1/2 exactly); returns the IndicialSet and the largest error."""
    from aeroservo.model.aerodynamics import IndicialSet

    b = np.geomspace(0.5 * k_min, 2 * k_max, n)
    k = np.geomspace(k_min, k_max, 400)
    G = 1j * k[:, None] / (1j * k[:, None] + b[None, :])  # C = 1 - G A
    C = theodorsen_C(k)
    M, y = np.vstack([G.real, G.imag]), np.r_[1 - C.real, -C.imag]
    kkt = np.block([[M.T @ M, np.ones((n, 1))], [np.ones((1, n)), np.zeros((1, 1))]])
    A = np.linalg.solve(kkt, np.r_[M.T @ y, 0.5])[:n]
    return IndicialSet(tuple(A), tuple(b), f"{n}-lag fit"), float(np.abs(1 - G @ A - C).max())


def test_exact_C_with_controllers_is_the_limit_of_high_order_lag_fits():
    """The two-flap example (Δp and AoA loops, actuator lags) with Theodorsen's exact C(k)
    in the frequency domain, against state-space sweeps whose wake is a 10-, 14- and 18-lag
    fit of C(k) (an independent route: lag states, descriptor pencil): the sweep's flutter
    speeds converge to the exact-C(k) ones as the fit error falls (4e-3, 3e-4, 3e-5)."""
    m = _two_flap_file()
    exact = frequency_flutter(m, k_range=(0.01, 100.0), n_k=1000, U_max=300.0)
    ref = [p.U for p in exact.points]
    errs = []
    for n in (10, 14, 18):
        ind, fit_err = _rational_fit(n)
        flutter, div = _sweep_limits(m.replace(indicial=ind), 300.0)
        assert len(flutter) == len(ref)
        errs.append(max(abs(a / b - 1) for a, b in zip(flutter, ref)))
        assert div == pytest.approx(list(exact.divergence), rel=1e-9)  # C(0) = 1 for all
    assert errs[0] > errs[1] > errs[2] and errs[2] < 5e-5


def test_neutral_points_of_any_model_from_its_frequency_matrix():
    """The solution for any model of the contract: sweep starts polished on D(s; U0). With
    the exact C(k) it reproduces the fixed-k solution of frequency_flutter (another route
    to the same roots) to 1e-9; with the model's own rational C(k) the sweep itself."""
    from aeroservo.analysis.frequency import neutral_points
    from aeroservo.model.frequency_form import section_frequency_matrix

    m = _two_flap_file()
    exact = frequency_flutter(m, k_range=(0.01, 100.0), n_k=1000, U_max=300.0)
    got = neutral_points(m, (1.0, 300.0), matrix=lambda U, s: section_frequency_matrix(m, U, s))
    assert [p.U for p in got.points] == pytest.approx([p.U for p in exact.points], rel=1e-9)
    assert [p.omega for p in got.points] == pytest.approx([p.omega for p in exact.points], rel=1e-9)
    assert got.divergence == pytest.approx(exact.divergence, rel=1e-9)
    own = neutral_points(
        m, (1.0, 300.0), matrix=lambda U, s: section_frequency_matrix(m, U, s, C=m.indicial)
    )
    flutter, div = _sweep_limits(m, 300.0)
    assert [p.U for p in own.points] == pytest.approx(flutter, rel=1e-9)
    assert list(own.divergence) == pytest.approx(div, rel=1e-9)


def test_frequency_flutter_of_a_wing_through_its_frequency_matrix():
    """A wing has no fixed-k form: frequency_flutter solves its own frequency_matrix from
    its sweep's starts.  Second routes: the wing's exact_flutter (a secant on its neutral
    eigenvalue, docs/wing.md (W.13)) and its closed-form divergence speed."""
    from aeroservo.model.beam import BeamTable
    from aeroservo.model.strips import uniform_modes
    from aeroservo.model.wing import WingModel

    # Patil, Hodges and Cesnik's (2001) HALE wing, as in tests/test_wing.py
    hale = BeamTable.uniform(
        16.0, chord=1.0, x_ea=0.5, x_cg=0.5, mass=0.75, I_ea=0.1, EI_flap=2e4, GJ=1e4
    )
    w = WingModel(hale, uniform_modes(hale, 4, 2), rho=0.0889, indicial=JONES, n_strips=8)
    res = frequency_flutter(w, U_range=(5.0, 60.0))
    r = stability(w, (5.0, 60.0), 40)
    U, om = w.exact_flutter(r.flutter_speed, r.flutter.frequency)
    assert res.flutter_speed == pytest.approx(U, rel=1e-8)
    assert res.points[0].omega == pytest.approx(om, rel=1e-8)
    assert res.divergence_speed == pytest.approx(w.divergence_speed(), rel=1e-9)
