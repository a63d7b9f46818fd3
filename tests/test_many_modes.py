"""Many flap modes: the model is built in about the time of its states, and a warning that
every high mode shares is given once.

Independent sources: the reduced frequency ``k = ω b/U0`` of each mode, computed here from
the modes' frequencies (docs/theory.md §3 and the limits of ``aeroservo.model.diagnostics``);
the mode-shape integrals themselves are checked against QUADPACK in ``test_integrals.py``.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from aeroservo.model import Flap, Flaps, Model, PolynomialShape
from aeroservo.model import integrals as I
from aeroservo.model.diagnostics import K_RANGE, degeneracies
from aeroservo.paper.reference import reference_model


def _model(n, f0_Hz=40.0, df_Hz=5.0):
    """The reference section with ``n`` polynomial flap modes on one hinge."""
    sec = reference_model("flap").section
    rng = np.random.default_rng(7)
    modes = []
    for j in range(n):
        shape = PolynomialShape(0.6, (0.0,) + tuple(0.01 * rng.uniform(-1, 1, 1 + j % 4)))
        umax = float(np.max(np.abs(shape.u(np.linspace(0.6, 1.0, 2001)))))
        m = 1e-3 * sec.m
        w = 2 * math.pi * (f0_Hz + df_Hz * j)
        modes.append(Flap(shape, w, m * (sec.b * umax) ** 2, m * umax, m * umax, 0.02))
    return Model(sec, Flaps(tuple(modes)))


def test_thirty_modes_are_built_in_seconds():
    # 435 mode pairs: once 16-30 s of integrals, now the nodes are shared by the modes
    I._ND_CACHE.clear()
    I._cross_cached.cache_clear()
    t0 = time.perf_counter()
    model = _model(30)
    E, A, B = model.descriptor([50.0])
    # velocity and displacement of heave, pitch and 30 modes, and the lag states
    assert A.shape[-1] == 2 * (2 + 30) + len(model.indicial.A)
    assert time.perf_counter() - t0 < 10.0


@pytest.mark.parametrize("n_high", [2, 12])
def test_reduced_frequency_warning_once_for_many_modes(n_high):
    b = reference_model("flap").section.b
    k_hi = K_RANGE[1]
    U_min = 1.0
    f_hi = k_hi * U_min / b / (2 * math.pi)  # the frequency [Hz] of k = k_hi at U_min
    model = _model(3 + n_high, f0_Hz=f_hi - 3 * 5.0 + 2.5, df_Hz=5.0)  # modes 4.. above
    high = [j for j, f in enumerate(model.flaps) if f.omega_fl * b / U_min > k_hi]
    assert len(high) == n_high
    reasons = [r for r in degeneracies(model, (U_min, 100.0)) if "reduced frequency" in r]
    if n_high <= 3:  # one sentence per mode, each naming its mode (counted from 1)
        assert len(reasons) == n_high
        assert all(f"flap mode {j + 1} frequency" in r for j, r in zip(high, reasons))
    else:
        assert len(reasons) == 1
        assert f"{n_high} frequencies (flap modes 4-{3 + n_high}," in reasons[0]
