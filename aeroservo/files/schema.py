"""The section-file schema: its tables, the keys each may hold, and the :class:`Case` a file
describes.

The file format is documented key by key in ``docs/files.md`` (generated from this module).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..model.aerodynamics import FLAT_PLATE, JONES, QUASI_STEADY, RISO_B1_18
from ..model.descriptor import Model

__all__ = ["Case", "NAMED_INDICIAL", "TABLES"]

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

#: Every key a table may hold (which ones are used depends on the variant).
ALLOWED = {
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
