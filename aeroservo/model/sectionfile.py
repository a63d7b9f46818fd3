"""A complete case in one human-written TOML file: section, flap, aerodynamics, control.

:func:`load_case` reads a file into a :class:`Case` (the :class:`~aeroservo.model.descriptor.Model`
and the speed sweep to analyse it over); :func:`dump_case` writes a model back, so that
``load_case(dump_case(model))`` gives an equal model.  A bad file raises one
:class:`~aeroservo.errors.SectionFileError` naming the file, the line, the table and key, the
value and what is allowed, before anything is computed.

Tables (units in the key names; docs/theory.md §1-§4 for the symbols)::

    name = "my section"                     # optional label
    [section]    b_m, eps_ea, eps_cg, m_kg_m, I_cg_kg_m, f_y_Hz | omega_y_rad_s,
                 f_alpha_Hz | omega_alpha_rad_s, zeta_y, zeta_alpha, rho_kg_m3
                 -- or Theodorsen's a, x_alpha, r_alpha2, mu, omega_h_ratio (§9), with
                 optional b_m (1), f_alpha_Hz | omega_alpha_rad_s (1 rad/s), rho_kg_m3 (1)
    [flap]       f_fl_Hz | omega_fl_rad_s | omega_beta_ratio, zeta_fl,
                 m_mod_kg_m, Ins_kg_m, Ims_kg_m  -- or [flap.mass_distribution]
                 -- or x_beta, r_beta2 (Theodorsen section, hinged shape)
    [flap.shape] type = "hinged" | "cubic" | "polynomial" | "sampled", and its keys
    [flap.mass_distribution]  mass_kg_m, ratio_hinge, ratio_te  (linear, (T.60))
                 -- or eps, density_kg_m2 (sampled, linear between points)
    [flap_couplings]  mass_kg_m, damping_kg_m_s, stiffness_kg_m_s2: n × n symmetric arrays
                 of numbers, the mode-mode couplings of docs/theory.md §12 (T.110)-(T.111)
    [aerodynamics]  indicial = "riso_b1_18" | "flat_plate" | "jones" | "quasi_steady"
                 -- or A, b (and name); acceleration_terms
    [controller] type = "none" | "heave_pd" | "angle_of_attack" | "pressure_difference"
                 A_y_per_m, B_y_s_per_m | A_alpha, eps_ctrl | A_dp, eps_p
                 (eps_p = "constant_pressure": the point of docs/theory.md §6, (T.58));
                 flap = j (the mode it drives, 0-based) | flap_weights = [w_0, .., w_n-1]
    [actuator]   t_half_s (one number, or an array of one per flap mode)
    [sweep]      U_min_m_s, U_max_m_s, n

No ``[flap]`` is the rigid airfoil.  Several flap modes are ``[[flap]]`` tables, one per mode
in order (mode ``j`` is the ``j``-th, from 0), each followed by its own ``[flap.shape]``;
they make a :class:`~aeroservo.model.section.Flaps` (as does one ``[[flap]]`` with a
``[flap_couplings]``).  Several controllers are ``[[controller]]`` tables (a tuple of
controllers, even of one); their ``flap`` is the Python controllers' ``flap`` field.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field

import numpy as np

from ..errors import SectionFileError
from .aerodynamics import FLAT_PLATE, JONES, QUASI_STEADY, RISO_B1_18, IndicialSet
from .controllers import AngleOfAttack, HeavePD, PressureDifference
from .descriptor import Model
from .section import Flap, Flaps, Section, typical_section
from .shapes import FunctionShape, PolynomialShape, SampledShape, cubic_flap, hinged_flap

__all__ = [
    "Case",
    "load_case",
    "loads_case",
    "dump_case",
    "dumps_case",
    "examples",
    "example_path",
    "template",
    "NAMED_INDICIAL",
    "FILE_PARAMETERS",
    "model_parameter",
]

#: Indicial sets by their file name.
NAMED_INDICIAL = {
    "riso_b1_18": RISO_B1_18,
    "flat_plate": FLAT_PLATE,
    "jones": JONES,
    "quasi_steady": QUASI_STEADY,
}
#: Section-file keys that are one model field: ``table.key -> (dotted model path, scale)``,
#: model value = scale × file value (for :func:`aeroservo.analysis.sweeps.sweep` paths).
FILE_PARAMETERS = {
    "section.b_m": ("section.b", 1.0),
    "section.eps_ea": ("section.eps_ea", 1.0),
    "section.eps_cg": ("section.eps_cg", 1.0),
    "section.m_kg_m": ("section.m", 1.0),
    "section.I_cg_kg_m": ("section.I_cg", 1.0),
    "section.f_y_Hz": ("section.omega_y", 2.0 * math.pi),
    "section.omega_y_rad_s": ("section.omega_y", 1.0),
    "section.f_alpha_Hz": ("section.omega_alpha", 2.0 * math.pi),
    "section.omega_alpha_rad_s": ("section.omega_alpha", 1.0),
    "section.zeta_y": ("section.zeta_y", 1.0),
    "section.zeta_alpha": ("section.zeta_alpha", 1.0),
    "section.rho_kg_m3": ("section.rho", 1.0),
    "flap.f_fl_Hz": ("flap.omega_fl", 2.0 * math.pi),
    "flap.omega_fl_rad_s": ("flap.omega_fl", 1.0),
    "flap.zeta_fl": ("flap.zeta_fl", 1.0),
    "flap.m_mod_kg_m": ("flap.m_mod", 1.0),
    "flap.Ins_kg_m": ("flap.Ins", 1.0),
    "flap.Ims_kg_m": ("flap.Ims", 1.0),
    "controller.A_y_per_m": ("controller.A_y", 1.0),
    "controller.B_y_s_per_m": ("controller.B_y", 1.0),
    "controller.A_alpha": ("controller.A_alpha", 1.0),
    "controller.eps_ctrl": ("controller.eps_ctrl", 1.0),
    "controller.A_dp": ("controller.A_dp", 1.0),
    "controller.eps_p": ("controller.eps_p", 1.0),
    "actuator.t_half_s": ("t_half", 1.0),
}


def model_parameter(path):
    """``(model path, scale)`` of a section-file key such as ``'flap.f_fl_Hz'``.

    Parameters
    ----------
    path : str
        ``table.key`` of a section file (``'flap[1].f_fl_Hz'``, ``'controller[0].A_dp'``,
        ``'actuator.t_half_s[1]'`` for one of several flap modes, controllers or
        actuators), or a dotted model path (``'flap.omega_fl'``), which is returned as it
        is, with scale 1.

    Returns
    -------
    (str, float)
        The model path and the factor ``model value / file value``.
    """
    m = re.fullmatch(r"(flap|controller)\[(\d+)\]\.(\w+)", path)
    if m and f"{m.group(1)}.{m.group(3)}" in FILE_PARAMETERS:  # one of several tables
        model_path, scale = FILE_PARAMETERS[f"{m.group(1)}.{m.group(3)}"]
        head = "flap.modes" if m.group(1) == "flap" else "controller"
        return f"{head}[{m.group(2)}]" + model_path[len(m.group(1)) :], scale
    m = re.fullmatch(r"actuator\.t_half_s\[(\d+)\]", path)
    if m:
        return f"t_half[{m.group(1)}]", 1.0
    return FILE_PARAMETERS.get(path, (path, 1.0))


_INDICIAL_ALIASES = {"b1-18": "riso_b1_18", "b1_18": "riso_b1_18"}
_TABLES = ("section", "flap", "flap_couplings", "aerodynamics", "controller", "actuator", "sweep")
_TWO_PI = 2.0 * math.pi
_MATRIX_KEYS = ("mass_kg_m", "damping_kg_m_s", "stiffness_kg_m_s2")


@dataclass(frozen=True)
class Case:
    """A model and the speeds to analyse it over, as read from a section file.

    Attributes
    ----------
    model : Model
    U_range : (float, float) or None
        ``[sweep]`` speeds [m/s]; ``None``: the analysis' default.
    n : int
        Number of speeds of the sweep grid.
    source : str
        The file it was read from (not compared).
    """

    model: Model
    U_range: tuple | None = None
    n: int = 200
    source: str = field(default="", compare=False)

    def __post_init__(self):
        if not isinstance(self.model, Model):
            raise TypeError(f"model must be a Model, got {type(self.model).__name__}")
        if self.U_range is not None:
            lo, hi = (float(x) for x in self.U_range)
            if not (0 < lo < hi and math.isfinite(hi)):
                raise ValueError(f"U_range={self.U_range!r} must be 0 < U_min < U_max [m/s]")
            object.__setattr__(self, "U_range", (lo, hi))
        if isinstance(self.n, bool) or int(self.n) != self.n or self.n < 3:
            raise ValueError(f"n={self.n!r} must be an integer >= 3 (speeds of the sweep)")
        object.__setattr__(self, "n", int(self.n))


# ============================================================================ errors
class _Src:
    """The text of a file, to point errors at a line."""

    def __init__(self, path, text):
        self.path = path
        self.lines = text.splitlines()

    def line(self, table, key=None):
        """Line number of ``key`` inside ``[table]`` (or of the table header), or None.

        ``table`` names the ``k``-th table of an array ``[[name]]`` as ``name[k]``
        (``flap[1]``, ``flap[1].shape``: the sub-table after the second ``[[flap]]``).
        """
        current, header, counts = "", None, {}
        for i, raw in enumerate(self.lines, 1):
            s = raw.strip()
            m = re.match(r"^(\[\[?)\s*([A-Za-z_][A-Za-z0-9_.\- ]*?)\s*\]\]?\s*(#.*)?$", s)
            if m:
                name = m.group(2).replace(" ", "")
                if m.group(1) == "[[":
                    counts[name] = counts.get(name, -1) + 1
                    current = f"{name}[{counts[name]}]"
                else:
                    head, _, rest = name.partition(".")
                    current = f"{head}[{counts[head]}]" if head in counts else head
                    current += "." + rest if rest else ""
                if current == table and header is None:
                    header = i
                continue
            if key is not None and current == table:
                if re.match(rf"^{re.escape(key)}\s*=", s) or re.match(
                    rf'^"{re.escape(key)}"\s*=', s
                ):
                    return i
        if key is not None and table and "." in key:
            return self.line(table + "." + key.rsplit(".", 1)[0], key.rsplit(".", 1)[1])
        return header

    def error(self, table, key, message, value=None, *, has_value=True):
        line = self.line(table, key)
        where = self.path + (f":{line}" if line else "")
        what = f"[{table}]" if table else "top level"
        if key is not None:
            what += f" {key}"
            if has_value:
                what += f" = {_show(value)}"
        return SectionFileError(
            f"{where}: {what}: {message}", path=self.path, line=line, table=table, key=key
        )


def _show(value):
    if isinstance(value, dict):
        return "(a table)"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    return (
        repr(value)
        if not isinstance(value, list)
        else "[" + ", ".join(_show(v) for v in value) + "]"
    )


class _Table:
    """One table of the file: typed access, unknown keys refused at the end."""

    def __init__(self, src, name, data):
        self.src, self.name = src, name
        if not isinstance(data, dict):
            raise src.error("", name, "must be a table ([" + name + "])", data)
        self.data = data
        self.used = set()
        allowed = _ALLOWED.get(re.sub(r"\[\d+\]", "", name))
        if allowed is not None:
            for k in data:
                if k not in allowed:
                    raise self.err(k, f"unknown key; allowed here: {', '.join(sorted(allowed))}")

    def has(self, key):
        return key in self.data

    def err(self, key, message, *, has_value=True):
        return self.src.error(self.name, key, message, self.data.get(key), has_value=has_value)

    def number(self, key, default=None, *, required=False, check=None, what=None):
        if key not in self.data:
            if required:
                raise self.err(key, f"missing ({what or 'a number'})", has_value=False)
            return default
        self.used.add(key)
        v = self.data[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.err(key, f"must be a number{f' ({what})' if what else ''}")
        v = float(v)
        if not math.isfinite(v):
            raise self.err(key, "must be finite")
        if check is not None:
            ok, allowed = check
            if not ok(v):
                raise self.err(key, f"must be {allowed}")
        return v

    def integer(self, key, default, *, minimum):
        if key not in self.data:
            return default
        self.used.add(key)
        v = self.data[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
            raise self.err(key, f"must be an integer >= {minimum}")
        return v

    def string(self, key, default=None, *, choices=None, required=False):
        if key not in self.data:
            if required:
                allowed = f": one of {', '.join(choices)}" if choices else ""
                raise self.err(key, f"missing{allowed}", has_value=False)
            return default
        self.used.add(key)
        v = self.data[key]
        if not isinstance(v, str):
            raise self.err(key, "must be a string")
        if choices is not None and v not in choices:
            raise self.err(key, f"unknown; allowed: {', '.join(choices)}")
        return v

    def boolean(self, key, default):
        if key not in self.data:
            return default
        self.used.add(key)
        v = self.data[key]
        if not isinstance(v, bool):
            raise self.err(key, "must be true or false")
        return v

    def numbers(self, key, *, required=True, what="an array of numbers"):
        if key not in self.data:
            if required:
                raise self.err(key, f"missing ({what})", has_value=False)
            return None
        self.used.add(key)
        v = self.data[key]
        if not isinstance(v, list) or any(
            isinstance(x, bool) or not isinstance(x, (int, float)) for x in v
        ):
            raise self.err(key, f"must be {what}")
        return tuple(float(x) for x in v)

    def matrix(self, key, n, what):
        """``key`` as an ``n × n`` symmetric array of numbers (``None`` if absent)."""
        if key not in self.data:
            return None
        self.used.add(key)
        v = self.data[key]
        rows = f"{n} rows of {n} {what}, one row and column per [flap] mode"
        if (
            not isinstance(v, list)
            or len(v) != n
            or any(not isinstance(r, list) or len(r) != n for r in v)
            or any(isinstance(x, bool) or not isinstance(x, (int, float)) for r in v for x in r)
        ):
            raise self.err(key, f"must be an array of {rows}")
        a = np.array(v, dtype=float)
        if not np.all(np.isfinite(a)):
            raise self.err(key, "must be finite")
        if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
            i, j = np.argwhere(~np.isclose(a, a.T, rtol=1e-12, atol=0.0))[0]
            raise self.err(
                key,
                f"must be symmetric: row {i} column {j} is {float(a[i, j])!r}, "
                f"row {j} column {i} is {float(a[j, i])!r} (rows and columns 0-based)",
            )
        return tuple(tuple(float(x) for x in r) for r in v)

    def sub(self, key):
        if key not in self.data:
            return None
        self.used.add(key)
        return _Table(self.src, f"{self.name}.{key}", self.data[key])

    def frequency(self, stem, *, required=True, what=""):
        """``f_<stem>_Hz`` or ``omega_<stem>_rad_s`` (one of them) in rad/s."""
        kh, kr = f"f_{stem}_Hz", f"omega_{stem}_rad_s"
        if kh in self.data and kr in self.data:
            raise self.err(kr, f"give either {kh} or {kr}, not both")
        if kr in self.data:
            return self.number(kr, check=_NONNEG, what="rad/s")
        if kh in self.data:
            return _TWO_PI * self.number(kh, check=_NONNEG, what="Hz")
        if required:
            raise self.src.error(
                self.name, kh, f"missing: give {kh} or {kr}{what}", has_value=False
            )
        return None

    def finish(self, allowed=None, what=None):
        """Refuse the keys no reader used (``allowed``: what the variant ``what`` takes)."""
        extra = [k for k in self.data if k not in self.used]
        if extra:
            k = extra[0]
            allowed = sorted(allowed if allowed is not None else self.used)
            head = f"not used with {what}" if what else "unknown key"
            raise self.err(k, f"{head}; allowed here: {', '.join(allowed) or 'none'}")


#: Every key a table may hold (which ones are used depends on the variant).
_ALLOWED = {
    "section": {
        "b_m",
        "eps_ea",
        "eps_cg",
        "m_kg_m",
        "I_cg_kg_m",
        "f_y_Hz",
        "omega_y_rad_s",
        "f_alpha_Hz",
        "omega_alpha_rad_s",
        "zeta_y",
        "zeta_alpha",
        "rho_kg_m3",
        "a",
        "x_alpha",
        "r_alpha2",
        "mu",
        "omega_h_ratio",
    },
    "flap": {
        "f_fl_Hz",
        "omega_fl_rad_s",
        "omega_beta_ratio",
        "zeta_fl",
        "m_mod_kg_m",
        "Ins_kg_m",
        "Ims_kg_m",
        "x_beta",
        "r_beta2",
        "shape",
        "mass_distribution",
    },
    "flap.shape": {"type", "eps_hp", "unit", "angle_deg", "coeffs", "eps", "values"},
    "flap.mass_distribution": {"mass_kg_m", "ratio_hinge", "ratio_te", "eps", "density_kg_m2"},
    "aerodynamics": {"indicial", "A", "b", "name", "acceleration_terms"},
    "flap_couplings": {"mass_kg_m", "damping_kg_m_s", "stiffness_kg_m_s2"},
    "controller": {
        "type",
        "flap",
        "flap_weights",
        "A_y_per_m",
        "B_y_s_per_m",
        "A_alpha",
        "eps_ctrl",
        "A_dp",
        "eps_p",
    },
    "actuator": {"t_half_s"},
    "sweep": {"U_min_m_s", "U_max_m_s", "n"},
}

_POS = (lambda v: v > 0, "> 0")
_NONNEG = (lambda v: v >= 0, ">= 0")
_CHORD = (lambda v: -1 < v < 1, "inside the chord, -1 < value < 1")


def _wrap(tbl, keymap, func, *args, **kwargs):
    """Call a constructor; a ValueError/TypeError it raises names the file key."""
    try:
        return func(*args, **kwargs)
    except (ValueError, TypeError) as exc:
        if isinstance(exc, SectionFileError):
            raise
        msg = str(exc)
        m = re.match(r"^([A-Za-z_][A-Za-z0-9_]*)", msg)
        key = keymap.get(m.group(1)) if m else None
        if key is None:
            for field_name, k in keymap.items():
                if re.search(rf"\b{re.escape(field_name)}\b", msg):
                    key = k
                    break
        raise tbl.src.error(
            tbl.name,
            key,
            msg,
            tbl.data.get(key) if key else None,
            has_value=key is not None and key in tbl.data,
        ) from None


# ============================================================================ reading
def _read_section(t):
    nondim = [k for k in ("a", "x_alpha", "r_alpha2", "mu", "omega_h_ratio") if t.has(k)]
    dim = [k for k in ("eps_ea", "eps_cg", "m_kg_m", "I_cg_kg_m") if t.has(k)]
    if nondim and dim:
        raise t.err(dim[0], f"mixes dimensional keys with Theodorsen's ({nondim[0]}); use one set")
    zeta_y = t.number("zeta_y", 0.0, check=_NONNEG)
    zeta_a = t.number("zeta_alpha", 0.0, check=_NONNEG)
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
        b = t.number("b_m", 1.0, check=_POS, what="half chord")
        w_a = t.frequency("alpha", required=False)
        w_a = 1.0 if w_a is None else w_a
        rho = t.number("rho_kg_m3", 1.0, check=_POS)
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
        sec, _ = _wrap(t, keymap, typical_section, **p, b=b, omega_alpha=w_a, rho=rho)
        from dataclasses import replace

        sec = replace(sec, zeta_y=zeta_y, zeta_alpha=zeta_a)
        return sec, p
    kw = dict(
        b=t.number("b_m", required=True, check=_POS, what="half chord [m]"),
        eps_ea=t.number("eps_ea", required=True, check=_CHORD, what="elastic axis ε_ea"),
        eps_cg=t.number("eps_cg", required=True, check=_CHORD, what="centre of gravity ε_cg"),
        m=t.number("m_kg_m", required=True, check=_POS, what="mass per span [kg/m]"),
        I_cg=t.number("I_cg_kg_m", required=True, check=_NONNEG, what="inertia [kg m]"),
        omega_y=t.frequency("y"),
        omega_alpha=t.frequency("alpha"),
        zeta_y=zeta_y,
        zeta_alpha=zeta_a,
        rho=t.number("rho_kg_m3", 1.225, check=_POS, what="air density [kg/m³]"),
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
    return _wrap(t, keymap, Section, **kw), None


_SHAPE_TYPES = ("hinged", "cubic", "polynomial", "sampled")


def _read_shape(t):
    kind = t.string("type", choices=_SHAPE_TYPES, required=True)
    km = {
        "eps_hp": "eps_hp",
        "coeffs": "coeffs",
        "eps": "eps",
        "values": "values",
        "unit": "unit",
        "angle_deg": "angle_deg",
        "eps[0]": "eps",
    }
    if kind == "hinged":
        eps_hp = t.number("eps_hp", required=True, check=_CHORD, what="hinge")
        unit = t.string("unit", "rad", choices=("rad", "deg"))
        t.finish(("type", "eps_hp", "unit"), 'type = "hinged"')
        return _wrap(t, km, hinged_flap, eps_hp, unit)
    if kind == "cubic":
        eps_hp = t.number("eps_hp", 0.8, check=_CHORD, what="hinge")
        ang = t.number("angle_deg", 1.0, what="hinge-to-TE angle per unit β")
        t.finish(("type", "eps_hp", "angle_deg"), 'type = "cubic"')
        return _wrap(t, km, cubic_flap, eps_hp, ang)
    if kind == "polynomial":
        eps_hp = t.number("eps_hp", required=True, check=_CHORD, what="hinge")
        coeffs = t.numbers("coeffs", what="an array of numbers c_0, c_1, ... (c_0 = 0)")
        unit = t.string("unit", "rad")
        t.finish(("type", "eps_hp", "coeffs", "unit"), 'type = "polynomial"')
        return _wrap(t, km, PolynomialShape, eps_hp, coeffs, unit)
    eps = t.numbers("eps", what="an array of chordwise points from the hinge to 1")
    values = t.numbers("values", what="an array of ū = u/b at the points eps")
    unit = t.string("unit", "user")
    t.finish(("type", "eps", "values", "unit"), 'type = "sampled" (the hinge is eps[0])')
    return _wrap(t, km, SampledShape, eps, values, unit)


def _read_mass_distribution(t, shape, b):
    if t.has("eps") or t.has("density_kg_m2"):
        e = np.array(t.numbers("eps", what="chordwise points of the density"))
        r = np.array(t.numbers("density_kg_m2", what="densities ρ2D [kg/m²] at eps"))
        t.finish()
        if e.size != r.size or e.size < 2 or np.any(np.diff(e) <= 0):
            raise t.err("eps", "eps and density_kg_m2 must have equal length >= 2, eps increasing")
        if e[0] > shape.eps_hp or e[-1] < 1.0:
            raise t.err("eps", f"must cover the flap [{shape.eps_hp:g}, 1]")
        if np.any(r < 0):
            raise t.err("density_kg_m2", "must be >= 0")
        return lambda x: np.interp(x, e, r)
    mass = t.number("mass_kg_m", required=True, check=_POS, what="flap mass [kg/m]")
    rh = t.number("ratio_hinge", 1.0, check=_NONNEG)
    rt = t.number("ratio_te", 1.0, check=_NONNEG)
    t.finish()
    km = {"ratio_hinge": "ratio_hinge", "ratio_te": "ratio_te"}
    return _wrap(t, km, Flap.linear_density, mass, b, shape.eps_hp, rh, rt)


def _read_flap(t, section, nondim):
    st = t.sub("shape")
    if st is None:
        raise t.err(
            "shape",
            "missing: add a [flap.shape] table with type = "
            + " | ".join(f'"{s}"' for s in _SHAPE_TYPES),
            has_value=False,
        )
    shape = _read_shape(st)
    zeta = t.number("zeta_fl", 0.0, check=_NONNEG)
    if t.has("omega_beta_ratio"):
        if nondim is None:
            raise t.err(
                "omega_beta_ratio",
                "needs a [section] in Theodorsen's parameters; give f_fl_Hz or omega_fl_rad_s",
            )
        w_fl = t.number("omega_beta_ratio", check=_NONNEG) * section.omega_alpha
    else:
        w_fl = t.frequency("fl", what=" (or omega_beta_ratio with Theodorsen's section)")
    md = t.sub("mass_distribution")
    direct = [k for k in ("m_mod_kg_m", "Ins_kg_m", "Ims_kg_m") if t.has(k)]
    theo = [k for k in ("x_beta", "r_beta2") if t.has(k)]
    given = [g for g in (md and ["mass_distribution"], direct, theo) if g]
    if len(given) != 1:
        raise t.err(
            None if not given else given[1][0],
            "give the flap inertia one way: m_mod_kg_m, Ins_kg_m, Ims_kg_m; or a "
            "[flap.mass_distribution]; or x_beta, r_beta2 (Theodorsen section)",
            has_value=False,
        )
    if md is not None:
        rho2d = _read_mass_distribution(md, shape, section.b)
        t.finish()
        return _wrap(
            t,
            {"omega_fl": "f_fl_Hz", "zeta_fl": "zeta_fl"},
            Flap.from_mass_distribution,
            shape,
            section.b,
            w_fl,
            rho2d,
            zeta,
        )
    if theo:
        if nondim is None:
            raise t.err(theo[0], "x_beta, r_beta2 need a [section] in Theodorsen's parameters")
        if shape.polynomial() is None or tuple(shape.polynomial()) != (0.0, -1.0):
            raise t.err(
                "shape",
                'x_beta, r_beta2 need [flap.shape] type = "hinged", unit = "rad"',
                has_value=False,
            )
        x_beta = t.number("x_beta", 0.0)
        r_beta2 = t.number("r_beta2", required=True, check=_POS)
        t.finish()
        _, flap = _wrap(
            t,
            {"r_beta2": "r_beta2"},
            typical_section,
            **nondim,
            c=shape.eps_hp,
            x_beta=x_beta,
            r_beta2=r_beta2,
            omega_beta_ratio=w_fl / section.omega_alpha,
            b=section.b,
            omega_alpha=section.omega_alpha,
            rho=section.rho,
        )
        return flap.replace(omega_fl=w_fl, zeta_fl=zeta)
    kw = dict(
        shape=shape,
        omega_fl=w_fl,
        m_mod=t.number("m_mod_kg_m", required=True, check=_POS, what="modal mass [kg m]"),
        Ins=t.number("Ins_kg_m", required=True, what="∫ū ρ2D dε [kg/m]"),
        Ims=t.number("Ims_kg_m", required=True, what="∫ū ρ2D ε dε [kg/m]"),
        zeta_fl=zeta,
    )
    t.finish()
    return _wrap(
        t,
        {"m_mod": "m_mod_kg_m", "Ins": "Ins_kg_m", "Ims": "Ims_kg_m", "omega_fl": "f_fl_Hz"},
        Flap,
        **kw,
    )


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
        return _wrap(
            t, {"A": "A", "b": "b", "sum": "A", "every": "b"}, IndicialSet, A, b, name
        ), acc
    names = tuple(NAMED_INDICIAL) + tuple(_INDICIAL_ALIASES)
    name = t.string("indicial", "riso_b1_18", choices=names)
    t.finish()
    return NAMED_INDICIAL[_INDICIAL_ALIASES.get(name, name)], acc


_CONTROLLERS = ("none", "heave_pd", "angle_of_attack", "pressure_difference")


def _read_drive(t, nf):
    """The controller's ``flap`` field: a mode index (``flap``) or weights (``flap_weights``)."""
    if t.has("flap") and t.has("flap_weights"):
        raise t.err(
            "flap_weights",
            "give either flap (the index of one mode) or flap_weights (one weight per mode), "
            "not both",
        )
    modes = f"{nf} flap mode{'s' if nf != 1 else ''} ([flap] tables in order, 0-based)"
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
    if isinstance(j, bool) or not isinstance(j, int) or not 0 <= j < nf:
        last = f"0..{nf - 1}" if nf > 1 else "0"
        raise t.err("flap", f"must be the index of one of the {modes}: an integer {last}")
    return j


def _read_controller(t, modes):
    if t is None:
        return None
    kind = t.string("type", choices=_CONTROLLERS, required=True)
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
        from .sensors import constant_pressure_point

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
            "eps_p", required=True, check=_CHORD, what='sensor position, or "constant_pressure"'
        )
    t.finish(keys + ("A_dp", "eps_p"), 'type = "pressure_difference"')
    return PressureDifference(A, e, flap=drive)


def _tables(src, data, name):
    """``[name]`` or ``[[name]]`` as a list of :class:`_Table`, and whether it is an array.

    The ``k``-th table of an array is named ``name[k]`` in messages (0-based, as the
    ``flap`` index of a controller).
    """
    v = data[name]
    if not isinstance(v, list):
        return [_Table(src, name, v)], False
    if not v or not all(isinstance(d, dict) for d in v):
        raise src.error("", name, f"must be a [{name}] table or [[{name}]] tables", v)
    return [_Table(src, f"{name}[{k}]", d) for k, d in enumerate(v)], True


#: ``[flap_couplings]`` keys: (file key, Flaps field, unit, the mode's own term, definite).
_COUPLINGS = (
    ("mass_kg_m", "mass", "kg m per unit β²", "m_mod", True),
    ("damping_kg_m_s", "damping", "kg m/s per unit β²", "c_fl", False),
    ("stiffness_kg_m_s2", "stiffness", "kg m/s² per unit β²", "k_fl", False),
)


def _read_flaps(src, data, section, nondim):
    """The model's flap (``None``, a :class:`Flap` or :class:`Flaps`) and its modes."""
    if "flap" not in data:
        if "flap_couplings" in data:
            raise src.error(
                "flap_couplings", None, "needs [[flap]] tables (no [flap] is the rigid airfoil)"
            )
        return None, ()
    tables, _ = _tables(src, data, "flap")
    modes = tuple(_read_flap(t, section, nondim) for t in tables)
    if "flap_couplings" not in data:
        return (modes[0] if len(modes) == 1 else Flaps(modes)), modes
    ct = _Table(src, "flap_couplings", data["flap_couplings"])
    n, mats = len(modes), {}
    for key, name, unit, own, definite in _COUPLINGS:
        mats[name] = m = ct.matrix(key, n, f"numbers [{unit}]")
        if m is None or not definite:  # damping and stiffness: any symmetric coupling
            continue
        total = np.diag([getattr(f, own) for f in modes]) + np.asarray(m)
        low = float(np.linalg.eigvalsh(total).min())
        if definite and low <= 0:
            raise ct.err(
                key,
                f"diag(m_mod) + {key}, the modal mass matrix, must be positive definite; "
                f"its smallest eigenvalue is {low:.6g}",
            )
    ct.finish()
    keymap = {"mass": "mass_kg_m", "damping": "damping_kg_m_s", "stiffness": "stiffness_kg_m_s2"}
    return _wrap(ct, keymap, Flaps, modes, **mats), modes


def _read_actuator(at, nf):
    """``t_half_s``: one number for every actuator, or an array of one per flap mode."""
    if not (at.has("t_half_s") and isinstance(at.data["t_half_s"], list)):
        t_half = at.number("t_half_s", 0.0, check=_NONNEG, what="actuator half time [s]")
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
    """
    try:
        import tomllib
    except ModuleNotFoundError:  # pragma: no cover - Python 3.10
        try:
            import tomli as tomllib
        except ModuleNotFoundError:
            raise ImportError(
                "reading section files on Python 3.10 needs tomli: pip install tomli"
            ) from None
    src = _Src(str(path), text)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        m = re.search(r"line (\d+)", str(exc))
        where = f"{path}:{m.group(1)}" if m else str(path)
        raise SectionFileError(
            f"{where}: not valid TOML: {exc}", path=str(path), line=int(m.group(1)) if m else None
        ) from None
    top = _Table(src, "", data)
    for k, v in data.items():
        if isinstance(v, (dict, list)) and k not in _TABLES and not (k == "name"):
            raise src.error(k, None, f"unknown table; allowed: {', '.join(_TABLES)}")
    name = top.string("name", "")
    top.integer("format", 1, minimum=1)
    for k in _TABLES:
        top.used.add(k)
    top.finish(allowed=("name", "format") + _TABLES)
    if "section" not in data:
        raise src.error("section", None, "missing: every file needs a [section] table")
    section, nondim = _read_section(_Table(src, "section", data["section"]))
    flap, modes = _read_flaps(src, data, section, nondim)
    ind, acc = _read_aero(
        _Table(src, "aerodynamics", data["aerodynamics"]) if "aerodynamics" in data else None
    )
    ctrl, ctrl_tables = None, []
    if "controller" in data:
        ctrl_tables, array = _tables(src, data, "controller")
        keymap = {
            "A_y": "A_y_per_m",
            "B_y": "B_y_s_per_m",
            "A_alpha": "A_alpha",
            "eps_ctrl": "eps_ctrl",
            "A_dp": "A_dp",
            "eps_p": "eps_p",
            "flap": "flap",
        }
        ctrls = [_wrap(t, keymap, _read_controller, t, modes) for t in ctrl_tables]
        # a sensor on a singular point of the shapes is refused here, at its own table
        plain = None
        for t, c in zip(ctrl_tables, ctrls):
            if isinstance(c, PressureDifference):
                plain = plain or Model(section, flap, indicial=ind, acceleration_terms=acc)
                _wrap(t, {"eps_p": "eps_p", "pressure": "eps_p"}, plain.pressure_at, c.eps_p)
        if array:
            ctrl = tuple(c for c in ctrls if c is not None) or None
        else:
            ctrl = ctrls[0]
    t_half = 0.0
    if "actuator" in data:
        t_half = _read_actuator(_Table(src, "actuator", data["actuator"]), len(modes))
    U_range, n = None, 200
    if "sweep" in data:
        sw = _Table(src, "sweep", data["sweep"])
        lo = sw.number("U_min_m_s", None, check=_POS, what="lowest speed [m/s]")
        hi = sw.number("U_max_m_s", None, check=_POS, what="highest speed [m/s]")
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
    model_table = ctrl_tables[0] if len(ctrl_tables) == 1 else top
    model = _wrap(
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
    SectionFileError
        (a ``ValueError``) naming the file, line, table, key, value and what is allowed.
    """
    path = os.fspath(path)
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


# ============================================================================ writing
def _toml(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"cannot write the non-finite number {v!r}")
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
        items.insert(1, ("flap", int(c.flap)))
    return items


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
    case = case_or_model if isinstance(case_or_model, Case) else None
    model = case.model if case else case_or_model
    if not isinstance(model, Model):
        raise TypeError(f"expected a Case or a Model, got {type(case_or_model).__name__}")
    s = model.section
    out = ["# aeroservo section file (docs/theory.md §1-§6, §12); written by dump_case", ""]
    if model.name:
        out += [f"name = {_toml(model.name)}", ""]

    def table(name, items, comments=None, array=False):
        out.append(f"[[{name}]]" if array else f"[{name}]")
        for k, v in items:
            note = (comments or {}).get(k)
            text = _matrix_text(v) if k in _MATRIX_KEYS else _toml(v)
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
            "omega_y_rad_s": f"{s.omega_y / _TWO_PI:.6g} Hz",
            "omega_alpha_rad_s": f"{s.omega_alpha / _TWO_PI:.6g} Hz",
        },
    )
    several = isinstance(model.flap, Flaps)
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
            {"omega_fl_rad_s": f"{f.omega_fl / _TWO_PI:.6g} Hz"},
            array=several,
        )
        table("flap.shape", _shape_lines(f.shape, sample))
    if several:
        items = [
            (key, getattr(model.flap, name))
            for key, name, *_ in _COUPLINGS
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
    """
    from .._io import atomic_write

    atomic_write(path, dumps_case(case_or_model, sample=sample))


# ============================================================================ examples
def _data_dir():
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data")


def examples() -> tuple:
    """Names of the shipped example section files (``example_path(name)`` opens one)."""
    return tuple(sorted(f[:-5] for f in os.listdir(_data_dir()) if f.endswith(".toml")))


def example_path(name) -> str:
    """Path of a shipped example section file, by name (see :func:`examples`).

    Parameters
    ----------
    name : str
        One of :func:`examples` (``.toml`` may be added).

    Returns
    -------
    str
    """
    if not isinstance(name, str):
        raise TypeError(f"name must be a string, got {type(name).__name__}")
    stem = name[:-5] if name.endswith(".toml") else name
    if stem not in examples():
        raise ValueError(f"example {name!r} unknown; choose one of {', '.join(examples())}")
    return os.path.join(_data_dir(), stem + ".toml")


def template() -> str:
    """The commented template ``aeroservo init`` writes (the reference section, Δp at -0.8)."""
    with open(example_path("reference_dp_08"), encoding="utf-8") as fh:
        return fh.read()
