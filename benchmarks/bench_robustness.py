"""Benchmark: robustness of the continuation engine on thousands of random models.

Random typical sections (with and without flaps, Jones or Risø B1-18 lags) and the
reference section with random controllers of every family (heave PD, AoA vane, Δp
sensor) at random sensor points, gains, flap stiffness and actuator lags, then (half as
many) the reference section with 2-3 flap modes and 0-3 controllers on random modes, each
with its own lag, are each swept on a coarse starting grid (5-10 speeds) over
``(0.05, 50) b ω_α`` and compared point by point with the number of unstable eigenvalues
of the descriptor's ``(A, E)`` computed directly by QZ (scipy) on a dense grid (400 speeds).  Prints the number of models that
disagree anywhere among those the tool does not warn about (must be 0), the number of
:class:`~aeroservo.errors.UnresolvedCrossingWarning` raised, the models refused, and the
models with a :class:`~aeroservo.errors.DegenerateModelWarning` (where the tool says it
cannot be sure) and how many of them disagree.
The generator and the comparison are those of ``tests/test_continuation.py`` (which runs
40 and 12 models).

Run: ``python benchmarks/bench_robustness.py [n_models]``
"""

import importlib.util
import os
import sys
import time
import warnings

import numpy as np

from aeroservo.errors import DegenerateModelWarning, UnresolvedCrossingWarning

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location(
    "test_continuation", os.path.join(HERE, "..", "tests", "test_continuation.py")
)
_tc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_tc)


def main(count=2000, seed=1, kinds=(0, 1, 2), what="random models"):
    rng = np.random.default_rng(seed)
    models = _tc.random_models(rng, count, kinds)
    bad, bad_warned, warned, degenerate, refused = [], [], 0, 0, 0
    t = time.perf_counter()
    for i, model in enumerate(models):
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            try:
                wrong = _tc.disagreements(model, int(rng.integers(5, 11))) > 0
            except ValueError:
                refused += 1
                wrong = False
        warned += sum(issubclass(x.category, UnresolvedCrossingWarning) for x in w)
        told = [str(x.message) for x in w if issubclass(x.category, DegenerateModelWarning)]
        degenerate += bool(told)
        if wrong:
            (bad_warned if told else bad).append((i, told))
    dt = time.perf_counter() - t
    print(
        f"{len(models)} {what}, coarse grids of 5-10 speeds over (0.05, 50) b ω_α, "
        f"dense check on 400 speeds: {len(bad)} disagree, {warned} warnings, "
        f"{refused} refused (ValueError), {degenerate} with a DegenerateModelWarning "
        f"(of which {len(bad_warned)} disagree: the tool said it cannot be sure), {dt:.1f} s"
    )
    for i, _ in bad[:10]:
        print("  disagrees:", models[i])
    for _, told in bad_warned[:10]:
        print("  disagrees, warned:", told[0][:160])


if __name__ == "__main__":
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    main(count)
    main(count // 2, kinds=(3,), what="random models with 2-3 flap modes and 0-3 controllers")
