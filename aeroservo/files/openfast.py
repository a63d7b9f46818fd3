"""OpenFAST blade files read with ``openfast-io`` into a :class:`~aeroservo.model.rotor.BladeData`.

The ElastoDyn main and blade files are parsed by ``openfast_io.FAST_reader`` (the OpenFAST
project's own reader; ``pip install openfast-io``, or the ``rotor`` extra), never by a parser
of this package. ElastoDyn describes flap and edge bending only: no torsion, no chordwise
offsets, no chord. What the model needs beyond that is either given by the caller or taken
from the defaults below, and every default is written into :attr:`BladeData.notes`
(docs/rotor.md §6).
"""

from __future__ import annotations

import math
import pathlib

import numpy as np

from ..model.beam import BeamTable
from ..model.rotor import BladeData

__all__ = ["read_elastodyn"]

#: Torsion stiffness of an ElastoDyn blade when none is given, per unit flap stiffness: a
#: torsionally stiff blade (ElastoDyn has no torsion degree of freedom).
STIFF_TORSION = 100.0


def _reader():
    try:
        from openfast_io.FAST_reader import InputReader_OpenFAST
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "reading OpenFAST files needs openfast-io: pip install openfast-io "
            "(or pip install 'aeroservo[rotor]')"
        ) from exc
    return InputReader_OpenFAST()


def _station_values(name, value, n, default):
    if value is None:
        return np.full(n, float(default)) if np.ndim(default) == 0 else np.asarray(default, float)
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(
            f"{name} must be one value or {n} (one per ElastoDyn station), got {arr.shape}"
        )
    return arr


def _read_decks(path, blade):
    """The ElastoDyn main file's and the blade file's dictionaries (openfast-io) and the
    blade file's path."""
    r = _reader()
    r.FAST_directory = str(path.parent)
    try:
        r.read_ElastoDyn(str(path))
        ed = r.fst_vt["ElastoDyn"]
        bld = ed.get(f"BldFile{blade}")
        if not bld:
            raise ValueError(f"{path}: no BldFile({blade}) in the ElastoDyn main file")
        bpath = path.parent / str(bld).strip('"')
        r.read_ElastoDynBlade(str(bpath))
    except (IndexError, KeyError, TypeError, ValueError) as exc:
        raise ValueError(f"{path}: openfast-io could not read it as ElastoDyn: {exc}") from exc
    return ed, r.fst_vt["ElastoDynBlade"][0], bpath


def read_elastodyn(
    path, blade=1, *, chord=None, GJ=None, I_ea=None, x_ea=0.25, x_cg=None, name=None
) -> BladeData:
    """A blade from an OpenFAST ElastoDyn main file and its blade file.

    Parameters
    ----------
    path : str or path
        The ElastoDyn main ``.dat`` (it names the blade file, the hub and tip radii and the
        rotor speed).
    blade : int
        Which blade file, 1 to 3.
    chord : float or array_like, optional
        Chord at the ElastoDyn stations [m] (not in ElastoDyn; default 1 m, which has no
        effect without chordwise offsets).
    GJ : float or array_like, optional
        Torsion stiffness [N m²] (default ``STIFF_TORSION`` times the flap stiffness).
    I_ea : float or array_like, optional
        Torsional inertia [kg m] (default ``m (0.1 c)²``).
    x_ea, x_cg : float or array_like
        Elastic axis and cg as chord fractions from the leading edge (default both 0.25:
        no offset, as ElastoDyn assumes).
    name : str, optional

    Returns
    -------
    BladeData
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise ValueError(f"ElastoDyn file {str(path)!r} does not exist")
    if blade not in (1, 2, 3):
        raise ValueError(f"blade={blade!r} must be 1, 2 or 3")
    ed, b, bpath = _read_decks(path, blade)
    tip, hub = float(ed["TipRad"]), float(ed["HubRad"])
    length = tip - hub
    frac = np.asarray(b["BlFract"], dtype=float)
    n = frac.size
    mass = np.asarray(b["BMassDen"], float) * float(b["AdjBlMs"])
    EIf = np.asarray(b["FlpStff"], float) * float(b["AdjFlSt"])
    EIe = np.asarray(b["EdgStff"], float) * float(b["AdjEdSt"])
    c = _station_values("chord", chord, n, 1.0)
    notes = [
        f"ElastoDyn {bpath.name}: {n} stations, AdjBlMs={b['AdjBlMs']}, AdjFlSt={b['AdjFlSt']}, "
        f"AdjEdSt={b['AdjEdSt']} applied",
        "flap and edge stiffness taken about the principal axes at the structural twist StrcTwst",
    ]
    if chord is None:
        notes.append("chord: not in ElastoDyn, 1 m placeholder (no effect without offsets)")
    if GJ is None:
        notes.append(f"torsion stiffness: not in ElastoDyn, GJ = {STIFF_TORSION:g} EI_flap (stiff)")
    if I_ea is None:
        notes.append("torsional inertia: not in ElastoDyn, I_ea = m (0.1 c)^2")
    if x_cg is None:
        notes.append("chordwise offsets: not in ElastoDyn, cg on the elastic axis")
    pre = float(ed.get("PreCone(1)") or 0.0)
    if pre:
        notes.append(f"precone {pre:g} deg ignored (straight blade in the plane of rotation)")
    table = BeamTable(
        r=frac * length,
        chord=c,
        twist=np.radians(np.asarray(b["StrcTwst"], float)),
        mass=mass,
        I_ea=_station_values("I_ea", I_ea, n, mass * (0.1 * c) ** 2),
        EI_flap=EIf,
        GJ=_station_values("GJ", GJ, n, STIFF_TORSION * EIf),
        x_ea=_station_values("x_ea", x_ea, n, 0.25),
        x_cg=_station_values("x_cg", x_cg if x_cg is not None else x_ea, n, 0.25),
        EI_edge=EIe,
        hub_radius=hub,
    )
    rpm = float(ed.get("RotSpeed") or 0.0)
    notes.append(f"rated speed: ElastoDyn RotSpeed = {rpm:g} rpm")
    damping = {
        "flap": float(b["BldFlDmp1"]) / 100.0,
        "edge": float(b["BldEdDmp1"]) / 100.0,
    }
    notes.append(
        f"damping: BldFlDmp(1) = {b['BldFlDmp1']} % for every flap mode, BldEdDmp(1) = "
        f"{b['BldEdDmp1']} % for every edge mode, none in torsion"
    )
    return BladeData(
        table=table,
        rated_speed=rpm * math.pi / 30 if rpm > 0 else None,
        damping=damping,
        notes=tuple(notes),
        source=str(path),
        name=name or bpath.stem,
    )
