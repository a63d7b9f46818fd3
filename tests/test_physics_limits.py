"""Physical limits and invariances of the model, over generated models (hypothesis).

Sources, each independent of the number it checks:

* **zero gain** -- a controller with every gain 0 commands ``β_set = 0``: the model must
  have the stability limits of the undeflected flap (``controller=None``);
* **stiff flap** -- as ``ω_β/ω_α → ∞`` the flap coordinate is held at zero and the section is
  Theodorsen's two-DOF one (``typical_section`` without a hinge): the limits converge to the
  rigid airfoil's, the error falling as the stiffness grows;
* **zero lag** -- as ``t½ → 0`` the actuator pole ``ln 0.5/t½`` leaves to infinity: the limits
  converge to the ``t½ = 0`` model's (where ``β_ctrl = β_cmd`` is substituted exactly);
* **mode-shape scaling** -- ``ū → cū`` with ``m_mod c²``, ``Ins c``, ``Ims c`` and the heave
  gains ``/c`` (docs/theory.md §1: the scaling of ``β`` is arbitrary) changes no limit;
* **size scaling** -- ``b → s b``, ``m → s² m``, ``I_cg → s⁴ I_cg`` (and the flap's
  ``m_mod → s⁴``, ``Ins, Ims → s²``, heave gains ``/s``) keeps ``μ``, ``r_α²``, ``x_α`` and
  the frequencies: the reduced limits ``U/(bω_α)`` are the same;
* **Theodorsen** -- with the same rational ``C(k)`` (docs/theory.md §9) Theodorsen &
  Garrick's determinant method (:mod:`aeroservo.paper.theodorsen`, no shared code) and the
  state-space sweep find the same flutter boundaries for rigid hinged flaps;
* **time marching** -- python-control's exact integration of the closed loop grows (decays)
  at the real part of the critical eigenvalue of the descriptor pencil.

Set ``AEROSERVO_DEVIATIONS=path`` to append the deviation of every example to ``path``
(one ``name value`` per line).
"""

from __future__ import annotations

import contextlib
import math
import os
import warnings

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from strategies import examples, floats, theodorsen_params, time_limit

from aeroservo.analysis.stability import stability
from aeroservo.errors import DegenerateModelWarning, UnresolvedCrossingWarning
from aeroservo.model.aerodynamics import FLAT_PLATE, JONES, RISO_B1_18
from aeroservo.model.controllers import AngleOfAttack, HeavePD, PressureDifference
from aeroservo.model.descriptor import Model
from aeroservo.model.diagnostics import degeneracies, warn_degeneracies
from aeroservo.model.section import Flap, Section, typical_section
from aeroservo.model.shapes import PolynomialShape
from aeroservo.paper.reference import reference_model, reference_section

LIMIT = 60.0


def record(name, value):
    path = os.environ.get("AEROSERVO_DEVIATIONS")
    if path:
        with open(path, "a") as fh:
            fh.write(f"{name} {value!r}\n")


def _limits(model, speeds):
    """Flutter/divergence crossings ``(U, kind, direction)`` and the critical speed."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", (UnresolvedCrossingWarning, DegenerateModelWarning))
        with time_limit(LIMIT):
            r = stability(model, speeds=speeds)
    return r


def _crossings(r):
    return [(c.U, c.kind, c.direction) for c in r.crossings if c.kind != "singular"]


def _rel_dev(a, b, scale=1.0):
    """Max relative difference of matched crossing speeds (kinds and directions equal)."""
    assert [(k, d) for _, k, d in a] == [(k, d) for _, k, d in b], (a, b)
    return max((abs(x[0] - y[0]) / (scale * y[0]) for x, y in zip(a, b)), default=0.0)


@st.composite
def reference_like(draw, controllers=("heave", "aoa", "dp")):
    sec, flap = reference_section(draw(floats(2.0, 8.0)))
    sec = Section(
        b=sec.b,
        eps_ea=draw(floats(-0.45, -0.3)),
        eps_cg=draw(floats(-0.3, -0.2)),
        m=sec.m * draw(floats(0.7, 1.5)),
        I_cg=sec.I_cg,
        omega_y=sec.omega_y * draw(floats(0.5, 2.0)),
        omega_alpha=sec.omega_alpha * draw(floats(0.8, 1.2)),
        rho=sec.rho,
    )
    kind = draw(st.sampled_from(controllers))
    ctrl = {
        "heave": HeavePD(-500.0, -25.0),
        "aoa": AngleOfAttack(1.0, draw(st.sampled_from([-2.0, 0.5]))),
        "dp": PressureDifference(draw(st.sampled_from([0.13, 0.56])), -0.8),
    }[kind].scaled(draw(floats(0.3, 1.0)))
    indicial = draw(st.sampled_from([RISO_B1_18, JONES, FLAT_PLATE]))
    return Model(sec, flap, indicial=indicial, controller=ctrl)


SPEEDS = np.geomspace(2.0, 300.0, 120)


# ------------------------------------------------------------------------------ zero gain
@examples(4)
@given(reference_like(), st.sampled_from([0.0, 0.01]))
def test_zero_gain_is_the_undeflected_flap(model, t_half):
    m0 = model.replace(controller=model.controller.scaled(0.0), t_half=t_half)
    ref = model.replace(controller=None, t_half=0.0)
    dev = _rel_dev(_crossings(_limits(m0, SPEEDS)), _crossings(_limits(ref, SPEEDS)))
    record("zero_gain", dev)
    assert dev <= 1e-9


# ------------------------------------------------------------------------------ stiff flap
@examples(3)
@given(theodorsen_params(flap=True))
def test_stiff_flap_gives_the_rigid_airfoil(p):
    two = {k: p[k] for k in ("a", "x_alpha", "r_alpha2", "mu", "omega_h_ratio")}
    speeds = np.geomspace(0.05, 8.0, 200)
    rigid = _limits(Model(typical_section(**two)[0], None, indicial=JONES), speeds)
    assume(rigid.critical_speed is not None)
    errors = []
    for ratio in (100.0, 300.0, 1000.0, 3000.0):
        s, f = typical_section(**dict(p, omega_beta_ratio=ratio))
        r = _limits(Model(s, f, indicial=JONES), speeds)
        assert r.critical_speed is not None
        errors.append(abs(r.critical_speed - rigid.critical_speed) / rigid.critical_speed)
    record("stiff_flap", errors[-1])
    # the trend: once the flap is much stiffer than the section the error falls with the
    # stiffness (like ω_β⁻²: each step of ×3-3.3 in ω_β takes half of it or more).  Below
    # ω_β ~ 50 ω_α it need not: a flap-mode flutter at a speed growing with ω_β can come
    # first, or the flap can suppress the heave flutter (Theodorsen's method agrees, e.g.
    # a=-0.5625, x_α=0.109, r_α²=0.25, μ=7, ω_h/ω_α=0.5, c=0.75, r_β²=0.00195: no flutter
    # below U/(bω_α) = 13.6 at ω_β/ω_α = 30, heave flutter at 4.28 from 100 on)
    assert all(b <= a * 0.5 + 1e-12 for a, b in zip(errors[1:], errors[2:])), errors
    assert errors[-1] <= 1e-3, errors


# ------------------------------------------------------------------------------ zero lag
@examples(3)
@given(reference_like(controllers=("heave", "aoa")))
def test_vanishing_lag_gives_the_zero_lag_limits(model):
    zero = _limits(model, SPEEDS)
    assume(zero.critical_speed is not None)

    def key(r):
        f = r.flutter_speed
        return (r.critical_speed, f)

    errors = []
    for t_half in (1e-3, 1e-4, 1e-5, 1e-6):
        r = _limits(model.replace(t_half=t_half), SPEEDS)
        errs = [abs(a - b) / b for a, b in zip(key(r), key(zero)) if a is not None and b]
        assert len(errs) == sum(v is not None for v in key(zero)), (key(r), key(zero))
        errors.append(max(errs))
    record("zero_lag", errors[-1])
    # the trend: from t½ = 1e-4 s to 1e-6 s most of the error goes (first order in t½
    # overall; between neighbouring decades the error may still change sign)
    assert errors[3] <= 0.5 * errors[1] + 1e-9, errors
    assert errors[-1] <= 1e-3, errors


# ------------------------------------------------------------------------------ mode-shape scale
@examples(4)
@given(reference_like(), st.floats(-3.0, 3.0))
def test_mode_shape_scaling_changes_no_limit(model, log_c):
    c = 10.0**log_c
    f = model.flap
    shape = PolynomialShape(f.shape.eps_hp, tuple(c * x for x in f.shape.coeffs), unit="scaled")
    flap = Flap(shape, f.omega_fl, f.m_mod * c**2, f.Ins * c, f.Ims * c, f.zeta_fl)
    ctrl = model.controller
    if isinstance(ctrl, HeavePD):
        ctrl = HeavePD(ctrl.A_y / c, ctrl.B_y / c)
    scaled = model.replace(flap=flap, controller=ctrl)
    assert degeneracies(scaled, (2.0, 300.0)) == degeneracies(model, (2.0, 300.0))
    dev = _rel_dev(_crossings(_limits(scaled, SPEEDS)), _crossings(_limits(model, SPEEDS)))
    record("shape_scaling", dev)
    assert dev <= 1e-8


# ------------------------------------------------------------------------------ size scale
@examples(4)
@given(reference_like(), st.floats(-1.0, 1.0))
def test_size_scaling_keeps_the_reduced_limits(model, log_s):
    s = 10.0**log_s
    sec, f = model.section, model.flap
    sec2 = Section(
        b=sec.b * s,
        eps_ea=sec.eps_ea,
        eps_cg=sec.eps_cg,
        m=sec.m * s**2,
        I_cg=sec.I_cg * s**4,
        omega_y=sec.omega_y,
        omega_alpha=sec.omega_alpha,
        rho=sec.rho,
    )
    flap2 = Flap(f.shape, f.omega_fl, f.m_mod * s**4, f.Ins * s**2, f.Ims * s**2)
    ctrl = model.controller
    if isinstance(ctrl, HeavePD):
        ctrl = HeavePD(ctrl.A_y / s, ctrl.B_y / s)
    big = model.replace(section=sec2, flap=flap2, controller=ctrl)
    a = _crossings(_limits(big, SPEEDS * s))
    b = _crossings(_limits(model, SPEEDS))
    dev = _rel_dev([(u / s, k, d) for u, k, d in a], b)
    record("size_scaling", dev)
    assert dev <= 1e-8


# ------------------------------------------------------------------------------ Theodorsen
@examples(3)
@given(theodorsen_params(flap=True), st.sampled_from([JONES, FLAT_PLATE]))
def test_theodorsen_and_state_space_agree_for_hinged_flaps(p, indicial):
    from aeroservo.paper import theodorsen as th

    speeds = np.geomspace(0.02, 6.0, 300)
    r = _limits(Model(*typical_section(**p), indicial=indicial), speeds)
    ss = [(c.U, c.frequency) for c in r.crossings if c.kind == "flutter"]
    with time_limit(LIMIT):
        t = th.flutter(th.TypicalSection(**p), k_range=(0.02, 60.0), n_k=400, C=indicial.C)
    lag = [(q.U_reduced, q.omega_ratio) for q in t.points if speeds[0] <= q.U_reduced <= speeds[-1]]
    assert len(ss) == len(lag), (ss, lag)
    dev = max(
        (max(abs(a[0] - b[0]) / b[0], abs(a[1] - b[1]) / b[1]) for a, b in zip(ss, lag)),
        default=0.0,
    )
    record("theodorsen", dev)
    assert dev <= 1e-6, (ss, lag)


# ------------------------------------------------------------------------------ marching
@examples(2)
@given(reference_like(controllers=("heave", "aoa")), st.sampled_from([0.97, 1.03]))
def test_marching_grows_at_the_critical_rate(model, factor):
    from aeroservo.analysis.marching import march

    r = _limits(model, SPEEDS)
    # the flutter onset that ends a stable interval (elsewhere another mode is unstable)
    ends = [iv.upper for iv in r.stable_intervals if iv.upper is not None]
    fl = next((c for c in ends if c.kind == "flutter" and c.direction > 0), None)
    assume(fl is not None and fl.resolved)
    assume(all(abs(c.U - fl.U) > 0.05 * fl.U for c in r.crossings if c is not fl))
    U = fl.U * factor
    with time_limit(LIMIT):
        m = march(model, U, near=fl.eigenvalue, x0="mode", signal="alpha")
    record("marching_sigma", m.sigma_error)
    record("marching_omega", m.omega_error)
    assert (m.measured.real > 0) == (factor > 1)
    assert m.sigma_error <= 1e-4 and m.omega_error <= 1e-6, (m.eigenvalue, m.measured)


# ------------------------------------------------------------------------------ degeneracies
def test_reference_section_is_not_degenerate():
    for name in ("rigid", "flap", "heave", "aoa_le", "aoa_34", "dp_029", "dp_08"):
        for rng in ((1.0, 300.0), (0.63, 314.0)):
            assert degeneracies(reference_model(name), rng) == []
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegenerateModelWarning)
        assert warn_degeneracies(reference_model("dp_08"), (1.0, 300.0)) == []


def test_tiny_chord_is_named():
    from dataclasses import replace

    sec, flap = reference_section()
    m = Model(replace(sec, b=1e-6), flap)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        reasons = warn_degeneracies(m, (1.0, 300.0))
    assert all(w.category is DegenerateModelWarning for w in rec)
    assert len(rec) == len(reasons) >= 2  # one warning per reason
    assert "vanishing chord" in reasons[0]
    assert any("ill-conditioned pencil" in r for r in reasons)


def test_zeroish_flap_is_named():
    sec, flap = reference_section()
    coeffs = tuple(1e-12 * c for c in flap.shape.coeffs)
    m = Model(sec, flap.replace(shape=PolynomialShape(flap.eps_hp, coeffs, unit="deg")))
    with pytest.warns(DegenerateModelWarning, match="vanishing flap"):
        warn_degeneracies(m)


def test_reduced_frequency_out_of_range_is_named():
    assert any(
        "flap frequency" in r for r in degeneracies(reference_model("dp_08", omega_ratio=1e4), 60.0)
    )
    assert any("pitch frequency" in r for r in degeneracies(reference_model("dp_08"), 1e-6))
    assert any("below" in r for r in degeneracies(reference_model("flap"), (1.0, 1e6)))


@pytest.mark.parametrize(
    "speed, omega_ratio", [(1e-6, 5.0), (60.0, 1e4)], ids=["speed-1e-6", "omega-ratio-1e4"]
)
def test_tuning_warns_on_degenerate_input(speed, omega_ratio):
    from aeroservo.analysis.tuning import ultimate_gain

    # The reason is warned before any computing; a refusal (ValueError) after it is as good
    # as a meaningless number flagged (at 1e-6 m/s the gain locus also says that it could
    # not follow the eigenvalues, and that K_u is not confirmed).
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        with contextlib.suppress(ValueError):
            ultimate_gain(reference_model("dp_08", omega_ratio=omega_ratio), speed)
    assert rec[0].category is DegenerateModelWarning
    assert "reduced frequency" in str(rec[0].message)
    assert all(w.category in (DegenerateModelWarning, UnresolvedCrossingWarning) for w in rec)


def test_tuning_is_quiet_at_the_reference_point():
    from aeroservo.analysis.tuning import ultimate_gain

    with warnings.catch_warnings():
        warnings.simplefilter("error", DegenerateModelWarning)
        ug = ultimate_gain(reference_model("dp_08"), 60.0)
    # control.margin's gain margin is the same crossing here (second formulation)
    assert math.isclose(ug.k_u, ug.margin_k_u, rel_tol=1e-9)
