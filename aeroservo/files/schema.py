"""The section-file schema: its tables, the keys each may hold, and the :class:`Case` a file
describes.

The file format is documented key by key in ``docs/files.md`` (generated from this module).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import plain
from ..model.aerodynamics import FLAT_PLATE, JONES, QUASI_STEADY, RISO_B1_18
from ..model.descriptor import Model

__all__ = ["Case", "Key", "KEYS", "NAMED_INDICIAL", "TABLES"]

#: Indicial sets by their file name.
NAMED_INDICIAL = {
    "riso_b1_18": RISO_B1_18,
    "flat_plate": FLAT_PLATE,
    "jones": JONES,
    "quasi_steady": QUASI_STEADY,
}
#: Other names of the indicial sets accepted in a file.
INDICIAL_ALIASES = {"b1-18": "riso_b1_18", "b1_18": "riso_b1_18"}
#: The tables of a section file, in the order they are read.
TABLES = ("section", "flap", "flap_couplings", "aerodynamics", "controller", "actuator", "sweep")
MATRIX_KEYS = ("mass_kg_m", "damping_kg_m_s", "stiffness_kg_m_s2")
SHAPE_TYPES = ("hinged", "cubic", "polynomial", "sampled")
CONTROLLERS = ("none", "heave_pd", "angle_of_attack", "pressure_difference")
#: ``[flap_couplings]`` keys: (file key, Flaps field, unit, the mode's own term, definite).
COUPLINGS = (
    ("mass_kg_m", "mass", "kg m per unit β²", "m_mod", True),
    ("damping_kg_m_s", "damping", "kg m/s per unit β²", "c_fl", False),
    ("stiffness_kg_m_s2", "stiffness", "kg m/s² per unit β²", "k_fl", False),
)


@dataclass(frozen=True)
class Key:
    """One key of a section file, as the key table of ``docs/files.md`` shows it.

    Attributes
    ----------
    table : str
        ``"section"``, ``"flap.shape"``, ... (``""``: the top level).
    name : str
        The key (its unit is in its name: ``b_m``, ``f_y_Hz``).
    type : str
        What TOML value it takes.
    unit : str
        SI unit (``"-"``: a pure number).
    default : str
        Its value when absent, ``"required"``, or when it is needed.
    allowed : str
        The values accepted.
    meaning : str
        What it is (docs/theory.md symbols).
    """

    table: str
    name: str
    type: str
    unit: str
    default: str
    allowed: str
    meaning: str


_NUM, _INT, _STR, _BOOL, _ARR = "number", "integer", "string", "boolean", "array of numbers"
_CH = "-1 < ε < 1"
_THEO = "Theodorsen set: all of b_m, the pitch frequency and rho_kg_m3, or none of them"
_SHAPE_UNIT = (
    "only a label: what β = 1 means, shown in tables; it changes no number (the shape's "
    "values are per unit β as given)"
)


def _keys(table, *rows):
    return tuple(Key(table, *r) for r in rows)


#: Every key of a section file, table by table (the reader refuses any other key).
KEYS = (
    _keys(
        "",
        ("name", _STR, "-", '""', "any text", "label of the model in tables and figures"),
        ("format", _INT, "-", "1", ">= 1", "file format version"),
    )
    + _keys(
        "section",
        ("b_m", _NUM, "m", "required; " + _THEO, "> 0", "half chord b"),
        ("eps_ea", _NUM, "-", "required (dimensional set)", _CH, "elastic axis ε_ea"),
        ("eps_cg", _NUM, "-", "required (dimensional set)", _CH, "centre of gravity ε_cg"),
        (
            "m_kg_m",
            _NUM,
            "kg/m",
            "required (dimensional set)",
            "> 0",
            "mass per span, flap included",
        ),
        (
            "I_cg_kg_m",
            _NUM,
            "kg m",
            "required (dimensional set)",
            ">= 0",
            "pitch inertia per span about the centre of gravity",
        ),
        (
            "f_y_Hz",
            _NUM,
            "Hz",
            "this or omega_y_rad_s (dimensional set)",
            ">= 0",
            "heave natural frequency",
        ),
        (
            "omega_y_rad_s",
            _NUM,
            "rad/s",
            "this or f_y_Hz (dimensional set)",
            ">= 0",
            "heave natural frequency ω_y",
        ),
        (
            "f_alpha_Hz",
            _NUM,
            "Hz",
            "this or omega_alpha_rad_s; " + _THEO,
            ">= 0",
            "pitch natural frequency",
        ),
        (
            "omega_alpha_rad_s",
            _NUM,
            "rad/s",
            "this or f_alpha_Hz; " + _THEO,
            ">= 0",
            "pitch natural frequency ω_α",
        ),
        ("zeta_y", _NUM, "-", "0", ">= 0", "heave damping ratio"),
        ("zeta_alpha", _NUM, "-", "0", ">= 0", "pitch damping ratio"),
        ("rho_kg_m3", _NUM, "kg/m³", "1.225; " + _THEO, "> 0", "air density ρ"),
        (
            "a",
            _NUM,
            "-",
            "required (Theodorsen set)",
            _CH,
            "elastic axis, half chords aft of mid-chord (§9)",
        ),
        (
            "x_alpha",
            _NUM,
            "-",
            "required (Theodorsen set)",
            "-1 < a + x_alpha < 1",
            "static unbalance S_α/(m b)",
        ),
        (
            "r_alpha2",
            _NUM,
            "-",
            "required (Theodorsen set)",
            "> x_alpha²",
            "gyration radius squared I_α/(m b²)",
        ),
        ("mu", _NUM, "-", "required (Theodorsen set)", "> 0", "mass ratio m/(π ρ b²)"),
        (
            "omega_h_ratio",
            _NUM,
            "-",
            "required (Theodorsen set)",
            ">= 0",
            "frequency ratio ω_h/ω_α",
        ),
    )
    + _keys(
        "flap",
        (
            "f_fl_Hz",
            _NUM,
            "Hz",
            "one of f_fl_Hz, omega_fl_rad_s, omega_beta_ratio",
            ">= 0",
            "flap natural frequency",
        ),
        (
            "omega_fl_rad_s",
            _NUM,
            "rad/s",
            "one of f_fl_Hz, omega_fl_rad_s, omega_beta_ratio",
            ">= 0",
            "flap natural frequency ω_fl",
        ),
        (
            "omega_beta_ratio",
            _NUM,
            "-",
            "one of f_fl_Hz, omega_fl_rad_s, omega_beta_ratio",
            ">= 0; Theodorsen [section]",
            "ω_β/ω_α",
        ),
        ("zeta_fl", _NUM, "-", "0", ">= 0", "flap damping ratio"),
        (
            "m_mod_kg_m",
            _NUM,
            "kg m per unit β²",
            "required, or a [flap.mass_distribution], or x_beta, r_beta2",
            "> 0",
            "modal mass ∫ū² ρ2D b² dε (§3)",
        ),
        (
            "Ins_kg_m",
            _NUM,
            "kg/m per unit β",
            "with m_mod_kg_m",
            "any; the flap no heavier than the section",
            "∫ū ρ2D b dε",
        ),
        ("Ims_kg_m", _NUM, "kg/m per unit β", "with m_mod_kg_m", "any", "∫ū ρ2D ε b dε"),
        (
            "x_beta",
            _NUM,
            "-",
            "0 (with r_beta2)",
            "any; Theodorsen [section], hinged shape in rad",
            "flap unbalance S_β/(m b) about the hinge",
        ),
        ("r_beta2", _NUM, "-", "required with x_beta", "> 0", "I_β/(m b²) about the hinge"),
        ("shape", "table", "-", "required", "a [flap.shape]", "the mode shape ū = u/b per unit β"),
        (
            "mass_distribution",
            "table",
            "-",
            "none",
            "a [flap.mass_distribution]",
            "chordwise density giving m_mod, Ins, Ims",
        ),
    )
    + _keys(
        "flap.shape",
        ("type", _STR, "-", "required", "hinged | cubic | polynomial | sampled", "kind of shape"),
        (
            "eps_hp",
            _NUM,
            "-",
            "required; cubic: 0.8",
            _CH,
            "hinge point ε_hp (hinged, cubic, polynomial)",
        ),
        (
            "unit",
            _STR,
            "-",
            'hinged, polynomial: "rad"; sampled: "user"',
            'hinged: "rad" | "deg"; else any text',
            'hinged: "deg" makes β degrees (scales the shape); polynomial, sampled: ' + _SHAPE_UNIT,
        ),
        (
            "angle_deg",
            _NUM,
            "deg per unit β",
            "1.0 (cubic)",
            "0 < |value| < 90",
            "hinge-to-trailing-edge angle per unit β (T.59)",
        ),
        (
            "coeffs",
            _ARR,
            "1/(unit of β)",
            "required (polynomial)",
            "c_0 = 0, at least 2",
            "ū = Σ c_k (ε - ε_hp)^k",
        ),
        (
            "eps",
            _ARR,
            "-",
            "required (sampled)",
            "increasing, eps[0] the hinge, last 1",
            "chordwise points",
        ),
        (
            "values",
            _ARR,
            "1/(unit of β)",
            "required (sampled)",
            "values[0] = 0, one per eps",
            "ū at eps (cubic spline between)",
        ),
    )
    + _keys(
        "flap.mass_distribution",
        (
            "mass_kg_m",
            _NUM,
            "kg/m",
            "required (linear density)",
            "> 0; <= the section's m_kg_m",
            "flap mass per span",
        ),
        ("ratio_hinge", _NUM, "-", "1.0", ">= 0", "density at the hinge / mean (linear, (T.60))"),
        ("ratio_te", _NUM, "-", "1.0", ">= 0", "density at the trailing edge / mean"),
        (
            "eps",
            _ARR,
            "-",
            "required (sampled density)",
            "increasing, covering [eps_hp, 1]",
            "chordwise points of the density",
        ),
        (
            "density_kg_m2",
            _ARR,
            "kg/m²",
            "required with eps",
            ">= 0, one per eps",
            "ρ2D at eps (linear between)",
        ),
    )
    + _keys(
        "flap_couplings",
        *[
            (
                key,
                "n × n array of numbers",
                unit,
                "zeros",
                "symmetric" + ("; diag(m_mod) + it positive definite" if definite else ""),
                f"mode-mode coupling added to diag({own}) (T.110)-(T.111)",
            )
            for key, _, unit, own, definite in COUPLINGS
        ],
    )
    + _keys(
        "aerodynamics",
        (
            "indicial",
            _STR,
            "-",
            '"riso_b1_18"',
            "riso_b1_18 (b1-18, b1_18) | flat_plate | jones | quasi_steady",
            "indicial (lag) set of C(k) (§2)",
        ),
        ("A", _ARR, "-", "none (or indicial)", "with b", "lag amplitudes A_i"),
        ("b", _ARR, "-", "none (or indicial)", "> 0, one per A", "lag rates b_i"),
        ("name", _STR, "-", '"user"', "any text", "label of the lag set given by A, b"),
        (
            "acceleration_terms",
            _BOOL,
            "-",
            "true",
            "true | false",
            "keep the non-circulatory acceleration terms",
        ),
    )
    + _keys(
        "controller",
        (
            "type",
            _STR,
            "-",
            "required",
            "none | heave_pd | angle_of_attack | pressure_difference",
            "built-in controller (§4)",
        ),
        (
            "flap",
            _INT,
            "-",
            "1",
            "1 .. (flap modes)",
            "the flap mode it drives, from 1 (1: the first [[flap]] table)",
        ),
        (
            "flap_weights",
            _ARR,
            "-",
            "none (or flap)",
            "one per flap mode, not all 0",
            "β_set,j = w_j β_set",
        ),
        ("A_y_per_m", _NUM, "unit of β per m", "required (heave_pd)", "any", "heave gain"),
        ("B_y_s_per_m", _NUM, "unit of β s per m", "required (heave_pd)", "any", "heave-rate gain"),
        ("A_alpha", _NUM, "-", "required (angle_of_attack)", "any", "angle-of-attack gain"),
        (
            "eps_ctrl",
            _NUM,
            "-",
            "required (angle_of_attack)",
            "any",
            "vane position, half chords from mid-chord",
        ),
        ("A_dp", _NUM, "-", "required (pressure_difference)", "any", "pressure-difference gain"),
        (
            "eps_p",
            "number or string",
            "-",
            "required (pressure_difference)",
            _CH + ' | "constant_pressure"',
            "pressure sensor point ((T.58) for constant_pressure)",
        ),
    )
    + _keys(
        "actuator",
        (
            "t_half_s",
            "number or " + _ARR,
            "s",
            "0",
            ">= 0; an array: one per flap mode",
            "actuator half time (0: no lag)",
        ),
    )
    + _keys(
        "sweep",
        ("U_min_m_s", _NUM, "m/s", "the analysis' default; both or neither", "> 0", "lowest speed"),
        (
            "U_max_m_s",
            _NUM,
            "m/s",
            "the analysis' default; both or neither",
            "> U_min_m_s",
            "highest speed",
        ),
        ("n", _INT, "-", "200", ">= 3", "speeds of the sweep grid"),
    )
)

#: Every key a table may hold (which ones are used depends on the variant).
ALLOWED = {
    t: {k.name for k in KEYS if k.table == t} for t in dict.fromkeys(k.table for k in KEYS) if t
}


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
                raise ValueError(f"U_range={plain(self.U_range)} must be 0 < U_min < U_max [m/s]")
            object.__setattr__(self, "U_range", (lo, hi))
        if isinstance(self.n, bool) or int(self.n) != self.n or self.n < 3:
            raise ValueError(f"n={plain(self.n)} must be an integer >= 3 (speeds of the sweep)")
        object.__setattr__(self, "n", int(self.n))
