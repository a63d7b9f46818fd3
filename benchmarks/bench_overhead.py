"""Benchmark: per-model time outside the continuation engine in the paper's Fig. 6 study.

:func:`aeroservo.paper.studies.controllers` (5 controllers x 91 ratios = 455 models and the
rigid airfoil's line, 100-speed grid, boundaries to 1e-4 m/s) serially, with timers around
the pieces of each model's analysis: the engine
(:func:`aeroservo.analysis.continuation.continuation_many` as called by
:func:`~aeroservo.analysis.stability.stability_many`), the degeneracy checks (their
stacked pencil-vs-descriptor part, which also fits the models' pencils, and the warnings),
the resolvability check at the lowest speed, the speed problems, the model's
construction.  Prints the total per
model and each piece in microseconds per model, best of 5 warm runs, and the share of the
run outside the engine.

Run: ``python benchmarks/bench_overhead.py``
"""

from __future__ import annotations

import collections
import time

import aeroservo.analysis.stability as st
import aeroservo.paper.studies as studies
from aeroservo.paper.studies import CONTROLLERS, controllers

REPEAT = 5
ACC = collections.Counter()


def _timed(module, name, key):
    func = getattr(module, name)

    def wrapper(*args, **kw):
        t = time.perf_counter()
        try:
            return func(*args, **kw)
        finally:
            ACC[key] += time.perf_counter() - t

    setattr(module, name, wrapper)


def main():
    _timed(st, "continuation_many", "engine (continuation)")
    _timed(st, "prefetch_speed_reasons", "degeneracy checks, stacked, with the pencil fit")
    _timed(st, "warn_degeneracies", "degeneracy checks, the rest and the warnings")
    _timed(st, "_lowest_speed_eigenvalues", "resolvability check: eigenvalues at U_min")
    _timed(st, "_check_resolvable", "resolvability check: the test")
    _timed(st, "speed_problem", "speed problem")
    _timed(studies, "reference_model", "model construction (reference_model)")

    def run():
        return controllers(configurations=CONTROLLERS, n=100, xtol=1e-4, quiet=True, n_jobs=1)

    run()
    best = None
    for _ in range(REPEAT):
        ACC.clear()
        t = time.perf_counter()
        res = run()
        total = time.perf_counter() - t
        if best is None or total < best[0]:
            best = (total, dict(ACC))
    total, acc = best
    n = res.timing["models"] + 1  # and the rigid airfoil's line
    engine = acc["engine (continuation)"]
    print(f"Fig. 6 study, serial, {n} models, best of {REPEAT}: {total:.3f} s")
    print(f"  {'total':<46} {total / n * 1e6:7.0f} us/model")
    for key, v in sorted(acc.items(), key=lambda kv: -kv[1]):
        print(f"  {key:<46} {v / n * 1e6:7.0f} us/model")
    out = total - engine
    print(
        f"  {'outside the engine':<46} {out / n * 1e6:7.0f} us/model ({out / total:.0%} of the run)"
    )


if __name__ == "__main__":
    main()
