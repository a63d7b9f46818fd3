"""Shared timing helper of the benchmarks (run them as scripts: ``python benchmarks/X.py``)."""

import time


def best_of(func, repeat=5, warmup=False):
    """``(best wall time of repeat calls [s], the last result)``; ``warmup`` calls once first."""
    if warmup:
        func()  # workers started, package loaded, caches filled
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = func()
        times.append(time.perf_counter() - t)
    return min(times), out
