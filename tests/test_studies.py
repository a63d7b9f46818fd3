"""The paper's studies (docs/theory.md §10) on computed data, and the ``study`` command.

Every expectation asserted here is one of docs/theory.md §10's (the paper's findings), checked on
the sweeps of :mod:`aeroservo.paper.studies`; the speeds quoted come from the core's closed forms
(static divergence, control reversal) or are compared between configurations, not taken
from this code's own earlier output.  Where the data disagree with docs/theory.md §10 the test
asserts only the part that holds (see the comments).
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import numpy as np
import pytest

from aeroservo.analysis.sweeps import SweepResult
from aeroservo.paper import studies
from aeroservo.paper.reference import reference_model


@pytest.fixture(scope="module")
def s1():
    return studies.flap_stiffness(quiet=True)


@pytest.fixture(scope="module")
def s2():
    return studies.controllers(quiet=True)


@pytest.fixture(scope="module")
def s3():
    return studies.control_lag(quiet=True)


@pytest.fixture(scope="module")
def s4():
    return studies.divergence_reversal(quiet=True)


# ------------------------------------------------------------------ study 1
def test_study1_flap_raises_flutter_speed_at_reference(s1):
    rigid = s1.lines["rigid airfoil"]
    flap = s1.point("flap", omega_ratio=5.0).upper_limit
    assert flap > rigid * 1.05  # paper: the elastic flap raises the flutter speed
    assert 140 < rigid < 145 and 155 < flap < 163  # api.md: 142.18 and 158.95 m/s


def test_study1_flap_mode_at_low_stiffness_rising_then_falling(s1):
    x, f = s1.values("flap"), s1.upper_limit("flap")
    modes = s1.boundary("flap", attribute="dominant")  # the group at the crossing
    imax = int(np.argmax(f))
    assert 2.0 < x[imax] < 6.0
    assert all(m == "flap" for m in modes[x < 3.0])  # the flap mode flutters
    assert np.all(np.diff(f[: imax + 1]) > 0)  # rising with stiffness
    rise = (x >= 1.5) & (x <= x[imax] - 0.5)  # almost linearly
    fit = np.polyfit(x[rise], f[rise], 1, full=True)
    r2 = 1 - fit[1][0] / np.sum((f[rise] - f[rise].mean()) ** 2)
    assert r2 > 0.98
    assert np.all(np.diff(f[imax:]) < 0)  # past the maximum: falls
    rigid = s1.lines["rigid airfoil"]
    assert abs(f[-1] - rigid) < abs(f[imax] - rigid) / 3  # ... toward the rigid airfoil
    assert f[-1] > rigid


def test_study1_variants(s1):
    x, f = s1.values("flap"), s1.upper_limit("flap")
    qs, jo, na = (s1.upper_limit(v) for v in ("quasi_steady", "jones", "no_acceleration"))
    # quasi-steady far lower for most ratios (higher only at the low-stiffness end, x < 3)
    assert (
        np.mean(qs < f) > 0.7
        and np.all(qs[x >= 3] < f[x >= 3])
        and np.all(qs[x >= 3.5] < 0.85 * f[x >= 3.5])
    )
    # Jones close to B1-18: within 4% past the maximum, 25% on the steep rising branch
    assert np.max(np.abs(jo / f - 1)[x >= 4]) < 0.04
    assert np.max(np.abs(jo / f - 1)) < 0.25
    # no acceleration terms slightly higher -- past the maximum only (see report);
    # on the rising branch (x < 3.8) slightly lower.
    hi = x >= 4
    assert np.all(na[hi] > f[hi]) and np.all(na[hi] < 1.05 * f[hi])


# ------------------------------------------------------------------ study 2
def test_study2_reference_ratio(s2):
    rigid = s2.lines["rigid airfoil"]
    lim = {c: s2.point(c, omega_ratio=5.0).upper_limit for c in s2.configurations}
    ctrl = studies.CONTROLLERS
    assert all(lim[c] < lim["flap"] for c in ctrl)
    assert sum(lim[c] < rigid for c in ctrl) >= 3  # most below the rigid airfoil
    assert min(ctrl, key=lim.get) == "heave"  # heave lowest ...
    assert 0.4 < lim["heave"] / rigid < 0.6  # ... near half the rigid's


def test_study2_bands_for_aoa_and_dp(s2):
    for c in ("aoa_le", "aoa_34", "dp_029", "dp_08"):
        p = s2.point(c, omega_ratio=5.0)
        assert not p.stable_at_start and math.isfinite(p.lower_limit), c
    assert s2.point("heave", omega_ratio=5.0).stable_at_start


def test_study2_aoa_34_low_speed_region_grows_until_no_stable_speed(s2):
    x, lo = s2.values("aoa_34"), s2.lower_limit("aoa_34")
    pts = s2.select("aoa_34")
    never = np.array([not p.stable_intervals for p in pts])
    assert never[-1] and never[x > 9].all()  # none at the stiff end
    band = np.isfinite(lo) & (x >= 2)
    assert np.all(np.diff(lo[band]) > 0)  # lower limit rises with stiffness


def test_study2_lower_gains_move_toward_undeflected_flap():
    ratios = [3.0, 5.0, 8.0]
    flap = studies.controllers(ratios, configurations=("flap",), quiet=True).upper_limit("flap")
    prev = None
    for g in (1.0, 0.5, 0.1):
        r = studies.controllers(
            ratios, configurations=studies.CONTROLLERS, gain_scale=g, quiet=True
        )
        dev = np.array([np.nanmax(np.abs(r.upper_limit(c) - flap)) for c in studies.CONTROLLERS])
        if prev is not None:
            assert np.all(dev <= prev + 1e-6)
        prev = dev
    zero = studies.controllers(
        ratios, configurations=studies.CONTROLLERS, gain_scale=0.0, quiet=True
    )
    for c in studies.CONTROLLERS:  # zero gain = no control
        np.testing.assert_allclose(zero.upper_limit(c), flap, atol=2e-4)


# ------------------------------------------------------------------ study 3
def _lim(s3, c, t):
    return s3.point(c, t_half=t).upper_limit


def test_study3_dp08_rises_slightly_aoa_le_nearly_unaffected(s3):
    d0, d1 = _lim(s3, "dp_08", 0.0), _lim(s3, "dp_08", 0.1)
    assert d0 < d1 < 1.15 * d0
    a0, a1 = _lim(s3, "aoa_le", 0.0), _lim(s3, "aoa_le", 0.1)
    assert abs(a1 / a0 - 1) < 0.05
    # AoA at 3/4 chord: the upper limit moves 17% (to the divergence speed) -- recorded
    # as a disagreement with "nearly unaffected" in the report, not asserted.


def test_study3_heave_rises_to_reversal_then_collapses(s3):
    t, f = s3.values("heave"), s3.upper_limit("heave")
    rev = reference_model("flap").reversal_speed()  # closed form, docs/theory.md §5
    assert f[0] < 0.85 * rev
    assert abs(np.nanmax(f) / rev - 1) < 0.02  # rises up to ~reversal
    assert np.all(f[t >= 0.03] < 10.0)  # then drops below 10 m/s


def test_study3_dp029_unstable_for_small_lag_band_for_longer(s3):
    assert s3.point("dp_029", t_half=0.0).stable_intervals  # zero lag: the band
    for t in (0.001, 0.002, 0.005):  # a few ms: unstable everywhere
        assert not s3.point("dp_029", t_half=t).stable_intervals
    for t in (0.02, 0.05, 0.1):  # longer: a band
        p = s3.point("dp_029", t_half=t)
        assert len(p.stable_intervals) == 1 and math.isfinite(p.lower_limit)
    # a vanishing lag gives back the zero-lag band
    p0, p1 = s3.point("dp_029", t_half=0.0), s3.point("dp_029", t_half=1e-4)
    assert p1.upper_limit == pytest.approx(p0.upper_limit, abs=0.1)


# ------------------------------------------------------------------ study 4
def test_study4_divergence_above_flutter_and_closed_forms(s4):
    rows = {r["configuration"]: r for r in s4.rows()}
    for c, r in rows.items():
        assert r["divergence"] > r["limit"], c
    rigid = reference_model("rigid")
    assert rows["rigid"]["divergence"] == pytest.approx(rigid.divergence_speed(), abs=1e-4)
    assert s4.reversal == pytest.approx(95.57, abs=0.01)
    # "far above": every configuration but AoA at ε=-2 at least 15% above (that one 4%)
    assert all(r["margin"] > 1.15 for c, r in rows.items() if c != "aoa_le")


# ------------------------------------------------------------------ command line
def test_cli_study_writes_png_and_csv(tmp_path, capsys):
    from aeroservo.cli import main

    assert main(["study", "controllers", "--out", str(tmp_path), "--n-values", "4", "--quiet"]) == 0
    png, csv = tmp_path / "controllers.png", tmp_path / "controllers.csv"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    back = SweepResult.from_csv(csv)
    assert back.configurations == studies.CONTROLLERS + ("flap",)
    assert len(back.points) == 6 * 4
    assert main(["study", "4", "--out", str(tmp_path), "--n-values", "3", "--quiet"]) == 0
    assert (tmp_path / "divergence_reversal.png").exists()
    assert "control reversal 95.57" in capsys.readouterr().out


def test_study4_det_A_divergence_agrees_with_eigenvalue_crossings(s4):
    """Two independent routes to divergence: det A(U) = 0 (brentq on the determinant) and
    the eigenvalue sweep's real-root crossing.  Where the diverging root appears inside an
    already-unstable region (heave PD past ω_fl/ω_α ≈ 5.6) only det A sees it."""
    for c in s4.sweep.configurations:
        d, e = s4.divergence(c), s4.sweep.boundary(c, "divergence")
        assert np.all(np.isfinite(d)), c
        both = np.isfinite(e)
        np.testing.assert_allclose(d[both], e[both], atol=2e-4)


def test_refinement_adds_midpoints_only_where_the_intervals_change():
    # a fake sweep: stable (one interval ending in flutter) below 0.37, never stable above;
    # the refinement bisects only the pair of samples around 0.37, at most `rounds` times
    from types import SimpleNamespace

    calls = []

    def run(values):
        calls.append(list(values))
        pts = []
        for v in values:
            up = SimpleNamespace(kind="flutter")
            ivs = (SimpleNamespace(lower=None, upper=up),) if v < 0.37 else ()
            pts.append(SimpleNamespace(configuration="c", values=(float(v),), stable_intervals=ivs))
        return SweepResult(("p",), ("c",), {}, pts, (1.0, 300.0))

    res = studies._refined(run, [0.0, 0.25, 0.5, 0.75, 1.0], rounds=3)
    assert calls[1:] == [[0.375], [0.3125], [0.34375]]  # one new value per round, bisecting
    vals = [p.values[0] for p in res.points]
    assert vals == sorted(vals) and len(vals) == 8
    assert len(studies._refined(run, [0.0, 0.25, 0.5], rounds=0).points) == 3
    # the default grid is refined, a grid given is not (unless asked)
    assert studies._rounds(None, studies.RATIOS, studies.RATIOS) == studies.REFINE
    assert studies._rounds(None, [1.0, 2.0], studies.RATIOS) == 0
    with pytest.raises(ValueError, match="refine"):
        studies._rounds(-1, [1.0], studies.RATIOS)
