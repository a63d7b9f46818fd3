"""Flap segments and span controllers on the Goland wing (docs/wing.md §4).

Independent formulation: the frequency-domain matrix ``D(s; U0)`` assembled from the load and
pressure coefficients with the indicial set's rational lift deficiency and the actuator's
transfer ``λ/(λ - s)`` (no lag states, no signal rows, no descriptor) is singular exactly at
the state-space eigenvalues, for every controller type, sensor station and segment.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from aeroservo.analysis.stability import eigenvalues, stability
from aeroservo.model.aerodynamics import JONES
from aeroservo.model.beam import BeamTable
from aeroservo.model.controllers import AngleOfAttack, HeavePD, PressureDifference
from aeroservo.model.section import Flap, Flaps
from aeroservo.model.shapes import cubic_flap, hinged_flap
from aeroservo.model.strips import FlapSegment, uniform_modes
from aeroservo.model.wing import SpanController, WingModel

GOLAND = BeamTable.uniform(
    6.096, chord=1.8288, x_ea=0.33, x_cg=0.43, mass=35.71, I_ea=8.64, EI_flap=9.77e6, GJ=0.987e6
)
B = 0.9144
FLAP = Flap.from_mass_distribution(
    cubic_flap(0.6, 1.0), B, 2 * np.pi * 100, Flap.linear_density(1.5, B, 0.6, 1.0, 1.0)
)


def _wing(flaps, controllers, **kw):
    return WingModel(
        GOLAND,
        uniform_modes(GOLAND, 3, 2),
        indicial=JONES,
        flaps=flaps,
        controllers=controllers,
        n_strips=6,
        **kw,
    )


def _check_singular(wing, U=110.0):
    lam = eigenvalues(wing, [U])[0]
    lam = lam[np.argsort(np.abs(lam))]
    poles = [np.log(0.5) / t for t in wing.t_halves if t > 0]  # D(s) is infinite there
    lam = np.array([s for s in lam if all(abs(s - p) > 1e-8 * abs(p) for p in poles)])
    for s in lam[:: max(1, lam.size // 8)]:
        sv = np.linalg.svd(wing.frequency_matrix(U, s, lift=JONES), compute_uv=False)
        assert sv[-1] < 1e-10 * sv[0], s


@pytest.mark.parametrize(
    "ctrl, r_sensor",
    [
        (PressureDifference(-1.0, -0.8), 3.0),
        (PressureDifference(-1.0, -0.8), 0.5),  # sensor on an unflapped strip
        (AngleOfAttack(0.5, -2.0), 5.5),
        (HeavePD(2.0, 0.05), 6.0),
    ],
)
@pytest.mark.parametrize("t_half", [0.0, 0.003])
def test_frequency_matrix_singular_at_state_space_eigenvalues(ctrl, r_sensor, t_half):
    seg = FlapSegment(2.25, 3.75, FLAP, t_half=t_half)
    _check_singular(_wing((seg,), (SpanController(ctrl, r_sensor),)))


def test_two_segments_two_modes():
    two = Flaps((FLAP, Flap(hinged_flap(0.5), 700.0, 1e-3, -0.05, -0.04)))
    segs = (FlapSegment(1.0, 2.5, FLAP), FlapSegment(4.0, 6.096, two, t_half=0.002))
    ctrls = (
        SpanController(PressureDifference(-0.5, -0.8), 2.0, 0),
        SpanController(PressureDifference(-0.5, -0.6, flap=(1.0, 0.5)), 5.0, 1),
    )
    w = _wing(segs, ctrls)
    assert w.nf == 3 and w.input_names == ("beta_off[0]", "beta_off[1]", "beta_off[2]", "w_g")
    _check_singular(w)


def test_dp_control_raises_goland_flutter_speed():
    # The controlled wing's flutter point is the rational frequency-domain solution's; a
    # mid-span Δp loop (A_dp = -1.5, 10 % chord) raises the flutter speed (measured 151.1 m/s
    # against 137.6 m/s with the flap held).
    seg = FlapSegment(2.25, 3.75, FLAP)
    held = stability(_wing((seg,), ()), (20, 400), 60)
    ctrl = _wing((seg,), (SpanController(PressureDifference(-1.5, -0.8), 3.0),))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = stability(ctrl, (20, 400), 60)
    assert r.flutter_speed > 1.05 * held.flutter_speed
    U, om = ctrl.exact_flutter(r.flutter_speed, r.flutter.frequency, lift=JONES)
    assert U == pytest.approx(r.flutter_speed, rel=1e-7)
    assert om == pytest.approx(r.flutter.frequency, rel=1e-7)


def test_bad_segments_refused():
    with pytest.raises(ValueError, match="overlaps"):
        _wing((FlapSegment(1.0, 3.0, FLAP), FlapSegment(2.0, 4.0, FLAP)), ())
    with pytest.raises(ValueError, match="beyond the tip"):
        _wing((FlapSegment(5.0, 7.0, FLAP),), ())
    with pytest.raises(ValueError, match="segment 1"):
        _wing((FlapSegment(1.0, 3.0, FLAP),), (SpanController(HeavePD(1, 0), 2.0, 1),))


@pytest.mark.parametrize("close_others", [True, False])
def test_open_loop_closes_to_the_model(close_others):
    # 1 + G = 0: the poles of the negative-feedback loop of G at k = 1 are the eigenvalues of
    # the model with that controller closed (the other one closed or opened with it).
    import control as ct

    segs = (FlapSegment(1.0, 2.5, FLAP), FlapSegment(4.0, 6.096, FLAP, t_half=0.002))
    ctrls = (
        SpanController(PressureDifference(-0.5, -0.8), 2.0, 0),
        SpanController(AngleOfAttack(0.3, -2.0), 5.0, 1),
    )
    w = _wing(segs, ctrls)
    assert [lp.name for lp in w.loops] == ["dp@2m", "aoa@5m"] and w.loops[1].flaps == (1,)
    G = w.open_loop(120.0, "aoa@5m", close_others=close_others)
    ref = w if close_others else w.replace(controllers=(ctrls[0].scaled(0.0), ctrls[1]))
    lam = np.sort_complex(eigenvalues(ref, [120.0])[0])
    poles = np.sort_complex(ct.poles(ct.feedback(G, 1)))
    np.testing.assert_allclose(poles, lam, rtol=1e-8, atol=1e-8 * np.abs(lam).max())


def test_gain_sweep_and_plant_export():
    # The engine's sweep machinery takes the wing as any model: a gain path set by
    # set_parameter, many wings in lockstep (each equal to its own sweep), the named plant.
    from aeroservo.analysis.sweeps import analyse, set_parameter

    seg = FlapSegment(2.25, 3.75, FLAP)
    w = _wing((seg,), (SpanController(PressureDifference(-1.0, -0.8), 3.0),))
    ws = [set_parameter(w, "controllers[0].controller.A_dp", a) for a in (0.0, -0.5, -1.0)]
    assert ws[1].controllers[0].controller.A_dp == -0.5
    packed = analyse(ws, (100, 200), 20)
    for m, (_intervals, crossings, _) in zip(ws, packed):
        alone = stability(m, (100, 200), 20)
        assert crossings[0].U == pytest.approx(alone.flutter_speed, rel=1e-9)
    sys = w.system(120.0)
    assert sys.input_labels == ["beta_off[0]", "w_g"]
    assert sys.output_labels == list(w.dof_names) and sys.nstates == w.n_states
    np.testing.assert_allclose(
        np.sort_complex(np.linalg.eigvals(sys.A)), np.sort_complex(eigenvalues(w, [120.0])[0])
    )


def test_heave_and_own_wake_dp_controllers_together():
    # A Δp sensor with its own wake states (off the strip centres) beside a heave loop.
    seg = FlapSegment(2.25, 3.75, FLAP)
    ctrls = (
        SpanController(PressureDifference(-0.5, -0.8), 3.1),
        SpanController(HeavePD(1.0, 0.02), 6.0),
    )
    _check_singular(_wing((seg,), ctrls))
