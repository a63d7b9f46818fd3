"""What the command line and the package load, and the small assignment they use instead
of scipy's.

Independent sources: the interpreter's own record of the loaded modules (``sys.modules``
of a fresh process), the paper layer's constants (the command line's light copies must
equal them), and ``scipy.optimize.linear_sum_assignment`` (the optimal assignment, which
the cheapest-first one must reproduce on sets that agree to rounding).
"""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from aeroservo._assign import greedy_assignment
from aeroservo.cli import _common

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEAVY = ("numpy", "scipy", "control", "matplotlib", "aeroservo.paper", "aeroservo.analysis")


def _loaded(code):
    """Top-level names of the modules a fresh interpreter has loaded after ``code``."""
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    script = code + "\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=env, check=True
    ).stdout
    return set(json.loads(out.splitlines()[-1]))


def _has(mods, prefix):
    return any(m == prefix or m.startswith(prefix + ".") for m in mods)


# --------------------------------------------------------------------------- what is loaded
def test_building_the_parser_loads_no_numerics():
    mods = _loaded("from aeroservo.cli import build_parser\nbuild_parser()")
    assert [h for h in HEAVY if _has(mods, h)] == []


def test_stability_table_loads_no_scipy_control_or_matplotlib():
    code = (
        "import contextlib, io\nfrom aeroservo.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n    main(['stability'])"
    )
    mods = _loaded(code)
    assert _has(mods, "numpy") and _has(mods, "aeroservo.analysis.stability")
    assert [h for h in ("scipy", "control", "matplotlib") if _has(mods, h)] == []


def test_stability_plot_adds_only_matplotlib_without_pyplot(tmp_path):
    png = tmp_path / "s.png"
    code = (
        "import contextlib, io\nfrom aeroservo.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    main(['stability', '--plot', {str(png)!r}])"
    )
    mods = _loaded(code)
    assert png.stat().st_size > 10_000
    assert _has(mods, "matplotlib") and "matplotlib.backends.backend_agg" in mods
    assert [h for h in ("scipy", "control", "matplotlib.pyplot") if _has(mods, h)] == []


# --------------------------------------------------------------------------- light constants
def test_cli_names_equal_the_paper_constants():
    from aeroservo.paper import reference, studies

    assert _common.CONFIGURATIONS == reference.CONFIGURATIONS
    assert _common.CONTROLLERS == reference.CONTROLLERS
    assert _common.STUDIES == tuple(studies.STUDIES)
    assert _common.STUDY_ALIASES == studies._ALIASES


# --------------------------------------------------------------------------- assignment
def test_greedy_assignment_is_the_optimum_on_sets_that_agree():
    rng = np.random.default_rng(7)
    for _ in range(200):
        n = int(rng.integers(1, 13))
        a = rng.normal(size=n) * 50 + 1j * rng.normal(size=n) * 300
        perm = rng.permutation(n)
        b = a[perm] * (1 + 1e-12 * rng.normal(size=n))  # the same set, to rounding
        cost = np.abs(a[:, None] - b[None, :])
        _, col = linear_sum_assignment(cost)
        got = greedy_assignment(cost)
        assert got.dtype.kind == "i"
        assert np.array_equal(got, col)
        assert np.array_equal(b[got], b[np.argsort(perm)])


def test_greedy_assignment_is_a_permutation():
    rng = np.random.default_rng(3)
    for n in range(0, 10):
        got = greedy_assignment(rng.random((n, n)))
        assert sorted(got.tolist()) == list(range(n))


def test_greedy_assignment_takes_the_cheapest_pair_first():
    # the optimum (total 5.0 + 0.2) pairs row 0 with column 1; cheapest-first keeps (0, 0)
    cost = [[0.1, 5.0], [0.2, 6.0]]
    assert greedy_assignment(cost).tolist() == [0, 1]
    assert linear_sum_assignment(cost)[1].tolist() == [1, 0]
    with pytest.raises(ValueError, match="square"):
        greedy_assignment(np.ones((2, 3)))


def _walk(cost):
    """Cheapest-first by walking the sorted entries (the definition, written out)."""
    n = cost.shape[0]
    out, used = [-1] * n, set()
    for flat in np.argsort(cost, axis=None, kind="stable"):
        i, j = divmod(int(flat), n)
        if out[i] < 0 and j not in used:
            out[i] = j
            used.add(j)
    return out


def test_greedy_assignment_of_a_stack_is_the_walk_matrix_by_matrix():
    rng = np.random.default_rng(11)
    for n in (1, 2, 5, 9):
        stack = rng.random((40, n, n))
        stack[3, 0, :] = np.inf  # a row of infinite costs is assigned last
        stack[4, :, 0] = np.nan
        got = greedy_assignment(stack)
        assert got.shape == (40, n)
        for c in range(40):
            ref = _walk(np.where(np.isfinite(stack[c]), stack[c], np.inf))
            assert got[c].tolist() == ref
            assert greedy_assignment(stack[c]).tolist() == ref


# --------------------------------------------------------------------------- fast paths
@pytest.mark.parametrize(
    "check",
    ["check_scalar", "check_finite", "check_positive", "check_nonnegative", "interval"],
)
def test_float_fast_path_of_the_checks_equals_the_numpy_path(check, monkeypatch):
    from aeroservo import _checks

    def call(value):
        func = getattr(_checks, check, None)
        try:
            if check == "interval":
                return ("ok", _checks.check_in_open_interval("x", value, -1.0, 1.0, "(-1, 1)"))
            return ("ok", func("x", value))
        except (TypeError, ValueError) as exc:
            return (type(exc).__name__, str(exc))

    values = [0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 3.0, -2.5, 1e-300, math.inf, -math.inf, math.nan]
    values += [np.float64(v) for v in values]
    fast = [call(v) for v in values]
    monkeypatch.setattr(_checks, "_FLOATS", ())
    slow = [call(v) for v in values]
    assert [(k, type(r), r) for k, r in fast] == [(k, type(r), r) for k, r in slow]


# --------------------------------------------------------------------------- one evaluation
def _models():
    from aeroservo.model.controllers import AngleOfAttack, PressureDifference
    from aeroservo.model.descriptor import Model
    from aeroservo.model.section import Flaps
    from aeroservo.model.shapes import PolynomialShape, cubic_flap
    from aeroservo.paper.reference import CONFIGURATIONS, reference_model, reference_section

    out = [reference_model(c, omega_ratio=r) for c in CONFIGURATIONS for r in (1.3, 7.0)]
    out.append(reference_model("dp_029", t_half=0.004))
    sec, _ = reference_section()
    shapes = (cubic_flap(0.6), PolynomialShape(0.85, (0.0, 0.0, -0.3)))
    fl = Flaps.from_mass_distribution(shapes, sec.b, (300.0, 500.0), lambda e: 2.0 + 0 * e)
    ctrl = (PressureDifference(0.1, -0.5, flap=1), AngleOfAttack(0.5, 0.5, flap=(1.0, 0.3)))
    out.append(Model(sec, fl, controller=ctrl, t_half=(0.002, 0.0)))
    return out


@pytest.mark.parametrize("U", [(1.0, 300.0), (0.63,), (2.5, 1e4)])
def test_pencil_and_descriptor_in_one_evaluation_equal_two_calls(U):
    # the diagnostic fits the pencil from the descriptor at its nodes and at the ends
    # together; the values must be those of the cached pencil and descriptor, bit for bit
    U = np.array(U)
    for one, two in zip(_models(), _models()):
        pencil, got = one.pencil_and_descriptor(U)
        assert one.pencil is pencil
        ref = two.pencil
        assert np.array_equal(pencil.coef, ref.coef) and pencil.shapes == ref.shapes
        for a, b in zip(got, two.descriptor(U)):
            assert np.array_equal(a, b)
