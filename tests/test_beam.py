"""The beam finite elements (aeroservo.model.beam), non-rotating.

Independent sources: the closed-form clamped-free Euler-Bernoulli frequencies
``(β_n L)² sqrt(EI/(m L⁴))`` with ``β_n L`` = 1.87510407, 4.69409113, 7.85475744 (the roots of
``1 + cos βL cosh βL = 0``, tabulated e.g. in Blevins, *Formulas for natural frequency and mode
shape*, 1979, table 8-1) and the uniform-shaft torsion ``(2n-1) π/2 sqrt(GJ/(I L²))``; the
Goland wing's published natural frequencies 48.13, 95.76, 243.79 rad/s (Goland, J. Appl.
Mech. 12, 1945, as quoted by Patil, Hodges and Cesnik, J. Aircraft 38, 2001); the finite
element method's known convergence orders (h⁴ for cubic Hermite bending frequencies, h² for
linear torsion elements); invariance of a uniform beam's frequencies under a rigid rotation of
its principal axes.
"""

import math

import numpy as np
import pytest

from aeroservo.model.beam import BeamTable, beam_matrices, beam_modes, ordinal, uniform_modes

BETA_L = np.array([1.87510407, 4.69409113, 7.85475744])

L, M, EI, GJ, IEA = 2.0, 3.0, 100.0, 50.0, 0.2


def _uniform(**kw):
    base = dict(chord=0.3, mass=M, I_ea=IEA, EI_flap=EI, GJ=GJ)
    base.update(kw)
    return BeamTable.uniform(L, **base)


def goland():
    """The Goland wing in SI (Goland 1945; inertia about the elastic axis)."""
    return BeamTable.uniform(
        6.096, chord=1.8288, mass=35.71, I_ea=8.64, EI_flap=9.77e6, GJ=0.987e6, x_ea=0.33, x_cg=0.43
    )


def test_closed_form_roots():
    u = uniform_modes(L, M, EI, GJ, IEA, n_modes=3)
    np.testing.assert_allclose(u["beta_L"], BETA_L, atol=5e-9)


def test_uniform_cantilever_against_closed_form():
    bm = beam_modes(_uniform(), n_elements=40)
    base = math.sqrt(EI / (M * L**4))
    flap = bm.frequencies[[n.endswith("flap") for n in bm.names]][:3]
    tors = bm.frequencies[[n.endswith("torsion") for n in bm.names]][:3]
    np.testing.assert_allclose(flap, BETA_L**2 * base, rtol=2e-6)  # h⁴ error
    exact_t = (2 * np.arange(1, 4) - 1) * math.pi / 2 * math.sqrt(GJ / (IEA * L**2))
    # linear elements: relative error ≈ (k h)²/12 (k = (2n-1)π/(2L), h = L/40)
    bound = ((2 * np.arange(1, 4) - 1) * math.pi / 2 / 40) ** 2 / 12
    err = tors / exact_t - 1
    assert np.all(err > 0) and np.all(err < 1.05 * bound)
    assert bm.names[:4] == ["1st flap", "1st torsion", "2nd flap", "2nd torsion"]


def test_convergence_orders():
    exact_b = BETA_L[1] ** 2 * math.sqrt(EI / (M * L**4))
    exact_t = 1.5 * math.pi * math.sqrt(GJ / (IEA * L**2))
    errs = []
    for ne in (4, 8, 16):
        bm = beam_modes(_uniform(), n_elements=ne)
        f = bm.frequencies
        fb = f[[n == "2nd flap" for n in bm.names]][0]
        ft = f[[n == "2nd torsion" for n in bm.names]][0]
        errs.append((fb / exact_b - 1, ft / exact_t - 1))
    errs = np.array(errs)
    order = np.log2(errs[:-1] / errs[1:])
    assert np.all(order[:, 0] > 3.6)  # h⁴ for Hermite cubic bending
    assert np.all(np.abs(order[:, 1] - 2) < 0.1)  # h² for linear torsion


def test_goland_published_frequencies():
    bm = beam_modes(goland(), n_elements=80, n_modes=3)
    # published to 4 significant digits (Goland 1945)
    np.testing.assert_allclose(bm.frequencies, [48.13, 95.76, 243.79], rtol=1e-3)
    assert bm.names == ["1st flap", "1st torsion", "2nd torsion"]
    # converged in the element count: 40 and 80 elements agree to 5e-4
    bm40 = beam_modes(goland(), n_elements=40, n_modes=3)
    np.testing.assert_allclose(bm40.frequencies, bm.frequencies, rtol=5e-4)


def test_mass_normalised_and_modal_stiffness():
    bm = beam_modes(goland(), n_elements=20, n_modes=5)
    mats = bm.matrices
    V = bm.vectors
    np.testing.assert_allclose(V.T @ mats.M @ V, np.eye(5), atol=1e-10)
    np.testing.assert_allclose(
        V.T @ mats.K0 @ V, np.diag(bm.frequencies**2), atol=1e-9 * bm.frequencies[-1] ** 2
    )
    # the shapes are the vectors' fields, signs kept
    np.testing.assert_allclose(bm.shapes["w"][1:], V[mats.field_rows("w")])
    assert np.all(bm.shapes["w"][0] == 0) and np.all(bm.shapes["theta"][0] == 0)


def test_at_interpolates_the_element_fields():
    bm = beam_modes(goland(), n_elements=10, n_modes=3)
    at = bm.at(bm.r)
    for key in ("w", "dw", "theta"):
        np.testing.assert_allclose(at[key], bm.shapes[key], atol=1e-12)
    # Hermite interpolation between nodes matches the converged shape of a fine mesh
    fine = beam_modes(goland(), n_elements=80, n_modes=3)
    r = np.linspace(0, 6.096, 37)
    np.testing.assert_allclose(
        bm.at(r)["w"][:, :2], fine.at(r)["w"][:, :2], atol=2e-3 * np.abs(fine.shapes["w"]).max()
    )
    with pytest.raises(ValueError, match="must lie on the beam"):
        bm.at([7.0])


def test_edgewise_and_principal_axes_rotation():
    t = _uniform(EI_edge=9 * EI)
    base = math.sqrt(EI / (M * L**4))
    bm = beam_modes(t, n_elements=30, edgewise=True)
    edge = bm.frequencies[[n.endswith("edge") for n in bm.names]][:2]
    np.testing.assert_allclose(edge, 3 * BETA_L[:2] ** 2 * base, rtol=1e-6)
    # a uniform rotation of the principal axes (pitch) leaves the frequencies unchanged
    rot = beam_modes(t, n_elements=30, edgewise=True, pitch=0.7)
    np.testing.assert_allclose(rot.frequencies[:8], bm.frequencies[:8], rtol=1e-9)


def test_offset_coupling_sign():
    # cg aft of the elastic axis: the flap-dominated mode twists nose down at the tip (w - dθ)
    bm = beam_modes(goland(), n_elements=20, n_modes=2)
    mats = bm.matrices
    iw, it = mats.field_rows("w")[-1], mats.field_rows("theta")[-1]
    assert mats.M[iw, it] < 0
    assert bm.shapes["w"][-1, 0] > 0 and bm.shapes["theta"][-1, 0] < 0


def test_results_out():
    pd = pytest.importorskip("pandas")
    bm = beam_modes(goland(), n_elements=8, n_modes=3)
    df = bm.to_dataframe()
    assert isinstance(df, pd.DataFrame) and list(df["name"]) == bm.names
    np.testing.assert_allclose(df["f_Hz"], bm.frequencies / (2 * math.pi))
    d = bm.to_dict()
    assert d["names"] == bm.names and len(d["shapes"]["w"]) == bm.r.size


def test_plot(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    ax = beam_modes(goland(), n_elements=10, n_modes=4).plot()
    assert "[m]" in ax[0].get_xlabel()


def test_ordinal():
    assert [ordinal(n) for n in (1, 2, 3, 4, 11, 12, 13, 21, 22)] == [
        "1st",
        "2nd",
        "3rd",
        "4th",
        "11th",
        "12th",
        "13th",
        "21st",
        "22nd",
    ]


@pytest.mark.parametrize(
    "kw, exc, match",
    [
        (dict(r=[0.0, 0.0]), ValueError, "strictly increasing"),
        (dict(mass=[1.0, -1.0]), ValueError, "mass must be > 0"),
        (dict(mass=[1.0, 1.0, 1.0]), ValueError, "mass has 3 stations"),
        (dict(x_cg=["a", "b"]), TypeError, "x_cg must be a real number"),
        (dict(I_ea=[1e-6, 1e-6]), ValueError, "I_ea must include m d"),
        (dict(hub_radius=-1.0), ValueError, "hub_radius must be >= 0"),
    ],
)
def test_table_validation(kw, exc, match):
    base = dict(
        r=[0.0, 1.0],
        chord=[1.0, 1.0],
        twist=[0.0, 0.0],
        mass=[1.0, 1.0],
        I_ea=[0.1, 0.1],
        EI_flap=[1.0, 1.0],
        GJ=[1.0, 1.0],
        x_ea=[0.3, 0.3],
        x_cg=[0.5, 0.5],
    )
    base.update(kw)
    with pytest.raises(exc, match=match):
        BeamTable(**base)


def test_call_validation():
    t = goland()
    with pytest.raises(ValueError, match="n_elements=0 must be an integer >= 1"):
        beam_modes(t, n_elements=0)
    with pytest.raises(ValueError, match="needs the table's EI_edge"):
        beam_modes(t, edgewise=True)
    with pytest.raises(ValueError, match="rotor_speed must be >= 0"):
        beam_modes(t, rotor_speed=-1.0)
    with pytest.raises(ValueError, match="n_modes=999 exceeds"):
        beam_modes(t, n_elements=2, n_modes=999)
    with pytest.raises(TypeError, match="table must be a BeamTable"):
        beam_matrices({"r": [0, 1]})
