"""Benchmark: the paper's Fig. 6 map — five controllers against ω_fl/ω_α — fast.

:func:`aeroservo.paper.studies.controllers` for 5 controllers × 91 ratios = 455 models,
a 100-speed starting grid 1..300 m/s, every boundary refined to 1e-4 m/s.  Prints

* warm serial (``n_jobs=1``), best of 5;
* warm on 2 worker processes (pool up), best of 5, and whether it equals the serial run;
* cold: a fresh interpreter (``python -c``) running import + pool + study, wall time;
* the LAPACK floor: one stacked ``numpy.linalg.eig`` with vectors of ``E⁻¹A`` over the
  100 grid speeds of every model (matrices precomputed), and the ratio of the serial run
  to it;
* with the second core busy part of the time (a process that computes for 50 ms and sleeps
  for 50 ms, and one that computes all the time): warm serial and 2 workers, best of 3;
* the baseline: the same grid point by point through python-control's ``interconnect``
  (:func:`aeroservo.model.blocks.closed_loop` + eigenvalues), on 3 models, extrapolated
  to 455 (grid only, no refinement: a lower bound of its cost).

Run:  python benchmarks/bench_studies.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np
from _timing import best_of

from aeroservo.analysis import sweeps
from aeroservo.model.blocks import closed_loop
from aeroservo.paper.reference import reference_model
from aeroservo.paper.studies import CONTROLLERS, RATIOS, controllers

N_GRID, XTOL = 100, 1e-4
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COLD = (
    "import time; t = time.perf_counter(); "
    "from aeroservo.paper.studies import controllers, CONTROLLERS; "
    f"r = controllers(configurations=CONTROLLERS, n={N_GRID:d}, xtol={XTOL:g}, quiet=True, "
    "n_jobs=2); print(time.perf_counter() - t, r.timing['models'])"
)


def cold_run():
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-c", COLD], capture_output=True, text=True, check=True, env=env
    ).stdout.split()
    return time.perf_counter() - t0, float(out[0]), int(out[1])


def lapack_floor():
    U = np.linspace(1.0, 300.0, N_GRID)
    mats = []
    for c in CONTROLLERS:
        for r in RATIOS:
            E, A, _ = reference_model(c, omega_ratio=r).pencil(U)
            mats.append(np.linalg.solve(E, A))
    return best_of(lambda: [np.linalg.eig(M) for M in mats], 3)[0]


def baseline(n_models=3):
    U = np.linspace(1.0, 300.0, N_GRID)
    picks = list(zip(CONTROLLERS, (1.0, 5.0, 10.0)))[:n_models]
    t = time.perf_counter()
    for name, ratio in picks:
        m = reference_model(name, omega_ratio=ratio)
        for u in U:
            try:
                np.linalg.eigvals(closed_loop(m, u).A)
            except ValueError:  # SingularLoopError exactly at det E = 0 (measure zero)
                pass
    return (time.perf_counter() - t) / len(picks)


BUSY = (
    "import time\n"
    "while True:\n"
    "    t = time.perf_counter()\n"
    "    while time.perf_counter() - t < {on}: pass\n"
    "    time.sleep({off})\n"
)


def loaded(duty):
    """Warm serial and 2-worker times while another process keeps a core busy ``duty`` of
    the time (periods of 100 ms)."""
    on, off = 0.1 * duty, 0.1 * (1 - duty)
    busy = subprocess.Popen([sys.executable, "-c", BUSY.format(on=on, off=off)])
    try:
        time.sleep(0.2)
        serial = best_of(lambda: run(1), 3)[0]
        par = best_of(lambda: run(2), 3)[0]
    finally:
        busy.kill()
        busy.wait()
    return serial, par


def run(n_jobs):
    return controllers(configurations=CONTROLLERS, n=N_GRID, xtol=XTOL, n_jobs=n_jobs, quiet=True)


def main():
    nm = len(CONTROLLERS) * RATIOS.size
    print(
        f"Fig. 6 map: {len(CONTROLLERS)} controllers x {RATIOS.size} ratios = {nm} models, "
        f"{N_GRID}-speed grid 1..300 m/s, boundaries to {XTOL:g} m/s, {os.cpu_count()} cores"
    )
    run(1)
    serial, rs = best_of(lambda: run(1))
    print(f"  warm serial (n_jobs=1):            {serial:.3f} s")
    run(2)
    par, rp = best_of(lambda: run(2))
    same = all(a.crossings == b.crossings for a, b in zip(rs.points, rp.points))
    print(f"  warm, 2 workers:                   {par:.3f} s (same results as serial: {same})")
    wall, inside, _ = cold_run()
    print(f"  cold (fresh interpreter, 2 workers): {wall:.2f} s wall ({inside:.2f} s inside)")
    fl = lapack_floor()
    print(
        f"  LAPACK floor (one stacked eig per model): {fl:.3f} s; serial / floor = {serial / fl:.1f}"
    )
    for duty in (0.5, 1.0):
        s_l, p_l = loaded(duty)
        print(
            f"  second core busy {duty:.0%} of the time: serial {s_l:.3f} s, 2 workers "
            f"{p_l:.3f} s ({s_l / p_l:.2f}x)"
        )
    per = baseline()
    print(
        f"  interconnect baseline: {per:.2f} s/model -> {per * nm:.0f} s for the grid alone; "
        f"speed-up warm 2 workers {per * nm / par:.0f}x, serial {per * nm / serial:.0f}x"
    )
    sweeps.shutdown_pools()


if __name__ == "__main__":
    main()
