"""The wing's two-dimensional limits (docs/wing.md §6).

Independent formulation: the section :class:`~aeroservo.model.descriptor.Model` built in the
test from the modal integrals, against the wing's strip assembly.
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroservo.analysis.stability import eigenvalues, stability
from aeroservo.model.aerodynamics import JONES, RISO_B1_18
from aeroservo.model.beam import BeamTable
from aeroservo.model.controllers import PressureDifference
from aeroservo.model.descriptor import Model
from aeroservo.model.section import Flap, Section
from aeroservo.model.shapes import cubic_flap
from aeroservo.model.strips import FlapSegment, ModalBasis, uniform_modes
from aeroservo.model.wing import SpanController, WingModel

B, EA, CG, M, I_EA = 0.9144, -0.34, -0.14, 35.71, 8.64


def _section(omega_y=48.0, omega_alpha=96.0):
    d = B * (CG - EA)
    return Section(B, EA, CG, M, I_EA - M * d * d, omega_y, omega_alpha, rho=1.225)


def test_one_strip_rigid_modes_is_the_section():
    # A wing of one strip whose modes are rigid heave and rigid pitch (w = 1, θ = 1 along the
    # span), with a full-span flap and a Δp controller, is the section times the span L:
    # the structural rows of E, A, B are L times the section's, every other row equal.
    L = 2.5
    sec = _section()
    flap = Flap(cubic_flap(0.6, 1.0), 150.0, 0.02, 0.3, 0.2, 0.01)
    ctrl = PressureDifference(0.4, 0.2)
    ref = Model(sec, flap, RISO_B1_18, ctrl, t_half=0.002)
    table = BeamTable.uniform(
        L, chord=2 * B, x_ea=(1 + EA) / 2, x_cg=(1 + CG) / 2, mass=M, I_ea=I_EA, EI_flap=1e6, GJ=1e6
    )
    r = np.array([0.0, L])
    ms, _, ks, _ = ref.structure
    modes = ModalBasis(
        r,
        np.array([[1.0, 0.0], [1.0, 0.0]]),
        np.array([[0.0, 1.0], [0.0, 1.0]]),
        L * np.array([[sec.m, -sec.S_alpha], [-sec.S_alpha, sec.I_ea]]),
        L * np.diag([sec.k_y, sec.k_alpha]),
        names=("heave", "pitch"),
    )
    wing = WingModel(
        table,
        modes,
        indicial=RISO_B1_18,
        flaps=(FlapSegment(0.0, L, flap, t_half=0.002),),
        controllers=(SpanController(ctrl, L / 2),),  # at the strip centre
        n_strips=1,
    )
    U = np.array([30.0, 80.0, 150.0])
    Ew, Aw, Bw = wing.descriptor(U)
    Es, As, Bs = ref.descriptor(U)
    scale = np.ones(ref.n_states)
    scale[: ref.nq] = L
    for W, S in ((Ew, Es), (Aw, As), (Bw, Bs)):
        np.testing.assert_allclose(W, scale[:, None] * S, rtol=1e-13, atol=1e-12 * np.abs(S).max())
    np.testing.assert_allclose(
        np.sort_complex(eigenvalues(wing, U)), np.sort_complex(eigenvalues(ref, U)), rtol=1e-10
    )


def test_uniform_wing_one_shape_is_the_typical_section():
    # Bending and torsion of one spanwise shape f(r) (the first clamped-free bending shape):
    # every modal integral is I_ff = Σ Δr f² times the section's, so the wing's flutter and
    # divergence are those of the typical section with the modal-weighted stiffnesses.
    table = BeamTable.uniform(
        6.096,
        chord=2 * B,
        x_ea=(1 + EA) / 2,
        x_cg=(1 + CG) / 2,
        mass=M,
        I_ea=I_EA,
        EI_flap=9.77e6,
        GJ=0.987e6,
    )
    f = uniform_modes(table, 1, 0)
    wing0 = WingModel(table, f, indicial=JONES, n_strips=12)
    wf = f.at(wing0.strips.r)[0][:, 0]
    I_ff = float(np.sum(wing0.strips.dr * wf**2))
    sec = _section(48.0, 96.0)
    w2 = np.column_stack([f.w[:, 0], 0 * f.w[:, 0]])
    t2 = np.column_stack([0 * f.w[:, 0], f.w[:, 0]])
    modes = ModalBasis(
        f.r,
        w2,
        t2,
        I_ff * np.array([[sec.m, -sec.S_alpha], [-sec.S_alpha, sec.I_ea]]),
        I_ff * np.diag([sec.k_y, sec.k_alpha]),
        names=("bending 1", "torsion 1"),
    )
    wing = WingModel(table, modes, indicial=JONES, n_strips=12)
    ref = Model(sec, None, JONES)
    lam_w = eigenvalues(wing, [120.0])[0]
    for lam in eigenvalues(ref, [120.0])[0]:
        assert np.min(np.abs(lam_w - lam)) < 1e-9 * abs(lam)
    rw, rs = stability(wing, (20, 400), 40), stability(ref, (20, 400), 40)
    assert rw.flutter_speed == pytest.approx(rs.flutter_speed, rel=1e-8)
    assert rw.flutter.frequency == pytest.approx(rs.flutter.frequency, rel=1e-8)
    assert wing.divergence_speed() == pytest.approx(sec.divergence_speed(), rel=1e-12)


def test_span_shapes_and_bad_input():
    # span_shapes at the strip centres is T_s q (the strips' own heave and pitch rows).
    from aeroservo.model.strips import FlapSegment as Seg

    table = BeamTable.uniform(
        6.096,
        chord=2 * B,
        x_ea=(1 + EA) / 2,
        x_cg=(1 + CG) / 2,
        mass=M,
        I_ea=I_EA,
        EI_flap=9.77e6,
        GJ=0.987e6,
    )
    flap = Flap(cubic_flap(0.6, 1.0), 150.0, 0.02, 0.3, 0.2, 0.01)
    w = WingModel(table, uniform_modes(table, 2, 2), flaps=(Seg(2.0, 3.0, flap),), n_strips=6)
    x = np.random.default_rng(1).normal(size=w.n_states)
    sh = w.span_shapes(x, w.strips.r)
    q = x[w.nq : 2 * w.nq]
    for s in range(w.strips.n):
        T = w._maps[s][0]
        assert sh["w"][s] == pytest.approx(T[0] @ q, rel=1e-12)
        assert sh["theta"][s] == pytest.approx(T[1] @ q, rel=1e-12)
    inside = w.strips.segment >= 0
    assert np.all(sh["flap_te"][~inside] == 0) and np.all(sh["flap_te"][inside] != 0)
    with pytest.raises(ValueError, match="r must be strictly increasing"):
        BeamTable([0.0, 2.0, 1.0], 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.3, 0.4)
    with pytest.raises(ValueError, match="x_cg"):
        BeamTable.uniform(
            2.0, chord=1.0, x_ea=0.3, x_cg=2.5, mass=1.0, I_ea=9.0, EI_flap=1.0, GJ=1.0
        )
    shifted = BeamTable(table.r + 1.0, *(getattr(table, c) for c in ("chord", "twist", "mass")),
                        table.I_ea, table.EI_flap, table.GJ, table.x_ea, table.x_cg)  # fmt: skip
    with pytest.raises(ValueError, match=r"table.r\[0\]=1.0 must be 0"):
        WingModel(shifted, uniform_modes(shifted, 1, 1))
    with pytest.raises(TypeError, match="modes must be a ModalBasis"):
        WingModel(table, "two modes")
    with pytest.raises(ValueError, match="rule="):
        WingModel(table, uniform_modes(table, 1, 1), rule="simpson")
    with pytest.raises(ValueError, match="x must be a state vector"):
        w.span_shapes(np.zeros(3))


def test_table_at_and_is_uniform():
    # at() is linear interpolation: halfway between two stations every column is their mean.
    t = BeamTable([0.0, 2.0], [2.0, 1.0], [0.0, 0.1], [4.0, 2.0], [3.0, 1.0], [2e4, 1e4],
                  [1e4, 5e3], [0.3, 0.4], [0.4, 0.5], EI_edge=[5e4, 3e4])  # fmt: skip
    mid = t.at(1.0)
    assert set(mid) == {
        "chord",
        "twist",
        "mass",
        "I_ea",
        "EI_flap",
        "GJ",
        "x_ea",
        "x_cg",
        "EI_edge",
    }
    for c, v in mid.items():
        assert v[0] == pytest.approx(np.mean(getattr(t, c)), rel=1e-15)
    assert t.length == 2.0 and not t.is_uniform()
    u = BeamTable.uniform(2.0, chord=1.0, mass=1.0, I_ea=1.0, EI_flap=1.0, GJ=1.0, twist=0.1)
    assert u.is_uniform() and u.at([0.0, 2.0])["twist"].tolist() == [0.1, 0.1]
