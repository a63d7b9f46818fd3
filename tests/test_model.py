"""The model's signal rows, descriptor pencil and python-control blocks.

Independent checks:
* the pressure distribution Δp(ε) integrated over the chord by quadrature gives the
  loads L, M, GF term by term (two separately written expressions of docs/theory.md §3);
* the descriptor form (hand-assembled E, A) has the eigenvalues of the closed loop
  that ``control.interconnect`` builds from the named blocks, for every configuration;
* the static control reversal speed (closed form, docs/theory.md §5) is where the
  interconnected closed loop's DC gain from flap command to lift vanishes;
* with several flap modes and several controllers (docs/theory.md §8.1, §12) the block
  assembly's eigenvalues equal the descriptor's and the pencil's, and the crossing speeds of
  ``stability`` are where a brute-force scan of the blocks' eigenvalues changes its count of
  unstable ones.
"""

import math

import control as ct
import numpy as np
import pytest
from scipy.optimize import brentq, linear_sum_assignment

from aeroservo.analysis.stability import eigenvalues
from aeroservo.model.aerodynamics import JONES, QUASI_STEADY, pressure_coefficients
from aeroservo.model.blocks import SingularLoopError, blocks, closed_loop
from aeroservo.model.blocks import interconnect_plant as plant
from aeroservo.model.controllers import AngleOfAttack, HeavePD, PressureDifference
from aeroservo.model.descriptor import Model
from aeroservo.model.integrals import sensor_integrals
from aeroservo.model.section import typical_section
from aeroservo.paper.reference import CONFIGURATIONS, reference_model, reference_section


def matched_relative_error(a, b):
    """Largest relative distance between two eigenvalue sets, optimally paired."""
    cost = np.abs(a[:, None] - b[None, :])
    r, c = linear_sum_assignment(cost)
    return np.max(np.abs(a[r] - b[c]) / np.abs(b[c]))


def _chord_nodes(eps_hp, n_flap=60, n_rest=120):
    """Gauss-Legendre in θ (ε = cos θ) split at the hinge; weights include dε = sin θ dθ."""

    def gl(a, c, n):
        x, w = np.polynomial.legendre.leggauss(n)
        return a + (x + 1) * (c - a) / 2, w * (c - a) / 2

    t1, w1 = gl(0.0, math.acos(eps_hp), n_flap)
    t2, w2 = gl(math.acos(eps_hp), math.pi, n_rest)
    th, w = np.r_[t1, t2], np.r_[w1, w2]
    return np.cos(th), w * np.sin(th)


@pytest.mark.parametrize("name", ["flap", "dp_08"])
def test_pressure_integrates_to_the_loads(name):
    # L = b∫Δp dε, M = -b²∫Δp (ε-ε_ea) dε, GF = ∫Δp u b dε (docs/theory.md §1), for every
    # coefficient of the signal basis (accelerations, rates, displacements, lag states,
    # gust), at two speeds.
    m = reference_model(name)
    sec, shape, b = m.section, m.flap.shape, m.section.b
    eps, w = _chord_nodes(shape.eps_hp)
    for U in (17.0, 80.0):
        rows = m.rows([U])
        F = rows["F"][0]
        acc = np.zeros_like(F)
        for e, wi in zip(eps, w):
            pc = pressure_coefficients(sec, m.integrals, sensor_integrals(shape, e))
            r = m.dp_row([U], pc, rows["w34"], rows["w_eff"])[0]
            acc += wi * np.outer(
                [b, -b * b * (e - sec.eps_ea), b * b * shape.u(np.array([e]))[0]], r
            )
        scale = np.abs(F).max(axis=1, keepdims=True)
        assert np.all(np.abs(acc - F) <= 1e-10 * scale + 1e-9 * np.abs(F))


def test_pressure_controller_gain_cancels_steady_pressure():
    # docs/theory.md §4: with A_ΔP = 1, K_ΔP times the steady Δp per unit β is -1.  The steady
    # Δp per β is read off the assembled Δp row (displacement and circulatory columns),
    # the gain from the closed form with ∂f_dydx/∂ε - H_dydx/√(1-ε²).
    for eps_p in (-0.8, -0.029, 0.3, 0.9):
        m = reference_model("flap").replace(controller=PressureDifference(1.0, eps_p))
        U = 45.0
        pc = m.pressure
        rows = m.rows([U])
        r = m.dp_row([U], pc, rows["w34"], rows["w_eff"])[0]
        B = m.basis
        # Steady state: q̇ = q̈ = 0 and the lag states at z_i = A_i w_3/4 = A_i U e_w·q.
        A_i = np.asarray(m.indicial.A)
        steady_total = r[B.q.start + 2] + np.sum(r[B.z] * A_i) * U * m.loads.e_w[2]
        gain = m.controller.gains(m, np.array([U]))["dp"][0]
        assert gain * steady_total == pytest.approx(-1.0, rel=1e-12)


@pytest.mark.parametrize("t_half", [0.0, 0.01])
@pytest.mark.parametrize("name", CONFIGURATIONS)
def test_descriptor_matches_interconnect_closed_loop(name, t_half):
    m = reference_model(name, t_half=t_half)
    for U in (8.0, 60.0, 150.0):
        E, A, _ = m.descriptor([U])
        cl = closed_loop(m, U)
        assert cl.nstates == m.n_states
        lam_ic = np.linalg.eigvals(cl.A)
        lam_pencil = eigenvalues(m, U)[0]
        assert matched_relative_error(lam_pencil, lam_ic) < 1e-9
        lam_direct = np.linalg.eigvals(np.linalg.solve(E[0], A[0]))
        assert matched_relative_error(lam_direct, lam_ic) < 1e-9


def test_state_count_has_no_artificial_pole():
    # docs/theory.md §5: 7+n states with a lag, 6+n without, 4+n for the rigid airfoil; the
    # zero-lag pressure loop is solved exactly (no fast actuator pole).
    n = 3
    assert reference_model("rigid").n_states == 4 + n
    assert reference_model("dp_029").n_states == 6 + n
    assert closed_loop(reference_model("dp_029"), 60.0).nstates == 6 + n
    assert reference_model("dp_029", t_half=0.005).n_states == 7 + n
    assert reference_model("flap").replace(indicial=QUASI_STEADY).n_states == 6


def test_closed_loop_signals_and_gust_input():
    cl = closed_loop(reference_model("dp_08"), 60.0)
    for name in ("y", "alpha", "beta", "L", "M", "GF", "dp", "beta_set", "beta_ctrl", "w_eff"):
        assert name in cl.output_labels
    assert cl.input_labels == ["beta_off", "w_g"]
    # Quasi-steady, the gust's lift on the section held still is the flat-plate
    # 2πρU b w_g (a given input: no apparent mass of its own).
    m = reference_model("flap").replace(indicial=QUASI_STEADY)
    aero = blocks(m, 60.0)["aerodynamics"]
    assert aero.nstates == 0
    assert aero.D[aero.output_labels.index("L_r"), aero.input_labels.index("w_g")] == pytest.approx(
        2 * math.pi * m.section.rho * 60.0 * m.section.b, rel=1e-14
    )


def test_reversal_speed_is_zero_lift_of_a_held_flap():
    # Closed form ρU_R² = k_α H_dydx / (π b² (H_dydx + 2F_dydx/π)) against the DC gain
    # from the flap command to the lift of the interconnected closed loop, with the flap
    # made 1000x stiffer so that β = β_ctrl statically ("held at a prescribed deflection").
    sec, flap = reference_section()
    stiff = flap.replace(omega_fl=1000 * flap.omega_fl)
    m = Model(sec, stiff)
    U_R = reference_model("flap").reversal_speed()

    def lift(U):
        cl = closed_loop(m, U)
        g = ct.dcgain(cl)
        return g[cl.output_labels.index("L"), cl.input_labels.index("beta_off")]

    U0 = brentq(lift, 0.8 * U_R, 1.2 * U_R, xtol=1e-10)
    assert U0 == pytest.approx(U_R, rel=1e-5)


def test_plant_closed_with_controller_block_gives_closed_loop():
    m = reference_model("heave", t_half=0.02)
    U = 70.0
    P = plant(m, U)
    K = blocks(m, U)["controller"]
    cl = ct.interconnect([P, K], inplist=["beta_off", "w_g"], outlist=["L"], check_unused=False)
    assert matched_relative_error(np.linalg.eigvals(cl.A), eigenvalues(m, U)[0]) < 1e-9


def test_zero_lag_pressure_loop_singular_speed():
    # det E of the zero-lag Δp loop vanishes at one low speed; the block assembly says so
    # with a SingularLoopError instead of returning a NaN system.
    from aeroservo.analysis.stability import stability

    m = reference_model("dp_029")
    r = stability(m, (2.0, 30.0), 60)
    sing = [c for c in r.crossings if c.kind == "singular"]
    assert len(sing) == 1
    with pytest.raises(SingularLoopError, match="singular"):
        closed_loop(m, sing[0].U)


def test_pencil_equals_direct_descriptor():
    for name in CONFIGURATIONS:
        m = reference_model(name, t_half=0.01)
        U = np.array([0.7, 13.0, 95.0, 311.0])
        for P, D in zip(m.pencil(U), m.descriptor(U)):
            scale = np.abs(D).max(axis=(1, 2), keepdims=True)
            assert np.all(np.abs(P - D) <= 1e-12 * scale)


def test_model_rejects_bad_input():
    sec, flap = reference_section()
    with pytest.raises(ValueError, match="t_half"):
        Model(sec, flap, t_half=-0.01)
    with pytest.raises(ValueError, match="controller needs a flap"):
        Model(sec, None, controller=HeavePD(1.0, 1.0))
    with pytest.raises(ValueError, match="eps_p"):
        Model(sec, flap, controller=PressureDifference(0.5, 1.0))
    with pytest.raises(ValueError, match="eps_p"):
        Model(sec, flap, controller=PressureDifference(0.5, -1.0))
    with pytest.raises(ValueError, match="U0"):
        Model(sec, flap).descriptor([10.0, -5.0])
    with pytest.raises(ValueError, match="U0"):
        Model(sec, flap).descriptor([0.0])
    s2, f2 = typical_section(-0.4, 0.2, 0.25, 4.0, 0.2, c=0.6, r_beta2=0.0012, omega_beta_ratio=1.5)
    with pytest.raises(ValueError, match="eps_p"):  # the hinge of a kinked flap is singular
        Model(s2, f2, controller=PressureDifference(0.5, 0.6))
    with pytest.raises(ValueError, match="A_alpha"):
        AngleOfAttack(float("nan"), -2.0)
    assert Model(s2, f2, indicial=JONES).n_states == 8


# ---------------------------------------------------------------- several controllers, modes
# docs/theory.md §8.1, §12: each built-in controller its own block, their shares summed into
# each mode's command, per-mode actuator lags; the eigenvalues of the interconnected closed
# loop against those of the descriptor and of the Laurent pencil (two formulations).


def _two_modes():
    from aeroservo.model.section import Flaps
    from aeroservo.model.shapes import PolynomialShape, cubic_flap

    sec, _ = reference_section()
    shapes = (cubic_flap(0.7), PolynomialShape(0.9, (0.0, 0.0, -0.3)))
    return Model(
        sec, Flaps.from_mass_distribution(shapes, sec.b, (300.0, 600.0), lambda e: 3.0 + 0 * e)
    )


def _three_modes():
    from test_multimode import three_modes  # the three-mode section of those tests

    return Model(*three_modes())


MIMO = {
    "1 mode, three controllers": (
        lambda: reference_model("flap"),
        (HeavePD(-300.0, -20.0), AngleOfAttack(0.3, -2.0), PressureDifference(0.2, -0.5)),
    ),
    "2 modes, heave + dp": (
        _two_modes,
        (HeavePD(-2.0, -0.4, flap=0), PressureDifference(0.4, -0.5, flap=1)),
    ),
    "2 modes, aoa + dp on both": (
        _two_modes,
        (AngleOfAttack(0.5, -2.0, flap=0), PressureDifference(0.3, 0.3, flap=(0.5, 1.0))),
    ),
    "2 modes, three controllers": (
        _two_modes,
        (
            HeavePD(-2.0, -0.4, flap=1),
            AngleOfAttack(0.4, -1.5, flap=0),
            PressureDifference(0.3, -0.4, flap=(1.0, -0.5)),
        ),
    ),
    "3 modes, three controllers": (
        _three_modes,
        (
            HeavePD(-3.0, -0.5, flap=0),
            AngleOfAttack(0.4, -2.0, flap=(0.0, 1.0, 0.5)),
            PressureDifference(0.3, -0.3, flap=2),
        ),
    ),
    "3 modes, two dp points": (
        _three_modes,
        (
            PressureDifference(0.3, -0.6, flap=0),
            PressureDifference(0.2, 0.2, flap=(0.0, 1.0, -1.0)),
        ),
    ),
}


def _lags(nf, kind):
    if kind == "lag":
        return (0.01,) * nf
    if kind == "zero":
        return (0.0,) * nf
    if kind == "mixed":  # lag on the even modes
        return tuple(0.0 if j % 2 else 0.004 * (j + 1) for j in range(nf))
    return tuple(0.006 if j % 2 else 0.0 for j in range(nf))  # lag on the odd modes


def _mimo(name, kind):
    make, ctrls = MIMO[name]
    base = make()
    return base.replace(controller=ctrls, t_half=_lags(base.nf, kind))


def _matched(a, b):
    """Largest distance of two optimally paired eigenvalue sets over ``max(|λ|, 1 rad/s)``."""
    r, c = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    return np.max(np.abs(a[r] - b[c]) / np.maximum(np.abs(b[c]), 1.0))


@pytest.mark.parametrize("kind", ["lag", "zero", "mixed", "mixed odd"])
@pytest.mark.parametrize("name", list(MIMO))
def test_several_controllers_blocks_match_descriptor_and_pencil(name, kind):
    m = _mimo(name, kind)
    for U in (10.0, 45.0, 90.0, 160.0):
        cl = closed_loop(m, U)
        assert cl.nstates == m.n_states
        assert cl.state_labels == list(m.state_names)
        assert cl.input_labels == list(m.input_names)
        lam = np.linalg.eigvals(cl.A)
        E, A, _ = m.descriptor([U])
        assert _matched(np.linalg.eigvals(np.linalg.solve(E[0], A[0])), lam) < 1e-9
        Ep, Ap, _ = m.pencil(np.array([U]))
        assert _matched(np.linalg.eigvals(np.linalg.solve(Ep[0], Ap[0])), lam) < 1e-9


def test_several_controllers_block_and_signal_names():
    m = _mimo("3 modes, two dp points", "mixed")
    blks = blocks(m, 60.0)
    assert list(blks) == [
        "kinematics",
        "structure",
        "aerodynamics",
        "loads",
        "dp_sensor@-0_6",
        "dp_sensor@0_2",
        "controller1",
        "controller2",
        "beta_set_sum",
        "actuator",
    ]
    # each controller outputs its share on the modes of its flap field only
    assert blks["controller1"].input_labels == ["dp@-0_6"]
    assert blks["controller1"].output_labels == ["beta_set_c1[0]"]
    assert blks["controller2"].output_labels == ["beta_set_c2[1]", "beta_set_c2[2]"]
    S = blks["beta_set_sum"]
    assert S.output_labels == ["beta_set[0]", "beta_set[1]", "beta_set[2]"]
    assert np.array_equal(S.D, [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    cl = closed_loop(m, 60.0)
    for s in ("dp@-0_6", "dp@0_2", "beta_set[2]", "beta_ctrl[0]", "beta_ctrl[2]", "GF3"):
        assert s in cl.output_labels
    # one point of a kind keeps the one-controller names
    m2 = _mimo("2 modes, three controllers", "lag")
    assert {"aoa_sensor", "dp_sensor"} <= set(blocks(m2, 60.0))
    assert {"alpha_ctrl", "dp", "beta_set[1]"} <= set(closed_loop(m2, 60.0).output_labels)
    # one flap mode: scalar shares summed into beta_set
    b1 = blocks(_mimo("1 mode, three controllers", "lag"), 60.0)
    assert b1["controller2"].output_labels == ["beta_set_c2"]
    assert b1["beta_set_sum"].input_labels == ["beta_set_c1", "beta_set_c2", "beta_set_c3"]
    assert b1["beta_set_sum"].output_labels == ["beta_set"]


def test_several_controllers_closed_loop_outputs_and_steady_state():
    # The exactly closed zero-lag channel outputs beta_ctrl = beta_set + beta_off (T.46),
    # (T.48); the DC gains from beta_off and w_g are the descriptor's steady state
    # 0 = A x + B u.
    m = _mimo("2 modes, three controllers", "mixed")
    assert m.lag_flaps == (0,)
    U = 70.0
    cl = closed_loop(m, U)
    i = cl.output_labels.index
    C = cl.C[i("beta_ctrl[1]")] - cl.C[i("beta_set[1]")]
    D = cl.D[i("beta_ctrl[1]")] - cl.D[i("beta_set[1]")]
    assert np.abs(C).max() < 1e-12 * np.abs(cl.C).max()
    assert np.allclose(D, [0.0, 1.0, 0.0], rtol=0.0, atol=1e-12)
    _, A, B = m.descriptor([U])
    x = np.linalg.solve(A[0], -B[0])
    g = ct.dcgain(cl)
    for name in ("y", "alpha", "beta1", "beta2"):
        k = list(m.state_names).index(name)
        assert np.allclose(g[i(name)], x[k], rtol=1e-8, atol=1e-12 * np.abs(x).max())


def test_several_zero_lag_pressure_loops_singular_speed():
    # Three zero-lag modes, two pressure controllers: the loops of every mode are closed at
    # once, singular where det E = 0 (the stability sweep's singular event).
    from aeroservo.analysis.stability import stability

    m = _mimo("3 modes, two dp points", "zero")
    sing = [c for c in stability(m, (5.0, 250.0), 150).crossings if c.kind == "singular"]
    assert len(sing) == 1
    with pytest.raises(SingularLoopError, match="singular"):
        closed_loop(m, sing[0].U)
    cl = closed_loop(m, 1.01 * sing[0].U)
    assert cl.nstates == m.n_states


def test_plant_with_several_controller_blocks_gives_closed_loop():
    # The controller blocks and the summing junction read the plant's sensor outputs at the
    # same points (alpha_ctrl@ε, dp@ε): closing them around the plant gives the model.
    m = _mimo("3 modes, two dp points", "lag")
    U = 80.0
    blks = blocks(m, U)
    P = plant(m, U, eps_p=[-0.6, 0.2])
    parts = [P, blks["controller1"], blks["controller2"], blks["beta_set_sum"]]
    ins = ["beta_off[0]", "beta_off[1]", "beta_off[2]", "w_g"]
    cl = ct.interconnect(parts, inplist=ins, outlist=["L"], check_unused=False)
    assert _matched(np.linalg.eigvals(cl.A), eigenvalues(m, U)[0]) < 1e-9


def test_several_controllers_crossings_match_a_brute_force_scan_of_the_blocks():
    # aeroservo.stability (pencil, continuation) against the number of eigenvalues of the
    # interconnected closed loop with Re λ > 0: every change bracketed on a 2 m/s grid and
    # bisected to 1e-6 m/s.  A zero-lag mode driven by the pressure sensor is in the loop.
    from aeroservo.analysis.stability import stability

    m = _mimo("2 modes, three controllers", "mixed")
    assert m.lag_flaps == (0,)

    def unstable(U):
        return int(np.sum(np.linalg.eigvals(closed_loop(m, U).A).real > 0))

    grid = np.arange(10.0, 190.5, 2.0)
    counts = [unstable(U) for U in grid]
    scan = []
    for a, c, na, nc in zip(grid[:-1], grid[1:], counts[:-1], counts[1:]):
        if na == nc:
            continue
        while c - a > 1e-6:
            mid = 0.5 * (a + c)
            if unstable(mid) == na:
                a = mid
            else:
                c = mid
        scan.append((0.5 * (a + c), nc - na))
    res = stability(m, (10.0, 190.0), 100)
    found = [(c.U, c.kind, c.direction) for c in res.crossings]
    assert len(scan) == len(found) >= 3
    assert scan[0][1] > 0  # the first onset: max Re λ changes sign
    for (Us, jump), (Uc, kind, direction) in zip(scan, found):
        assert abs(Us - Uc) < 2e-6
        assert jump == (2 if kind == "flutter" else 1) * direction


def test_block_assembly_rejects_what_it_cannot_build():
    from dataclasses import dataclass

    from aeroservo.model.controllers import Controller
    from aeroservo.model.plant import ControlledModel

    base = _two_modes()

    @dataclass(frozen=True)
    class Accel(Controller):
        flap: int = 0
        signals = ("y_ddot",)

        def gains(self, model, U):
            return {"y_ddot": np.ones(np.shape(U))}

    with pytest.raises(ValueError, match="y_ddot"):
        blocks(base.replace(controller=(HeavePD(1.0, 0.0), Accel(flap=1))), 50.0)
    # two sensor points the signal names (6 digits) cannot tell apart
    twins = (AngleOfAttack(0.3, -2.0, flap=0), AngleOfAttack(0.3, -2.0000001, flap=1))
    with pytest.raises(ValueError, match="one signal name"):
        closed_loop(base.replace(controller=twins), 50.0)
    # a user sensor reusing a controller sensor's signal
    m = base.replace(controller=(HeavePD(1.0, 0.0), PressureDifference(0.3, -0.5, flap=1)))
    with pytest.raises(ValueError, match="reuse"):
        blocks(m, 50.0, {"sensor dp": ("dp", 0.3)})
    K = ct.ss([], [], [], [[-500.0, -25.0]], inputs=["y", "y_dot"], outputs=["beta_set"])
    with pytest.raises(TypeError, match="ControlledModel"):
        closed_loop(ControlledModel(reference_model("flap"), K), 50.0)


def test_speeds_are_checked_once_at_the_public_boundary(monkeypatch):
    """descriptor, rows, state_scale and the closed loop's outputs check their speeds once
    (the internal rows, sensor rows and descriptor take the checked array), and refuse a
    bad speed naming it."""
    import aeroservo.model.descriptor as desc
    import aeroservo.model.section_outputs as outs

    m = reference_model("dp_08")
    calls = []
    real = desc.as_speeds

    def counting(U):
        calls.append(1)
        return real(U)

    monkeypatch.setattr(desc, "as_speeds", counting)
    monkeypatch.setattr(outs, "as_speeds", counting)  # the outputs part of the model
    for f in (m.descriptor, m.rows, m.state_scale, m.output_matrices):
        calls.clear()
        f([30.0, 60.0])
        assert len(calls) == 1, f.__name__
    monkeypatch.undo()
    for f in (m.descriptor, m.rows, m.state_scale, m.output_matrices):
        for bad in ([0.0], [np.inf], [[1.0, 2.0]], [-3.0]):
            with pytest.raises(ValueError, match="flow speeds U0"):
                f(bad)
    with pytest.raises(ValueError, match="U"):
        m.system(-1.0)
