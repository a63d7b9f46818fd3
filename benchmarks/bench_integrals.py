"""Benchmark: the paper's N-point chord discretization against the exact shape integrals.

For the reference cubic flap (``cubic_flap(0.8)``, ``b = 0.5`` m) and a rigid hinged flap
(``hinged_flap(0.6)``), prints the relative error of every shape integral and of the sensor
integrals at ``ε_p = -0.8`` and ``-0.029`` for ``N = 50 ... 2000`` chord points
(:func:`aeroservo.model.integrals.discretized_integrals`) against the exact values
(:func:`aeroservo.model.integrals.shape_integrals`), and the time per call of each method.

Many flap modes (``modes``): :func:`aeroservo.model.integrals.mode_integrals` of
``n = 10, 30, 100`` polynomial modes (degree 1-4, random coefficients, one hinge or three),
caches cleared, against the same integrals one pair and one mode at a time; the ratio is
pairwise / shared time, and the largest difference of the two results (the same digits).
Before the modes shared their evaluation, 30 modes took 31.5 s and 100 modes 368 s on the
development machine (1.1 s and 1.7 s after, the same digits).

Run:  python benchmarks/bench_integrals.py [chord|modes]
"""

from __future__ import annotations

import sys
import time

import numpy as np

from aeroservo.model import integrals as I
from aeroservo.model.shapes import PolynomialShape, cubic_flap, hinged_flap

N_LIST = (50, 100, 200, 500, 1000, 2000)
SHAPE_FIELDS = ("H_y", "H_dydx", "F_dydx", "F_y", "G_dydx", "G_y", "P_yy", "P_xx")
SENSOR_FIELDS = ("f_y", "f_dydx", "df_y", "df_dydx")
SENSORS = (-0.8, -0.029)


def time_per_call(func, min_time=0.2, min_repeat=3):
    """Best-of-blocks wall time per call [s] (time.perf_counter)."""
    func()  # warm up
    best, total, calls = float("inf"), 0.0, 0
    while total < min_time or calls < min_repeat:
        t0 = time.perf_counter()
        func()
        dt = time.perf_counter() - t0
        best, total, calls = min(best, dt), total + dt, calls + 1
    return best


def rel(a, b):
    return abs(a - b) / abs(b) if b != 0.0 else abs(a - b)


def bench(name, shape, b):
    exact = I.shape_integrals(shape, b)
    exact_s = {e: I.sensor_integrals(shape, e) for e in SENSORS}
    print(f"\n=== {name}: eps_hp = {shape.eps_hp}, b = {b} m ===")
    print("exact values: " + ", ".join(f"{k}={getattr(exact, k):.10g}" for k in SHAPE_FIELDS))
    for e in SENSORS:
        print(
            f"  sensor eps_p={e}: "
            + ", ".join(f"{k}={getattr(exact_s[e], k):.10g}" for k in SENSOR_FIELDS)
        )

    cols = SHAPE_FIELDS + tuple(f"{k}@{e}" for e in SENSORS for k in SENSOR_FIELDS)
    print("\nrelative error of the N-point discretization")
    print(f"{'N':>5} " + " ".join(f"{c:>13}" for c in cols))
    for n in N_LIST:
        d = I.discretized_integrals(shape, b, n)
        row = [rel(getattr(d, k), getattr(exact, k)) for k in SHAPE_FIELDS]
        for e in SENSORS:
            ds = I.discretized_sensor_integrals(shape, e, n)
            row += [rel(getattr(ds, k), getattr(exact_s[e], k)) for k in SENSOR_FIELDS]
        print(f"{n:>5} " + " ".join(f"{v:13.2e}" for v in row))

    print("\ntime per call")
    t = time_per_call(lambda: I._nondimensional_uncached([shape]))
    print(f"  shape_integrals, exact (uncached)       {t * 1e3:9.3f} ms")
    t = time_per_call(lambda: I.shape_integrals(shape, b))
    print(f"  shape_integrals, exact (cached)         {t * 1e6:9.3f} us")
    t = time_per_call(lambda: I._sensor.__wrapped__(shape, SENSORS[1]))
    print(f"  sensor_integrals, exact (uncached)      {t * 1e3:9.3f} ms")
    for n in N_LIST:
        t = time_per_call(lambda: I.discretized_integrals(shape, b, n))
        ts = time_per_call(lambda: I.discretized_sensor_integrals(shape, SENSORS[1], n))
        print(f"  discretized, N = {n:4d}: shape {t * 1e3:9.3f} ms, sensor {ts * 1e3:7.3f} ms")


def many_modes(n, hinges):
    """``n`` polynomial modes of degree 1-4 with random coefficients on ``hinges``."""
    rng = np.random.default_rng(7)
    return [
        PolynomialShape(hinges[j % len(hinges)], (0.0,) + tuple(rng.uniform(-1, 1, 1 + j % 4)))
        for j in range(n)
    ]


def _clear():
    I._ND_CACHE.clear()
    I._cross_cached.cache_clear()


def pairwise(shapes):
    """``[P_yy, P_xx, Q]`` with every mode and every pair integrated on its own."""
    n = len(shapes)
    Pyy, Pxx, Q = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    for k, sk in enumerate(shapes):
        (_, (Pyy[k, k], Pxx[k, k])) = I._nondimensional_uncached([sk])[0]
        for l in range(k + 1, n):
            yy, xx, yx, xy = I._cross_uncached((sk, shapes[l]))[:, 0, 1]
            Pyy[k, l] = Pyy[l, k] = yy
            Pxx[k, l] = Pxx[l, k] = xx
            Q[k, l], Q[l, k] = yx - xy, xy - yx
    return Pyy, Pxx, Q


def bench_modes(sizes=(10, 30, 100), pairwise_up_to=30):
    print("\n=== many flap modes: mode_integrals, caches cleared ===")
    print(
        f"{'modes':>5} {'hinges':>6} {'shared [s]':>10} {'pairwise [s]':>12} {'ratio':>7} "
        f"{'max |diff|':>10}"
    )
    for n in sizes:
        for hinges in ((0.6,), (0.6, 0.75, 0.4)):
            shapes = many_modes(n, hinges)
            _clear()
            t0 = time.perf_counter()
            mi = I.mode_integrals(shapes, 0.5)
            shared = time.perf_counter() - t0
            row = f"{n:>5} {len(hinges):>6} {shared:>10.2f}"
            if n <= pairwise_up_to:
                t0 = time.perf_counter()
                ref = pairwise(shapes)
                alone = time.perf_counter() - t0
                diff = max(np.max(np.abs(a - b)) for a, b in zip((mi.P_yy, mi.P_xx, mi.Q), ref))
                row += f" {alone:>12.2f} {alone / shared:>7.1f} {diff:>10.1e}"
            print(row)


def main(argv):
    what = argv[1:] or ["chord", "modes"]
    if "chord" in what:
        bench("reference cubic flap cubic_flap(0.8)", cubic_flap(0.8), 0.5)
        bench("rigid hinged flap hinged_flap(0.6)", hinged_flap(0.6), 0.5)
    if "modes" in what:
        bench_modes()


if __name__ == "__main__":
    main(sys.argv)
