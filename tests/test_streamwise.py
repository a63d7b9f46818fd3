"""Rigid section with a streamwise DOF in HGM attached flow (aeroservo.model.streamwise, docs/theory.md §7).

Independent references: the 2-DOF flap-free :class:`aeroservo.model.descriptor.Model` (its own code
path), the closed-form divergence speed of docs/theory.md §5, closed-form spring-damper and
static-equilibrium solutions, python-control's finite-difference ``linearize`` and
``find_eqpt``, time marching of the nonlinear system against the eigenvalues, and
first-order perturbation estimates of the damping.
"""

import math

import control as ct
import matplotlib
import numpy as np
import pytest

from aeroservo.analysis.stability import stability
from aeroservo.analysis.streamwise import (
    flutter_ratio_study,
    removing_damping,
    streamwise_mode,
    time_response,
)
from aeroservo.model.descriptor import Model
from aeroservo.model.streamwise import FLAT_PLATE_PROFILE, Profile, StreamwiseModel
from aeroservo.paper.reference import reference_section

matplotlib.use("Agg")

SEC = reference_section()[0]
A0 = math.radians(-2.0)
CM0 = math.pi / 2 * A0  # thin-airfoil parabolic camber: C_M,c/4 = (π/2) α_0


def camber(cd):
    return Profile(alpha_0=A0, C_M0=CM0, C_D0=cd)


@pytest.fixture(scope="module")
def flat():
    return StreamwiseModel(SEC, omega_x=SEC.omega_y)


@pytest.fixture(scope="module")
def rigid_sweeps(flat):
    return stability(flat, (1, 300), 300), stability(Model(SEC, None), (1, 300), 300)


# ---------------------------------------------------------------- flat plate = 2-DOF model
def test_flat_plate_linearization_is_the_2dof_model(flat):
    U = np.array([20.0, 90.0, 160.0, 250.0])
    _, A, _ = flat.descriptor(U)
    E2, A2, _ = Model(SEC, None).descriptor(U)
    ref = np.linalg.solve(E2, A2)
    keep = [1, 2, 4, 5, 6, 7, 8]  # y_dot, alpha_dot, y, alpha, z1..z3
    assert np.max(np.abs(A[:, keep][:, :, keep] - ref)) <= 1e-13 * np.max(np.abs(ref))
    # The streamwise rows and columns are the bare spring (no coupling either way).
    others = [i for i in range(9) if i not in (0, 3)]
    assert np.all(A[:, 0, others] == 0) and np.all(A[:, others, 0] == 0)
    assert np.all(A[:, others, 3] == 0)
    np.testing.assert_allclose(A[:, 0, 3], -(SEC.omega_y**2), rtol=1e-14)


def test_flat_plate_limits_equal_2dof_limits(rigid_sweeps):
    three, two = rigid_sweeps
    assert three.flutter_speed == pytest.approx(two.flutter_speed, rel=1e-6)
    assert three.divergence_speed == pytest.approx(two.divergence_speed, rel=1e-6)
    assert [c.kind for c in three.crossings] == [c.kind for c in two.crossings]
    # The published reference values (api summary) and the closed form (docs/theory.md §5).
    assert three.flutter_speed == pytest.approx(142.176, abs=5e-4)
    assert three.divergence_speed == pytest.approx(SEC.divergence_speed(), rel=1e-8)


def test_streamwise_eigenvalue_is_the_uncoupled_spring_damper():
    zx = 0.02
    m = StreamwiseModel(SEC, omega_x=1.7 * SEC.omega_y, zeta_x=zx)
    w = m.omega_x
    for U in (30.0, 140.0):
        lam = np.linalg.eigvals(m.descriptor([U])[1][0])
        exact = -zx * w + 1j * w * math.sqrt(1 - zx**2)
        assert np.min(np.abs(lam - exact)) <= 1e-10 * w


def test_symmetric_profile_with_drag_decouples_with_drag_damping():
    """Zero camber (zero mean lift): the x-mode is decoupled, only damped by the drag,
    ``m λ² + (c_x + 2ρU0 b C_D0) λ + k_x = 0``."""
    cd = 0.012
    m = StreamwiseModel(SEC, omega_x=SEC.omega_y, zeta_x=0.003, profile=Profile(C_D0=cd))
    U = 70.0
    A = m.descriptor([U])[1][0]
    others = [i for i in range(9) if i not in (0, 3)]
    assert np.max(np.abs(A[0, others])) <= 1e-12 and np.max(np.abs(A[others, 0])) <= 1e-12
    c = m.c_x + 2 * SEC.rho * U * SEC.b * cd
    exact = np.roots([SEC.m, c, m.k_x])
    lam = np.linalg.eigvals(A)
    for r in exact:
        assert np.min(np.abs(lam - r)) <= 1e-10 * abs(r)


# ---------------------------------------------------------------- equilibrium, linearization
def test_equilibrium_closed_form_find_eqpt_and_divergence():
    m = StreamwiseModel(SEC, omega_x=SEC.omega_y, profile=camber(0.01))
    for U in (40.0, 120.0):
        sys = m.nonlinear_system(U)
        e = m.equilibrium(U)
        e2 = m.equilibrium(U, method="find_eqpt")
        np.testing.assert_allclose(e2.states, e.states, rtol=1e-8, atol=1e-12)
        assert np.max(np.abs(sys._rhs(0.0, e.states, np.zeros(2)))) < 1e-12
        # Mean loads balance the springs.
        assert e.lift == pytest.approx(SEC.k_y * e.y, rel=1e-12)
        assert e.drag == pytest.approx(m.k_x * e.x, rel=1e-12)
        assert e.drag == pytest.approx(SEC.rho * U**2 * SEC.b * 0.01, rel=1e-12)
    assert m.divergence_speed() == pytest.approx(SEC.divergence_speed(), rel=1e-12)


def test_complex_step_jacobian_matches_control_linearize():
    m = StreamwiseModel(SEC, omega_x=SEC.omega_y, zeta_x=0.01, profile=camber(0.01))
    U = 110.0
    e = m.equilibrium(U)
    fd = ct.linearize(m.nonlinear_system(U), e.states, np.zeros(2), params={"U0": U}, eps=1e-6)
    cs = m.linearize(U)
    for a, b in ((fd.A, cs.A), (fd.B, cs.B), (fd.C, cs.C), (fd.D, cs.D)):
        assert np.max(np.abs(a - b)) <= 2e-6 * np.max(np.abs(b))
    assert list(cs.state_labels) == m.state_names
    assert list(cs.input_labels) == ["u_g", "w_g"]


def test_mean_lift_tilts_into_streamwise_force():
    """Heave velocity tilts the mean lift ``L0``: ``∂F_x/∂ẏ = L0/U0`` (no induced drag)."""
    p = Profile(alpha_0=A0, C_M0=CM0, C_D0=0.01, induced_drag=False)
    m = StreamwiseModel(SEC, omega_x=SEC.omega_y, profile=p)
    U = 60.0
    e = m.equilibrium(U)
    A = m.descriptor([U])[1][0]
    assert A[0, 1] == pytest.approx(e.lift / (U * SEC.m), rel=1e-12)


# ---------------------------------------------------------------- time marching
def test_time_marching_below_and_above_flutter(flat):
    m = flat.replace(zeta_x=0.01)
    below = time_response(m, 130.0, T=3.0, deviation={"alpha": 1e-5, "y": 1e-5})
    a = np.abs(below.state("alpha"))
    assert a[below.t > 2.5].max() < 0.05 * a[below.t < 0.5].max()
    above = time_response(m, 150.0, T=3.0, deviation={"alpha": 1e-5, "y": 1e-5}, n_t=3001)
    assert above.max_real > 0
    assert above.growth_rate("alpha", t_min=1.0) == pytest.approx(above.max_real, rel=2e-3)
    assert np.abs(above.state("alpha"))[-300:].max() > 100 * 1e-5


def test_small_amplitude_response_matches_linearization():
    m = StreamwiseModel(SEC, omega_x=SEC.omega_y, zeta_x=0.01, profile=camber(0.01))
    dev = {"alpha": 1e-4, "x": 1e-4, "y": 1e-4}
    small = time_response(m, 100.0, T=1.5, deviation=dev)
    big = time_response(m, 100.0, T=1.5, deviation={k: 100 * v for k, v in dev.items()})
    assert small.mismatch() < 1e-3
    # The difference is second order in the amplitude.
    assert 50 < big.mismatch() / small.mismatch() < 200


# ---------------------------------------------------------------- camber: streamwise mode
def test_cambered_streamwise_mode_and_removing_damping():
    m = StreamwiseModel(SEC, omega_x=SEC.omega_y, profile=camber(0.0))
    r = streamwise_mode(m, (1, 200), 300)
    assert r.unstable and r.zeta_min < 0
    assert 40 < r.U_min < 150
    assert abs(abs(r.lam_min.imag) - m.omega_x) < 0.01 * m.omega_x
    zx = removing_damping(m, (1, 200), 300)
    # Weak coupling: structural damping adds ζ_x to the mode's damping ratio directly.
    assert zx == pytest.approx(-r.zeta_min, rel=0.02)
    assert streamwise_mode(m.replace(zeta_x=1.02 * zx), (1, 200), 300).zeta_min > 0
    assert streamwise_mode(m.replace(zeta_x=0.98 * zx), (1, 200), 300).zeta_min < 0
    # Profile drag damps the streamwise motion by ζ_D = ρ U0 b C_D0 / (m ω_x): a drag
    # of 0.01 outweighs the camber coupling, with or without structural damping.
    cd_needed = -r.zeta_min * SEC.m * m.omega_x / (SEC.rho * r.U_min * SEC.b)
    assert cd_needed < 0.01
    assert streamwise_mode(m.replace(profile=camber(0.01)), (1, 200), 300).zeta_min > 0
    # Realistic structural damping (0.5 %) removes it: no streamwise crossing.
    res = stability(m.replace(zeta_x=0.005), (1, 200), 300)
    assert all(c.mode != "streamwise" for c in res.crossings)


def test_ratio_study_flat_plate_with_and_without_x():
    st = flutter_ratio_study(
        SEC, [0.05, 0.3, 0.7], {"flat + x": (FLAT_PLATE_PROFILE, 0.0)}, U_range=(1, 400), n=200
    )
    assert st.max_flutter_difference("flat + x", "2-DOF Model") <= 1e-6
    assert np.all(np.isfinite(st.flutter["2-DOF Model"]))
    # Flutter speed falls as the heave frequency approaches the pitch frequency.
    assert np.all(np.diff(st.flutter["2-DOF Model"]) < 0)


# ---------------------------------------------------------------- API
def test_validation_errors():
    with pytest.raises(ValueError, match="C_La"):
        Profile(C_La=-1.0)
    with pytest.raises(ValueError, match="alpha_0"):
        Profile(alpha_0=-2.0)  # degrees given by mistake
    with pytest.raises(ValueError, match="omega_x"):
        StreamwiseModel(SEC, omega_x=0.0)
    with pytest.raises(ValueError, match="zeta_x"):
        StreamwiseModel(SEC, omega_x=1.0, zeta_x=-0.1)
    m = StreamwiseModel(SEC, omega_x=SEC.omega_y)
    with pytest.raises(ValueError, match="not a state"):
        time_response(m, 50.0, deviation={"theta": 0.1})
    with pytest.raises(ValueError, match="method"):
        m.equilibrium(50.0, method="newton")
    with pytest.raises(ValueError, match="U0"):
        m.descriptor([-1.0])


def test_nlsys_signals_and_plots(flat):
    sys = flat.nonlinear_system(80.0)
    assert isinstance(sys, ct.NonlinearIOSystem)
    assert sys.state_labels == flat.state_names
    assert sys.output_labels[:3] == ["x", "y", "alpha"]
    assert sys.params == {"U0": 80.0}
    r = time_response(flat, 80.0, T=0.2, n_t=50)
    assert len(r.plot()) == 3
    st = streamwise_mode(flat.replace(profile=camber(0.0)), (1, 120), 60)
    assert len(st.plot()) == 2
    assert "streamwise mode" in st.summary()
    import matplotlib.pyplot as plt

    plt.close("all")
