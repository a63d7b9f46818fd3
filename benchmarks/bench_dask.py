"""Benchmark: the paper's Fig. 6 map on a dask.distributed cluster, against serial and the
process pool, in one process.

:func:`aeroservo.paper.studies.controllers` for 5 controllers x 91 ratios = 455 models,
a 100-speed starting grid 1..300 m/s, every boundary refined to 1e-4 m/s (as
``bench_studies.py``), run

* serially (``n_jobs=1``);
* on the package's process pool with 2 workers (``n_jobs=2``, kept warm);
* on ``dask.distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True)``
  (``client=``);

each best of 3 after one warm-up run (which starts the workers and loads the package in
them).  Prints the times, the ratios to the serial run, and whether the pool's and the
cluster's results equal the serial run's exactly (every point's crossings and stable
intervals, ``==`` on the floats).

Run: ``python benchmarks/bench_dask.py`` (needs ``dask[distributed]``).
"""

from __future__ import annotations

import os

from _timing import best_of as _best_of

from aeroservo.analysis import sweeps
from aeroservo.paper.studies import CONTROLLERS, controllers

N_GRID, XTOL, REPEAT = 100, 1e-4, 3


def run(**kw):
    return controllers(configurations=CONTROLLERS, n=N_GRID, xtol=XTOL, quiet=True, **kw)


def best_of(func, repeat=REPEAT):
    return _best_of(func, repeat, warmup=True)


def same(a, b):
    """Exact equality of every point (configuration, values, intervals, crossings)."""
    return len(a.points) == len(b.points) and all(p == q for p, q in zip(a.points, b.points))


def main():
    from dask.distributed import Client, LocalCluster

    print(
        f"Fig. 6 map: {len(CONTROLLERS)} controllers x 91 ratios = 455 models, {N_GRID}-speed "
        f"grid, boundaries to {XTOL:g} m/s, {os.cpu_count()} cores; best of {REPEAT} after a "
        "warm-up"
    )
    serial, rs = best_of(lambda: run(n_jobs=1))
    print(f"  serial (n_jobs=1):                     {serial:.3f} s")
    pool, rp = best_of(lambda: run(n_jobs=2))
    print(
        f"  process pool, 2 workers:               {pool:.3f} s  serial/pool {serial / pool:.2f}"
        f"  identical to serial: {same(rs, rp)}"
    )
    sweeps.shutdown_pools()
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        dask, rd = best_of(lambda: run(client=client))
    print(
        f"  dask LocalCluster, 2 worker processes: {dask:.3f} s  serial/dask {serial / dask:.2f}"
        f"  identical to serial: {same(rs, rd)}; dask/pool {dask / pool:.2f}"
    )


if __name__ == "__main__":
    main()
