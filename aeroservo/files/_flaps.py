"""Reading the flap tables of a section file: ``[flap]`` (or ``[[flap]]``), its
``[flap.shape]`` and ``[flap.mass_distribution]``, and ``[flap_couplings]``."""

from __future__ import annotations

import numpy as np

from ..model.section import Flap, Flaps, least_flap_mass, typical_section
from ..model.shapes import PolynomialShape, SampledShape, cubic_flap, hinged_flap
from ._source import CHORD, NONNEG, POS, Table, wrap
from .schema import COUPLINGS, SHAPE_TYPES


def read_shape(t):
    kind = t.string("type", choices=SHAPE_TYPES, required=True)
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
        eps_hp = t.number("eps_hp", required=True, check=CHORD, what="hinge")
        unit = t.string("unit", "rad", choices=("rad", "deg"))
        t.finish(("type", "eps_hp", "unit"), 'type = "hinged"')
        return wrap(t, km, hinged_flap, eps_hp, unit)
    if kind == "cubic":
        eps_hp = t.number("eps_hp", 0.8, check=CHORD, what="hinge")
        ang = t.number("angle_deg", 1.0, what="hinge-to-TE angle per unit β")
        t.finish(("type", "eps_hp", "angle_deg"), 'type = "cubic"')
        return wrap(t, km, cubic_flap, eps_hp, ang)
    if kind == "polynomial":
        eps_hp = t.number("eps_hp", required=True, check=CHORD, what="hinge")
        coeffs = t.numbers("coeffs", what="an array of numbers c_0, c_1, ... (c_0 = 0)")
        unit = t.string("unit", "rad")
        t.finish(("type", "eps_hp", "coeffs", "unit"), 'type = "polynomial"')
        return wrap(t, km, PolynomialShape, eps_hp, coeffs, unit)
    eps = t.numbers("eps", what="an array of chordwise points from the hinge to 1")
    values = t.numbers("values", what="an array of ū = u/b at the points eps")
    unit = t.string("unit", "user")
    t.finish(("type", "eps", "values", "unit"), 'type = "sampled" (the hinge is eps[0])')
    return wrap(t, km, SampledShape, eps, values, unit)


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
        # the flap's mass b ∫ ρ2D dε over [eps_hp, 1], exact for the linear interpolant
        x = np.unique(np.concatenate(([shape.eps_hp, 1.0], e[(e > shape.eps_hp) & (e < 1.0)])))
        y = np.interp(x, e, r)
        mass = b * float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))
        return (lambda z: np.interp(z, e, r)), ("density_kg_m2", mass)
    mass = t.number("mass_kg_m", required=True, check=POS, what="flap mass [kg/m]")
    rh = t.number("ratio_hinge", 1.0, check=NONNEG)
    rt = t.number("ratio_te", 1.0, check=NONNEG)
    t.finish()
    km = {"ratio_hinge": "ratio_hinge", "ratio_te": "ratio_te"}
    return wrap(t, km, Flap.linear_density, mass, b, shape.eps_hp, rh, rt), ("mass_kg_m", mass)


def _read_flap(t, section, nondim):
    """One ``[flap]`` table as a :class:`Flap`, refused if it is heavier than the section."""
    flap, given = _read_flap_terms(t, section, nondim)
    m = section.m
    whole = f"the whole section ([section] m_kg_m = {m:.6g} kg/m, which includes the flap)"
    fix = "give the section's total mass, flap included, or a lighter flap"
    if given is not None:  # a mass distribution: the flap's mass itself
        md, (key, mass) = given
        if mass > m * (1.0 + 1e-12):
            raise md.err(key, f"the flap weighs {mass:.6g} kg/m, more than {whole}; {fix}")
        return flap
    least = least_flap_mass(flap, section.b)
    if least is not None and least[0] > m * (1.0 + 1e-9):
        mass, term, umax = least
        key = {"Ins": "Ins_kg_m", "Ims": "Ims_kg_m", "m_mod": "m_mod_kg_m"}[term]
        if not t.has(key):  # Theodorsen's x_beta, r_beta2 set the terms
            key = "r_beta2" if term == "m_mod" else "x_beta"
        raise t.err(
            key,
            f"a flap with {term} = {getattr(flap, term):.6g} and this shape (max |u/b| = "
            f"{umax:.4g} per unit β) weighs at least {mass:.6g} kg/m, more than {whole}; {fix}",
        )
    return flap


def _read_flap_terms(t, section, nondim):
    """The flap of a ``[flap]`` table and, with a mass distribution, ``(table, (key, mass))``."""
    st = t.sub("shape")
    if st is None:
        raise t.err(
            "shape",
            "missing: add a [flap.shape] table with type = "
            + " | ".join(f'"{s}"' for s in SHAPE_TYPES),
            has_value=False,
        )
    shape = read_shape(st)
    zeta = t.number("zeta_fl", 0.0, check=NONNEG)
    if t.has("omega_beta_ratio"):
        if nondim is None:
            raise t.err(
                "omega_beta_ratio",
                "needs a [section] in Theodorsen's parameters; give f_fl_Hz or omega_fl_rad_s",
            )
        w_fl = t.number("omega_beta_ratio", check=NONNEG) * section.omega_alpha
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
        rho2d, mass = _read_mass_distribution(md, shape, section.b)
        t.finish()
        flap = wrap(
            t,
            {"omega_fl": "f_fl_Hz", "zeta_fl": "zeta_fl"},
            Flap.from_mass_distribution,
            shape,
            section.b,
            w_fl,
            rho2d,
            zeta,
        )
        return flap, (md, mass)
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
        r_beta2 = t.number("r_beta2", required=True, check=POS)
        t.finish()
        _, flap = wrap(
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
        return flap.replace(omega_fl=w_fl, zeta_fl=zeta), None
    kw = dict(
        shape=shape,
        omega_fl=w_fl,
        m_mod=t.number("m_mod_kg_m", required=True, check=POS, what="modal mass [kg m]"),
        Ins=t.number("Ins_kg_m", required=True, what="∫ū ρ2D dε [kg/m]"),
        Ims=t.number("Ims_kg_m", required=True, what="∫ū ρ2D ε dε [kg/m]"),
        zeta_fl=zeta,
    )
    t.finish()
    keymap = {"m_mod": "m_mod_kg_m", "Ins": "Ins_kg_m", "Ims": "Ims_kg_m", "omega_fl": "f_fl_Hz"}
    return wrap(t, keymap, Flap, **kw), None


def tables(src, data, name):
    """``[name]`` or ``[[name]]`` as a list of :class:`Table`, and whether it is an array.

    The ``k``-th table of an array is named ``name[k]`` in messages, counted from 1 (as the
    ``flap`` index of a controller and the command line; docs/files.md).
    """
    v = data[name]
    if not isinstance(v, list):
        return [Table(src, name, v)], False
    if not v or not all(isinstance(d, dict) for d in v):
        raise src.error("", name, f"must be a [{name}] table or [[{name}]] tables", v)
    return [Table(src, f"{name}[{k}]", d) for k, d in enumerate(v, 1)], True


def read_flaps(src, data, section, nondim):
    """The model's flap (``None``, a :class:`Flap` or :class:`Flaps`) and its modes."""
    if "flap" not in data:
        if "flap_couplings" in data:
            raise src.error(
                "flap_couplings", None, "needs [[flap]] tables (no [flap] is the rigid airfoil)"
            )
        return None, ()
    tbls, _ = tables(src, data, "flap")
    modes = tuple(_read_flap(t, section, nondim) for t in tbls)
    if "flap_couplings" not in data:
        return (modes[0] if len(modes) == 1 else Flaps(modes)), modes
    ct = Table(src, "flap_couplings", data["flap_couplings"])
    n, mats = len(modes), {}
    for key, name, unit, own, definite in COUPLINGS:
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
    return wrap(ct, keymap, Flaps, modes, **mats), modes
