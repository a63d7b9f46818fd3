"""Cantilever beam finite elements for wings and rotating blades (docs/rotor.md §1-§3).

A straight beam along the span coordinate ``r`` carries flap bending ``w`` (positive up,
the section's heave), optionally edge bending ``v`` (in the plane of rotation, positive
towards the leading edge) and torsion ``θ`` (nose up, the section's pitch).  Bending uses
cubic Hermite elements (nodal ``w, w'`` and ``v, v'``), torsion linear elements (nodal
``θ``); the mass matrix is consistent, the properties are linear between the stations of
the table and integrated with 4-point Gauss quadrature.  The root ``r[0]`` is clamped, the
tip free.

Energies (docs/rotor.md eq. (R1)-(R4)), with the section angle ``φ = twist + pitch`` and
the cg a distance ``d = b (ε_cg - ε_ea)`` aft of the elastic axis::

    T = ½ ∫ m (ẇ - d cosφ θ̇)² + m (v̇ + d sinφ θ̇)² + I_cg θ̇² dr
    U = ½ ∫ EI_flap κ_n² + EI_edge κ_t² + GJ θ'² dr
      + ½ ∫ T_c (w'² + v'²) dr - ½ Ω² ∫ m v² + 2 m d sinφ v θ dr
      + ½ Ω² ∫ (I_edge - I_flat) cos2φ θ² dr - Ω² ∫ x m d θ (w' cosφ - v' sinφ) dr

with the curvatures normal and along the chord ``κ_n = w'' cosφ - v'' sinφ``,
``κ_t = w'' sinφ + v'' cosφ``, the centrifugal tension ``T_c(r) = Ω² ∫_r^R m x ds`` and
``x`` the distance from the rotation axis.  The matrices are therefore
``M``, ``K = K0 + Ω² K2`` (exact in Ω; the linearized Coriolis matrix of a straight,
axially rigid blade without precone is zero, docs/rotor.md §2).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from .._checks import check_int, check_nonnegative, check_real, check_scalar
from .._io import ResultMixin
from ..errors import plain

__all__ = [
    "BeamTable",
    "BeamMatrices",
    "BeamModes",
    "beam_matrices",
    "beam_modes",
    "uniform_modes",
    "ordinal",
]

#: Gauss-Legendre points and weights on [0, 1] (exact for polynomials of degree 7).
_GX, _GW = np.polynomial.legendre.leggauss(4)
_GX, _GW = 0.5 * (_GX + 1.0), 0.5 * _GW

_REQUIRED = ("r", "chord", "twist", "mass", "I_ea", "EI_flap", "GJ", "x_ea", "x_cg")


def _array(name, value, n=None):
    arr = np.array(check_real(name, value), dtype=float, ndmin=1)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array of stations, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite at every station, got {plain(arr)}")
    if n is not None and arr.size != n:
        raise ValueError(f"{name} has {arr.size} stations, r has {n}: give one value per station")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class BeamTable:
    """Spanwise stations of a straight cantilever beam, SI units.

    Parameters
    ----------
    r : array_like
        Span coordinate of the stations [m], strictly increasing; ``r[0]`` is the clamped
        root of the elastic beam.
    chord, twist : array_like
        Chord [m] (> 0) and twist [rad] (nose up positive).
    mass : array_like
        Mass per length [kg/m] (> 0).
    I_ea : array_like
        Torsional mass moment of inertia per length about the elastic axis [kg m] (> 0),
        including ``m d²``.
    EI_flap, GJ : array_like
        Flapwise bending and torsion stiffness [N m²] (> 0).
    x_ea, x_cg : array_like
        Elastic axis and centre of gravity as fractions of the chord from the leading edge.
    EI_edge : array_like, optional
        Edgewise bending stiffness [N m²] (> 0); needed for ``edgewise=True``.
    I_edge : array_like, optional
        The part of ``I_ea`` from the mass spread along the chord [kg m] (``∫ η² dm``,
        ``0 <= I_edge <= I_ea``); it sets the centrifugal (propeller) moment in torsion.
        ``None``: ``I_edge = I_ea`` (the thin-section limit, docs/rotor.md §2).
    hub_radius : float
        Distance of the root ``r[0]`` from the rotation axis [m] (a wing: 0); a station's
        radius is ``hub_radius + r - r[0]`` (:attr:`radius`).
    """

    r: np.ndarray
    chord: np.ndarray
    twist: np.ndarray
    mass: np.ndarray
    I_ea: np.ndarray
    EI_flap: np.ndarray
    GJ: np.ndarray
    x_ea: np.ndarray
    x_cg: np.ndarray
    EI_edge: np.ndarray | None = None
    I_edge: np.ndarray | None = None
    hub_radius: float = 0.0

    def __post_init__(self):
        r = _array("r", self.r)
        if r.size < 2:
            raise ValueError(f"r needs at least 2 stations (root and tip), got {r.size}")
        if np.any(np.diff(r) <= 0):
            raise ValueError(f"r must be strictly increasing, got {plain(r)}")
        object.__setattr__(self, "r", r)
        for name in _REQUIRED[1:]:
            object.__setattr__(self, name, _array(name, getattr(self, name), r.size))
        for name in ("EI_edge", "I_edge"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _array(name, getattr(self, name), r.size))
        for name in ("chord", "mass", "I_ea", "EI_flap", "GJ") + (
            ("EI_edge",) if self.EI_edge is not None else ()
        ):
            arr = getattr(self, name)
            if np.any(arr <= 0):
                raise ValueError(f"{name} must be > 0 at every station, got {plain(arr)}")
        if self.I_edge is not None and (
            np.any(self.I_edge < 0) or np.any(self.I_edge > self.I_ea * (1 + 1e-12))
        ):
            raise ValueError(
                f"I_edge must lie in [0, I_ea] at every station, got {plain(self.I_edge)}"
            )
        for name in ("x_ea", "x_cg"):
            arr = getattr(self, name)
            if np.any(arr < -1) or np.any(arr > 2):
                raise ValueError(
                    f"{name} is a fraction of the chord from the leading edge; "
                    f"got {plain(arr)}, allowed -1 <= {name} <= 2"
                )
        d = self.offset
        if np.any(self.I_ea < self.mass * d**2 * (1 - 1e-9)):
            raise ValueError(
                "I_ea must include m d² (inertia about the elastic axis): "
                f"I_ea={plain(self.I_ea)} < m d²={plain(self.mass * d**2)}"
            )
        hub = check_nonnegative("hub_radius", float(check_scalar("hub_radius", self.hub_radius)))
        object.__setattr__(self, "hub_radius", float(hub))

    @property
    def length(self) -> float:
        """Length of the elastic beam ``r[-1] - r[0]`` [m]."""
        return float(self.r[-1] - self.r[0])

    @property
    def radius(self) -> np.ndarray:
        """Distance of each station from the rotation axis [m]."""
        return self.hub_radius + self.r - self.r[0]

    @property
    def offset(self) -> np.ndarray:
        """cg offset aft of the elastic axis ``d = b (ε_cg - ε_ea) = c (x_cg - x_ea)`` [m]."""
        return self.chord * (self.x_cg - self.x_ea)

    def replace(self, **changes) -> BeamTable:
        """A new table with ``changes`` applied (validated again)."""
        return dataclasses.replace(self, **changes)

    def _columns(self) -> tuple:
        return tuple(
            c for c in _REQUIRED[1:] + ("EI_edge", "I_edge") if getattr(self, c) is not None
        )

    def at(self, r) -> dict:
        """Every column interpolated linearly at stations ``r`` (dict of arrays).

        Parameters
        ----------
        r : array_like
            Span stations [m].
        """
        r = np.atleast_1d(np.asarray(r, dtype=float))
        return {c: np.interp(r, self.r, getattr(self, c)) for c in self._columns()}

    def is_uniform(self) -> bool:
        """Whether every column but the twist is the same at every station."""
        return all(np.ptp(getattr(self, c)) == 0 for c in self._columns() if c != "twist")

    @classmethod
    def uniform(
        cls,
        length,
        *,
        chord,
        mass,
        I_ea,
        EI_flap,
        GJ,
        x_ea=0.5,
        x_cg=None,
        twist=0.0,
        EI_edge=None,
        I_edge=None,
        hub_radius=0.0,
    ) -> BeamTable:
        """A uniform beam of ``length`` [m] from its constant properties (two stations)."""
        x_cg = x_ea if x_cg is None else x_cg
        two = lambda v: None if v is None else np.full(2, float(v))
        return cls(
            r=np.array([0.0, float(length)]),
            chord=two(chord),
            twist=two(twist),
            mass=two(mass),
            I_ea=two(I_ea),
            EI_flap=two(EI_flap),
            GJ=two(GJ),
            x_ea=two(x_ea),
            x_cg=two(x_cg),
            EI_edge=two(EI_edge),
            I_edge=two(I_edge),
            hub_radius=hub_radius,
        )


# ---------------------------------------------------------------------------------------
# element shape functions at the Gauss points (element length h, ξ in [0, 1])


def _hermite(h):
    """Hermite cubic values, slopes and curvatures, each (ne, ng, 4) for dofs (u1, u1', u2, u2')."""
    x = _GX[None, :] * np.ones((h.size, 1))
    h = h[:, None] * np.ones((1, _GX.size))
    N = np.stack(
        [
            1 - 3 * x**2 + 2 * x**3,
            h * (x - 2 * x**2 + x**3),
            3 * x**2 - 2 * x**3,
            h * (x**3 - x**2),
        ],
        axis=-1,
    )
    dN = np.stack(
        [(6 * x**2 - 6 * x) / h, 1 - 4 * x + 3 * x**2, (6 * x - 6 * x**2) / h, 3 * x**2 - 2 * x],
        axis=-1,
    )
    d2N = np.stack(
        [(12 * x - 6) / h**2, (6 * x - 4) / h, (6 - 12 * x) / h**2, (6 * x - 2) / h], axis=-1
    )
    return N, dN, d2N


def _linear(h):
    """Linear values and slopes, each (ne, ng, 2)."""
    x = _GX[None, :] * np.ones((h.size, 1))
    N = np.stack([1 - x, x], axis=-1)
    dN = np.stack([-np.ones_like(x), np.ones_like(x)], axis=-1) / h[:, None, None]
    return N, dN


@dataclass(frozen=True)
class BeamMatrices:
    """Clamped beam matrices ``M q̈ + Ω G q̇ + (K0 + Ω² K2) q = 0`` (docs/rotor.md eq. (R5)).

    Attributes
    ----------
    nodes : ndarray
        Node coordinates ``r`` [m] (the root included).
    fields : tuple of str
        Nodal dofs per node in order, ``('w', 'dw', 'theta')`` or
        ``('w', 'dw', 'v', 'dv', 'theta')``.
    M, G, K0, K2 : ndarray (n, n)
        Mass, Coriolis (per unit Ω; zero for a straight blade, docs/rotor.md §2), elastic
        stiffness and centrifugal stiffness per unit Ω² on the free dofs (root removed).
    pitch : float
        Blade pitch [rad] in the section angle ``φ = twist + pitch``.
    """

    nodes: np.ndarray
    fields: tuple
    M: np.ndarray
    G: np.ndarray
    K0: np.ndarray
    K2: np.ndarray
    pitch: float = 0.0

    def stiffness(self, rotor_speed=0.0) -> np.ndarray:
        """``K0 + Ω² K2`` at the rotor speed Ω.

        Parameters
        ----------
        rotor_speed : float
            Ω [rad/s].
        """
        return self.K0 + float(rotor_speed) ** 2 * self.K2

    def field_rows(self, name) -> np.ndarray:
        """Indices of the free dofs of one nodal field (node 1 to the tip).

        Parameters
        ----------
        name : str
            One of :attr:`fields`.
        """
        nd = len(self.fields)
        k = self.fields.index(name)
        return np.arange(self.nodes.size - 1) * nd + k


def _properties(table, xg, pitch):
    """Linearly interpolated properties at the Gauss points ``xg`` (ne, ng)."""
    interp = lambda a: np.interp(xg, table.r, a)
    p = {n: interp(getattr(table, n)) for n in ("chord", "twist", "mass", "I_ea", "EI_flap", "GJ")}
    p["d"] = interp(table.offset)
    p["phi"] = p["twist"] + pitch
    p["EI_edge"] = interp(table.EI_edge) if table.EI_edge is not None else p["EI_flap"] * 0.0
    p["I_edge"] = interp(table.I_edge) if table.I_edge is not None else p["I_ea"]
    p["x"] = table.hub_radius + xg - table.r[0]
    return p


def _tension(table, xg):
    """Centrifugal tension per unit Ω², ``∫_x^R m(s) s ds`` at the points ``xg`` (docs/rotor.md
    eq. (R3)): Simpson's rule per station interval, exact for the piecewise-linear ``m``
    times the linear radius."""
    r, m = table.r, table.mass
    rad = lambda y: table.hub_radius + y - r[0]
    f = lambda y: np.interp(y, r, m) * rad(y)

    def simpson(a, b):
        return (b - a) / 6.0 * (f(a) + 4.0 * f(0.5 * (a + b)) + f(b))

    full = simpson(r[:-1], r[1:])
    tail = np.concatenate([np.cumsum(full[::-1])[::-1], [0.0]])  # ∫_{r_j}^{R}
    xs = xg.ravel()
    j = np.clip(np.searchsorted(r, xs, side="right") - 1, 0, r.size - 2)
    return (simpson(xs, r[j + 1]) + tail[j + 1]).reshape(xg.shape)


def _mesh(r, n_elements):
    """Nodes: ``n_elements`` equal elements on ``[r[0], r[-1]]`` with every station of ``r``
    added (a uniform node closer than 1 % of an element to a station gives way to it)."""
    uniform = np.linspace(r[0], r[-1], n_elements + 1)
    h = (r[-1] - r[0]) / n_elements
    near = np.min(np.abs(uniform[:, None] - r[None, :]), axis=1) < 0.01 * h
    return np.union1d(uniform[~near], r)


def beam_matrices(table, n_elements=40, pitch=0.0, edgewise=False) -> BeamMatrices:
    """Assemble the clamped beam's finite-element matrices (docs/rotor.md §3).

    Parameters
    ----------
    table : BeamTable
    n_elements : int
        Equal elements along ``r[0]..r[-1]`` (>= 1); the table's stations are added as
        nodes (:func:`_mesh`), so the piecewise-linear properties are integrated exactly.
    pitch : float
        Blade pitch [rad], added to the twist.
    edgewise : bool
        Include edge bending ``v`` (needs ``table.EI_edge``).

    Returns
    -------
    BeamMatrices
    """
    if not isinstance(table, BeamTable):
        raise TypeError(f"table must be a BeamTable, got {type(table).__name__}")
    ne = check_int("n_elements", n_elements, minimum=1)
    pitch = float(check_scalar("pitch", pitch))
    if not math.isfinite(pitch):
        raise ValueError(f"pitch must be finite [rad], got {plain(pitch)}")
    if edgewise and table.EI_edge is None:
        raise ValueError("edgewise=True needs the table's EI_edge (edgewise bending stiffness)")
    nodes = _mesh(table.r, ne)
    ne = nodes.size - 1
    h = np.diff(nodes)
    xg = nodes[:-1, None] + h[:, None] * _GX[None, :]
    wh = h[:, None] * _GW[None, :]
    p = _properties(table, xg, pitch)
    Tc = _tension(table, xg)
    fields = ("w", "dw", "v", "dv", "theta") if edgewise else ("w", "dw", "theta")
    nd = len(fields)
    nde = 2 * nd
    H, dH, d2H = _hermite(h)
    L, dL = _linear(h)

    def expand(local, slots):
        out = np.zeros(local.shape[:2] + (nde,))
        out[..., slots] = local
        return out

    iw = [fields.index("w"), fields.index("dw")]
    slot_w = [iw[0], iw[1], nd + iw[0], nd + iw[1]]
    it = fields.index("theta")
    slot_t = [it, nd + it]
    w, dw, d2w = (expand(a, slot_w) for a in (H, dH, d2H))
    th, dth = expand(L, slot_t), expand(dL, slot_t)
    zero = np.zeros_like(w)
    v = dv = d2v = zero
    if edgewise:
        iv = [fields.index("v"), fields.index("dv")]
        slot_v = [iv[0], iv[1], nd + iv[0], nd + iv[1]]
        v, dv, d2v = (expand(a, slot_v) for a in (H, dH, d2H))
    c, s = np.cos(p["phi"]), np.sin(p["phi"])
    if not edgewise:  # w out of the plane alone: EI_flap unless EI_edge is given
        c, s = np.ones_like(c), np.zeros_like(s)
    m, d = p["mass"], p["d"]

    def form(coef, a, b=None):
        if b is None:
            return np.einsum("eg,egi,egj->eij", coef * wh, a, a)
        x = np.einsum("eg,egi,egj->eij", coef * wh, a, b)
        return x + x.transpose(0, 2, 1)

    # kinetic energy: cg displacements w - d cosφ θ, v + d sinφ θ (eq. R1)
    Me = form(m, w) + form(p["I_ea"], th) + form(-m * d * c, w, th)
    if edgewise:
        Me = Me + form(m, v) + form(m * d * s, v, th)
    # elastic strain energy (eq. R2)
    kn = d2w * c[..., None] - d2v * s[..., None]
    kt = d2w * s[..., None] + d2v * c[..., None]
    K0e = form(p["EI_flap"], kn) + form(p["GJ"], dth)
    if edgewise:
        K0e = K0e + form(p["EI_edge"], kt)
    # centrifugal potential per unit Ω² (eqs. R3-R4)
    I_flat = p["I_ea"] - p["I_edge"]
    cos2 = np.cos(2 * p["phi"]) if edgewise else np.ones_like(c)
    K2e = form(Tc, dw) + form((p["I_edge"] - I_flat) * cos2, th) + form(-p["x"] * m * d * c, dw, th)
    if edgewise:
        K2e = K2e + form(Tc, dv) - form(m, v) - form(m * d * s, v, th)
        K2e = K2e + form(p["x"] * m * d * s, dv, th)
    n = nd * (ne + 1)
    idx = (np.arange(ne)[:, None] * nd + np.arange(nde)[None, :]).astype(int)
    mats = []
    for Ae in (Me, K0e, K2e):
        A = np.zeros((n, n))
        np.add.at(A, (idx[:, :, None], idx[:, None, :]), Ae)
        A = 0.5 * (A + A.T)
        mats.append(A[nd:, nd:])
    Mg, K0g, K2g = mats
    return BeamMatrices(
        nodes=nodes, fields=fields, M=Mg, G=np.zeros_like(Mg), K0=K0g, K2=K2g, pitch=pitch
    )


# ---------------------------------------------------------------------------------------
# modes


def ordinal(n: int) -> str:
    """The English ordinal of ``n``: ``1st``, ``2nd``, ``3rd``, ``4th``, ... ``11th``, ``21st``.

    Parameters
    ----------
    n : int
    """
    if 10 <= n % 100 <= 20:
        return f"{n}th"
    return f"{n}{ {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th') }"


def _kinds(mats, vectors):
    """Dominant kind per mode ('flap', 'edge', 'torsion') and the kinetic-energy fractions."""
    groups = {"flap": ("w", "dw"), "edge": ("v", "dv"), "torsion": ("theta",)}
    fractions = {}
    for kind, names in groups.items():
        rows = np.concatenate([mats.field_rows(f) for f in names if f in mats.fields] or [[]])
        rows = rows.astype(int)
        if rows.size == 0:
            continue
        Mb = mats.M[np.ix_(rows, rows)]
        fractions[kind] = np.einsum("im,ij,jm->m", vectors[rows], Mb, vectors[rows])
    total = sum(fractions.values())
    fractions = {k: f / total for k, f in fractions.items()}
    keys = list(fractions)
    stack = np.vstack([fractions[k] for k in keys])
    return [keys[i] for i in np.argmax(stack, axis=0)], fractions


def _names(kinds):
    count, names = {}, []
    for k in kinds:
        count[k] = count.get(k, 0) + 1
        names.append(f"{ordinal(count[k])} {k}")
    return names


def _hermite_at(nodes, u, du, r):
    """Cubic Hermite interpolation of nodal values ``u`` and slopes ``du`` at ``r``."""
    j = np.clip(np.searchsorted(nodes, r, side="right") - 1, 0, nodes.size - 2)
    h = nodes[j + 1] - nodes[j]
    x = ((r - nodes[j]) / h)[:, None]
    hh = h[:, None]
    return (
        (1 - 3 * x**2 + 2 * x**3) * u[j]
        + hh * (x - 2 * x**2 + x**3) * du[j]
        + (3 * x**2 - 2 * x**3) * u[j + 1]
        + hh * (x**3 - x**2) * du[j + 1]
    )


@dataclass
class BeamModes(ResultMixin):
    """Natural modes of the clamped beam (docs/rotor.md §3).

    Attributes
    ----------
    frequencies : ndarray
        Natural frequencies [rad/s], ascending (a negative value ``-sqrt(-λ)`` marks a
        statically unstable mode, ``λ < 0``).
    names : list of str
        ``'1st flap'``, ``'1st torsion'``, ``'1st edge'``, ... by the dominant kinetic energy.
    r : ndarray
        Node coordinates [m], the root included.
    shapes : dict
        ``'w'``, ``'dw'``, ``'theta'`` (and ``'v'``, ``'dv'`` with edge bending), each
        ``(n_nodes, n_modes)``, mass-normalised (modal mass identity, modal stiffness
        ``diag(ω²)``); the tip's dominant component is positive.
    energy : dict
        Kinetic-energy fraction of each mode in ``'flap'``, ``'torsion'`` (``'edge'``).
    rotor_speed, pitch : float
        Ω [rad/s] and pitch [rad] of the solution.
    vectors : ndarray
        Modal matrix on the free dofs of :attr:`matrices`.
    matrices : BeamMatrices
    """

    frequencies: np.ndarray
    names: list
    r: np.ndarray
    shapes: dict
    energy: dict
    rotor_speed: float
    pitch: float
    vectors: np.ndarray = field(repr=False)
    matrices: BeamMatrices = field(repr=False)

    def to_dict(self) -> dict:
        """Frequencies, names, nodes, shapes and energy fractions as JSON-ready data."""
        from .._io import to_jsonable

        keys = ("frequencies", "names", "r", "shapes", "energy", "rotor_speed", "pitch")
        return {k: to_jsonable(getattr(self, k)) for k in keys}

    def _table_rows(self) -> list:
        rows = []
        for i, (om, name) in enumerate(zip(self.frequencies, self.names)):
            row = {"mode": i + 1, "name": name, "omega_rad_s": float(om)}
            row["f_Hz"] = float(om) / (2 * math.pi)
            row.update({f"energy_{k}": float(v[i]) for k, v in self.energy.items()})
            rows.append(row)
        return rows

    def at(self, r) -> dict:
        """All shapes at span positions (Hermite for ``w``, ``dw``, ``v``; linear for θ).

        Parameters
        ----------
        r : array_like
            Span positions [m] on the beam.

        Returns
        -------
        dict
            ``'w'``, ``'dw'``, ``'theta'`` (``'v'``), each ``(len(r), n_modes)``.
        """
        r = np.atleast_1d(np.asarray(check_real("r", r), dtype=float))
        lo, hi = self.r[0], self.r[-1]
        if r.ndim != 1 or np.any(r < lo - 1e-12 * (hi - lo)) or np.any(r > hi * (1 + 1e-12)):
            raise ValueError(f"r must lie on the beam [{lo}, {hi}] m, got {plain(r)}")
        out = {"w": _hermite_at(self.r, self.shapes["w"], self.shapes["dw"], r)}
        out["theta"] = np.stack(
            [np.interp(r, self.r, self.shapes["theta"][:, k]) for k in range(len(self.names))],
            axis=1,
        )
        j = np.clip(np.searchsorted(self.r, r, side="right") - 1, 0, self.r.size - 2)
        x = ((r - self.r[j]) / (self.r[j + 1] - self.r[j]))[:, None]
        w, dw, h = self.shapes["w"], self.shapes["dw"], (self.r[j + 1] - self.r[j])[:, None]
        out["dw"] = (
            (6 * x**2 - 6 * x) / h * w[j]
            + (1 - 4 * x + 3 * x**2) * dw[j]
            + (6 * x - 6 * x**2) / h * w[j + 1]
            + (3 * x**2 - 2 * x) * dw[j + 1]
        )
        if "v" in self.shapes:
            out["v"] = _hermite_at(self.r, self.shapes["v"], self.shapes["dv"], r)
        return out

    def plot(self, ax=None, n_modes=None):
        """Mode shapes along the span (:func:`aeroservo.plotting.campbell.plot_beam_modes`).

        Parameters
        ----------
        ax : sequence of two axes, optional
        n_modes : int, optional
            The lowest modes drawn (default up to 6).
        """
        from ..plotting.campbell import plot_beam_modes

        return plot_beam_modes(self, ax=ax, n_modes=n_modes)


def _normalise_signs(shapes, names):
    """Make the tip value of each mode's dominant field positive."""
    key = {"flap": "w", "edge": "v", "torsion": "theta"}
    for k, name in enumerate(names):
        f = key[name.split()[1]]
        if shapes[f][-1, k] < 0:
            for arr in shapes.values():
                arr[:, k] *= -1
    return shapes


def beam_modes(
    table, n_elements=40, n_modes=None, rotor_speed=0.0, pitch=0.0, edgewise=False
) -> BeamModes:
    """Natural modes of the clamped beam (docs/rotor.md eq. (R6)), ``(K - ω² M) φ = 0``.

    Parameters
    ----------
    table : BeamTable
    n_elements : int
        Equal finite elements (>= 1), the table's stations added as nodes; 40 converge the
        first modes to about 1e-4 (torsion is the slowest, linear elements).
    n_modes : int or None
        Modes kept (lowest first); ``None`` keeps all.
    rotor_speed : float
        Ω [rad/s] (>= 0); the centrifugal stiffness enters as ``K0 + Ω² K2``.
    pitch : float
        Blade pitch [rad].
    edgewise : bool
        Include edge bending (needs ``table.EI_edge``).

    Returns
    -------
    BeamModes
    """
    Om = float(check_nonnegative("rotor_speed", check_scalar("rotor_speed", rotor_speed)))
    mats = beam_matrices(table, n_elements, pitch=pitch, edgewise=edgewise)
    n = mats.M.shape[0]
    if n_modes is not None:
        n_modes = check_int("n_modes", n_modes, minimum=1)
        if n_modes > n:
            raise ValueError(f"n_modes={n_modes} exceeds the {n} dofs of {n_elements} elements")
    subset = None if n_modes is None else [0, n_modes - 1]
    K = mats.stiffness(Om)
    lam, vec = scipy.linalg.eigh(K, mats.M, subset_by_index=subset)
    # Rayleigh quotients: eigenvalues to rounding whatever the tolerance of the subset driver
    vec = vec / np.sqrt(np.einsum("im,ij,jm->m", vec, mats.M, vec))
    lam = np.einsum("im,ij,jm->m", vec, K, vec)
    freqs = np.sign(lam) * np.sqrt(np.abs(lam))
    kinds, energy = _kinds(mats, vec)
    names = _names(kinds)
    nm = vec.shape[1]
    shapes = {}
    for f in mats.fields:
        arr = np.zeros((mats.nodes.size, nm))
        arr[1:] = vec[mats.field_rows(f)]
        shapes[f] = arr
    shapes = _normalise_signs(shapes, names)
    sign = np.ones(nm)
    for k in range(nm):  # the vectors follow the shapes' signs
        probe = {"flap": "w", "edge": "v", "torsion": "theta"}[kinds[k]]
        rows = mats.field_rows(probe)
        sign[k] = 1.0 if vec[rows[-1], k] * shapes[probe][-1, k] >= 0 else -1.0
    return BeamModes(
        frequencies=freqs,
        names=names,
        r=mats.nodes,
        shapes=shapes,
        energy=energy,
        rotor_speed=Om,
        pitch=mats.pitch,
        vectors=vec * sign,
        matrices=mats,
    )


# ---------------------------------------------------------------------------------------
# closed form


def _clamped_free_roots(n):
    """The first ``n`` roots ``β L`` of ``1 + cos βL cosh βL = 0``."""
    from scipy.optimize import brentq

    f = lambda x: math.cos(x) + 1.0 / math.cosh(x)  # (1 + cos cosh)/cosh, well scaled
    return np.array(
        [brentq(f, (k - 0.5) * math.pi - 0.8, (k - 0.5) * math.pi + 0.8) for k in range(1, n + 1)]
    )


def uniform_modes(length, mass, EI_flap, GJ, I_ea, n_modes=3) -> dict:
    """Closed-form natural frequencies of a uniform clamped-free beam, no coupling.

    Bending ``ω_n = (β_n L)² sqrt(EI / (m L⁴))`` with ``1 + cos βL cosh βL = 0``
    (``β L = 1.87510, 4.69409, 7.85476, ...``); torsion
    ``ω_n = (2n - 1) π/2 sqrt(GJ / (I_ea L²))`` (docs/rotor.md eq. (R7)).

    Parameters
    ----------
    length, mass, EI_flap, GJ, I_ea : float
        Length [m], mass per length [kg/m], stiffnesses [N m²], inertia [kg m].
    n_modes : int
        Frequencies of each kind.

    Returns
    -------
    dict
        ``'bending'``, ``'torsion'`` [rad/s] and ``'beta_L'``.
    """
    for name, val in (("length", length), ("mass", mass), ("EI_flap", EI_flap), ("GJ", GJ)):
        if not float(check_scalar(name, val)) > 0:
            raise ValueError(f"{name} must be > 0, got {plain(val)}")
    if not float(check_scalar("I_ea", I_ea)) > 0:
        raise ValueError(f"I_ea must be > 0, got {plain(I_ea)}")
    n = check_int("n_modes", n_modes, minimum=1)
    bl = _clamped_free_roots(n)
    L = float(length)
    bending = bl**2 * math.sqrt(EI_flap / (mass * L**4))
    k = np.arange(1, n + 1)
    torsion = (2 * k - 1) * math.pi / 2 * math.sqrt(GJ / (I_ea * L**2))
    return {"bending": bending, "torsion": torsion, "beta_L": bl}
