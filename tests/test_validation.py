"""Cross-validation of the state-space tool against Theodorsen's method; N-point convergence.

Independent sources: the Theodorsen & Garrick determinant method of aeroservo.paper.theodorsen
(no shared code with the state-space model), the published values of docs/theory.md §9, and the
exact shape integrals against their N-point sums.
"""

import dataclasses
from functools import cached_property

import numpy as np
import pytest

from aeroservo.analysis.stability import stability
from aeroservo.cli import main
from aeroservo.model.aerodynamics import FLAT_PLATE, JONES, QUASI_STEADY
from aeroservo.model.descriptor import Model
from aeroservo.model.integrals import discretized_integrals, shape_integrals
from aeroservo.model.section import typical_section
from aeroservo.paper import theodorsen as th
from aeroservo.paper.reference import reference_model
from aeroservo.paper.validation import (
    PUBLISHED_CASES,
    THREE_DOF_BASE,
    DiscretizedModel,
    compare_case,
    convergence,
    cross_validate_three_dof,
    cross_validate_two_dof,
    state_space_model,
)

# Parameter sets for the exact-equivalence test: two DOF and three DOF, with flap
# unbalance, other hinge and axis positions, and the low-speed high-k band.
CASES = {
    "2dof Hodges-Pierce": PUBLISHED_CASES["Hodges & Pierce"]["params"],
    "2dof NACA 685": PUBLISHED_CASES["NACA 685 two-DOF"]["params"],
    "2dof w_h=0": dict(a=-0.4, x_alpha=0.1, r_alpha2=0.25, mu=10.0, omega_h_ratio=0.0),
    "3dof w_b=1.5": dict(THREE_DOF_BASE, mu=10.0, omega_beta_ratio=1.5),
    "3dof low-speed band": dict(THREE_DOF_BASE, mu=10.0, omega_beta_ratio=0.9),
    "3dof unbalanced flap": dict(
        a=-0.3,
        c=0.5,
        x_alpha=0.15,
        x_beta=0.01,
        r_alpha2=0.3,
        r_beta2=0.005,
        omega_h_ratio=0.4,
        omega_beta_ratio=1.3,
        mu=8.0,
    ),
    "3dof mu=4": dict(THREE_DOF_BASE, mu=4.0, omega_beta_ratio=0.6),
}


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("indicial", [JONES, FLAT_PLATE], ids=["Jones", "flat plate"])
def test_same_lags_exact_equivalence(name, indicial):
    """State space with lag terms == Theodorsen's determinant with C = C_lag, every boundary."""
    p = compare_case(CASES[name], indicial, exact=())
    assert p.ss, "no flutter boundary found"
    assert p.branches_agree, (p.ss, p.lag)
    du, dw = p.equivalence
    assert du < 1e-8 and dw < 1e-8, (p.ss, p.lag)


def test_low_speed_band_found_by_both():
    """μ=10, ω_β/ω_α=0.9: the weakly unstable band, with exact C(k) and with the lags."""
    p = compare_case(CASES["3dof low-speed band"], FLAT_PLATE)
    assert [d for _, d, _ in p.ss] == [1, -1, 1]
    # exact C(k) has the same three boundaries (theodorsen module: 0.105244, 0.569236, 1.764784)
    assert len(p.exact) == 3
    assert p.exact[0][0] == pytest.approx(0.105244, rel=1e-5)
    assert p.exact[2][0] == pytest.approx(1.764778, rel=1e-5)
    # lag approximation error of the three-term set on this branch: below 0.5 %, 3.5 %, 0.1 %
    err = [abs(a[0] - b[0]) / b[0] for a, b in zip(p.ss, p.exact)]
    assert err[0] < 5e-3 and err[1] < 3.5e-2 and err[2] < 1e-3


@pytest.mark.parametrize("case", ["Hodges & Pierce", "NACA 685 two-DOF"])
def test_published_jones_values(case):
    c = PUBLISHED_CASES[case]
    r = stability(state_space_model(c["params"], JONES), (0.05, 5), 200)
    assert r.flutter_speed == pytest.approx(c["jones"][0], abs=6e-5)
    if c["jones"][1] is not None:
        assert r.flutter.frequency == pytest.approx(c["jones"][1], abs=6e-5)
    # exact C(k): the flat-plate set is within its lag accuracy (< 1 %) of the published value
    rf = stability(state_space_model(c["params"], FLAT_PLATE), (0.05, 5), 200)
    assert abs(rf.flutter_speed - c["exact"][0]) / c["exact"][0] < 1e-2


@pytest.mark.parametrize("case", ["Hodges & Pierce", "NACA 685 two-DOF"])
def test_divergence_two_dof(case):
    c = PUBLISHED_CASES[case]
    r = stability(state_space_model(c["params"], FLAT_PLATE), (0.05, 5), 200)
    assert r.divergence_static == pytest.approx(c["divergence"], abs=5e-5)


@pytest.mark.parametrize("wb", [0.9, 1.5])
def test_divergence_three_dof_against_theodorsen(wb):
    """Static (k → 0) limit: independent of C(k); state-space sweep vs the 2x2 eigenproblem."""
    p = compare_case(dict(THREE_DOF_BASE, mu=10.0, omega_beta_ratio=wb), JONES, exact=())
    assert p.ss_divergence == pytest.approx(p.divergence, rel=1e-8)


# ------------------------------------------------------------------ the tests can fail
def _perturbed_model(params, indicial, which, i, j):
    """A model with one load coefficient sign-flipped (a deliberate 'sign slip')."""
    section, flap = typical_section(**params)

    @dataclasses.dataclass(frozen=True)
    class Slipped(Model):
        @cached_property
        def loads(self):
            lc = Model.loads.func(self)
            arr = getattr(lc, which).copy()
            if arr.ndim == 1:
                arr[i] = -arr[i]
            else:
                arr[i, j] = -arr[i, j]
            return dataclasses.replace(lc, **{which: arr})

    return Slipped(section, flap, indicial=indicial)


SLIPS = [
    ("N_rate", 2, 1),
    ("N_rate", 1, 2),
    ("N_disp", 1, 2),
    ("N_disp", 2, 2),
    ("N_acc", 2, 0),
    ("N_acc", 1, 2),
    ("n_w", 2, None),
    ("d_w", 2, None),
    ("e_w", 2, None),
    ("N_rate", 0, 1),
]


@pytest.mark.parametrize("which,i,j", SLIPS)
def test_sign_slip_breaks_agreement(which, i, j):
    """Flip the sign of one load term: the exact agreement with Theodorsen is lost."""
    params = CASES["3dof unbalanced flap"]
    speeds = np.geomspace(0.02, 6.0, 300)
    good = stability(state_space_model(params, JONES), speeds=speeds)
    bad = stability(_perturbed_model(params, JONES, which, i, j), speeds=speeds)
    ref = th.flutter(th.TypicalSection(**params), k_range=(0.02, 60), n_k=250, C=JONES.C)
    ref_u = [q.U_reduced for q in ref.points if q.U_reduced <= 6.0]
    good_u = [c.U for c in good.crossings if c.kind == "flutter"]
    bad_u = [c.U for c in bad.crossings if c.kind == "flutter"]
    assert np.allclose(good_u, ref_u, rtol=1e-8)
    assert len(bad_u) != len(ref_u) or not np.allclose(bad_u, ref_u, rtol=1e-4)


def test_conjugated_C_breaks_agreement():
    params = CASES["3dof w_b=1.5"]
    good = compare_case(params, JONES, exact=())
    conj = th.flutter(
        th.TypicalSection(**params), k_range=(0.02, 60), n_k=250, C=lambda k: np.conj(JONES.C(k))
    )
    u = [q.U_reduced for q in conj.points if q.U_reduced <= 6.0]
    assert good.branches_agree and good.equivalence[0] < 1e-8
    assert len(u) != len(good.ss) or abs(u[0] - good.ss_onset) / good.ss_onset > 1e-3


# ------------------------------------------------------------------ curves (few points)
def test_two_dof_curve_against_published():
    c = cross_validate_two_dof(0.2, 4.0, FLAT_PLATE, ratios=(0.0, 0.6, 1.2))
    assert c.max_equivalence < 1e-8 and not c.branch_mismatches
    assert c.max_published_error < 1e-4  # Theodorsen exact vs NACA 685 table
    assert c.max_lag_error < 1.5e-2  # three-term set vs exact C(k)
    assert "published" in c.table()


def test_three_dof_curve_quick():
    c = cross_validate_three_dof(10.0, JONES, ratios=(0.8, 1.2))
    assert c.max_equivalence < 1e-8 and not c.branch_mismatches
    assert c.max_lag_error < 2e-2  # Jones' two terms vs exact C(k)


@pytest.mark.slow
@pytest.mark.parametrize("mu", [4.0, 10.0])
def test_full_curves(mu):
    for ind in (FLAT_PLATE, JONES):
        for c in (cross_validate_two_dof(0.2, mu, ind), cross_validate_three_dof(mu, ind)):
            assert c.max_equivalence < 1e-8 and not c.branch_mismatches


# ------------------------------------------------------------------ convergence
def test_discretized_model_uses_n_point_integrals():
    m = reference_model("dp_08")
    d = DiscretizedModel.from_model(m, 200)
    ref = discretized_integrals(m.flap.shape, m.section.b, 200)
    assert d.integrals == ref
    assert d.integrals != m.integrals
    assert not np.allclose(d.loads.n_w, m.loads.n_w)
    assert not np.allclose(d.pencil(np.array([100.0]))[1], m.pencil(np.array([100.0]))[1])
    assert d.pressure.steady_per_beta != pytest.approx(m.pressure.steady_per_beta, rel=1e-3)


def test_discretized_integrals_converge_to_exact():
    sh = reference_model("flap").flap.shape
    e = shape_integrals(sh, 0.5)
    err = [abs(discretized_integrals(sh, 0.5, n).H_y / e.H_y - 1) for n in (500, 2000, 8000)]
    # product midpoint rule: the trailing-edge panel (weight ~ 1/√(1-ε) integrated
    # exactly, ū sampled at its centre) leaves an O(Δ^{3/2}) error, 8x smaller when N is
    # quadrupled
    assert err[1] == pytest.approx(err[0] / 8, rel=0.15)
    assert err[2] == pytest.approx(err[1] / 8, rel=0.15)


def test_convergence_hinged_flap():
    p = dict(THREE_DOF_BASE, mu=10.0, omega_beta_ratio=1.5)
    r = convergence(state_space_model(p), (50, 500, 2000), speeds=np.geomspace(0.02, 3, 200))
    exact = compare_case(p, FLAT_PLATE, exact=()).ss_onset
    assert r.exact == pytest.approx(exact, rel=1e-9)
    err = np.abs(r.rel_error)
    assert err[0] > err[1] > err[2] and err[2] < 1e-3  # converges to the exact integrals
    assert "2000" in r.table()


def test_convergence_cubic_flap_biased_below_500_points():
    # The paper (docs/theory.md §9): flutter speeds from N-point integrals are biased below
    # 500 points.  For the reference cubic flap the bias is several percent at N = 200.
    r = convergence(reference_model("flap"), (200, 2000), speeds=np.linspace(100, 220, 60))
    err = np.abs(r.rel_error)
    assert err[0] > 0.03 and err[1] < 5e-3


def test_errors():
    with pytest.raises(ValueError, match="n_points"):
        DiscretizedModel.from_model(reference_model("flap"), 1)
    with pytest.raises(ValueError, match="flap"):
        DiscretizedModel(reference_model("rigid").section, None)
    with pytest.raises(ValueError, match="lag terms"):
        compare_case(CASES["2dof NACA 685"], QUASI_STEADY)
    with pytest.raises(ValueError, match="U_range"):
        convergence(reference_model("flap"))


def test_cli_validate_quick(capsys):
    rc = main(
        [
            "validate",
            "--quick",
            "--study",
            "2dof",
            "--summary-only",
            "--no-convergence",
            "--no-marching",
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0
    assert "Largest disagreement per curve" in out and "Hodges & Pierce" in out
    assert "DIFFER" not in out


# ------------------------------------------------------------------ several flap modes
def _two_flap_file():
    from aeroservo.files import example_path, load_case

    return load_case(example_path("two_flap_modes")).model


def test_discretized_model_of_one_mode_as_flaps_is_the_flap_model():
    """The several-mode path with one mode (Flaps of one Flap) gives the one-mode N-point
    integrals and limits (the cross terms vanish)."""
    from aeroservo.model.section import Flaps

    m = reference_model("dp_08")
    one = DiscretizedModel.from_model(m, 300)
    many = DiscretizedModel.from_model(m.replace(flap=Flaps((m.flap,))), 300)
    for f in ("H_y", "H_dydx", "F_dydx", "F_y", "G_dydx", "G_y", "P_yy", "P_xx"):
        assert np.ravel(getattr(many.integrals, f))[0] == pytest.approx(
            getattr(one.integrals, f), rel=1e-13
        )
    assert many.pressure.steady_per_beta == pytest.approx(one.pressure.steady_per_beta, rel=1e-13)


def test_discretized_cross_terms_converge_to_the_exact_mode_integrals():
    """P_yy, P_xx (polarization) and Q (sensor sums) of the two-flap example's modes
    against mode_integrals (adaptive quadrature split at the other hinge, a separate
    code): the error falls with N; Q is antisymmetric."""
    m = _two_flap_file()
    ex = m.integrals
    errs = []
    for N in (200, 800, 3200):
        d = DiscretizedModel.from_model(m, N).integrals
        assert np.allclose(d.Q, -d.Q.T, rtol=0, atol=1e-15)
        errs.append(
            [abs(getattr(d, f)[0, 1] / getattr(ex, f)[0, 1] - 1) for f in ("P_yy", "P_xx", "Q")]
        )
    errs = np.array(errs)
    assert np.all(errs[1] < errs[0]) and np.all(errs[2] < errs[1])
    assert errs[2].max() < 1e-3


def test_discretized_two_flap_model_converges_to_the_continuous_one():
    """The flutter speed (Δp and AoA loops closed) and divergence speed of the two-flap
    example with N-point integrals converge to the continuous model's as N grows."""
    m = _two_flap_file()
    exact = stability(m, (100, 200), 100)
    errs = []
    for N in (200, 800, 3200):
        r = stability(DiscretizedModel.from_model(m, N), (100, 200), 100)
        errs.append(
            (
                abs(r.flutter_speed / exact.flutter_speed - 1),
                abs(r.divergence_speed / exact.divergence_speed - 1),
            )
        )
    errs = np.array(errs)
    assert np.all(errs[1] < errs[0] / 4) and np.all(errs[2] < errs[1] / 4)
    assert errs[2].max() < 2e-3
