"""The finite wing in strip theory (docs/wing.md).

Independent sources: Goland (J. Appl. Mech. 12, 1945) and Patil, Hodges and Cesnik
(J. Aircraft 38, 2001) for the Goland and HALE wings' frequencies, flutter and divergence;
the closed-form divergence of a uniform wing in torsion; the frequency-domain assembly of the
same wing (loads from the load coefficients, no lag states, no descriptor) whose determinant
vanishes at the state-space eigenvalues.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aeroservo.analysis.stability import eigenvalues, stability
from aeroservo.model.aerodynamics import JONES
from aeroservo.model.strips import SpanTable, uniform_modes
from aeroservo.model.wing import WingModel

GOLAND = SpanTable.uniform(6.096, 1.8288, 0.33, 0.43, 35.71, 8.64, 9.77e6, 0.987e6)
HALE = SpanTable.uniform(16.0, 1.0, 0.5, 0.5, 0.75, 0.1, 2e4, 1e4)


@pytest.fixture(scope="module")
def goland():
    return WingModel(GOLAND, uniform_modes(GOLAND, 4, 3), indicial=JONES, n_strips=10)


@pytest.fixture(scope="module")
def goland_sweep(goland):
    return stability(goland, (20, 250), 60)


def test_goland_frequencies():
    # Goland (1945): 48.13, 95.76, 243.79 rad/s (coupled bending-torsion, cg 10 % aft of the ea)
    f = uniform_modes(GOLAND, 6, 4).frequencies()[:3]
    np.testing.assert_allclose(f, [48.13, 95.76, 243.79], rtol=1.5e-3)


def test_goland_flutter(goland, goland_sweep):
    # Goland (1945) 137.2 m/s at 70.7 rad/s; Patil et al. (2001) 135.6 m/s at 70.2 rad/s
    r = goland_sweep
    assert r.flutter_speed == pytest.approx(136.4, rel=0.015)
    assert r.flutter.frequency == pytest.approx(70.4, rel=0.02)
    U, w = goland.exact_flutter(r.flutter_speed, r.flutter.frequency)
    assert U == pytest.approx(136.4, rel=0.01)
    assert w == pytest.approx(70.4, rel=0.01)


def test_goland_divergence(goland):
    # closed form of the uniform wing in its first torsion mode (bending does not enter):
    # ρ U² π b² (1 + 2 ε_ea) = GJ (π/2L)²
    b, e = 0.9144, 2 * 0.33 - 1
    U = math.sqrt(0.987e6 * (math.pi / (2 * 6.096)) ** 2 / (1.225 * math.pi * b * b * (1 + 2 * e)))
    assert goland.divergence_speed() == pytest.approx(U, rel=1e-10)


def test_rational_lift_frequency_matrix_vanishes_at_eigenvalues(goland, goland_sweep):
    # Second formulation: D(s; U) with the indicial set's rational C is singular exactly at
    # the state-space eigenvalues; its flutter point is the sweep's.
    lam = eigenvalues(goland, [100.0])[0]
    for s in lam[np.argsort(np.abs(lam))][:6]:
        sv = np.linalg.svd(goland.frequency_matrix(100.0, s, lift=JONES), compute_uv=False)
        assert sv[-1] < 1e-12 * sv[0]
    r = goland_sweep
    U, w = goland.exact_flutter(r.flutter_speed, r.flutter.frequency, lift=JONES)
    assert U == pytest.approx(r.flutter_speed, rel=1e-8)
    assert w == pytest.approx(r.flutter.frequency, rel=1e-8)


def test_hale_flutter_and_divergence():
    # Patil, Hodges and Cesnik (2001): 32.21 m/s at 22.61 rad/s, divergence 37.29 m/s, with
    # Peters' finite-state inflow; exact-C(k) strip theory within about 1 %.
    w = WingModel(HALE, uniform_modes(HALE, 4, 2), rho=0.0889, indicial=JONES, n_strips=8)
    r = stability(w, (5, 60), 40)
    U, om = w.exact_flutter(r.flutter_speed, r.flutter.frequency)
    assert U == pytest.approx(32.21, rel=0.012)
    assert om == pytest.approx(22.61, rel=0.015)
    assert w.divergence_speed() == pytest.approx(37.29, rel=0.005)
    assert r.divergence_speed == pytest.approx(w.divergence_speed(), rel=1e-6)
