"""Benchmark: a wing's stability sweep against its LAPACK floor, by the number of states.

The Goland wing (docs/wing.md §6) with 3 + 2 modes, the Jones wake (2 lag states per strip)
and ``n`` Gauss strips, with and without a Δp-controlled flap: the time of one
``stability`` sweep (continuation: batched eigenpairs, MAC tracking, subdivision, Newton
refinement) as a multiple of the floor, one stacked ``numpy.linalg.eig`` with vectors of
``E⁻¹A`` at the speeds the sweep evaluated (its grid and subdivisions), and the time to build
the model's pencil (five descriptor evaluations, strip by strip).

    python benchmarks/bench_wing.py [--quick]
"""

from __future__ import annotations

import os
import sys
import time
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from _timing import best_of  # noqa: E402

from aeroservo.analysis.stability import stability  # noqa: E402
from aeroservo.model.aerodynamics import JONES  # noqa: E402
from aeroservo.model.beam import BeamTable  # noqa: E402
from aeroservo.model.controllers import PressureDifference  # noqa: E402
from aeroservo.model.section import Flap  # noqa: E402
from aeroservo.model.shapes import cubic_flap  # noqa: E402
from aeroservo.model.strips import FlapSegment, uniform_modes  # noqa: E402
from aeroservo.model.wing import SpanController, WingModel  # noqa: E402

GOLAND = BeamTable.uniform(
    6.096, chord=1.8288, x_ea=0.33, x_cg=0.43, mass=35.71, I_ea=8.64, EI_flap=9.77e6, GJ=0.987e6
)
B = 0.9144


def models(n_strips):
    flap = Flap.from_mass_distribution(
        cubic_flap(0.6, 1.0), B, 2 * np.pi * 100, Flap.linear_density(1.5, B, 0.6, 1.0, 1.0)
    )
    base = WingModel(GOLAND, uniform_modes(GOLAND, 3, 2), indicial=JONES, n_strips=n_strips)
    seg = FlapSegment(2.298, 3.798, flap)
    ctrl = SpanController(PressureDifference(-1.0, -0.8), 3.048)
    return {"plain": base, "dp flap": base.replace(flaps=(seg,), controllers=(ctrl,))}


def main(quick=False):
    counts = (2, 4, 8) if quick else (2, 4, 8, 12, 16, 24)
    print(f"{'model':<8} {'strips':>6} {'states':>6} {'pencil [ms]':>11} {'sweep [ms]':>10} "
          f"{'eig [ms]':>9} {'ratio':>6} {'evals':>6}")  # fmt: skip
    for ns in counts:
        for name, m in models(ns).items():
            t0 = time.perf_counter()
            m.pencil  # noqa: B018
            t_pencil = time.perf_counter() - t0
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                t, res = best_of(lambda m=m: stability(m, (20, 400), 60), repeat=2)
            E, A = m.pencil(np.asarray(res.U, dtype=float))[:2]
            M = np.linalg.solve(E, A)
            f = best_of(lambda M=M: np.linalg.eig(M), repeat=3)[0]
            print(f"{name:<8} {ns:>6} {m.n_states:>6} {1e3 * t_pencil:>11.1f} {1e3 * t:>10.1f} "
                  f"{1e3 * f:>9.1f} {t / f:>6.2f} {res.U.size:>6}")  # fmt: skip


if __name__ == "__main__":
    main("--quick" in sys.argv)
