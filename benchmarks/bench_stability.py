"""Benchmark: one stability sweep against its LAPACK floor and against interconnect.

(a) For one configuration at ``n = 200`` speeds, :func:`aeroservo.analysis.stability.stability`
    (continuation: batched eigenpairs, MAC tracking, subdivision, Newton refinement to
    1e-10 relative) against one stacked ``numpy.linalg.eig`` with vectors of ``E⁻¹A``
    over the same grid speeds (the floor: the eigenpairs of the grid alone).
(b) For all seven configurations, against rebuilding the python-control ``interconnect``
    closed loop (:func:`aeroservo.model.blocks.closed_loop`) and taking its eigenvalues at
    every grid speed (no tracking, no refinement: the baseline does less).
(c) Where the time of one sweep goes, each part as a multiple of the floor: the grid's
    eigenpairs, their slopes ``dλ/dU`` (T.119), the weighted vectors and labels, the cell
    tests (MAC matching, continuability), and the rest (subdivision, refinement,
    bookkeeping: the sweep minus the four).
(d) The lower bound of any sweep that tracks by MAC and refines with ``dλ/dU``: the grid's
    eigenpairs, their slopes and the MAC products of consecutive speeds, each one batched
    call, with nothing else (no matching, tests, subdivision, refinement or result), as a
    multiple of the floor, and what a 1.3× aim leaves for everything else, in µs.

Best of 5 runs each, in this process; the ratios are what to quote.

Run: ``python benchmarks/bench_stability.py [n_speeds]``
"""

import sys
import time

import numpy as np
from _timing import best_of

from aeroservo.analysis.continuation import cells, eigen
from aeroservo.analysis.stability import speed_problem, stability
from aeroservo.model.blocks import closed_loop
from aeroservo.paper.reference import CONFIGURATIONS, reference_model

U_RANGE = (1.0, 300.0)


def floor(model, U):
    """One stacked eig with vectors of E⁻¹A over the grid (matrices precomputed)."""
    E, A, _ = model.pencil(U)
    M = np.linalg.solve(E, A)
    return best_of(lambda: np.linalg.eig(M))[0]


def main(n=200):
    U = np.linspace(*U_RANGE, n)
    print(f"(a) one configuration, {n} speeds in {U_RANGE} m/s, crossings to 1e-10 relative")
    print(f"{'configuration':<10} {'sweep [ms]':>10} {'eig [ms]':>9} {'ratio':>6} {'evals':>6}")
    for name in CONFIGURATIONS:
        model = reference_model(name)
        stability(model, U_RANGE, n)
        t, res = best_of(lambda: stability(model, U_RANGE, n))
        f = floor(model, U)
        print(f"{name:<10} {t * 1e3:10.2f} {f * 1e3:9.2f} {t / f:6.2f} {res.evaluations:6d}")
    print()
    print(f"(b) against closed_loop() + eigvals at each of the {n} speeds")
    print(
        f"{'configuration':<10} {'sweep [ms]':>10} {'interconnect [ms]':>18} {'ratio':>7}  limits"
    )
    tot_fast = tot_ic = 0.0
    for name in CONFIGURATIONS:
        model = reference_model(name)
        warm, res = best_of(lambda: stability(model, U_RANGE, n))
        sub = U[:: max(1, n // 20)]  # the baseline is slow: time a subset, scale to n
        t = time.perf_counter()
        for u in sub:
            np.linalg.eigvals(closed_loop(model, float(u)).A)
        ic = (time.perf_counter() - t) * n / len(sub)
        tot_fast += warm
        tot_ic += ic
        lim = ", ".join(str(i) for i in res.stable_intervals)
        print(f"{name:<10} {warm * 1e3:10.2f} {ic * 1e3:18.0f} {ic / warm:7.0f}  {lim}")
    print(f"{'all seven':<10} {tot_fast * 1e3:10.2f} {tot_ic * 1e3:18.0f} {tot_ic / tot_fast:7.0f}")
    print(
        f"interconnect timed on every {max(1, n // 20)}th speed and scaled to {n}; "
        "sweep = best of 5"
    )


def breakdown(n):
    U = np.linspace(*U_RANGE, n)
    print()
    print(f"(c) where one sweep's time goes, n = {n}, as multiples of the floor")
    print(
        f"{'configuration':<10} {'grid eig':>8} {'slopes':>7} {'vectors':>8} {'cells':>6} {'rest':>6}"
    )
    for name in CONFIGURATIONS:
        model = reference_model(name)
        prob = speed_problem(model)
        pts = eigen._Points(prob)
        M, dM = prob.operator(U, True)
        lam, V = np.linalg.eig(M)
        w = pts.weights_at(U)
        W, _ = pts.weighted(V, w)
        dl = eigen._dlam_grid(lam, V, dM)
        f = floor(model, U)
        t_eig = best_of(lambda: np.linalg.eig(prob.operator(U, False)[0]))[0]
        t_dl = best_of(lambda: eigen._dlam_grid(lam, V, prob.operator(U, True)[1]))[0]
        t_w = best_of(lambda: pts.weighted(V, pts.weights_at(U)))[0]
        t_j = best_of(
            lambda: cells._judge(
                None, U[:-1], U[1:], lam[:-1], lam[1:], W[:-1], W[1:], dl[:-1], dl[1:]
            )
        )[0]
        total = best_of(lambda: stability(model, U_RANGE, n))[0]
        rest = total - t_eig - t_dl - t_w - t_j
        print(
            f"{name:<10} {t_eig / f:8.2f} {t_dl / f:7.2f} {t_w / f:8.2f} {t_j / f:6.2f} "
            f"{rest / f:6.2f}"
        )


def bound(n):
    U = np.linspace(*U_RANGE, n)
    print()
    print(f"(d) lower bound of a MAC-tracking sweep with slopes, n = {n}")
    print(f"{'configuration':<10} {'bound/floor':>11} {'left by 1.3x [us]':>18}")
    for name in CONFIGURATIONS:
        prob = speed_problem(reference_model(name))

        def minimal():
            M, dM = prob.operator(U, True)
            lam, V = np.linalg.eig(M)
            eigen._dlam_grid(lam, V, dM)
            G = np.matmul(np.swapaxes(V[:-1].conj(), 1, 2), V[1:])
            return G.real**2 + G.imag**2

        f = floor(reference_model(name), U)
        t = best_of(minimal)[0]
        print(f"{name:<10} {t / f:11.2f} {(1.3 * f - t) * 1e6:18.0f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
    breakdown(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
    bound(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
