"""Writing a model back to a section file: ``load_case(dump_case(model))`` gives an equal
model (every built-in controller, one flap or several modes and their couplings)."""

from __future__ import annotations

import math

import numpy as np

from .._io import atomic_write
from ..errors import plain
from ..model.controllers import AngleOfAttack, HeavePD, PressureDifference
from ..model.descriptor import Model
from ..model.section import Flaps, least_flap_mass
from ..model.shapes import FunctionShape, PolynomialShape, SampledShape
from ._source import TWO_PI, file_name
from .schema import COUPLINGS, MATRIX_KEYS, NAMED_INDICIAL, Case

__all__ = ["dump_case", "dumps_case"]


def _toml(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"cannot write the non-finite number {plain(v)}")
        return repr(v)
    if isinstance(v, str):
        return _toml_string(v)
    if isinstance(v, (tuple, list)):
        return "[" + ", ".join(_toml(float(x)) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _toml_string(text):
    """A TOML basic string: quote, backslash and control characters escaped."""
    out = []
    for ch in text:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ch != "\t" and (ord(ch) < 0x20 or ord(ch) == 0x7F):
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _shape_lines(shape, sample):
    if isinstance(shape, PolynomialShape):
        return [
            ("type", "polynomial"),
            ("eps_hp", shape.eps_hp),
            ("coeffs", shape.coeffs),
            ("unit", shape.unit),
        ]
    if isinstance(shape, SampledShape):
        return [
            ("type", "sampled"),
            ("eps", shape.eps),
            ("values", shape.values),
            ("unit", shape.unit),
        ]
    if isinstance(shape, FunctionShape):
        if not sample:
            raise ValueError(
                "the flap shape is a FunctionShape (a Python callable), which a file cannot "
                "hold; pass sample=N to write it as a sampled shape (a cubic spline through "
                "N points), or build a PolynomialShape/SampledShape"
            )
        eps = np.linspace(shape.eps_hp, 1.0, int(sample))
        vals = shape.u(eps)
        vals[0] = 0.0
        return [
            ("type", "sampled"),
            ("eps", tuple(eps)),
            ("values", tuple(vals)),
            ("unit", shape.unit),
        ]
    raise ValueError(f"cannot write a {type(shape).__name__} mode shape to a section file")


def _matrix_text(rows):
    """A square matrix as a TOML array of arrays, one row a line."""
    return "[\n" + "".join(f"    {_toml(tuple(r))},\n" for r in rows) + "]"


def _controller_items(c, nf):
    """The keys of one built-in controller's table."""
    if type(c) is HeavePD:
        items = [("type", "heave_pd"), ("A_y_per_m", float(c.A_y)), ("B_y_s_per_m", float(c.B_y))]
    elif type(c) is AngleOfAttack:
        items = [
            ("type", "angle_of_attack"),
            ("A_alpha", float(c.A_alpha)),
            ("eps_ctrl", float(c.eps_ctrl)),
        ]
    elif type(c) is PressureDifference:
        items = [
            ("type", "pressure_difference"),
            ("A_dp", float(c.A_dp)),
            ("eps_p", float(c.eps_p)),
        ]
    else:
        raise ValueError(
            f"cannot write a {type(c).__name__} controller: a section file holds "
            "heave_pd, angle_of_attack or pressure_difference"
        )
    if isinstance(c.flap, tuple):
        items.insert(1, ("flap_weights", c.flap))
    elif nf > 1 or c.flap != 0:
        items.insert(1, ("flap", int(c.flap) + 1))  # the file counts modes from 1
    return items


def _refuse_heavy_flaps(model):
    """A flap heavier than the section (whose mass includes it) is not written: the reader
    would refuse the file (:func:`aeroservo.model.section.least_flap_mass`)."""
    m = model.section.m
    for j, f in enumerate(model.flaps):
        least = least_flap_mass(f, model.section.b)
        if least is not None and least[0] > m * (1.0 + 1e-9):
            mass, term, umax = least
            which = "the flap" if model.nf == 1 else f"flap mode {j + 1}"
            raise ValueError(
                f"cannot write {which}: with {term} = {getattr(f, term):.6g} and its shape "
                f"(max |u/b| = {umax:.4g} per unit β) it weighs at least {mass:.6g} kg/m, more "
                f"than the whole section, m = {m:.6g} kg/m, which includes the flap"
            )


def dumps_case(case_or_model, *, sample=None) -> str:
    """The section-file text of a :class:`Case` or a :class:`Model` (see :func:`dump_case`).

    Parameters
    ----------
    case_or_model : Case or Model
    sample : int, optional
        Number of points to sample a :class:`FunctionShape` at (refused without it).

    Returns
    -------
    str
    """
    if sample is not None and (isinstance(sample, bool) or not isinstance(sample, int)):
        raise TypeError(f"sample must be an integer number of points, got {plain(sample)}")
    if sample is not None and sample < 4:
        raise ValueError(f"sample={plain(sample)} must be >= 4 points (a cubic spline)")
    case = case_or_model if isinstance(case_or_model, Case) else None
    model = case.model if case else case_or_model
    if not isinstance(model, Model):
        raise TypeError(
            f"case_or_model must be a Case or a Model, got {type(case_or_model).__name__}"
        )
    s = model.section
    out = ["# aeroservo section file (docs/theory.md §1-§6, §12); written by dump_case", ""]
    if model.name:
        out += [f"name = {_toml(model.name)}", ""]

    def table(name, items, comments=None, array=False):
        out.append(f"[[{name}]]" if array else f"[{name}]")
        for k, v in items:
            note = (comments or {}).get(k)
            text = _matrix_text(v) if k in MATRIX_KEYS else _toml(v)
            out.append(f"{k} = {text}" + (f"  # {note}" if note else ""))
        out.append("")

    table(
        "section",
        [
            ("b_m", s.b),
            ("eps_ea", s.eps_ea),
            ("eps_cg", s.eps_cg),
            ("m_kg_m", s.m),
            ("I_cg_kg_m", s.I_cg),
            ("omega_y_rad_s", s.omega_y),
            ("omega_alpha_rad_s", s.omega_alpha),
            ("zeta_y", s.zeta_y),
            ("zeta_alpha", s.zeta_alpha),
            ("rho_kg_m3", s.rho),
        ],
        {
            "omega_y_rad_s": f"{s.omega_y / TWO_PI:.6g} Hz",
            "omega_alpha_rad_s": f"{s.omega_alpha / TWO_PI:.6g} Hz",
        },
    )
    several = isinstance(model.flap, Flaps)
    _refuse_heavy_flaps(model)
    for f in model.flaps:
        table(
            "flap",
            [
                ("omega_fl_rad_s", f.omega_fl),
                ("zeta_fl", f.zeta_fl),
                ("m_mod_kg_m", f.m_mod),
                ("Ins_kg_m", f.Ins),
                ("Ims_kg_m", f.Ims),
            ],
            {"omega_fl_rad_s": f"{f.omega_fl / TWO_PI:.6g} Hz"},
            array=several,
        )
        table("flap.shape", _shape_lines(f.shape, sample))
    if several:
        items = [
            (key, getattr(model.flap, name))
            for key, name, *_ in COUPLINGS
            if np.any(np.asarray(getattr(model.flap, name)))
        ]
        if items or model.nf == 1:  # one mode in a Flaps: the table says so
            table("flap_couplings", items)
    ind = model.indicial
    named = next((k for k, v in NAMED_INDICIAL.items() if v == ind), None)
    if named:
        items = [("indicial", named)]
    else:
        items = [("A", ind.A), ("b", ind.b), ("name", ind.name)]
    table("aerodynamics", items + [("acceleration_terms", model.acceleration_terms)])
    c = model.controller
    for ci in model.controllers:
        table("controller", _controller_items(ci, model.nf), array=isinstance(c, tuple))
    if isinstance(model.t_half, tuple) or model.t_half or c is not None:
        table("actuator", [("t_half_s", model.t_half)])
    if case is not None and case.U_range is not None:
        table(
            "sweep", [("U_min_m_s", case.U_range[0]), ("U_max_m_s", case.U_range[1]), ("n", case.n)]
        )
    elif case is not None and case.n != 200:
        table("sweep", [("n", case.n)])
    return "\n".join(out).rstrip() + "\n"


def dump_case(case_or_model, path, *, sample=None) -> None:
    """Write a :class:`Case` or :class:`Model` to a section file (whole or not at all).

    Every model of built-in controllers round-trips exactly, with one flap or several
    modes and their couplings (floats are written with ``repr``, frequencies in rad/s).
    A :class:`FunctionShape` holds a Python
    callable and is refused unless ``sample=N``: it is then written as a sampled shape
    through ``N`` points (and reads back as a :class:`SampledShape`, not an equal shape).

    Parameters
    ----------
    case_or_model : Case or Model
    path : str or path-like
        The file to write (``.toml``).
    sample : int, optional
        Number of points to sample a :class:`FunctionShape` at.

    Raises
    ------
    TypeError
        If ``path`` is not a ``str`` or path-like, or ``case_or_model`` is neither.
    """
    path = file_name("path", path)
    atomic_write(path, dumps_case(case_or_model, sample=sample))
