"""Reading a section file (TOML) into a :class:`~aeroservo.files.schema.Case`.

A bad file raises one :class:`~aeroservo.errors.SectionFileError` naming the file, the line,
the table and key, the value and what is allowed, before anything is computed.  Every key
is listed in ``docs/files.md``.
"""

from __future__ import annotations

import math
import os
from dataclasses import replace

from ..errors import SectionFileError
from ..model.aerodynamics import RISO_B1_18, IndicialSet
from ..model.controllers import AngleOfAttack, HeavePD, PressureDifference
from ..model.descriptor import Model
from ..model.section import Section, typical_section
from ..model.sensors import constant_pressure_point
from ._flaps import read_flaps, tables
from ._source import CHORD, NONNEG, POS, Src, Table, file_name, parse_toml, wrap
from .schema import CONTROLLERS, INDICIAL_ALIASES, NAMED_INDICIAL, TABLES, Case

__all__ = ["load_case", "loads_case"]


def _theodorsen_scales(t):
    """Theodorsen's set takes its scales (half chord, pitch frequency, air density) all
    three or none (the reduced problem: b = 1 m, ω_α = 1 rad/s, ρ = 1 kg/m³)."""
    freq = "omega_alpha_rad_s" if t.has("omega_alpha_rad_s") else "f_alpha_Hz"
    scales = {"b_m": "the half chord", freq: "the pitch frequency", "rho_kg_m3": "the air density"}
    given = [k for k in scales if t.has(k)]
    if given and len(given) < len(scales):
        missing = [k for k in scales if k not in given]
        raise t.src.error(
            t.name,
            missing[0],
            f"missing: with Theodorsen's parameters, {' and '.join(given)} "
            f"make{'s' if len(given) == 1 else ''} the case dimensional, which needs "
            + " and ".join(f"{k} ({scales[k]})" for k in missing)
            + " too; give all of b_m, f_alpha_Hz (or omega_alpha_rad_s) and rho_kg_m3, or "
            "none of them for the reduced problem (b = 1 m, ω_α = 1 rad/s, ρ = 1 kg/m³: "
            "speeds are U/(b ω_α))",
            has_value=False,
        )


def _read_section(t):
    nondim = [k for k in ("a", "x_alpha", "r_alpha2", "mu", "omega_h_ratio") if t.has(k)]
    dim = [k for k in ("eps_ea", "eps_cg", "m_kg_m", "I_cg_kg_m") if t.has(k)]
    if nondim and dim:
        raise t.err(dim[0], f"mixes dimensional keys with Theodorsen's ({nondim[0]}); use one set")
    zeta_y = t.number("zeta_y", 0.0, check=NONNEG)
    zeta_a = t.number("zeta_alpha", 0.0, check=NONNEG)
    if nondim:
        p = {
            k: t.number(k, required=True, what=w)
            for k, w in (
                ("a", "elastic axis, half chords aft of mid-chord"),
                ("x_alpha", "S_α/(m b)"),
                ("r_alpha2", "I_α/(m b²)"),
                ("mu", "mass ratio m/(πρb²)"),
                ("omega_h_ratio", "ω_h/ω_α"),
            )
        }
        _theodorsen_scales(t)
        b = t.number("b_m", 1.0, check=POS, what="half chord")
        w_a = t.frequency("alpha", required=False)
        w_a = 1.0 if w_a is None else w_a
        rho = t.number("rho_kg_m3", 1.0, check=POS)
        t.finish()
        keymap = {
            "a": "a",
            "eps_ea": "a",
            "mu": "mu",
            "r_alpha2": "r_alpha2",
            "x_alpha": "x_alpha",
            "omega_y": "omega_h_ratio",
            "omega_alpha": "omega_alpha_rad_s" if t.has("omega_alpha_rad_s") else "f_alpha_Hz",
            "eps_cg": "x_alpha",
            "b": "b_m",
            "rho": "rho_kg_m3",
        }
        sec, _ = wrap(t, keymap, typical_section, **p, b=b, omega_alpha=w_a, rho=rho)
        sec = replace(sec, zeta_y=zeta_y, zeta_alpha=zeta_a)
        return sec, p
    kw = dict(
        b=t.number("b_m", required=True, check=POS, what="half chord [m]"),
        eps_ea=t.number("eps_ea", required=True, check=CHORD, what="elastic axis ε_ea"),
        eps_cg=t.number("eps_cg", required=True, check=CHORD, what="centre of gravity ε_cg"),
        m=t.number("m_kg_m", required=True, check=POS, what="mass per span [kg/m]"),
        I_cg=t.number("I_cg_kg_m", required=True, check=NONNEG, what="inertia [kg m]"),
        omega_y=t.frequency("y"),
        omega_alpha=t.frequency("alpha"),
        zeta_y=zeta_y,
        zeta_alpha=zeta_a,
        rho=t.number("rho_kg_m3", 1.225, check=POS, what="air density [kg/m³]"),
    )
    t.finish()
    keymap = {
        "b": "b_m",
        "eps_ea": "eps_ea",
        "eps_cg": "eps_cg",
        "m": "m_kg_m",
        "I_cg": "I_cg_kg_m",
        "omega_y": "f_y_Hz",
        "omega_alpha": "f_alpha_Hz",
        "rho": "rho_kg_m3",
    }
    return wrap(t, keymap, Section, **kw), None


def _read_aero(t):
    if t is None:
        return RISO_B1_18, True
    acc = t.boolean("acceleration_terms", True)
    if t.has("A") or t.has("b"):
        if t.has("indicial"):
            raise t.err("indicial", "give either indicial (a name) or A and b, not both")
        A = t.numbers("A", what="an array of lag amplitudes A_i")
        b = t.numbers("b", what="an array of lag rates b_i > 0")
        name = t.string("name", "user")
        t.finish()
        return wrap(t, {"A": "A", "b": "b", "sum": "A", "every": "b"}, IndicialSet, A, b, name), acc
    names = tuple(NAMED_INDICIAL) + tuple(INDICIAL_ALIASES)
    name = t.string("indicial", "riso_b1_18", choices=names)
    t.finish()
    return NAMED_INDICIAL[INDICIAL_ALIASES.get(name, name)], acc


def _read_drive(t, nf):
    """The controller's ``flap`` field: a mode index (``flap``) or weights (``flap_weights``)."""
    if t.has("flap") and t.has("flap_weights"):
        raise t.err(
            "flap_weights",
            "give either flap (the number of one mode, from 1) or flap_weights (one weight per mode), "
            "not both",
        )
    modes = f"{nf} flap mode{'s' if nf != 1 else ''} ([flap] tables in order, from 1)"
    if t.has("flap_weights"):
        w = t.numbers("flap_weights", what=f"an array of {nf} numbers, one weight per mode")
        if len(w) != nf:
            raise t.err("flap_weights", f"must hold one weight per mode: {nf} numbers, for {modes}")
        if not all(math.isfinite(x) for x in w) or not any(w):
            raise t.err("flap_weights", "must be finite weights, not all 0")
        return w
    if not t.has("flap"):
        return 0
    t.used.add("flap")
    j = t.data["flap"]
    if j == 0 and not isinstance(j, bool) and isinstance(j, int):
        raise t.err(
            "flap",
            "modes count from 1, as the [[flap]] tables and the command line: "
            "flap = 1 is the first [[flap]] table",
        )
    if isinstance(j, bool) or not isinstance(j, int) or not 1 <= j <= nf:
        last = f"1..{nf}" if nf > 1 else "1"
        raise t.err("flap", f"must be the number of one of the {modes}: an integer {last}")
    return j - 1  # the model's index (Python's, from 0)


def _read_controller(t, modes):
    if t is None:
        return None
    kind = t.string("type", choices=CONTROLLERS, required=True)
    if kind != "none" and not modes:
        raise t.err("type", "a controller needs a [flap] (no [flap] is the rigid airfoil)")
    if kind == "none":
        t.finish(("type",), 'type = "none"')
        return None
    drive = _read_drive(t, len(modes))
    keys = ("type", "flap", "flap_weights")
    if kind == "heave_pd":
        A = t.number("A_y_per_m", required=True, what="β units per m")
        B = t.number("B_y_s_per_m", required=True, what="β units s per m")
        t.finish(keys + ("A_y_per_m", "B_y_s_per_m"), 'type = "heave_pd"')
        return HeavePD(A, B, flap=drive)
    if kind == "angle_of_attack":
        A = t.number("A_alpha", required=True, what="nondimensional gain")
        e = t.number("eps_ctrl", required=True, what="vane position, half chords")
        t.finish(keys + ("A_alpha", "eps_ctrl"), 'type = "angle_of_attack"')
        return AngleOfAttack(A, e, flap=drive)
    A = t.number("A_dp", required=True, what="nondimensional gain")
    if t.has("eps_p") and isinstance(t.data["eps_p"], str):
        t.string("eps_p", choices=("constant_pressure",))
        if not isinstance(drive, int):
            raise t.err(
                "eps_p",
                "the constant-pressure point is a property of one mode shape; with "
                "flap_weights give a number",
            )
        e = constant_pressure_point(modes[drive]).eps
        if e is None:
            raise t.err(
                "eps_p",
                "this flap shape has no constant-pressure point ahead of the hinge; give a number",
            )
    else:
        e = t.number(
            "eps_p", required=True, check=CHORD, what='sensor position, or "constant_pressure"'
        )
    t.finish(keys + ("A_dp", "eps_p"), 'type = "pressure_difference"')
    return PressureDifference(A, e, flap=drive)


def _read_actuator(at, nf):
    """``t_half_s``: one number for every actuator, or an array of one per flap mode."""
    if not (at.has("t_half_s") and isinstance(at.data["t_half_s"], list)):
        t_half = at.number("t_half_s", 0.0, check=NONNEG, what="actuator half time [s]")
        at.finish()
        return t_half
    what = f"one number, or an array of {nf} numbers: one per flap mode ([flap] tables in order)"
    th = at.numbers("t_half_s", what=what)
    at.finish()
    if len(th) != nf:
        raise at.err("t_half_s", f"has {len(th)} numbers; must be {what}")
    if not all(math.isfinite(x) and x >= 0 for x in th):
        raise at.err("t_half_s", "must be finite half times >= 0 [s]")
    return th


def loads_case(text, path="<string>") -> Case:
    """A :class:`Case` from the text of a section file (see :func:`load_case`).

    Parameters
    ----------
    text : str
        The TOML text.
    path : str
        File name used in error messages.

    Returns
    -------
    Case

    Raises
    ------
    TypeError
        If ``text`` is not a ``str`` or ``path`` not a ``str`` or path-like.
    SectionFileError
        (a ``ValueError``) naming the file, line, table, key, value and what is allowed.
    """
    if not isinstance(text, str):
        raise TypeError(
            f"text must be the TOML text of a section file (a str), got {type(text).__name__}"
            + (
                "; to read a file by name use load_case(path)"
                if isinstance(text, os.PathLike)
                else ""
            )
        )
    path = file_name("path", path)
    src = Src(str(path), text)
    data = parse_toml(text, path)
    top, name = _read_top(src, data)
    if "section" not in data:
        raise src.error("section", None, "missing: every file needs a [section] table")
    section, nondim = _read_section(Table(src, "section", data["section"]))
    flap, modes = read_flaps(src, data, section, nondim)
    ind, acc = _read_aero(
        Table(src, "aerodynamics", data["aerodynamics"]) if "aerodynamics" in data else None
    )
    ctrl, ctrl_tables = _read_controllers(src, data, section, flap, modes, ind, acc)
    t_half = 0.0
    if "actuator" in data:
        t_half = _read_actuator(Table(src, "actuator", data["actuator"]), len(modes))
    U_range, n = _read_sweep(src, data)
    model_table = ctrl_tables[0] if len(ctrl_tables) == 1 else top
    model = wrap(
        model_table,
        {"eps_p": "eps_p", "pressure": "eps_p"},
        Model,
        section,
        flap,
        indicial=ind,
        controller=ctrl,
        t_half=t_half,
        acceleration_terms=acc,
        name=name,
    )
    return Case(model, U_range, n, source=str(path))


def _read_top(src, data):
    """The top-level keys: ``(top table, name)``; an unknown table is refused."""
    top = Table(src, "", data)
    for k, v in data.items():
        if isinstance(v, (dict, list)) and k not in TABLES and not (k == "name"):
            raise src.error(k, None, f"unknown table; allowed: {', '.join(TABLES)}")
    name = top.string("name", "")
    top.integer("format", 1, minimum=1)
    for k in TABLES:
        top.used.add(k)
    top.finish(allowed=("name", "format") + TABLES)
    return top, name


def _read_controllers(src, data, section, flap, modes, ind, acc):
    """The ``[controller]`` table(s): ``(controller or tuple or None, their tables)``."""
    ctrl, ctrl_tables = None, []
    if "controller" in data:
        ctrl_tables, array = tables(src, data, "controller")
        keymap = {
            "A_y": "A_y_per_m",
            "B_y": "B_y_s_per_m",
            "A_alpha": "A_alpha",
            "eps_ctrl": "eps_ctrl",
            "A_dp": "A_dp",
            "eps_p": "eps_p",
            "flap": "flap",
        }
        ctrls = [wrap(t, keymap, _read_controller, t, modes) for t in ctrl_tables]
        # a sensor on a singular point of the shapes is refused here, at its own table
        plain = None
        for t, c in zip(ctrl_tables, ctrls):
            if isinstance(c, PressureDifference):
                plain = plain or Model(section, flap, indicial=ind, acceleration_terms=acc)
                wrap(t, {"eps_p": "eps_p", "pressure": "eps_p"}, plain.pressure_at, c.eps_p)
        if array:
            ctrl = tuple(c for c in ctrls if c is not None) or None
        else:
            ctrl = ctrls[0]
    return ctrl, ctrl_tables


def _read_sweep(src, data):
    """The ``[sweep]`` table: ``(U_range or None, n)``."""
    U_range, n = None, 200
    if "sweep" in data:
        sw = Table(src, "sweep", data["sweep"])
        lo = sw.number("U_min_m_s", None, check=POS, what="lowest speed [m/s]")
        hi = sw.number("U_max_m_s", None, check=POS, what="highest speed [m/s]")
        n = sw.integer("n", 200, minimum=3)
        sw.finish()
        if (lo is None) != (hi is None):
            raise sw.err(
                "U_max_m_s" if hi is None else "U_min_m_s",
                "give both U_min_m_s and U_max_m_s (or neither)",
                has_value=False,
            )
        if lo is not None:
            if not hi > lo:
                raise sw.err("U_max_m_s", f"must be > U_min_m_s = {lo:g}")
            U_range = (lo, hi)
    return U_range, n


def load_case(path) -> Case:
    """Read a section file (TOML) into a :class:`Case`.

    Parameters
    ----------
    path : str or path-like
        The section file.

    Returns
    -------
    Case

    Raises
    ------
    TypeError
        If ``path`` is not a ``str`` or path-like.
    SectionFileError
        (a ``ValueError``) naming the file, line, table, key, value and what is allowed.
    """
    path = file_name("path", path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise SectionFileError(
            f"{path}: cannot read the section file: {exc.strerror}", path=path
        ) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SectionFileError(f"{path}: not UTF-8 text", path=path) from None
    return loads_case(text, path)
