"""Benchmark: a wing's stability sweep against its LAPACK floor, by the number of states.

The Goland wing (docs/wing.md §6) with 5 beam modes (``elements`` finite elements), the Jones
wake (2 lag states per strip) and ``strips`` Gauss strips, with and without a Δp-controlled
flap: the time of one ``stability`` sweep (continuation: batched eigenpairs, MAC tracking,
subdivision, Newton refinement) as a multiple of the floor, one stacked ``numpy.linalg.eig``
with vectors of ``E⁻¹A`` at the speeds the sweep evaluated (its grid and subdivisions;
``eigs`` of them against the ``grid`` of 60).  Run it with one BLAS thread
(``OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1``): on shared cores, BLAS threads competing
for busy cores dominate the timings otherwise.

    python benchmarks/bench_wing.py [--quick]
"""

from __future__ import annotations

import os
import sys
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
from aeroservo.model.strips import FlapSegment  # noqa: E402
from aeroservo.model.wing import SpanController, WingModel  # noqa: E402

GOLAND = BeamTable.uniform(
    6.096, chord=1.8288, x_ea=0.33, x_cg=0.43, mass=35.71, I_ea=8.64, EI_flap=9.77e6, GJ=0.987e6
)
B = 0.9144
N_GRID = 60


def models(n_strips, n_elements=20):
    """The plain Goland wing (5 beam modes of ``n_elements`` elements) and the Δp-flap one."""
    flap = Flap.from_mass_distribution(
        cubic_flap(0.6, 1.0), B, 2 * np.pi * 100, Flap.linear_density(1.5, B, 0.6, 1.0, 1.0)
    )
    base = WingModel.from_beam(
        GOLAND, n_modes=5, n_elements=n_elements, indicial=JONES, n_strips=n_strips
    )
    seg = FlapSegment(2.298, 3.798, flap)
    ctrl = SpanController(PressureDifference(-1.0, -0.8), 3.048)
    return {"plain": base, "dp flap": base.replace(flaps=(seg,), controllers=(ctrl,))}


def main(quick=False):
    cases = ((8, 20), (24, 20)) if quick else ((8, 20), (24, 20), (48, 20), (48, 40), (96, 20))
    print(f"{'model':<8} {'states':>6} {'strips':>6} {'elements':>8} {'sweep [s]':>9} "
          f"{'floor [s]':>9} {'ratio':>6} {'eigs':>5} {'grid':>5}")  # fmt: skip
    for ns, ne in cases:
        for name, m in models(ns, ne).items():
            if name != "plain" and ns > 24:
                continue
            m.pencil  # noqa: B018  (built once, not timed)
            rep = 2 if m.n_states < 100 else 1
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                t, res = best_of(lambda m=m: stability(m, (20, 400), N_GRID), repeat=rep)
            E, A = m.pencil(np.asarray(res.U, dtype=float))[:2]
            M = np.linalg.solve(E, A)
            f = best_of(lambda M=M: np.linalg.eig(M), repeat=rep + 1)[0]
            print(f"{name:<8} {m.n_states:>6} {ns:>6} {ne:>8} {t:>9.2f} {f:>9.2f} "
                  f"{t / f:>6.2f} {res.evaluations:>5} {N_GRID:>5}")  # fmt: skip


if __name__ == "__main__":
    main("--quick" in sys.argv)
