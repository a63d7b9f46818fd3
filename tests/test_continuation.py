"""The continuation engine (aeroservo.analysis.continuation): answers independent of the grid.

Independent sources: closed forms of synthetic pencils (a stable band of known width
inside one grid cell, an eigenvalue through infinity at a known parameter value); the
number of eigenvalues with ``Re λ > 0`` of the descriptor pencil ``(A, E)`` computed directly
(LAPACK's QZ, scipy) on a dense grid, against the crossings found from coarse grids; the published limits of the
reference section (docs/theory.md §10) for the grid-independence and wide-range checks;
the residual ``(A - λE) v`` of the critical eigenvectors.
"""

import json
import math
import warnings

import numpy as np
import pytest

from aeroservo.analysis import continuation as cont
from aeroservo.analysis.stability import eigenvalues, stability
from aeroservo.errors import DegenerateModelWarning, UnresolvedCrossingWarning
from aeroservo.model.aerodynamics import JONES, RISO_B1_18
from aeroservo.model.controllers import AngleOfAttack, HeavePD, PressureDifference
from aeroservo.model.descriptor import Model
from aeroservo.model.section import Flaps, typical_section
from aeroservo.model.shapes import cubic_flap
from aeroservo.paper.reference import reference_model, reference_models, reference_section

# docs/theory.md §10, zero lag, ω_fl/ω_α = 5, 1-300 m/s: (stable intervals, divergence)
PUBLISHED = {
    "rigid": ([(None, 142.176)], 207.569),
    "flap": ([(None, 158.947)], 195.539),
    "heave": ([(None, 75.281)], 95.993),
    "aoa_le": ([(11.640, 108.139)], 112.633),
    "aoa_34": ([(53.284, 95.834)], 112.633),
    "dp_029": ([(10.176, 128.067)], 151.982),
    "dp_08": ([(24.489, 143.402)], 172.603),
}


def _check_published(r, name):
    ivs, div = PUBLISHED[name]
    assert len(r.stable_intervals) == len(ivs), (name, [str(i) for i in r.stable_intervals])
    for iv, (lo, hi) in zip(r.stable_intervals, ivs):
        assert (iv.lower is None) == (lo is None)
        if lo is not None:
            assert iv.lo == pytest.approx(lo, abs=6e-4)
        assert iv.hi == pytest.approx(hi, abs=6e-4)
    assert r.divergence_speed == pytest.approx(div, abs=6e-4)


@pytest.fixture(scope="module")
def fine():
    return {k: stability(m, (1.0, 300.0), 2000) for k, m in reference_models().items()}


@pytest.mark.parametrize("n", [3, 5, 17])
def test_coarse_grids_agree_with_n_2000(fine, n):
    for name, model in reference_models().items():
        r = stability(model, (1.0, 300.0), n)
        _check_published(r, name)
        f = fine[name]
        assert [(c.kind, c.direction) for c in r.crossings] == [
            (c.kind, c.direction) for c in f.crossings
        ], name
        for a, b in zip(r.crossings, f.crossings):
            assert a.U == pytest.approx(b.U, rel=1e-8)
            assert a.mode == b.mode


def test_fine_grid_published(fine):
    for name, r in fine.items():
        _check_published(r, name)


def test_aoa_34_at_n5_flutters_at_95_834():
    # the band ends in flutter; at 100 m/s a mode is unstable, Re λ = +2.12 (direct eig)
    r = stability(reference_model("aoa_34"), (1.0, 300.0), 5)
    assert len(r.stable_intervals) == 1
    assert r.stable_intervals[0].upper.kind == "flutter"
    lam = eigenvalues(reference_model("aoa_34"), [100.0])[0]
    assert lam.real.max() == pytest.approx(2.12, abs=0.01)
    assert [c.kind for c in r.crossings].count("divergence") == 1


def test_wide_range_rigid_flutters_at_142():
    # the answer, and the warning that the lag fit is extrapolated at the top of the range
    with pytest.warns(DegenerateModelWarning, match="reduced frequency"):
        r = stability(reference_model("rigid"), (1.0, 1e5), 300)
    assert r.stable_intervals[0].hi == pytest.approx(142.176, abs=6e-4)
    assert r.flutter.U == pytest.approx(142.176, abs=6e-4)
    with pytest.warns(DegenerateModelWarning, match="reduced frequency"):
        r6 = stability(reference_model("rigid"), (1.0, 1e6), 50)
    assert r6.flutter.U == pytest.approx(142.176, abs=6e-4)


def test_speed_too_low_for_meaning_is_refused():
    # warned (the reduced frequencies, the pencil) and then refused, before any sweep
    with pytest.warns(DegenerateModelWarning) as rec, pytest.raises(ValueError, match="U_min"):
        stability(reference_model("rigid"), (1e-12, 300.0), 50)
    assert {str(w.message).split(": ")[1] for w in rec} >= {
        "reduced frequency out of range",
        "ill-conditioned pencil",
    }


@pytest.mark.parametrize("bad", [0.0, -1e-6, float("nan"), 1.0, 10.0, float("inf")])
def test_impossible_tolerance_is_refused(bad):
    with pytest.raises(ValueError, match="xtol_rel"):
        stability(reference_model("flap"), (1.0, 300.0), 20, xtol_rel=bad)


def test_tolerance_type():
    with pytest.raises(TypeError, match="xtol_rel"):
        stability(reference_model("flap"), (1.0, 300.0), 20, xtol_rel="1e-8")


def test_chunked_evaluation_gives_the_same_answer(monkeypatch):
    ref = stability(reference_model("dp_029"), (1.0, 300.0), 100)
    monkeypatch.setattr(cont.driver, "CHUNK", 7)  # the grid scan's chunks
    monkeypatch.setattr(cont.eigen, "CHUNK", 7)  # the batched eigenpairs' chunks
    r = stability(reference_model("dp_029"), (1.0, 300.0), 100)
    assert r.crossings == ref.crossings
    np.testing.assert_array_equal(r.U, ref.U)


def test_bounds_warn_instead_of_hanging(monkeypatch):
    monkeypatch.setattr(cont.driver, "MAX_ROUNDS", 0)
    with pytest.warns(UnresolvedCrossingWarning):
        stability(reference_model("aoa_34"), (1.0, 300.0), 3)


# ------------------------------------------------------------------ synthetic pencils
def _pair(p0, eps, omega=1.0):
    """λ = eps - (p - p0)² ± iω: unstable exactly for |p - p0| < √eps."""

    def matrices(p):
        p = np.asarray(p, dtype=float)
        sig = eps - (p - p0) ** 2
        A = np.zeros((p.size, 3, 3))
        A[:, 0, 0] = A[:, 1, 1] = sig
        A[:, 0, 1], A[:, 1, 0] = omega, -omega
        A[:, 2, 2] = -1.0 - p  # a stable real mode
        return np.broadcast_to(np.eye(3), A.shape).copy(), A

    def derivative(p):
        p = np.asarray(p, dtype=float)
        dA = np.zeros((p.size, 3, 3))
        dA[:, 0, 0] = dA[:, 1, 1] = -2 * (p - p0)
        dA[:, 2, 2] = -1.0
        return np.zeros_like(dA), dA

    return cont.Problem(
        matrices,
        lambda p: np.ones((np.size(p), 3)),
        (0, 1, 2),
        ("a", "a", "b"),
        derivative=derivative,
        parameter="p",
        unit="",
        label="pair",
    )


def test_narrow_band_inside_one_cell():
    p0, eps = 0.37, 1e-6  # unstable band of width 2e-3 inside the cell [0, 1]
    prob = _pair(p0, eps)
    r = cont.continuation(prob, [0.0, 1.0, 2.0], xtol_rel=1e-12)
    assert [(c.kind, c.direction) for c in r.crossings] == [("flutter", 1), ("flutter", -1)]
    assert r.crossings[0].value == pytest.approx(p0 - math.sqrt(eps), rel=1e-10)
    assert r.crossings[1].value == pytest.approx(p0 + math.sqrt(eps), rel=1e-10)
    assert [(iv.lo, iv.hi) for iv in r.stable_intervals] == [
        (0.0, r.crossings[0].value),
        (r.crossings[1].value, 2.0),
    ]
    assert r.crossings[0].frequency == pytest.approx(1.0, rel=1e-9)


def test_generic_result_is_parameter_neutral():
    # the closed form of _pair: crossings at p0 ∓ √eps; the result speaks of p, not of U
    p0, eps = 0.37, 1e-6
    r = cont.continuation(_pair(p0, eps), [0.0, 1.0, 2.0], xtol_rel=1e-12)
    assert isinstance(r, cont.ContinuationResult) and not hasattr(r, "U_range")
    assert not hasattr(r, "divergence_static") and r.value_range == (0.0, 2.0)
    d = json.loads(r.to_json())
    assert d["parameter"] == "p" and d["p_range"] == [0.0, 2.0]
    assert d["crossings"][0]["p"] == pytest.approx(p0 - math.sqrt(eps), rel=1e-10)
    assert d["upper_limit_p"] == r.crossings[0].value
    assert d["stable_intervals"][0]["hi"] == r.crossings[0].value
    # the branch names: the dominant group at the first value, on every crossing
    assert r.crossings[0].mode == r.branch_names[r.crossings[0].branch] == "a"
    assert r.crossings[0].participation == pytest.approx({"a": 1.0, "b": 0.0})
    # the queries, one implementation for every result
    assert r.upper_limit == cont.upper_limit(r.stable_intervals)
    assert r.first("flutter", -1) is cont.first_crossing(r.crossings, "flutter", -1)


def test_eigenvalue_through_infinity_is_singular():
    # E = diag(1, p - 0.3), A = diag(-2, 1): λ₂ = 1/(p - 0.3) goes through ∞ at p = 0.3
    def matrices(p):
        p = np.asarray(p, dtype=float)
        E = np.zeros((p.size, 2, 2))
        E[:, 0, 0], E[:, 1, 1] = 1.0, p - 0.3
        A = np.zeros_like(E)
        A[:, 0, 0], A[:, 1, 1] = -2.0, 1.0
        return E, A

    prob = cont.Problem(matrices, lambda p: np.ones((np.size(p), 2)), (0, 1), ("x", "y"))
    r = cont.continuation(prob, np.linspace(0.01, 1.0, 4), xtol_rel=1e-12)
    (c,) = r.crossings
    assert c.kind == "singular" and c.direction == 1  # λ₂ from -∞ ... to +∞ ...
    assert c.value == pytest.approx(0.3, rel=1e-10)
    assert len(r.stable_intervals) == 1 and r.stable_intervals[0].hi == c.value


# ------------------------------------------------------------------ results out
def test_results_to_json_and_critical_eigenvector():
    m = reference_model("heave")
    r = stability(m, (1.0, 300.0), 50)
    d = json.loads(r.to_json())
    assert d["state_names"] == list(m.state_names) and d["parameter"] == "U"
    c = r.flutter
    assert json.loads(c.to_json())["kind"] == "flutter"
    assert str(r.stable_intervals[0]) == "[<=1.000, 75.281]"
    assert json.loads(json.dumps(r.stable_intervals[0].to_dict()))["hi_m_s"] == c.U
    # one to_dict per result, the units in the keys
    assert d["U_range_m_s"] == [1.0, 300.0] and d["flutter_speed_m_s"] == c.U
    assert d["crossings"][0]["U_m_s"] == c.U
    assert d["crossings"][0]["frequency_Hz"] == pytest.approx(c.frequency / (2 * math.pi))
    assert d["branch_names"] == list(r.branch_names)
    # (A - λE) v = 0 at the crossing: the eigenvector is the flutter mode
    E, A, _ = m.descriptor([c.U])
    v = c.eigenvector
    assert np.linalg.norm(v) == pytest.approx(1.0)
    res = np.linalg.norm((A[0] - c.eigenvalue * E[0]) @ v)
    assert res < 1e-8 * np.linalg.norm(A[0])


# ------------------------------------------------------------------ robustness
def _density(eps):
    """A chordwise density of the trailing edge [kg/m²] (the modal masses of random modes)."""
    return 3.0 + 0.0 * np.asarray(eps)


def _random_controller(rng, flap=0):
    fam = rng.integers(3)
    if fam == 0:
        return HeavePD(A_y=rng.uniform(-1000, 0), B_y=rng.uniform(-50, 0), flap=flap)
    if fam == 1:
        return AngleOfAttack(A_alpha=rng.uniform(0, 2), eps_ctrl=rng.uniform(-2, 1), flap=flap)
    return PressureDifference(A_dp=rng.uniform(0, 1), eps_p=rng.uniform(-0.95, 0.95), flap=flap)


def random_models(rng, count, kinds=(0, 1, 2)):
    """Random models of the ``kinds``: 0 typical sections, 1 typical sections with a hinged
    flap, 2 the reference section with one controller of any family, 3 the reference
    section with 2-3 flap modes (cubic shapes from random hinges, the modal masses from one
    chordwise density) and 0-3 controllers on random modes."""
    out = []
    while len(out) < count:
        kind = kinds[rng.integers(len(kinds))]
        try:
            if kind == 0:
                sec, flap = typical_section(
                    a=rng.uniform(-0.6, 0.2),
                    x_alpha=rng.uniform(0.0, 0.3),
                    r_alpha2=rng.uniform(0.15, 0.5),
                    mu=rng.uniform(3, 60),
                    omega_h_ratio=rng.uniform(0.2, 1.5),
                )
                out.append(Model(sec, indicial=JONES if rng.random() < 0.5 else RISO_B1_18))
            elif kind == 1:
                sec, flap = typical_section(
                    a=rng.uniform(-0.6, 0.2),
                    x_alpha=rng.uniform(0.0, 0.3),
                    r_alpha2=rng.uniform(0.15, 0.5),
                    mu=rng.uniform(3, 60),
                    omega_h_ratio=rng.uniform(0.2, 1.5),
                    c=rng.uniform(0.3, 0.7),
                    x_beta=rng.uniform(0.0, 0.02),
                    r_beta2=rng.uniform(0.002, 0.01),
                    omega_beta_ratio=rng.uniform(0.5, 4.0),
                )
                out.append(Model(sec, flap))
            elif kind == 2:
                sec, flap = reference_section(rng.uniform(1.0, 10.0))
                ctrl = _random_controller(rng)
                t = 0.0 if rng.random() < 0.5 else rng.uniform(0, 0.02)
                out.append(Model(sec, flap, controller=ctrl, t_half=t))
            else:
                sec, _ = reference_section()
                nf = int(rng.integers(2, 4))
                hinges = np.sort(rng.uniform(0.55, 0.92, nf))
                shapes = tuple(cubic_flap(float(h)) for h in hinges)
                omegas = sec.omega_alpha * rng.uniform(1.0, 10.0, nf)
                fl = Flaps.from_mass_distribution(shapes, sec.b, tuple(omegas), _density, 0.01)
                ctrls = tuple(
                    _random_controller(rng, int(rng.integers(nf)))
                    for _ in range(rng.integers(0, 4))
                )
                t = tuple(0.0 if rng.random() < 0.5 else rng.uniform(0, 0.02) for _ in range(nf))
                out.append(Model(sec, fl, controller=ctrls or None, t_half=t))
        except ValueError:
            continue
    return out


def direct_eigenvalues(model, U):
    """The eigenvalues of the descriptor pencil ``(A, E)`` at each speed by LAPACK's QZ
    (scipy), which needs neither ``E⁻¹`` nor the speed pencil: a second formulation, exact
    to rounding where ``E`` is close to singular too.  Returns the eigenvalues ``(k, n)``
    (NaN where infinite) and, per speed, whether one of them is infinite within rounding
    (``|β| ≤ 100 n eps max|β|``: ``E`` singular to working precision, the sign of that
    eigenvalue undetermined)."""
    from scipy.linalg import eigvals

    E, A = model.descriptor(np.asarray(U, dtype=float))[:2]
    ab = [eigvals(a, e, homogeneous_eigvals=True) for a, e in zip(A, E)]
    alpha, beta = np.array([x[0] for x in ab]), np.array([x[1] for x in ab])
    tiny = (
        np.abs(beta)
        <= 100 * beta.shape[1] * np.finfo(float).eps * np.abs(beta).max(axis=1)[:, None]
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = np.where(tiny, np.nan, alpha / np.where(tiny, 1.0, beta))
    return lam, tiny.any(axis=1)


def disagreements(model, n, dense=400):
    """Dense-grid points where the unstable count differs from the coarse-grid answer."""
    ref = model.section.b * model.section.omega_alpha
    U_range = (0.05 * ref, 50.0 * ref)
    r = stability(model, U_range, n)
    U = np.geomspace(*U_range, dense)
    lam, at_infinity = direct_eigenvalues(model, U)
    direct = cont.unstable_count(lam)
    pred = np.full(U.size, cont.unstable_count(r.eigenvalues[:1])[0])
    for c in r.crossings:
        pred[U > c.U] += c.direction * (2 if c.kind == "flutter" else 1)
    near = np.zeros(U.size, dtype=bool)
    for c in r.crossings:
        near |= np.abs(U - c.U) <= 1e-6 * c.U
    near |= np.any(np.abs(lam.real) <= 1e-9 * np.abs(lam), axis=1) | at_infinity
    return int(np.sum((pred != direct) & ~near))


@pytest.mark.parametrize(
    "kinds, count", [((0, 1, 2), 40), ((3,), 12)], ids=["one-flap", "several-modes"]
)
@pytest.mark.filterwarnings("error")  # no warning of any kind (numpy's included)
def test_random_models_agree_with_dense_counts(kinds, count):
    rng = np.random.default_rng(20100151)
    bad = 0
    models = random_models(rng, count, kinds)
    for model in models:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            bad += disagreements(model, int(rng.integers(5, 11))) > 0
    assert bad == 0
    if kinds == (3,):  # the loop did see several modes and several loops
        assert all(m.nf >= 2 for m in models)
        assert any(isinstance(m.controller, tuple) and len(m.controller) >= 2 for m in models)


@pytest.mark.filterwarnings("error")
def test_inverse_form_keeps_complex_values_without_a_warning():
    # the zero-lag Δp loop at ε = 0.8 from 0.5 m/s: at the lowest speed every eigenvalue of
    # E⁻¹A is real and E is close to singular, and the inverse form's eigenvalues, complex,
    # were stored into the real array (numpy's ComplexWarning, the imaginary part lost)
    from aeroservo.analysis.stability import speed_problem

    model = reference_model("dp_08")
    r = stability(model, (0.5, 1000.0), 20)
    prob = speed_problem(model)
    (lam, _), *_ = cont.eigenvalues_with_rounding([prob], [0.5])
    assert np.iscomplexobj(lam)
    # the same limits as from a wider grid (independent of the grid, and so of the form
    # the engine happened to take at the lowest speed)
    r2 = stability(model, (0.5, 1000.0), 200)
    assert [c.kind for c in r.crossings] == [c.kind for c in r2.crossings]
    for a, b in zip(r.crossings, r2.crossings):
        assert a.U == pytest.approx(b.U, rel=1e-8)


def _near_singular_model():
    """Three flap modes, two zero-lag pressure loops: ``E`` is singular near 8.05 m/s, where
    a complex pair of |λ| ~ 1e5 meets and one eigenvalue goes through infinity."""
    sec, _ = reference_section()
    shapes = tuple(cubic_flap(h) for h in (0.63, 0.71, 0.89))
    fl = Flaps.from_mass_distribution(shapes, sec.b, (113.0, 566.0, 321.0), _density, 0.01)
    ctrl = (
        AngleOfAttack(A_alpha=1.25, eps_ctrl=-1.98, flap=2),
        PressureDifference(A_dp=0.92, eps_p=0.81, flap=2),
        PressureDifference(A_dp=0.14, eps_p=-0.59, flap=1),
    )
    return Model(sec, fl, controller=ctrl, t_half=(0.017, 0.0, 0.0))


def test_near_singular_E_keeps_the_small_eigenvalues():
    # 1e-9 from det E = 0, E⁻¹A has |λ_max| ~ 1e10 and its small eigenvalues are off by
    # ~0.1 (the damping of the heave mode is 0.06): the engine's values against LAPACK's
    # generalized eigenvalues of (A, E) (QZ), which do not suffer from a singular E
    from scipy.linalg import eig

    from aeroservo._assign import greedy_assignment
    from aeroservo.analysis.stability import speed_problem

    model = _near_singular_model()
    r = stability(model, (1.0, 300.0), 50)
    Us = next(c.U for c in r.crossings if c.kind == "singular")
    prob = speed_problem(model)
    q = Us * (1 + np.array([-1e-9, 1e-9, -1e-8, 1e-6]))
    lam = cont._evaluate([cont._Eval(cont._Points(prob), q.copy())])[0][0]
    E, A = prob.matrices(q)[:2]
    for k in range(q.size):
        # the structural, wake and controller modes (|λ| < 1e4); the pair near 2e5 is at an
        # exceptional point, where both computations agree to about sqrt(eps) only
        ref = eig(A[k], E[k], right=False)
        ref = ref[np.abs(ref) < 1e4]
        got = lam[k][np.abs(lam[k]) < 1e4]
        assert got.size == ref.size
        pair = greedy_assignment(np.abs(got[:, None] - ref[None, :]))
        assert np.abs(got - ref[pair]).max() <= 1e-6 * np.abs(ref).max(), q[k]


def test_singular_point_gives_the_same_crossings_on_any_grid():
    model = _near_singular_model()
    ref = model.section.b * model.section.omega_alpha
    U_range = (0.05 * ref, 50.0 * ref)
    fine = stability(model, U_range, 400).crossings
    assert [c.kind for c in fine].count("singular") == 1
    for n in range(5, 11):
        got = stability(model, U_range, n).crossings
        assert [c.kind for c in got] == [c.kind for c in fine], n
        assert all(abs(a.U - b.U) <= 1e-8 * b.U for a, b in zip(got, fine)), n
        assert disagreements(model, n) == 0, n


def test_sign_changes_at_rounding_level_are_warned():
    # two almost equal flap modes (hinges 2e-4 apart): E is ill-conditioned at every speed,
    # and where A turns singular too (near 1321 m/s) Re λ changes sign hundreds of times
    # within 1e-6 m/s. The tool says the model is degenerate, and that those are not
    # stability changes it can resolve.
    sec, _ = reference_section()
    shapes = (cubic_flap(0.7368), cubic_flap(0.7370))
    fl = Flaps.from_mass_distribution(shapes, sec.b, (120.25, 456.32), _density, 0.01)
    ctrl = (
        AngleOfAttack(A_alpha=0.847, eps_ctrl=0.998, flap=0),
        HeavePD(A_y=-959.6, B_y=-12.93, flap=1),
        PressureDifference(A_dp=0.715, eps_p=0.769, flap=1),
    )
    model = Model(sec, fl, controller=ctrl, t_half=(0.0147, 0.0106))
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        stability(model, (1.571, 1571.0), 7)
    kinds = {w.category for w in rec}
    assert DegenerateModelWarning in kinds
    assert any(
        issubclass(w.category, UnresolvedCrossingWarning) and "sign changes of Re" in str(w.message)
        for w in rec
    )


def test_ill_conditioned_mass_is_resolved_by_the_inverse_form():
    # three almost equal flap modes (hinges within 2e-3): the mass matrix E is constant
    # and near singular (cond ~1e18), E⁻¹A has |λ_max| ~ 1e12, and its small eigenvalues
    # are off by up to 1e-4 at the lowest speed. The engine takes them from A⁻¹E there,
    # so the lowest speed is not refused as below rounding (as it was while the check
    # used eps‖E⁻¹A‖ ~ 80 1/s). Its eigenvalues there against the exact ones of the
    # descriptor's (A, E) (mpmath, 60 digits), and its stable speeds against LAPACK's QZ
    # on (A, E) at 300 speeds, a second formulation that needs no E⁻¹.
    mp = pytest.importorskip("mpmath")
    from aeroservo._assign import greedy_assignment

    sec, _ = reference_section()
    shapes = tuple(cubic_flap(h) for h in (0.7075, 0.7089, 0.7095))
    fl = Flaps.from_mass_distribution(shapes, sec.b, (411.4, 530.7, 387.3), _density, 0.01)
    ctrl = AngleOfAttack(A_alpha=1.167, eps_ctrl=0.719, flap=0)
    model = Model(sec, fl, controller=ctrl, t_half=(0.0, 0.0, 0.0098))
    ref = sec.b * sec.omega_alpha
    U_range = (0.05 * ref, 50.0 * ref)
    E, A = (x[0] for x in model.descriptor([U_range[0]])[:2])
    assert np.linalg.cond(E) > 1e15
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DegenerateModelWarning)  # cond E, said once more
        fine = stability(model, U_range, 400)
        coarse = {n: stability(model, U_range, n) for n in (5, 8)}
    mp.mp.dps = 60
    exact = mp.eig(
        mp.inverse(mp.matrix(E.tolist())) * mp.matrix(A.tolist()), left=False, right=False
    )
    exact = np.array([complex(x) for x in exact])
    exact = exact[np.abs(exact) < 1e6]  # all but the one near 7e11, off by 1e-5 relative
    got = fine.eigenvalues[0][np.abs(fine.eigenvalues[0]) < 1e6]
    err = np.abs(got - exact[greedy_assignment(np.abs(got[:, None] - exact[None, :]))])
    slow = np.abs(got) < 1e3  # the structural, wake and controller modes
    assert err[slow].max() <= 1e-10 * np.abs(got[slow]).max()
    assert (err <= 1e-8 * np.abs(got)).all()  # the fast ones, to about eps ‖A⁻¹E‖ |λ|²
    for r in coarse.values():
        assert [c.kind for c in r.crossings] == [c.kind for c in fine.crossings]
        assert all(abs(a.U - b.U) <= 1e-6 * b.U for a, b in zip(r.crossings, fine.crossings))
    U = np.geomspace(*U_range, 300)
    stable = np.zeros(U.size, dtype=bool)
    for iv in fine.stable_intervals:
        stable |= (U >= iv.lo) & (U <= iv.hi)
    lam, at_infinity = direct_eigenvalues(model, U)  # (QZ's far-out one: infinite at some)
    ok = ~at_infinity
    assert stable[ok].any() and not stable[ok].all()
    assert np.array_equal(stable[ok], cont.unstable_count(lam[ok]) == 0)
    # and where QZ cannot say (up to 90 m/s), the 60-digit eigenvalues at four speeds
    for u in (20.0, 40.0, 60.0, 80.0):
        E, A = (x[0] for x in model.descriptor([u])[:2])
        ex = mp.eig(
            mp.inverse(mp.matrix(E.tolist())) * mp.matrix(A.tolist()), left=False, right=False
        )
        inside = any(iv.lo <= u <= iv.hi for iv in fine.stable_intervals)
        assert inside == (cont.unstable_count(np.array([complex(x) for x in ex]))[0] == 0), u


def test_a_crossing_cell_that_hides_two_more_is_subdivided():
    # near 90 m/s a complex pair becomes real, one of the two dips into the stable half
    # plane for 2.6 m/s and comes back, and the pair, complex again, regains damping at
    # 93.0 m/s: one sign change between the ends of a cell, three inside. The bent path
    # (tangents far from the chord) puts the cell in doubt, on every grid.
    sec, _ = reference_section()
    shapes = tuple(cubic_flap(h) for h in (0.7071, 0.7129, 0.8106))
    fl = Flaps.from_mass_distribution(shapes, sec.b, (360.5, 153.4, 484.8), _density, 0.01)
    ctrl = (
        HeavePD(A_y=-110.9, B_y=-38.5, flap=2),
        AngleOfAttack(A_alpha=1.465, eps_ctrl=-1.027, flap=1),
        PressureDifference(A_dp=0.849, eps_p=0.775, flap=1),
    )
    model = Model(sec, fl, controller=ctrl, t_half=(0.0159, 0.0131, 0.0146))
    ref = model.section.b * model.section.omega_alpha
    U_range = (0.05 * ref, 50.0 * ref)
    fine = stability(model, U_range, 400).crossings
    assert [c.kind for c in fine][1:3] == ["divergence", "divergence"]
    for n in range(5, 11):
        got = stability(model, U_range, n).crossings
        assert [c.kind for c in got] == [c.kind for c in fine], n
        assert all(abs(a.U - b.U) <= 1e-8 * b.U for a, b in zip(got, fine)), n
        assert disagreements(model, n) == 0, n
