"""The continuation engine (aeroservo.analysis.continuation): answers independent of the grid.

Independent sources: closed forms of synthetic pencils (a stable band of known width
inside one grid cell, an eigenvalue through infinity at a known parameter value); the
number of eigenvalues with ``Re λ > 0`` computed directly (``numpy.linalg.eigvals``) on a
dense grid, against the crossings found from coarse grids; the published limits of the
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
from aeroservo.model.section import typical_section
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
    monkeypatch.setattr(cont, "CHUNK", 7)
    r = stability(reference_model("dp_029"), (1.0, 300.0), 100)
    assert r.crossings == ref.crossings
    np.testing.assert_array_equal(r.U, ref.U)


def test_bounds_warn_instead_of_hanging(monkeypatch):
    monkeypatch.setattr(cont, "MAX_ROUNDS", 0)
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
    assert json.loads(json.dumps(r.stable_intervals[0].to_dict()))["hi"] == c.U
    # (A - λE) v = 0 at the crossing: the eigenvector is the flutter mode
    E, A, _ = m.descriptor([c.U])
    v = c.eigenvector
    assert np.linalg.norm(v) == pytest.approx(1.0)
    res = np.linalg.norm((A[0] - c.eigenvalue * E[0]) @ v)
    assert res < 1e-8 * np.linalg.norm(A[0])


# ------------------------------------------------------------------ robustness
def random_models(rng, count):
    """Typical sections with and without flaps, reference sections with controllers."""
    out = []
    while len(out) < count:
        kind = rng.integers(3)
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
            else:
                sec, flap = reference_section(rng.uniform(1.0, 10.0))
                fam = rng.integers(3)
                if fam == 0:
                    ctrl = HeavePD(A_y=rng.uniform(-1000, 0), B_y=rng.uniform(-50, 0))
                elif fam == 1:
                    ctrl = AngleOfAttack(A_alpha=rng.uniform(0, 2), eps_ctrl=rng.uniform(-2, 1))
                else:
                    ctrl = PressureDifference(
                        A_dp=rng.uniform(0, 1), eps_p=rng.uniform(-0.95, 0.95)
                    )
                t = 0.0 if rng.random() < 0.5 else rng.uniform(0, 0.02)
                out.append(Model(sec, flap, controller=ctrl, t_half=t))
        except ValueError:
            continue
    return out


def disagreements(model, n, dense=400):
    """Dense-grid points where the unstable count differs from the coarse-grid answer."""
    ref = model.section.b * model.section.omega_alpha
    U_range = (0.05 * ref, 50.0 * ref)
    r = stability(model, U_range, n)
    U = np.geomspace(*U_range, dense)
    direct = cont.unstable_count(eigenvalues(model, U))
    pred = np.full(U.size, cont.unstable_count(r.eigenvalues[:1])[0])
    for c in r.crossings:
        pred[U > c.U] += c.direction * (2 if c.kind == "flutter" else 1)
    near = np.zeros(U.size, dtype=bool)
    for c in r.crossings:
        near |= np.abs(U - c.U) <= 1e-6 * c.U
    lam = eigenvalues(model, U)
    near |= np.any(np.abs(lam.real) <= 1e-9 * np.abs(lam), axis=1)
    return int(np.sum((pred != direct) & ~near))


def test_random_models_agree_with_dense_counts():
    rng = np.random.default_rng(20100151)
    bad, warned = 0, 0
    for model in random_models(rng, 40):
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            bad += disagreements(model, int(rng.integers(5, 11))) > 0
        warned += sum(issubclass(x.category, UnresolvedCrossingWarning) for x in w)
    assert bad == 0
    assert warned == 0
