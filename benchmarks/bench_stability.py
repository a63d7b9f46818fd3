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

(e) ``modes``: one sweep of the reference section with 100 polynomial flap modes (207
    states, 100 speeds over 1-300 m/s): wall and CPU time, and the shares of the batched
    eigenpairs, the slopes' inverse, the MAC matching and the rest (cProfile).  Compare
    ``OMP_NUM_THREADS=1`` with the default: on a machine whose cores are busy, OpenBLAS
    threads spinning for each 207 x 207 ``eig`` multiply the CPU time.

Best of 5 runs each, in this process; the ratios are what to quote.

Run: ``python benchmarks/bench_stability.py [n_speeds]`` or
``python benchmarks/bench_stability.py modes``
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


def many_modes(n_modes=100, n=100):
    """(e): the time of one sweep of ``n_modes`` flap modes and where it goes."""
    import cProfile
    import pathlib
    import pstats

    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
    from test_many_modes import _model

    model = _model(n_modes)
    model.descriptor([50.0])  # the mode-shape integrals, outside the sweep
    prof = cProfile.Profile()
    t, c = time.perf_counter(), time.process_time()
    prof.enable()
    res = stability(model, U_RANGE, n, progress=False)
    prof.disable()
    wall, cpu = time.perf_counter() - t, time.process_time() - c
    st = pstats.Stats(prof)
    own = {}
    for (_, _, func), (_, _, tt, _, _) in st.stats.items():
        own[func] = own.get(func, 0.0) + tt
    total = sum(own.values())
    print()
    print(f"(e) {n_modes} flap modes, {len(model.state_names)} states, {n} speeds in {U_RANGE}")
    print(f"wall {wall:.1f} s, CPU {cpu:.1f} s, {res.evaluations} eigenproblems")
    for name in ("eig", "inv", "_match", "_dlam_grid", "eigvals"):
        print(f"  {name:<10} {100 * own.get(name, 0.0) / total:5.1f} % (own time)")


if __name__ == "__main__":
    if sys.argv[1:] == ["modes"]:
        many_modes()
        sys.exit()
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
    breakdown(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
    bound(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
