"""The rotating blade in wind: strips at ``W = sqrt((Ω x)² + (V (1 - a))²)`` (docs/rotor.md (R9)).

Independent sources: (i) still air is the model without wind, bit for bit (the same code path
must give the same numbers, not merely close ones); (ii) a one-strip blade is the wing model at
the strip's own speed ``W`` (the wing knows nothing of rotation or wind), plus the centrifugal
stiffness, in the state space and in the frequency domain; (iii) the closed forms of ``W`` and
the inflow angle; (iv) the continuation engine on the descriptor pencil against the Campbell
diagram's onset on a grid (a second algorithm on the same model).
"""

import math
import warnings

import numpy as np
import pytest

from aeroservo.analysis.campbell import campbell
from aeroservo.model.beam import BeamTable
from aeroservo.model.interface import DescriptorPencil
from aeroservo.model.pencil import LaurentPencil
from aeroservo.model.rotor import rotor_aero_model
from aeroservo.model.wing import WingModel


def blade(**kw):
    base = dict(chord=1.0, mass=20.0, I_ea=2.0, EI_flap=2e5, GJ=2e4, x_ea=0.25, x_cg=0.40)
    base.update(kw)
    return BeamTable.uniform(10.0, hub_radius=2.0, **base)


def test_zero_wind_is_still_air_exactly():
    t = blade()
    still = rotor_aero_model(t, n_modes=3, edgewise=False, n_strips=6)
    calm = rotor_aero_model(t, n_modes=3, edgewise=False, n_strips=6, wind=0.0, induction=0.3)
    Om = np.array([0.7, 2.0, 3.3])
    for X, Y in zip(still.descriptor(Om), calm.descriptor(Om)):
        assert np.array_equal(X, Y)
    assert isinstance(calm.pencil, LaurentPencil) and calm.label == "blade in still air"
    D0, D1 = still.frequency_matrix(2.0, 1.5j), calm.frequency_matrix(2.0, 1.5j)
    assert np.array_equal(D0, D1)


@pytest.mark.parametrize("V, a", [(8.0, 0.0), (11.0, 1 / 3)])
def test_one_strip_is_the_wing_at_the_local_speed(V, a):
    t = blade()
    m = rotor_aero_model(t, n_modes=3, edgewise=False, n_strips=1, wind=V, induction=a)
    x1 = 2.0 + m.strips.r[0]
    wing = WingModel(t, m.modes, n_strips=1)
    Om = 1.7
    W = math.sqrt((Om * x1) ** 2 + (V * (1 - a)) ** 2)  # closed form (R9)
    np.testing.assert_allclose(m.local_speed(Om, m.strips.r[0]), W, rtol=1e-15)
    np.testing.assert_allclose(
        m.inflow_angle(Om, m.strips.r[0]), math.atan(V * (1 - a) / (Om * x1)), rtol=1e-14
    )
    E, A, B = m.descriptor([Om])
    Ew, Aw, Bw = wing.descriptor([W])
    A[:, : m.nm, m.nq : m.nq + m.nm] += Om**2 * m.centrifugal
    np.testing.assert_allclose(E, Ew, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(A, Aw, rtol=1e-13, atol=1e-12 * np.abs(Aw).max())
    np.testing.assert_allclose(B, Bw, rtol=1e-13, atol=1e-12 * np.abs(Bw).max())
    for lift in (None, m.indicial):
        D = m.frequency_matrix(Om, 0.3 + 4.0j, lift)
        Dw = wing.frequency_matrix(W, 0.3 + 4.0j, lift)
        D[: m.nm, : m.nm] -= Om**2 * m.centrifugal
        np.testing.assert_allclose(D, Dw, rtol=1e-13, atol=1e-12 * np.abs(Dw).max())


def test_wind_uses_the_descriptor_pencil_and_the_engine_sweeps_it():
    from aeroservo.analysis.stability import stability

    m = rotor_aero_model(blade(), n_modes=4, edgewise=False, n_strips=12, wind=10.0, induction=0.25)
    assert isinstance(m.pencil, DescriptorPencil) and m.label == "blade in wind 10 m/s"
    aoa = m.angle_of_attack(2.0, 5.0)
    assert aoa == pytest.approx(math.atan(7.5 / 14.0))  # no twist, no pitch
    res = campbell(m, np.linspace(1.0, 5.0, 161))
    first = res.onsets[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        st = stability(m, (1.0, 5.0), 40)
    c = [x for x in st.crossings if x.direction == 1][0]
    assert c.kind == "flutter" and first["kind"] == "flutter"
    np.testing.assert_allclose(first["Omega"], c.value, rtol=2e-3)
    np.testing.assert_allclose(first["frequency"], c.frequency, rtol=2e-3)
    # the axial flow adds to every strip's speed: the blade flutters at a lower rotor speed
    still = rotor_aero_model(blade(), n_modes=4, edgewise=False, n_strips=12)
    assert first["Omega"] < campbell(still, np.linspace(1.0, 5.0, 161)).onsets[0]["Omega"]


def test_wind_refusals():
    t = blade()
    for kw, msg in (
        (dict(wind=-1.0), "wind must be >= 0"),
        (dict(wind=float("nan")), "wind must be finite"),
        (dict(induction=1.0), r"induction must be in \[0, 1\)"),
        (dict(induction=-0.1), r"induction must be in \[0, 1\)"),
    ):
        with pytest.raises(ValueError, match=msg):
            rotor_aero_model(t, n_modes=2, edgewise=False, n_strips=2, **kw)
    with pytest.raises(TypeError, match="wind"):
        rotor_aero_model(t, n_modes=2, edgewise=False, n_strips=2, wind="5")
