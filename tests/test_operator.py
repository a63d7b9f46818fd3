"""The engine's fast evaluation: E⁻¹A without a factorization per speed (docs/theory.md
(T.118)), the eigenvalue slopes in real arithmetic (T.119) and the Hermite start and
accepted Newton step of the refinement (T.120), each against an independent computation."""

import math

import numpy as np
import pytest

from aeroservo.analysis import continuation as C
from aeroservo.paper.reference import reference_model

CASES = [
    ("flap", {}),  # E constant: precomputed E⁻¹A_p
    ("dp_08", {}),  # E varies in one row: Woodbury, t½ = 0
    ("dp_029", {}),  # ... passing through det E = 0 at 10.18 m/s
    ("dp_08", {"t_half": 0.01}),
    ("aoa_34", {"t_half": 0.005}),
]


def _direct(model, U):
    """M = E⁻¹A by one solve per speed, from the descriptor itself (not the pencil)."""
    E, A, _ = model.descriptor(U)
    return np.linalg.solve(E, A)


@pytest.mark.parametrize("name,kw", CASES)
def test_operator_equals_solve_of_descriptor(name, kw):
    model = reference_model(name, **kw)
    # the low speeds take the direct branch of the Woodbury update (|N Z| > 10)
    U = np.r_[np.geomspace(0.05, 5, 9), np.linspace(5.5, 400, 40)]
    M, dM = model.pencil.operator(U, derivative=True)
    M0 = _direct(model, U)
    scale = np.abs(M0).max(axis=(1, 2))
    assert np.all(np.abs(M - M0).max(axis=(1, 2)) <= 1e-11 * scale)
    # the slope against a central difference of the descriptor's E⁻¹A (O(h²), h = 1e-4 U)
    h = 1e-4 * U
    fd = (_direct(model, U + h) - _direct(model, U - h)) / (2 * h)[:, None, None]
    err = np.abs(dM - fd).max(axis=(1, 2)) / np.abs(fd).max(axis=(1, 2))
    assert np.all(err <= 1e-6), err.max()


def test_operator_branches_and_errors():
    flap, dp = reference_model("flap").pencil, reference_model("dp_08").pencil
    assert flap._resolvent[2] is None  # constant E: no update
    assert dp._resolvent[2].shape == (flap.shapes[0][0], 1)  # one varying row
    M, dM = flap.operator(np.array([50.0]))
    assert dM is None and M.shape == (1,) + flap.shapes[1]
    # det E = 0 exactly: the update's C vanishes -> LinAlgError (the engine steps off it)
    pen = reference_model("dp_029").pencil
    K, pw, Z, NR, pn = pen._resolvent
    # N Z = c U^-2 for the single varying row: C = 1 + c/U² = 0 at U = sqrt(-c)
    c = ((np.power.outer(np.array([1.0]), pn) @ NR).reshape(1, 1, -1) @ Z).item()
    U0 = math.sqrt(-c)
    from aeroservo.analysis.stability import stability

    (sing,) = [
        x for x in stability(reference_model("dp_029"), (1, 300)).crossings if x.kind == "singular"
    ]
    assert abs(U0 - sing.value) <= 1e-9 * U0  # the sweep locates it on det E itself
    E = pen(np.array([U0]))[0][0]
    assert abs(np.linalg.det(E)) <= 1e-9 * np.prod(np.abs(np.diag(E)))
    # an E singular at every speed: no update is possible, the solve says so
    singular = type(pen)(pen.powers, pen.coef.copy(), pen.shapes)
    singular.coef[:, : pen._sizes[0]] = 0.0
    assert singular._resolvent is None
    with pytest.raises(np.linalg.LinAlgError):
        singular.operator(np.array([U0]))


@pytest.mark.parametrize("name", ["rigid", "heave", "dp_08"])
def test_slopes_against_finite_differences(name):
    model = reference_model(name)
    U = np.linspace(20.0, 250.0, 24)  # more than 16 values: the real-arithmetic path
    M, dM = model.pencil.operator(U, derivative=True)
    lam, V = np.linalg.eig(M)
    dl = C._dlam_grid(lam, V, dM)
    dlc = C._dlam_grid(lam, V, dM, real=False)  # the complex formula, V⁻¹ itself
    h = 1e-5 * U
    for k in range(U.size):
        lp = np.linalg.eigvals(_direct(model, U[k : k + 1] + h[k])[0])
        lm = np.linalg.eigvals(_direct(model, U[k : k + 1] - h[k])[0])
        for j, l0 in enumerate(lam[k]):
            ip, im = np.argmin(abs(lp - l0)), np.argmin(abs(lm - l0))
            fd = (lp[ip] - lm[im]) / (2 * h[k])
            tol = 1e-5 * (abs(fd) + abs(l0) / U[k])
            assert abs(dl[k, j] - fd) <= tol
            assert abs(dlc[k, j] - dl[k, j]) <= 1e-9 * (abs(dl[k, j]) + abs(l0) / U[k])


def test_hermite_root_of_a_known_cubic():
    # f = (x - r)(x² + 1): one real root r; K = |f''/(2 f')| = |2r·2/(2(r²+1))| there
    r = 0.3
    f = lambda x: (x - r) * (x * x + 1)  # noqa: E731
    df = lambda x: (x * x + 1) + 2 * x * (x - r)  # noqa: E731
    a, b = -0.2, 1.1
    x, K = C._hermite_root(a, b, f(a), f(b), df(a), df(b))
    assert abs(x - r) <= 1e-14
    assert abs(K - abs(4 * r / (2 * (r * r + 1)))) <= 1e-12
    assert C._hermite_root(a, b, f(a), f(b), math.nan, df(b)) is None


def test_accepted_newton_step_meets_the_tolerance():
    """Crossings at the default tolerance against the same sweep refined to 1e-14 (whose
    last steps are evaluated, not accepted on the prediction): within 1e-10 relative."""
    from aeroservo.analysis.stability import stability

    for name in ("rigid", "flap", "aoa_le", "dp_08"):
        model = reference_model(name)
        coarse = stability(model, (1, 300), 50)
        fine = stability(model, (1, 300), 50, xtol_rel=1e-14)
        assert [c.kind for c in coarse.crossings] == [c.kind for c in fine.crossings]
        for c, d in zip(coarse.crossings, fine.crossings):
            assert abs(c.value - d.value) <= 1e-10 * d.value
            if c.kind == "flutter":
                assert abs(c.frequency - d.frequency) <= 1e-8 * d.frequency


def test_lockstep_gives_each_problem_its_own_result():
    """stability_many serves the evaluations of many problems in shared LAPACK calls; each
    result equals the problem's own stability() (eigenvalues bit for bit: LAPACK works
    matrix by matrix), across matrix sizes (rigid 7x7, flap 9x9) and grids."""
    from aeroservo.analysis.stability import stability, stability_many

    models = [
        reference_model("rigid"),
        reference_model("heave", omega_ratio=7.5),
        reference_model("dp_029"),
        reference_model("aoa_34", t_half=0.004),
        reference_model("flap", omega_ratio=2.0),
    ]
    many = stability_many(models, (1.0, 300.0), 40)
    for m, r in zip(models, many):
        alone = stability(m, (1.0, 300.0), 40)
        assert np.array_equal(alone.U, r.U)
        assert np.array_equal(alone.eigenvalues, r.eigenvalues)
        assert [(c.kind, c.value) for c in alone.crossings] == [
            (c.kind, c.value) for c in r.crossings
        ]
        assert alone.evaluations == r.evaluations


def test_lockstep_error_names_the_model():
    from aeroservo.analysis.stability import stability_many

    with pytest.raises(ValueError, match="speeds must be"):
        stability_many([reference_model("flap")], speeds=[1.0, 2.0])
    with pytest.raises(ValueError, match="one grid and range per problem"):
        C.continuation_many([None, None], [np.arange(3.0)] * 3)
