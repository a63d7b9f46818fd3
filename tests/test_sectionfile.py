"""Section files: the shipped examples, the exact round trip, and one clear error per bad file.

Independent sources: the published flutter and divergence speeds of docs/theory.md §9.3
(Hodges & Pierce; the NACA 685 two-DOF set, both with Jones' two lag states); Theodorsen &
Garrick's flutter determinant with the same flat-plate lags for the three-DOF hinged flap
(a second formulation, :mod:`aeroservo.paper.theodorsen`); the paper's reference
configurations as built in Python (``reference_model``); and for the round trip the model
itself (write, read, compare fields and descriptor matrices).
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from aeroservo.errors import SectionFileError
from aeroservo.files import (
    FILE_PARAMETERS,
    Case,
    dump_case,
    dumps_case,
    example_path,
    examples,
    load_case,
    loads_case,
    template,
)
from aeroservo.model import (
    FLAT_PLATE,
    JONES,
    QUASI_STEADY,
    RISO_B1_18,
    AngleOfAttack,
    Flap,
    FunctionShape,
    HeavePD,
    IndicialSet,
    Model,
    PolynomialShape,
    PressureDifference,
    SampledShape,
    Section,
    cubic_flap,
    hinged_flap,
)
from aeroservo.paper.reference import CONFIGURATIONS, reference_model


# ------------------------------------------------------------------ shipped examples
def test_examples_are_listed_and_open():
    names = examples()
    for n in ("hodges_pierce", "naca685_two_dof", "three_dof_hinged_flap", "parabolic_flap"):
        assert n in names
    for c in CONFIGURATIONS:
        assert f"reference_{c}" in names
    with pytest.raises(ValueError, match="unknown"):
        example_path("no_such_case")


@pytest.mark.parametrize("name", CONFIGURATIONS)
def test_reference_files_are_the_papers_configurations(name):
    case = load_case(example_path(f"reference_{name}"))
    assert case.model.replace(name="") == reference_model(name).replace(name="")
    assert case.U_range == (1.0, 300.0) and case.n == 300


def test_template_is_the_reference_dp_08_case():
    m = loads_case(template()).model
    assert m.replace(name="") == reference_model("dp_08").replace(name="")


@pytest.mark.parametrize(
    "name, flutter, omega, divergence",
    [
        ("hodges_pierce", 2.1704, 0.6443, math.sqrt(8.0)),
        ("naca685_two_dof", 1.5299, None, 2.2361),
    ],
)
def test_two_dof_examples_give_the_published_limits(name, flutter, omega, divergence):
    from aeroservo.analysis.stability import stability

    case = load_case(example_path(name))
    res = stability(case.model, case.U_range, case.n)
    # b = ω_α = 1: speeds are U/(bω_α), frequencies ω/ω_α; published to 4 decimals.
    assert res.flutter_speed == pytest.approx(flutter, abs=6e-5)
    if omega is not None:
        assert res.flutter.frequency == pytest.approx(omega, abs=6e-5)
    assert res.divergence_static == pytest.approx(divergence, abs=6e-5)


def test_three_dof_example_matches_theodorsen_with_the_same_lags():
    from aeroservo.analysis.stability import stability
    from aeroservo.paper import theodorsen as th
    from aeroservo.paper.validation import THREE_DOF_BASE

    case = load_case(example_path("three_dof_hinged_flap"))
    res = stability(case.model, case.U_range, case.n)
    tg = th.flutter(
        th.TypicalSection(**THREE_DOF_BASE, mu=4.0, omega_beta_ratio=1.5), C=FLAT_PLATE.C
    )
    # U/(bω_α) (``reduced_flutter_speed`` in newer versions, ``flutter_speed`` before)
    ref = getattr(tg, "reduced_flutter_speed", None) or tg.flutter_speed
    assert res.flutter_speed == pytest.approx(ref, rel=1e-6)


def test_parabolic_file_and_python_give_the_same_limits():
    """The notebook's section: from the file and from Python, equal to the last digit."""
    from aeroservo.analysis.stability import stability

    case = load_case(example_path("parabolic_flap"))
    b = 0.8
    shape = PolynomialShape(0.7, (0.0, 0.0, -0.0581835), unit="deg")
    flap = Flap.from_mass_distribution(
        shape, b, 2 * math.pi * 30.0, Flap.linear_density(2.5, b, 0.7, 1.3, 0.7), zeta_fl=0.02
    )
    section = Section(
        b=b,
        eps_ea=-0.3,
        eps_cg=-0.15,
        m=60.0,
        I_cg=4.5,
        omega_y=2 * math.pi * 0.8,
        omega_alpha=2 * math.pi * 7.0,
        zeta_y=0.005,
        zeta_alpha=0.005,
        rho=1.225,
    )
    model = Model(
        section,
        flap,
        controller=PressureDifference(0.2, -0.5),
        t_half=0.002,
        name="parabolic flap, Δp at ε=-0.5",
    )
    assert case.model == model
    r_file = stability(case.model, case.U_range, case.n)
    r_py = stability(model, (1.0, 250.0), 250)
    assert [f"{c.U:.4f} {c.frequency_hz:.3f}" for c in r_file.crossings] == [
        f"{c.U:.4f} {c.frequency_hz:.3f}" for c in r_py.crossings
    ]
    assert str(r_file.stable_intervals) == str(r_py.stable_intervals)


def test_constant_pressure_keyword_places_the_sensor():
    from aeroservo.model.sensors import constant_pressure_point

    text = template().replace("eps_p = -0.8", 'eps_p = "constant_pressure"')
    m = loads_case(text).model
    assert m.controller.eps_p == constant_pressure_point(m.flap).eps
    assert m.controller.eps_p == pytest.approx(-0.0294, abs=5e-5)


def test_other_forms_of_the_file():
    # Hz or rad/s, Theodorsen's parameters, a sampled density, [[flap]], custom lags.
    t = template()
    t2 = t.replace("f_alpha_Hz = 10.0", f"omega_alpha_rad_s = {2 * math.pi * 10.0!r}")
    assert loads_case(t2).model == loads_case(t).model
    t3 = t.replace("[flap]\n", "[[flap]]\n").replace("[flap.shape]", "[flap.shape]")
    assert loads_case(t3).model == loads_case(t).model
    t4 = t.replace(
        'indicial = "riso_b1_18"', 'A = [0.165, 0.335]\nb = [0.0455, 0.3]\nname = "Jones"'
    )
    assert loads_case(t4).model.indicial == JONES
    t5 = (
        t.split("[flap]")[0] + "[flap]\nf_fl_Hz = 50.0\n[flap.mass_distribution]\n"
        'eps = [0.8, 1.0]\ndensity_kg_m2 = [16.5, 16.5]\n[flap.shape]\ntype = "cubic"\n'
    )
    f5 = loads_case(t5).model.flap
    f_ref = Flap.from_mass_distribution(
        cubic_flap(0.8), 0.5, 2 * math.pi * 50.0, Flap.linear_density(1.65, 0.5, 0.8, 1, 1)
    )
    assert f5.m_mod == pytest.approx(f_ref.m_mod, rel=1e-12)


def test_function_shape_is_refused_or_sampled(tmp_path):
    shape = FunctionShape(0.7, lambda e: -0.05 * (e - 0.7) ** 2)
    model = Model(reference_model("flap").section, Flap(shape, 300.0, 1e-6, -1e-3, -1e-3))
    with pytest.raises(ValueError, match="sample=N"):
        dumps_case(model)
    dump_case(model, tmp_path / "f.toml", sample=41)
    back = load_case(tmp_path / "f.toml").model
    assert isinstance(back.flap.shape, SampledShape)
    e = np.linspace(0.7, 1.0, 13)
    np.testing.assert_allclose(back.flap.shape.u(e), shape.u(e), atol=1e-9)


def test_case_carries_the_sweep(tmp_path):
    case = Case(reference_model("heave"), (2.0, 150.0), 77)
    dump_case(case, tmp_path / "c.toml")
    assert load_case(tmp_path / "c.toml") == case


# ------------------------------------------------------------------ the round trip
_f = st.floats


def _random_flap(draw, shape, section):
    """A flap of ``shape`` with drawn frequency [rad/s], modal mass, Ins, Ims and damping,
    each inertia term a drawn fraction of the most a flap no heavier than ``section`` has."""
    umax = float(np.max(np.abs(shape.u(np.linspace(shape.eps_hp, 1.0, 4097)))))
    m, b = section.m, section.b
    if umax == 0.0:  # a shape zero on the flap: any terms (nothing to weigh them against)
        umax, m, b = 1.0, 1.0, 1.0
    assume(umax * b > 1e-100)  # the modal mass m_mod ~ (b umax)² m must not underflow
    return Flap(
        shape,
        draw(_f(0.0, 2000.0)),
        draw(_f(1e-8, 0.99)) * m * (b * umax) ** 2,
        draw(_f(-0.99, 0.99)) * m * umax,
        draw(_f(-0.99, 0.99)) * m * umax,
        draw(_f(0.0, 0.2)),
    )


@st.composite
def models(draw):
    b = draw(_f(0.05, 5.0))
    eps_ea = draw(_f(-0.9, 0.9))
    eps_cg = draw(_f(-0.9, 0.9))
    m = draw(_f(0.5, 500.0))
    section = Section(
        b=b,
        eps_ea=eps_ea,
        eps_cg=eps_cg,
        m=m,
        I_cg=draw(_f(0.0, 50.0)),
        omega_y=draw(_f(0.0, 100.0)),
        omega_alpha=draw(_f(0.1, 300.0)),
        zeta_y=draw(_f(0.0, 0.1)),
        zeta_alpha=draw(_f(0.0, 0.1)),
        rho=draw(_f(0.1, 2.0)),
    )
    indicial = draw(st.sampled_from([RISO_B1_18, FLAT_PLATE, JONES, QUASI_STEADY, None]))
    if indicial is None:
        n = draw(st.integers(1, 3))
        A = draw(st.lists(_f(0.0, 0.3), min_size=n, max_size=n))
        bb = draw(st.lists(_f(0.01, 2.0), min_size=n, max_size=n))
        indicial = IndicialSet(tuple(A), tuple(bb), draw(st.text(max_size=8)))
    name = draw(st.text(max_size=12))
    acc = draw(st.booleans())
    if draw(st.integers(0, 4)) == 0:
        return Model(section, None, indicial=indicial, acceleration_terms=acc, name=name)
    eps_hp = draw(_f(-0.5, 0.9))
    kind = draw(st.sampled_from(["hinged", "cubic", "poly", "sampled"]))
    if kind == "hinged":
        shape = hinged_flap(eps_hp, draw(st.sampled_from(["rad", "deg"])))
    elif kind == "cubic":
        shape = cubic_flap(eps_hp, draw(_f(0.1, 5.0)))
    elif kind == "poly":
        c = draw(st.lists(_f(-2.0, 2.0), min_size=1, max_size=4))
        c = [0.0] + c
        if not any(c[1:]):
            c[-1] = -1.0
        shape = PolynomialShape(eps_hp, tuple(c), unit=draw(st.text(max_size=5)))
    else:
        k = draw(st.integers(4, 9))
        eps = np.linspace(eps_hp, 1.0, k)
        vals = [0.0] + draw(st.lists(_f(-0.5, 0.5), min_size=k - 1, max_size=k - 1))
        if not any(vals[1:]):  # a flap that does not move is refused by SampledShape
            vals[-1] = -0.5
        shape = SampledShape(tuple(eps), tuple(vals))
    flap = _random_flap(draw, shape, section)
    ctrl_kind = draw(st.sampled_from(["none", "heave", "aoa", "dp"]))
    ctrl = None
    if ctrl_kind == "heave":
        ctrl = HeavePD(draw(_f(-1e3, 1e3)), draw(_f(-100.0, 100.0)))
    elif ctrl_kind == "aoa":
        ctrl = AngleOfAttack(draw(_f(-3.0, 3.0)), draw(_f(-3.0, 1.0)))
    elif ctrl_kind == "dp":
        e = draw(_f(-0.95, 0.95))
        if shape.kinked and abs(e - shape.eps_hp) < 0.02:
            e = shape.eps_hp - 0.05
        ctrl = PressureDifference(draw(_f(-2.0, 2.0)), e)
    t_half = draw(st.sampled_from([0.0, draw(_f(1e-4, 0.1))]))
    return Model(
        section,
        flap,
        indicial=indicial,
        controller=ctrl,
        t_half=t_half,
        acceleration_terms=acc,
        name=name,
    )


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models())
def test_every_model_round_trips(model):
    back = loads_case(dumps_case(model)).model
    assert back == model
    U = [0.7 * model.section.b * model.section.omega_alpha + 1.0]
    with np.errstate(all="ignore"):  # a degenerate random model may give inf/nan entries
        try:
            E1, A1, B1 = model.descriptor(U)
        except ZeroDivisionError:  # e.g. an AoA gain 2π/H_dydx with H_dydx = 0
            with pytest.raises(ZeroDivisionError):
                back.descriptor(U)
            return
        E2, A2, B2 = back.descriptor(U)
    for X, Y in ((E1, E2), (A1, A2), (B1, B2)):
        np.testing.assert_array_equal(X, Y)


# ------------------------------------------------------------------ malformed files
_T = None


def _t():
    global _T
    if _T is None:
        _T = template()
    return _T


#: (what is wrong, edit of the template, the key the error must name)
BAD_FILES = [
    ("missing key", lambda t: t.replace("m_kg_m = 40.0", ""), "m_kg_m"),
    ("wrong type", lambda t: t.replace("m_kg_m = 40.0", 'm_kg_m = "forty"'), "m_kg_m"),
    ("wrong unit", lambda t: t.replace("f_alpha_Hz = 10.0", "f_alpha_rpm = 600.0"), "f_alpha_rpm"),
    ("out of range", lambda t: t.replace("eps_ea = -0.4", "eps_ea = 1.4"), "eps_ea"),
    ("negative mass", lambda t: t.replace("m_kg_m = 40.0", "m_kg_m = -40.0"), "m_kg_m"),
    ("unknown shape", lambda t: t.replace('type = "cubic"', 'type = "spline"'), "type"),
    (
        "sensor on a kinked hinge",
        lambda t: (
            t.replace('type = "cubic"', 'type = "hinged"\nunit = "deg"')
            .replace("angle_deg = 1.0", "")
            .replace("eps_p = -0.8", "eps_p = 0.8")
        ),
        "eps_p",
    ),
    ("unknown table", lambda t: t + '\n[controler]\ntype = "none"\n', "controler"),
    (
        "unknown controller",
        lambda t: t.replace('type = "pressure_difference"', 'type = "pid"'),
        "type",
    ),
    (
        "both Hz and rad/s",
        lambda t: t.replace("f_y_Hz = 1.0", "f_y_Hz = 1.0\nomega_y_rad_s = 6.0"),
        "omega_y_rad_s",
    ),
    ("unknown indicial set", lambda t: t.replace('"riso_b1_18"', '"wagner"'), "indicial"),
    ("sweep upside down", lambda t: t.replace("U_max_m_s = 300.0", "U_max_m_s = 0.5"), "U_max_m_s"),
    (
        "bad polynomial",
        lambda t: t.replace('type = "cubic"', 'type = "polynomial"\ncoeffs = [1.0, 2.0]').replace(
            "angle_deg = 1.0", ""
        ),
        "coeffs",
    ),
    ("not TOML", lambda t: t.replace("[sweep]", "[sweep"), None),
]


@pytest.mark.parametrize("what, edit, key", BAD_FILES, ids=[b[0] for b in BAD_FILES])
def test_malformed_file_is_one_clear_error(what, edit, key, tmp_path, capsys):
    from aeroservo.cli import main

    path = tmp_path / "bad.toml"
    path.write_text(edit(_t()), encoding="utf-8")
    with pytest.raises(SectionFileError) as exc:
        load_case(path)
    msg = str(exc.value)
    assert "\n" not in msg and str(path) in msg
    if key is not None:
        assert key in msg
    assert exc.value.line is not None  # every one of these is located on a line
    assert main(["stability", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("aeroservo: error:")
    if key is not None:
        assert key in err


def test_line_number_points_at_the_key(tmp_path):
    text = _t().replace("m_kg_m = 40.0", "m_kg_m = -40.0")
    line = next(i for i, s in enumerate(text.splitlines(), 1) if s.startswith("m_kg_m"))
    with pytest.raises(SectionFileError, match=f"bad.toml:{line}: \\[section\\] m_kg_m = -40.0"):
        loads_case(text, "bad.toml")


def test_missing_file_is_one_clear_error(tmp_path):
    with pytest.raises(SectionFileError, match="cannot read"):
        load_case(tmp_path / "nope.toml")


# ------------------------------------------------------------------ file keys as sweep paths
def _with_key(text, table, key, value, path):
    """``text`` with ``key = value`` in ``[table]`` (lines of the same model field removed)."""
    lines, out, current = text.splitlines(), [], None
    for line in lines:
        if line.startswith("["):
            current = line.strip("[]")
            out.append(line)
            if current == table:
                out.append(f"{key} = {value!r}")
            continue
        k = line.split("=")[0].strip()
        if current == table and FILE_PARAMETERS.get(f"{table}.{k}", (None,))[0] == path:
            continue
        out.append(line)
    return "\n".join(out) + "\n"


def _field(obj, path):
    for part in path.split("."):
        obj = getattr(obj, part)
    return obj


@pytest.mark.parametrize("key", sorted(FILE_PARAMETERS))
def test_file_keys_address_the_same_model_field(key):
    from aeroservo.analysis.sweeps import set_parameter
    from aeroservo.files import model_parameter

    table, k = key.split(".")
    config = {
        "A_y_per_m": "heave",
        "B_y_s_per_m": "heave",
        "A_alpha": "aoa_34",
        "eps_ctrl": "aoa_34",
    }.get(k, "dp_08")
    model = reference_model(config)
    path, scale = model_parameter(key)
    old = _field(model, path) / scale
    new = 1.1 * old if old != 0 else 0.01
    via_file = loads_case(_with_key(dumps_case(model), table, k, new, path)).model
    assert via_file == set_parameter(model, path, scale * new)


# ------------------------------------------------------------------ several flap modes
def _eigenvalues(model, U):
    from scipy.linalg import eig

    E, A, _ = model.descriptor([U])
    lam = eig(A[0], E[0], right=False)
    return lam[np.isfinite(lam)]


def _two_mode_python_model():
    """The example two_flap_modes.toml built in Python from its description."""
    from scipy.integrate import quad

    from aeroservo.model.section import Flaps

    ref = reference_model("dp_08")  # the paper's Table 1 section and flap
    b = ref.section.b
    mode0 = ref.flap.replace(zeta_fl=0.02)
    rho2d = Flap.linear_density(1.65, b, 0.8, 1.168, 0.832)  # the paper's flap (T.60)
    mode1 = Flap.from_mass_distribution(
        cubic_flap(0.9, 1.0), b, 2 * math.pi * 80.0, rho2d, zeta_fl=0.02
    )
    # the file's mass coupling, 2.0144e-7, is b³ ∫ ū_0 ū_1 ρ2D dε over the aft mode (T.110)
    m01 = (
        b**3
        * quad(
            lambda e: (
                float(mode0.shape.u(np.array([e]))[0] * mode1.shape.u(np.array([e]))[0])
                * float(rho2d(e))
            ),
            0.9,
            1.0,
            epsabs=0.0,
            epsrel=1e-12,
        )[0]
    )
    assert m01 == pytest.approx(2.0144e-7, rel=5e-5)
    flaps = Flaps((mode0, mode1), mass=((0.0, 2.0144e-7), (2.0144e-7, 0.0)))
    return Model(
        ref.section,
        flaps,
        controller=(PressureDifference(0.13, -0.8, flap=0), AngleOfAttack(0.2, -1.0, flap=1)),
        t_half=(0.004, 0.002),
        name="reference section, two flap modes",
    )


def test_two_flap_modes_example_is_the_python_model():
    from aeroservo.analysis.stability import stability

    assert "two_flap_modes" in examples()
    case = load_case(example_path("two_flap_modes"))
    model = _two_mode_python_model()
    m = case.model
    assert case.U_range == (1.0, 300.0) and case.n == 300
    # everything but mode 1's inertia (one quadrature of the density each way) is equal
    assert m.flap.modes[0] == model.flap.modes[0]
    assert m.flap.mass == model.flap.mass
    assert m.controller == model.controller and m.t_half == model.t_half
    f_file, f_py = m.flap.modes[1], model.flap.modes[1]
    assert f_file.shape == f_py.shape and f_file.omega_fl == f_py.omega_fl
    for name in ("m_mod", "Ins", "Ims"):
        assert getattr(f_file, name) == pytest.approx(getattr(f_py, name), rel=1e-12)
    for U in (5.0, 60.0, 150.0):
        lam_file, lam_py = _eigenvalues(m, U), _eigenvalues(model, U)
        assert lam_file.size == lam_py.size == m.n_states
        gap = np.abs(lam_file[:, None] - lam_py[None, :]).min(axis=1)
        assert np.all(gap <= 1e-8 * np.maximum(np.abs(lam_file), 1.0))
    r_file = stability(m, case.U_range, case.n)
    r_py = stability(model, (1.0, 300.0), 300)
    assert len(r_file.crossings) == len(r_py.crossings) > 0
    for a, c in zip(r_file.crossings, r_py.crossings):
        assert (a.kind, a.mode) == (c.kind, c.mode)
        assert a.U == pytest.approx(c.U, rel=1e-7)


def test_two_flap_modes_example_runs_from_the_command_line(capsys):
    from aeroservo.cli import main

    assert main(["stability", example_path("two_flap_modes")]) == 0
    out = capsys.readouterr().out
    assert "two flap modes" in out and "t½ = 0.004, 0.002 s" in out


def _two_mode_text():
    with open(example_path("two_flap_modes"), encoding="utf-8") as fh:
        return fh.read()


def test_single_tables_in_a_two_mode_file():
    t = _two_mode_text()
    # one [controller] on the second mode (flap = 2: modes count from 1), one t_half
    head, tail = t.split("[[controller]]", 1)
    one = (
        head + '[controller]\ntype = "heave_pd"\nflap = 2\nA_y_per_m = -500.0\n'
        "B_y_s_per_m = -25.0\n\n[actuator]\nt_half_s = 0.003\n"
    )
    m = loads_case(one).model
    assert m.controller == HeavePD(-500.0, -25.0, flap=1)
    assert m.t_half == 0.003 and m.t_halves == (0.003, 0.003)
    # flap_weights: one controller driving both modes
    w = t.replace("flap = 2\n", "flap_weights = [0.25, 1.0]\n")
    assert loads_case(w).model.controller[1] == AngleOfAttack(0.2, -1.0, flap=(0.25, 1.0))
    # no [flap_couplings]: the modes are independent
    nc = t.split("[flap_couplings]")[0] + "[aerodynamics]" + t.split("[aerodynamics]")[1]
    assert loads_case(nc).model.flap.mass == ((0.0, 0.0), (0.0, 0.0))
    # constant_pressure on a mode: the point of that mode's shape (T.58)
    from aeroservo.model.sensors import constant_pressure_point

    cp = t.replace("eps_p = -0.8", 'eps_p = "constant_pressure"')
    cp = cp.replace("flap = 1 ", "flap = 2 ", 1)
    c = loads_case(cp).model.controller[0]
    assert c.flap == 1 and c.eps_p == constant_pressure_point(cubic_flap(0.9)).eps


def test_multi_mode_round_trips_with_and_without_couplings(tmp_path):
    from aeroservo.model.section import Flaps

    ref = reference_model("flap")
    sec, f0 = ref.section, ref.flap
    f1 = Flap(hinged_flap(0.6, "deg"), 400.0, 2e-6, -3e-3, -2e-3, 0.01)
    f2 = Flap(PolynomialShape(0.3, (0.0, 0.1, -0.2)), 150.0, 1e-5, 1e-3, 4e-4)
    ctrls = (
        HeavePD(-500.0, -25.0, flap=2),
        AngleOfAttack(1.0, -2.0, flap=(0.5, -1.0, 0.25)),
        PressureDifference(0.13, -0.8),
    )
    k = 0.37
    cases = [
        Model(sec, (f0, f1), controller=ctrls[2]),
        Model(sec, (f0, f1, f2), controller=ctrls, t_half=(0.0, 0.002, 0.01)),
        Model(
            sec,
            Flaps(
                (f0, f1, f2),
                mass=((0.0, 1e-7, 0.0), (1e-7, 0.0, -2e-7), (0.0, -2e-7, 0.0)),
                damping=((1e-4, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
                stiffness=((k, -k, 0.0), (-k, k, 0.0), (0.0, 0.0, 0.0)),
            ),
            indicial=JONES,
            controller=ctrls[:2],
            t_half=0.004,
            acceleration_terms=False,
            name="three modes",
        ),
        Model(sec, Flaps((f0,)), controller=(ctrls[2],), t_half=(0.001,)),
        Model(sec, f0, controller=(ctrls[2],)),
    ]
    for i, model in enumerate(cases):
        path = tmp_path / f"m{i}.toml"
        dump_case(Case(model, (2.0, 200.0), 50), path)
        back = load_case(path)
        assert back == Case(model, (2.0, 200.0), 50)
        assert type(back.model.flap) is type(model.flap)
        for X, Y in zip(model.descriptor([80.0]), back.model.descriptor([80.0])):
            np.testing.assert_array_equal(X, Y)


@st.composite
def multi_mode_models(draw):
    from aeroservo.model.section import Flaps

    sec = reference_model("flap").section
    n = draw(st.integers(2, 3))
    modes = []
    for _ in range(n):
        eps_hp = draw(_f(-0.5, 0.9))
        shape = draw(
            st.sampled_from(
                [
                    hinged_flap(eps_hp),
                    cubic_flap(eps_hp, 1.0),
                    PolynomialShape(eps_hp, (0.0, 0.3, -1.0), unit="deg"),
                ]
            )
        )
        modes.append(_random_flap(draw, shape, sec))
    mm = [f.m_mod for f in modes]
    mass = damping = stiffness = None
    if draw(st.booleans()):
        # |M_ij| < sqrt(m_i m_j)/(n-1): diag(m_mod) + mass stays positive definite
        mass = np.zeros((n, n))
        for i in range(n):
            for j in range(i + 1, n):
                mass[i, j] = mass[j, i] = draw(_f(-0.9, 0.9)) * math.sqrt(mm[i] * mm[j]) / (n - 1)
        k, c = draw(_f(0.0, 1e3)), draw(_f(0.0, 1.0))
        tie = np.zeros((n, n))
        tie[:2, :2] = [[1.0, -1.0], [-1.0, 1.0]]  # a spring and a damper between modes 0, 1
        stiffness, damping = k * tie, c * tie
    flap = Flaps(tuple(modes), mass=mass, damping=damping, stiffness=stiffness)
    ctrls = []
    for _ in range(draw(st.integers(0, 3))):
        drive = draw(
            st.one_of(
                st.integers(0, n - 1),
                st.lists(_f(-2.0, 2.0), min_size=n, max_size=n).filter(any).map(tuple),
            )
        )
        kind = draw(st.sampled_from(["heave", "aoa", "dp"]))
        if kind == "heave":
            ctrls.append(HeavePD(draw(_f(-1e3, 1e3)), draw(_f(-100.0, 100.0)), flap=drive))
        elif kind == "aoa":
            ctrls.append(AngleOfAttack(draw(_f(-3.0, 3.0)), draw(_f(-3.0, 1.0)), flap=drive))
        else:
            e = draw(_f(-0.95, 0.95))
            if any(f.shape.kinked and abs(e - f.eps_hp) < 0.02 for f in modes):
                e = -0.97
            ctrls.append(PressureDifference(draw(_f(-2.0, 2.0)), e, flap=drive))
    ctrl = draw(st.sampled_from([None if not ctrls else tuple(ctrls), ctrls[0] if ctrls else None]))
    t_half = draw(
        st.one_of(
            st.sampled_from([0.0, 0.003]),
            st.lists(_f(0.0, 0.1), min_size=n, max_size=n).map(tuple),
        )
    )
    return Model(sec, flap, controller=ctrl, t_half=t_half)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(multi_mode_models())
def test_every_multi_mode_model_round_trips(model):
    back = loads_case(dumps_case(model)).model
    assert back == model
    with np.errstate(all="ignore"):
        try:
            mats = model.descriptor([60.0])
        except ZeroDivisionError:  # e.g. weights with Σ w_j H_dydx,j = 0
            return
        for X, Y in zip(mats, back.descriptor([60.0])):
            np.testing.assert_array_equal(X, Y)


def test_indefinite_couplings_round_trip():
    # the file holds every Flaps: a coupling spring with an indefinite stiffness matrix too
    from aeroservo.model.section import Flaps

    f0 = reference_model("flap").flap
    k = 2.0 * f0.k_fl  # diag(k_fl) + stiffness has eigenvalues k_fl ± 2 k_fl: indefinite
    model = Model(reference_model("flap").section, Flaps((f0, f0), stiffness=((0, k), (k, 0))))
    assert np.linalg.eigvalsh(model.flap.K).min() < 0
    assert loads_case(dumps_case(model)).model == model


#: (what is wrong, edit of two_flap_modes.toml, the key the error must name, its table)
BAD_MULTI = [
    (
        "too many t_half",
        lambda t: t.replace("[0.004, 0.002]", "[0.004, 0.002, 0.001]"),
        "t_half_s",
        "actuator",
    ),
    ("too few t_half", lambda t: t.replace("[0.004, 0.002]", "[0.004]"), "t_half_s", "actuator"),
    (
        "negative t_half",
        lambda t: t.replace("[0.004, 0.002]", "[0.004, -0.002]"),
        "t_half_s",
        "actuator",
    ),
    (
        "flap index out of range",
        lambda t: t.replace("flap = 2\n", "flap = 3\n"),
        "flap",
        "controller[2]",
    ),
    (
        "flap index zero (modes count from 1)",
        lambda t: t.replace("flap = 2\n", "flap = 0\n"),
        "flap",
        "controller[2]",
    ),
    (
        "negative flap index",
        lambda t: t.replace("flap = 2\n", "flap = -1\n"),
        "flap",
        "controller[2]",
    ),
    (
        "flap index not an integer",
        lambda t: t.replace("flap = 2\n", "flap = 2.0\n"),
        "flap",
        "controller[2]",
    ),
    (
        "flap index with one mode",
        lambda t: _t().replace("eps_p = -0.8", "eps_p = -0.8\nflap = 2"),
        "flap",
        "controller",
    ),
    (
        "wrong number of weights",
        lambda t: t.replace("flap = 2\n", "flap_weights = [1.0, 0.5, 0.2]\n"),
        "flap_weights",
        "controller[2]",
    ),
    (
        "weights all zero",
        lambda t: t.replace("flap = 2\n", "flap_weights = [0.0, 0.0]\n"),
        "flap_weights",
        "controller[2]",
    ),
    (
        "index and weights",
        lambda t: t.replace("flap = 2\n", "flap = 2\nflap_weights = [0.0, 1.0]\n"),
        "flap_weights",
        "controller[2]",
    ),
    (
        "constant pressure of weights",
        lambda t: t.replace("flap = 1 ", "flap_weights = [1.0, 1.0] ").replace(
            "eps_p = -0.8", 'eps_p = "constant_pressure"'
        ),
        "eps_p",
        "controller[1]",
    ),
    (
        "coupling rows",
        lambda t: t.replace("    [2.0144e-7, 0.0],\n", ""),
        "mass_kg_m",
        "flap_couplings",
    ),
    (
        "coupling columns",
        lambda t: t.replace("[0.0, 2.0144e-7],", "[0.0, 2.0144e-7, 0.0],"),
        "mass_kg_m",
        "flap_couplings",
    ),
    (
        "coupling not numbers",
        lambda t: t.replace("[0.0, 2.0144e-7],", '[0.0, "2.0144e-7"],'),
        "mass_kg_m",
        "flap_couplings",
    ),
    (
        "coupling not symmetric",
        lambda t: t.replace("[0.0, 2.0144e-7],", "[0.0, 2.1e-7],"),
        "mass_kg_m",
        "flap_couplings",
    ),
    (
        "mass matrix not positive definite",
        lambda t: t.replace("2.0144e-7", "5e-7"),
        "mass_kg_m",
        "flap_couplings",
    ),
    (
        "stiffness matrix not symmetric",
        lambda t: t.replace(
            "# damping_kg_m_s", "stiffness_kg_m_s2 = [[0.0, 1.0], [2.0, 0.0]]\n# damping_kg_m_s"
        ),
        "stiffness_kg_m_s2",
        "flap_couplings",
    ),
    (
        "unknown coupling key",
        lambda t: t.replace("mass_kg_m = [", "mass = ["),
        "mass",
        "flap_couplings",
    ),
    (
        "couplings of the rigid airfoil",
        lambda t: _t().split("[flap]")[0] + "[flap_couplings]\nmass_kg_m = [[0.0]]\n",
        "flap_couplings",
        "flap_couplings",
    ),
    (
        "bad key of the second mode",
        lambda t: t.replace("f_fl_Hz = 80.0\nzeta_fl = 0.02", "f_fl_Hz = 80.0\nzeta_fl = -0.02"),
        "zeta_fl",
        "flap[2]",
    ),
    (
        "bad shape of the second mode",
        lambda t: t.replace("eps_hp = 0.9", "eps_hp = 1.9"),
        "eps_hp",
        "flap[2].shape",
    ),
    (
        "second controller unknown key",
        lambda t: t.replace("A_alpha = 0.2", "A_aoa = 0.2"),
        "A_aoa",
        "controller[2]",
    ),
    (
        "sensor on the second mode's kinked hinge",
        lambda t: (
            t.replace("eps_hp = 0.9\nangle_deg = 1.0", 'eps_hp = 0.9\ntype = "hinged"')
            .replace('type = "cubic"\neps_hp = 0.9', "eps_hp = 0.9")
            .replace("eps_p = -0.8", "eps_p = 0.9")
        ),
        "eps_p",
        "controller[1]",
    ),
]


@pytest.mark.parametrize("what, edit, key, table", BAD_MULTI, ids=[b[0] for b in BAD_MULTI])
def test_malformed_multi_mode_file_is_one_clear_error(what, edit, key, table, tmp_path, capsys):
    from aeroservo.cli import main

    path = tmp_path / "bad.toml"
    text = edit(_two_mode_text())
    assert text != _two_mode_text() and text != _t()
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SectionFileError) as exc:
        load_case(path)
    msg = str(exc.value)
    assert "\n" not in msg and str(path) in msg and key in msg
    assert exc.value.table == table and f"[{table}]" in msg
    assert exc.value.line is not None
    lines = text.splitlines()
    if key in ("t_half_s", "flap", "flap_weights", "mass_kg_m", "zeta_fl", "eps_hp", "A_aoa"):
        assert lines[exc.value.line - 1].split("=")[0].strip() == key
    assert main(["stability", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and key in err


def test_errors_point_at_the_table_of_the_mode():
    # the second [[flap]]'s zeta_fl, not the first one's
    text = _two_mode_text().replace(
        "f_fl_Hz = 80.0\nzeta_fl = 0.02", "f_fl_Hz = 80.0\nzeta_fl = -0.02"
    )
    line = next(i for i, s in enumerate(text.splitlines(), 1) if s == "zeta_fl = -0.02")
    with pytest.raises(SectionFileError, match=rf"x.toml:{line}: \[flap\[2\]\] zeta_fl = -0.02"):
        loads_case(text, "x.toml")


def test_the_documented_two_mode_tables_are_the_example():
    import pathlib

    doc = (pathlib.Path(__file__).resolve().parents[1] / "docs" / "theory.md").read_text("utf-8")
    part = doc.split("**Several flap modes**", 1)[1]
    snippet = part.split("```toml\n", 1)[1].split("```", 1)[0]
    t = _two_mode_text()
    head = t.split("\n[[flap]]", 1)[0] + "\n"  # name and [section]
    aero = "\n[aerodynamics]" + t.split("\n[aerodynamics]", 1)[1].split("\n[[controller]]")[0]
    case = loads_case(head + snippet + aero + "\n[sweep]" + t.split("\n[sweep]", 1)[1])
    assert case == load_case(example_path("two_flap_modes"))


# ------------------------------------------------------------------ the old import path
def test_old_module_path_warns_and_gives_the_same_functions():
    # the section files left the model layer; the 0.1 path still imports, with a warning
    import importlib
    import sys

    import aeroservo.files as files

    sys.modules.pop("aeroservo.model.sectionfile", None)
    with pytest.warns(DeprecationWarning, match="aeroservo.files"):
        old = importlib.import_module("aeroservo.model.sectionfile")
    assert old.load_case is files.load_case and old.FILE_PARAMETERS is files.FILE_PARAMETERS


def test_model_layer_does_no_io():
    # the model layer's modules neither open files nor import the files layer
    import pathlib

    model = pathlib.Path(__file__).resolve().parents[1] / "aeroservo" / "model"
    for path in model.glob("*.py"):
        text = path.read_text()
        assert "open(" not in text and "tomllib" not in text, path.name
        assert "aeroservo.files" not in text and "..files" not in text, path.name


# ------------------------------------------------------------------ wrong kinds of argument
@pytest.mark.parametrize(
    ("call", "param"),
    [
        (lambda: load_case(42), "path"),
        (lambda: load_case(None), "path"),
        (lambda: loads_case(42), "text"),
        (lambda: loads_case(b"[section]"), "text"),
        (lambda: loads_case("", path=3), "path"),
        (lambda: dumps_case(42), "case_or_model"),
        (lambda: dump_case(reference_model("dp_08"), 3.5), "path"),
        (lambda: dumps_case(reference_model("dp_08"), sample=2.5), "sample"),
    ],
)
def test_wrong_argument_kind_is_a_type_error_naming_the_parameter(call, param):
    with pytest.raises(TypeError, match=rf"^{param} must be"):
        call()


def test_a_path_object_given_as_text_points_at_load_case(tmp_path):
    with pytest.raises(TypeError, match="load_case"):
        loads_case(tmp_path / "x.toml")


def test_a_polynomial_shapes_unit_is_only_a_label():
    # the coefficients are ū per unit β whatever the label; the matrices must not change
    text = template()
    text = text.replace('type = "cubic"', 'type = "polynomial"').replace(
        "angle_deg = 1.0", "coeffs = [0.0, 0.0, 0.0, -0.436]"
    )
    a = loads_case(text).model
    b = loads_case(text.replace("coeffs = [0.0,", 'unit = "deg"\ncoeffs = [0.0,')).model
    assert a.flap.shape.unit == "rad" and b.flap.shape.unit == "deg"
    for x, y in zip(a.descriptor([50.0]), b.descriptor([50.0])):
        np.testing.assert_array_equal(x, y)


# ------------------------------------------------------------------ inconsistent input
def _with_flap(flap_lines, m="40.0"):
    head = template().split("[flap]")[0].replace("m_kg_m = 40.0", f"m_kg_m = {m}")
    return head + flap_lines + '[flap.shape]\ntype = "cubic"\n'


@pytest.mark.parametrize(
    ("flap", "key", "mass"),
    [
        # the flap mass itself: the given mass, or b × the trapezoid of the density
        ("[flap.mass_distribution]\nmass_kg_m = 600.0\n", "mass_kg_m", "600"),
        (
            "[flap.mass_distribution]\neps = [0.8, 1.0]\ndensity_kg_m2 = [1500.0, 1500.0]\n",
            "density_kg_m2",
            "150",  # 0.5 m × 0.2 × 1500 kg/m²
        ),
        # |Ins| <= max|ū| M, so M >= |Ins| / max|ū| (cubic flap: max|ū| = 0.2 tan 1°)
        ("Ins_kg_m = -288.0\nIms_kg_m = 0.0\nm_mod_kg_m = 1e-7\n", "Ins_kg_m", None),
    ],
)
def test_a_flap_heavier_than_its_section_is_refused_in_plain_words(flap, key, mass):
    text = _with_flap("[flap]\nf_fl_Hz = 50.0\n" + flap, m="140.0")
    with pytest.raises(SectionFileError) as err:
        loads_case(text)
    msg = str(err.value)
    assert f"{key} = " in msg and "m_kg_m = 140 kg/m, which includes the flap" in msg
    if mass is not None:
        assert f"the flap weighs {mass} kg/m" in msg
    else:  # closed form of the bound: |Ins| / max|ū|, max|ū| = (1 - ε_hp) tan(1°)
        least = 288.0 / (0.2 * math.tan(math.radians(1.0)))
        assert f"weighs at least {least:.6g} kg/m" in msg


def test_a_flap_as_heavy_as_the_section_is_accepted():
    loads_case(_with_flap("[flap]\nf_fl_Hz = 50.0\n[flap.mass_distribution]\nmass_kg_m = 40.0\n"))


def test_the_writer_refuses_a_flap_heavier_than_its_section():
    ref = reference_model("flap")
    heavy = ref.replace(flap=ref.flap.replace(Ins=-288.0))
    with pytest.raises(ValueError, match="more than the whole section"):
        dumps_case(heavy)


@pytest.mark.parametrize(
    "scales",
    ["f_alpha_Hz = 5.0", "b_m = 0.3\nf_alpha_Hz = 5.0", "omega_alpha_rad_s = 3.0", "b_m = 0.3"],
)
def test_theodorsen_scales_are_all_or_none(scales):
    text = open(example_path("naca685_two_dof"), encoding="utf-8").read()
    partial = text.replace("omega_h_ratio = 0.25\n", f"omega_h_ratio = 0.25\n{scales}\n")
    with pytest.raises(SectionFileError, match="all of b_m, f_alpha_Hz .* and rho_kg_m3, or none"):
        loads_case(partial)
    full = text.replace(
        "omega_h_ratio = 0.25\n",
        "omega_h_ratio = 0.25\nb_m = 0.3\nf_alpha_Hz = 5.0\nrho_kg_m3 = 1.2\n",
    )
    s = loads_case(full).model.section
    assert (s.b, s.rho) == (0.3, 1.2) and s.omega_alpha == pytest.approx(2 * math.pi * 5.0)
    reduced = loads_case(text).model.section  # none: b = 1 m, ω_α = 1 rad/s, ρ = 1 kg/m³
    assert (reduced.b, reduced.omega_alpha, reduced.rho) == (1.0, 1.0, 1.0)


# ------------------------------------------------------------------ the key table's defaults
def _defaults():
    """``(table, key, TOML text)`` of every documented default that is one TOML value."""
    import tomllib

    from aeroservo.files.schema import KEYS

    out = []
    for k in KEYS:
        token = k.default.split(";")[0].split(" (")[0].strip()
        try:
            tomllib.loads(f"v = {token}")
        except tomllib.TOMLDecodeError:
            continue
        out.append((k.table, k.name, token))
    return out


def _set_key(text, table, key, value):
    """``text`` with ``key`` of ``[table]`` set to ``value`` (``None``: the line removed)."""
    lines, current, done = text.splitlines(), "", False
    for i, line in enumerate(lines):
        s = line.strip()
        if s.startswith("["):
            current = s.strip("[]").split("]")[0]
        elif current == table and s.split("=")[0].strip() == key:
            lines[i] = "" if value is None else f"{key} = {value}"
            done = True
    return "\n".join(lines) + "\n" if done else None


@pytest.mark.parametrize(("table", "key", "default"), _defaults(), ids=lambda v: str(v))
def test_documented_default_is_what_the_reader_takes(table, key, default):
    # independent source: the reader itself, with the key absent and given its documented value
    text = template()
    absent = _set_key(text, table, key, None)
    if absent is None:
        pytest.skip(f"[{table}] {key} is not in the template")
    assert loads_case(absent) == loads_case(_set_key(text, table, key, default))
