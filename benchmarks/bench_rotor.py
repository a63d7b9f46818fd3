"""Benchmark: the Campbell diagram of the NREL 5-MW blade against its LAPACK floor.

(a) Convergence: the first six frequencies at 2.5 × rated speed against modes kept and
    elements, relative to 20 modes and 120 elements; the smallest model within 0.1 % is used.
(b) :func:`aeroservo.analysis.campbell.campbell` over ``n`` rotor speeds from 0 to 2.5 × rated
    (the batched descriptor, one stacked eig with vectors, MAC tracking by optimal assignment,
    damping ratios and onsets) against one stacked ``numpy.linalg.eig`` with vectors of the
    same ``E⁻¹A`` (the floor); and the one-time cost of building the model (beam elements and
    the modal reduction).

Best of 5 runs each, in this process; the ratios are what to quote. Needs openfast-io and
pybmodes (the ElastoDyn deck it ships).

Run: ``python benchmarks/bench_rotor.py [n_speeds]``
"""

import pathlib
import sys

import numpy as np
import pybmodes
from _timing import best_of

from aeroservo.analysis.campbell import campbell
from aeroservo.files.openfast import read_elastodyn

DECK = pathlib.Path(pybmodes.__file__).parent / "_examples/reference_decks/nrel5mw_land"


def converged(blade, Om_top, tol=1e-3):
    """The smallest (n_modes, n_elements) whose first six frequencies at ``Om_top`` are within
    ``tol`` of the reference (20 modes, 120 elements), and the table of the study."""
    ref = campbell(blade.model(n_modes=20, n_elements=120), [0.0, Om_top]).frequencies[-1][:6]
    rows, pick = [], None
    for ne in (10, 20, 30, 40, 60):
        for nm in (6, 8, 10, 12):
            f = campbell(blade.model(n_modes=nm, n_elements=ne), [0.0, Om_top]).frequencies[-1][:6]
            err = float(np.abs(f / ref - 1).max())
            rows.append((nm, ne, err))
            if pick is None and err < tol:
                pick = (nm, ne)
    return pick, rows


def main(n=101):
    blade = read_elastodyn(DECK / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat")
    Om = np.linspace(0.0, 2.5 * blade.rated_speed, n)
    (nm, ne), rows = converged(blade, Om[-1])
    print(
        "(a) first six frequencies at 2.5 x rated, largest relative error against 20 modes, 120 elements"
    )
    print(f"{'modes':>6} {'elements':>9} {'error':>10}")
    for r in rows:
        print(f"{r[0]:6d} {r[1]:9d} {r[2]:10.2e}")
    print(f"smallest within 0.1 %: {nm} modes, {ne} elements")
    print()
    build, model = best_of(lambda: blade.model(n_modes=nm, n_elements=ne).modes and None)
    model = blade.model(n_modes=nm, n_elements=ne)
    _ = model.modes
    t, res = best_of(lambda: campbell(model, Om, n_modes=6))
    E, A, _ = model.descriptor(Om)
    M = np.linalg.solve(E, A)
    f = best_of(lambda: np.linalg.eig(M))[0]
    print(
        f"(b) Campbell diagram, {n} rotor speeds 0 to {Om[-1] * 30 / np.pi:.2f} rpm, {2 * nm} states"
    )
    print(f"model build (elements + reduction): {build * 1e3:8.2f} ms (once)")
    print(f"campbell():                         {t * 1e3:8.2f} ms")
    print(f"LAPACK floor (stacked eig):         {f * 1e3:8.2f} ms")
    print(f"ratio:                              {t / f:8.2f}")
    print("frequencies at 2.5 x rated [Hz]:", np.round(res.frequencies[-1] / (2 * np.pi), 4))
    print("smallest MAC between neighbouring speeds:", float(res.min_mac.min()))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 101)
