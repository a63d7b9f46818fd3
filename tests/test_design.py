"""Plant export and user-defined controllers (aeroservo.model.plant).

Independent sources: the plant is built from the descriptor rows and compared with
``assembly.interconnect_plant`` (python-control interconnect of the literal blocks); closing it by hand
is compared with ``assembly.closed_loop`` and the descriptor eigenvalues; a user
controller equal to a built-in one must reproduce the built-in sweep.
"""

import math

import control as ct
import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from aeroservo.analysis.stability import eigenvalues, stability
from aeroservo.model import blocks as assembly
from aeroservo.model import plant as design
from aeroservo.paper.reference import reference_model

U = 60.0


def _rel(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / max(np.abs(b).max(), 1e-300)


def _match(p, q):
    """Largest relative distance between two pole sets after optimal pairing."""
    cost = np.abs(p[:, None] - q[None, :])
    r, c = linear_sum_assignment(cost)
    return np.max(cost[r, c] / np.maximum(np.abs(q[c]), 1.0))


@pytest.mark.parametrize(
    "name,t_half", [("dp_029", 0.0), ("dp_08", 0.01), ("aoa_le", 0.0), ("heave", 0.005)]
)
def test_plant_matches_interconnected_blocks(name, t_half):
    m = reference_model(name, t_half=t_half)
    P = design.plant(m, U)
    Pc = assembly.interconnect_plant(m, U)
    assert P.input_labels == Pc.input_labels
    assert P.state_labels == Pc.state_labels
    rows = [P.output_labels.index(o) for o in Pc.output_labels]
    for a, b in ((P.A, Pc.A), (P.B, Pc.B), (P.C[rows], Pc.C), (P.D[rows], Pc.D)):
        assert _rel(a, b) < 1e-12


def test_feedthrough_only_on_acceleration_outputs():
    P = design.plant(reference_model("dp_08"), U)
    D = dict(zip(P.output_labels, P.D[:, 0]))
    for s in ("y", "y_dot", "alpha", "alpha_dot", "alpha_ctrl", "w34"):
        assert D[s] == 0.0
    assert D["dp"] != 0 and D["beta_ddot"] != 0 and D["beta_ctrl"] == 1.0


@pytest.mark.parametrize(
    "name,t_half",
    [
        ("dp_029", 0.0),
        ("dp_08", 0.0),
        ("heave", 0.0),
        ("dp_08", 0.01),
        ("heave", 0.01),
        ("aoa_34", 0.005),
    ],
)
def test_hand_closed_loop_gives_builtin_poles(name, t_half):
    m = reference_model(name, t_half=t_half)
    P = design.plant(m, U)
    C = design.controller_block(m.controller, m, U)
    if t_half == 0 and "dp" in C.input_labels:
        # algebraic loop (Δp contains β̈): close it exactly with ct.feedback
        cl = ct.feedback(P, design.feedback_gain(P, C), sign=1)
        cl = ct.ss(cl.A, cl.B, cl.C, cl.D, inputs=P.input_labels, outputs=P.output_labels)
    else:
        cl = ct.interconnect(
            [P, C],
            inplist=["beta_off", "w_g"],
            outlist=P.output_labels,
            inputs=["beta_off", "w_g"],
            outputs=P.output_labels,
        )
    p = cl.poles()
    assert _match(p, assembly.closed_loop(m, U).poles()) < 1e-9
    assert _match(p, eigenvalues(m, [U])[0]) < 1e-9
    # the closed loop's gust-to-lift response agrees too (outputs, not only poles)
    ref = assembly.closed_loop(m, U)
    s = 1j * 20.0
    g1 = cl(s)[cl.output_labels.index("L"), cl.input_labels.index("w_g")]
    g2 = ref(s)[ref.output_labels.index("L"), ref.input_labels.index("w_g")]
    assert abs(g1 - g2) < 1e-9 * abs(g2)


def test_user_heave_pd_reproduces_builtin_flutter_speed():
    m = reference_model("heave")
    builtin = stability(m, (1, 300), 300)
    K = ct.ss([], [], [], [[-500.0, -25.0]], inputs=["y", "y_dot"], outputs=["beta_set"])
    user = stability(design.ControlledModel(m.replace(controller=None), K), (1, 300), 300)
    assert builtin.flutter_speed == pytest.approx(75.2809, abs=1e-4)  # api summary
    assert user.flutter_speed == pytest.approx(builtin.flutter_speed, rel=1e-6)
    assert user.flutter.mode == builtin.flutter.mode


def test_speed_dependent_dp_controller_reproduces_singular_event_and_band():
    m = reference_model("dp_029")
    ctrl = m.controller

    def K(u):
        g = ctrl.gains(m, [u])["dp"][0]
        return ct.ss([], [], [], [[g]], inputs=["dp"], outputs=["beta_set"])

    user = stability(
        design.ControlledModel(m.replace(controller=None), K, eps_p=ctrl.eps_p), (1, 300), 300
    )
    builtin = stability(m, (1, 300), 300)
    assert [c.kind for c in user.crossings] == [c.kind for c in builtin.crossings]
    assert user.crossings[0].kind == "singular"
    for a, b in zip(user.crossings, builtin.crossings):
        assert a.U == pytest.approx(b.U, rel=1e-6)


@pytest.mark.parametrize("name", ["heave", "dp_08"])
def test_user_controller_with_states_equals_builtin_lag(name):
    """A first-order lag written as a controller state on the zero-lag plant is the
    built-in actuator lag: the sweeps agree (dynamic controller, and for Δp a feedthrough
    into the controller state)."""
    t_half = 0.01
    lagged = reference_model(name, t_half=t_half)
    lam = math.log(0.5) / t_half
    sig = list(lagged.controller.signals)

    def K(u):
        g = np.array([[lagged.controller.gains(lagged, [u])[s][0] for s in sig]])
        return ct.ss(
            [[lam]], -lam * g, [[1.0]], np.zeros((1, len(sig))), inputs=sig, outputs=["beta_set"]
        )

    kw = {"eps_p": lagged.controller.eps_p} if "dp" in sig else {}
    plant_model = reference_model(name).replace(controller=None)
    user = stability(design.ControlledModel(plant_model, K, **kw), (1, 300), 300)
    builtin = stability(lagged, (1, 300), 300)
    assert len(user.crossings) == len(builtin.crossings) >= 2
    for a, b in zip(user.crossings, builtin.crossings):
        assert (a.kind, a.direction) == (b.kind, b.direction)
        assert a.U == pytest.approx(b.U, rel=1e-6)


def test_several_sensor_points():
    m = reference_model("flap")
    P = design.plant(m, U, eps_p=[-0.8, -0.029])
    ref = assembly.interconnect_plant(reference_model("dp_029"), U)
    i, j = P.output_labels.index("dp@-0_029"), ref.output_labels.index("dp")
    assert _rel(P.C[i], ref.C[j]) < 1e-12 and _rel(P.D[i], ref.D[j]) < 1e-12
    assert np.array_equal(P.C[P.output_labels.index("dp")], P.C[P.output_labels.index("dp@-0_8")])


def test_errors():
    K = ct.ss([], [], [], [[1.0]], inputs=["y"], outputs=["beta_set"])
    with pytest.raises(ValueError, match="has a controller"):
        design.ControlledModel(reference_model("heave"), K)
    bad = ct.ss([], [], [], [[1.0]], inputs=["nope"], outputs=["beta_set"])
    with pytest.raises(ValueError, match="not plant outputs"):
        design.ControlledModel(reference_model("flap"), bad)
    two = ct.ss([], [], [], [[1.0], [2.0]], inputs=["y"], outputs=["a", "b"])
    with pytest.raises(ValueError, match="one output"):
        design.ControlledModel(reference_model("flap"), two)
    with pytest.raises(ValueError, match="rigid"):
        design.plant(reference_model("rigid"), U)
