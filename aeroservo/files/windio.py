"""windIO turbine ontology (IEA Wind Task 37) blades read with ``windio`` into a
:class:`~aeroservo.model.rotor.BladeData`.

The YAML is loaded by ``windIO.load_yaml`` (the ontology's own loader; ``pip install windio``
or the ``rotor`` extra). From ``components.blade`` the reader takes the reference axis
(its ``z`` as the span), ``outer_shape`` (chord, twist in degrees, ``section_offset_y``) and
``structure.elastic_properties`` (the 6×6 ``stiffness_matrix`` and the ``inertia_matrix``);
from ``components.hub`` the diameter and from ``control`` the rated rotor speed [rpm].

The 6×6 matrix is reduced to the model's three stiffnesses by its compliance
``S = K⁻¹``: ``EI = 1/S₄₄``, ``1/S₅₅`` and ``GJ = 1/S₆₆`` are the stiffnesses under a pure
moment with every other strain free, so the tension-centre offsets and the axial couplings
are accounted for; the flap-edge and bending-torsion elastic couplings ``S₄₅``, ``S₄₆``,
``S₅₆`` are dropped, and a blade whose normalised coupling exceeds ``max_coupling`` is
refused (docs/rotor.md §6).
"""

from __future__ import annotations

import functools
import math
import pathlib

import numpy as np

from ..model.beam import BeamTable, beam_modes
from ..model.rotor import BladeData

__all__ = ["read_windio_blade"]


def _load(path):
    st = path.stat()
    return _load_cached(str(path.resolve()), st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=4)
def _load_cached(path, mtime_ns, size):
    """The parsed YAML, kept for a file unchanged since (the parse takes seconds); the
    reader never modifies it."""
    try:
        import windIO
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "reading windIO files needs windio: pip install windio (or pip install 'aeroservo[rotor]')"
        ) from exc
    return windIO.load_yaml(path)


def _get(d, keys, path):
    cur = d
    for i, k in enumerate(keys):
        if not isinstance(cur, dict) or k not in cur:
            raise ValueError(f"{path}: windIO key {'.'.join(keys[: i + 1])} is missing")
        cur = cur[k]
    return cur


def _curve(node, grid):
    return np.interp(grid, np.asarray(node["grid"], float), np.asarray(node["values"], float))


def _compliance(km, n):
    """Per station of the stiffness grid: EI_44, EI_55, GJ and the normalised couplings."""
    out = np.zeros((n, 6))
    for i in range(n):
        K = np.zeros((6, 6))
        for a in range(6):
            for b in range(a, 6):
                v = km.get(f"K{a + 1}{b + 1}")
                if v is not None:
                    K[a, b] = K[b, a] = float(v[i])
        S = np.linalg.inv(K)
        d = np.sqrt(np.diag(S))
        out[i] = [
            1 / S[3, 3],
            1 / S[4, 4],
            1 / S[5, 5],
            S[3, 4] / (d[3] * d[4]),
            S[3, 5] / (d[3] * d[5]),
            S[4, 5] / (d[4] * d[5]),
        ]
    return out


def _auto_axes(grid, K44, K55, ival, notes):
    """``'swapped'`` where the data are physical only with ``K55`` flapwise and ``cm_y``
    chordwise (the edgewise stiffness above the flapwise one outboard, the larger cg offset
    along ``y``), else ``'schema'``; the choice is recorded in ``notes``."""
    out = grid >= 0.2
    swapped = np.mean(K44[out] > K55[out]) > 0.5 and np.median(np.abs(ival["cm_y"])) > np.median(
        np.abs(ival["cm_x"])
    )
    if swapped:
        notes.append(
            "axes: the data are physical only with K55 flapwise and cm_y chordwise (K44 > K55 "
            "outboard, |cm_y| > |cm_x|), the opposite of the schema's text; read that way"
        )
    return "swapped" if swapped else "schema"


def _damping(table, ep, axes, notes):
    """``{kind: ζ}`` of each kind's first mode from the stiffness-proportional ``mu`` of the
    file (``ζ = mu ω/2``), or ``{}`` where it gives none; recorded in ``notes``."""
    mu = np.asarray(ep.get("structural_damping", {}).get("mu", [0.0] * 6), float)
    if not np.any(mu > 0):
        notes.append("damping: the file gives none (mu = 0)")
        return {}
    damping = {}
    bm = beam_modes(table, 40, n_modes=8, edgewise=True)
    for kind, k in (
        ("flap", 3 if axes == "schema" else 4),
        ("edge", 4 if axes == "schema" else 3),
        ("torsion", 5),
    ):
        w = [f for f, n in zip(bm.frequencies, bm.names) if n.endswith(kind)]
        if w:
            damping[kind] = 0.5 * mu[k] * w[0]
    notes.append(
        f"damping: stiffness-proportional mu = {mu.tolist()} as zeta = mu omega/2 of each kind's 1st mode"
    )
    return damping


def read_windio_blade(path, *, axes="auto", max_coupling=0.3, name=None) -> BladeData:
    """A blade from a windIO turbine YAML.

    Parameters
    ----------
    path : str or path
        The turbine YAML (e.g. ``IEA-15-240-RWT.yaml`` as ``windio`` ships it).
    axes : {'auto', 'schema', 'swapped'}
        Which section axis is flapwise. ``'schema'``: as the ontology's text says, ``K44``
        flapwise and ``cm_x`` chordwise; ``'swapped'``: ``K55`` flapwise and ``cm_y``
        chordwise; ``'auto'``: ``'swapped'`` when the data are only physical that way (the
        edgewise stiffness above the flapwise one at most stations and the larger cg offset
        along ``y``), as in the IEA-15 and IEA-22 files of windio 2.1.
    max_coupling : float
        Largest normalised bending-torsion coupling ``|S_i6| / sqrt(S_ii S_66)`` accepted
        (these couplings are dropped).
    name : str, optional

    Returns
    -------
    BladeData
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise ValueError(f"windIO file {str(path)!r} does not exist")
    if axes not in ("auto", "schema", "swapped"):
        raise ValueError(f"axes={axes!r} must be 'auto', 'schema' or 'swapped'")
    d = _load(path)
    blade = _get(d, ["components", "blade"], path)
    shape = _get(blade, ["outer_shape"], path)
    ep = _get(blade, ["structure", "elastic_properties"], path)
    im, km = _get(ep, ["inertia_matrix"], path), _get(ep, ["stiffness_matrix"], path)
    gi, gk = np.asarray(im["grid"], float), np.asarray(km["grid"], float)
    grid = np.union1d(gi, gk)
    comp = _compliance(km, gk.size)
    K44, K55, GJ = (np.interp(grid, gk, comp[:, j]) for j in range(3))
    ival = {k: np.interp(grid, gi, np.asarray(im[k], float)) for k in ("mass", "cm_x", "cm_y")}
    ival.update({k: np.interp(grid, gi, np.asarray(im[k], float)) for k in ("i_edge", "i_flap")})
    notes = []
    if axes == "auto":
        axes = _auto_axes(grid, K44, K55, ival, notes)
    EIf, EIe, cm = (K44, K55, ival["cm_x"]) if axes == "schema" else (K55, K44, ival["cm_y"])
    worst = np.abs(comp[:, 3:]).max(axis=0)
    if max(worst[1], worst[2]) > max_coupling:
        j = int(np.argmax(np.abs(comp[:, 4:]).max(axis=1)))
        raise ValueError(
            f"{path}: bending-torsion coupling {np.abs(comp[j, 4:]).max():.3f} at span {gk[j]:g} "
            f"exceeds max_coupling={max_coupling}; the model has no elastic bend-twist coupling"
        )
    notes.append(
        f"6x6 reduced by its compliance; dropped couplings (max over span): flap-edge "
        f"{worst[0]:.3f}, bending-torsion {max(worst[1], worst[2]):.3f}"
    )
    z = _curve(_get(blade, ["reference_axis", "z"], path), grid)
    chord = _curve(shape["chord"], grid)
    x_ref = _curve(shape["section_offset_y"], grid) / chord
    mass = ival["mass"]
    # the cg offset is along the chord, aft positive; inertias about the cg
    x_cg = x_ref + cm / chord
    i_edge = ival["i_edge"] + mass * cm**2
    I_ea = ival["i_edge"] + ival["i_flap"] + mass * cm**2
    notes += [
        "elastic axis at the reference (pitch) axis; tension and shear centre offsets not modelled",
        "inertias i_edge, i_flap taken about the centre of mass; I_ea = i_edge + i_flap + m d^2",
        "span: the reference axis z; prebend and sweep ignored (straight blade)",
    ]
    hub = float(_get(d, ["components", "hub", "diameter"], path)) / 2
    table = BeamTable(
        r=z - z[0],
        chord=chord,
        twist=np.radians(_curve(shape["twist"], grid)),
        mass=mass,
        I_ea=I_ea,
        EI_flap=EIf,
        GJ=GJ,
        x_ea=x_ref,
        x_cg=x_cg,
        EI_edge=EIe,
        I_edge=i_edge,
        hub_radius=hub,
    )
    rated = d.get("control", {}).get("rated_rotor_speed")
    damping = _damping(table, ep, axes, notes)
    return BladeData(
        table=table,
        rated_speed=None if rated is None else float(rated) * math.pi / 30,
        damping=damping,
        notes=tuple(notes),
        source=str(path),
        name=name or path.stem,
    )
