"""Spanwise description of a wing: modal basis, flap segments, strips (docs/wing.md §1-§3).

A straight cantilever along ``r`` (root ``r = 0``, tip ``r = L``) whose stations (chord,
chordwise elastic axis and centre of gravity, mass and torsional inertia per length) are a
:class:`~aeroservo.model.beam.BeamTable`.  The structure
enters through a :class:`ModalBasis` (shapes of bending ``w`` and twist ``θ`` along the span,
generalized mass and stiffness), given directly or built by :func:`uniform_modes`
(closed-form clamped-free modes of a uniform beam, a Rayleigh-Ritz basis).  The strips are
the quadrature of the spanwise integral ``Q_i = ∫ (L φ_w,i + M φ_θ,i) dr`` (docs/wing.md
(W.5)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from .._checks import check_int, check_nonnegative, check_positive, check_scalar
from ..errors import plain
from .beam import BeamTable
from .section import Flap, Flaps

__all__ = [
    "ModalBasis",
    "uniform_modes",
    "FlapSegment",
    "Strips",
    "strip_layout",
]


def _array(name, value, n=None):
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of numbers, got {plain(value)}") from None
    if a.ndim == 0 and n is not None:
        a = np.full(n, float(a))
    if a.ndim != 1 or (n is not None and a.size != n):
        want = f"{n} values (one per station)" if n else "a 1-D array"
        raise ValueError(f"{name} must be {want}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}={a.tolist()} must be finite")
    return a


@dataclass(frozen=True)
class ModalBasis:
    """Structural modes along the span: shapes, generalized mass, damping and stiffness.

    Parameters
    ----------
    r : array_like, shape (n_nodes,)
        Nodes of the shapes [m], increasing, covering the span.
    w, theta : array_like, shape (n_nodes, n_modes)
        Bending deflection (positive up) [m] and twist (nose up) [rad] per unit modal
        coordinate.
    mass, stiffness : array_like, shape (n_modes, n_modes)
        Generalized mass and stiffness (identity and ``diag(ω²)`` for mass-normalised
        modes); symmetric, mass positive definite.
    damping : array_like, optional
        Generalized damping (default zero).
    names : tuple of str
        One per mode, e.g. ``'bending 1'``, ``'torsion 1'`` (the state groups).
    shape_at : callable, optional
        ``shape_at(r) -> (w, theta)`` evaluating the shapes anywhere (the beam elements'
        own interpolation); default cubic splines through the nodes (:meth:`at`).
    """

    r: np.ndarray
    w: np.ndarray
    theta: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray | None = None
    names: tuple = ()
    shape_at: object = field(default=None, compare=False, repr=False)
    _splines: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        r = _array("r", self.r)
        if r.size < 2 or np.any(np.diff(r) <= 0):
            raise ValueError("r must hold at least 2 strictly increasing nodes")
        w = np.asarray(self.w, dtype=float)
        th = np.asarray(self.theta, dtype=float)
        if w.ndim == 1:
            w, th = w[:, None], th[:, None]
        if w.shape != th.shape or w.shape[0] != r.size:
            raise ValueError(
                f"w {w.shape} and theta {th.shape} must both be (n_nodes={r.size}, n_modes)"
            )
        n = w.shape[1]
        for name in ("mass", "stiffness", "damping"):
            v = getattr(self, name)
            a = np.zeros((n, n)) if v is None else np.asarray(v, dtype=float)
            if a.shape != (n, n) or not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be a finite ({n}, {n}) matrix, got {a.shape}")
            if not np.allclose(a, a.T, rtol=1e-10, atol=1e-12 * np.abs(a).max(initial=0)):
                raise ValueError(f"{name} must be symmetric")
            object.__setattr__(self, name, a)
        if np.any(np.linalg.eigvalsh(self.mass) <= 0):
            raise ValueError("mass must be positive definite")
        names = tuple(self.names) if self.names else tuple(f"mode {i + 1}" for i in range(n))
        if len(names) != n or not all(isinstance(s, str) for s in names):
            raise ValueError(f"names must be {n} strings, got {self.names!r}")
        for k, v in (("r", r), ("w", w), ("theta", th), ("names", names)):
            object.__setattr__(self, k, v)

    @property
    def n(self) -> int:
        """Number of modes."""
        return self.w.shape[1]

    def at(self, r):
        """``(w, theta)`` at stations ``r``, each of shape ``(len(r), n_modes)``.

        Parameters
        ----------
        r : array_like
            Span stations [m] within the nodes.
        """
        r = np.atleast_1d(np.asarray(r, dtype=float))
        if np.any(r < self.r[0] - 1e-12) or np.any(r > self.r[-1] + 1e-12):
            raise ValueError(f"stations {r.tolist()} must lie within the nodes' span")
        if self.shape_at is not None:
            w, th = self.shape_at(r)
            return np.asarray(w, dtype=float), np.asarray(th, dtype=float)
        if not self._splines:
            self._splines["w"] = CubicSpline(self.r, self.w, axis=0)
            self._splines["theta"] = CubicSpline(self.r, self.theta, axis=0)
        return self._splines["w"](r), self._splines["theta"](r)

    @classmethod
    def from_beam_modes(cls, modes) -> ModalBasis:
        """The modes of the beam finite elements (:func:`aeroservo.model.beam.beam_modes`):
        mass-normalised, ``K = diag(ω²)``, shapes by the elements' interpolation; names
        ``'bending n'`` (flap), ``'torsion n'``, ``'edge n'``.

        Parameters
        ----------
        modes : BeamModes
        """
        kinds = {"flap": "bending", "torsion": "torsion", "edge": "edge"}
        count, names = {}, []
        for nm in modes.names:
            kind = next((v for k, v in kinds.items() if k in nm), "mode")
            count[kind] = count.get(kind, 0) + 1
            names.append(f"{kind} {count[kind]}")
        r0 = float(modes.r[0])

        def shape_at(r):
            s = modes.at(np.asarray(r, dtype=float) + r0)
            return s["w"], s["theta"]

        n = len(modes.names)
        return cls(
            modes.r - r0,
            modes.shapes["w"],
            modes.shapes["theta"],
            np.eye(n),
            np.diag(np.asarray(modes.frequencies, dtype=float) ** 2),
            None,
            tuple(names),
            shape_at,
        )

    def frequencies(self) -> np.ndarray:
        """Natural frequencies of the basis [rad/s], ascending (``K v = ω² M v``)."""
        from scipy.linalg import eigh

        return np.sqrt(np.abs(eigh(self.stiffness, self.mass, eigvals_only=True)))

    def select(self, index) -> ModalBasis:
        """The basis restricted to some modes.

        Parameters
        ----------
        index : sequence of int
            The mode numbers kept, in order.
        """
        i = np.asarray(index, dtype=int)
        at = None
        if self.shape_at is not None:
            f = self.shape_at

            def at(r):
                w, th = f(r)
                return np.asarray(w)[:, i], np.asarray(th)[:, i]

        return ModalBasis(
            self.r,
            self.w[:, i],
            self.theta[:, i],
            self.mass[np.ix_(i, i)],
            self.stiffness[np.ix_(i, i)],
            self.damping[np.ix_(i, i)],
            tuple(self.names[j] for j in i),
            at,
        )


def _bending_roots(n):
    """``β_n L`` of a clamped-free beam, roots of ``1 + cos x cosh x = 0`` (docs/wing.md (W.3))."""
    out = []
    for j in range(1, n + 1):
        guess = (j - 0.5) * math.pi
        f = lambda x: math.cos(x) + 1.0 / math.cosh(x)  # noqa: E731  (same roots, bounded)
        out.append(brentq(f, guess - 1.0 if j == 1 else guess - 0.5, guess + 0.5, xtol=1e-15))
    return np.array(out)


def uniform_modes(table, n_bending=3, n_torsion=2, n_nodes=401, order=None) -> ModalBasis:
    """Closed-form clamped-free modes of a uniform beam as a Rayleigh-Ritz basis (docs/wing.md §2).

    Bending ``φ_w,n(r) = cosh βr - cos βr - σ_n (sinh βr - sin βr)`` with ``β_n L`` the roots of
    ``1 + cos βL cosh βL = 0`` (1.8751, 4.6941, ...) and torsion ``φ_θ,n = √2 sin((2n-1)πr/2L)``,
    each normalised to ``∫ φ² dr = L``.  The generalized mass has the inertial bend-twist
    coupling ``M_wθ = -m d ∫ φ_w φ_θ dr`` of the cg offset ``d = b (ε_cg - ε_ea)`` (W.4), so the
    basis' frequencies converge to the coupled beam's as modes are added.

    Parameters
    ----------
    table : BeamTable
        A uniform table (:meth:`~aeroservo.model.beam.BeamTable.is_uniform`).
    n_bending, n_torsion : int
        Number of bending and torsion modes.
    n_nodes : int
        Nodes of the stored shapes.
    order : sequence of int, optional
        Mode order; default sorted by the uncoupled frequency.
    """
    if not isinstance(table, BeamTable) or not table.is_uniform():
        raise ValueError("uniform_modes needs a uniform BeamTable (BeamTable.uniform)")
    nb = check_int("n_bending", n_bending, minimum=0)
    nt = check_int("n_torsion", n_torsion, minimum=0)
    if nb + nt == 0:
        raise ValueError("n_bending + n_torsion must be at least 1")
    n_nodes = check_int("n_nodes", n_nodes, minimum=11)
    L = table.length
    m, I_ea, EI, GJ = (float(getattr(table, c)[0]) for c in ("mass", "I_ea", "EI_flap", "GJ"))
    b = 0.5 * float(table.chord[0])
    d = b * 2.0 * (float(table.x_cg[0]) - float(table.x_ea[0]))  # b (ε_cg - ε_ea)

    def shapes(r):
        x = r / L
        W, T, om2, names = [], [], [], []
        for j, bl in enumerate(_bending_roots(nb)):
            sig = (math.sinh(bl) - math.sin(bl)) / (math.cosh(bl) + math.cos(bl))
            t = bl * x
            W.append(np.cosh(t) - np.cos(t) - sig * (np.sinh(t) - np.sin(t)))
            T.append(np.zeros_like(x))
            om2.append(EI * bl**4 / (m * L**4))
            names.append(f"bending {j + 1}")
        for j in range(nt):
            kap = (2 * j + 1) * math.pi / 2
            W.append(np.zeros_like(x))
            T.append(math.sqrt(2.0) * np.sin(kap * x))
            om2.append(GJ * kap**2 / (I_ea * L**2))
            names.append(f"torsion {j + 1}")
        return np.array(W).T, np.array(T).T, np.array(om2), names

    # ∫φ_w² = L for the clamped-free shape (classical identity), ∫φ_θ² = L: exact masses.
    xg, wg = np.polynomial.legendre.leggauss(200)
    rg = 0.5 * L * (xg + 1)
    Wg, Tg, om2, names = shapes(rg)
    wq = 0.5 * L * wg
    M = (
        m * (Wg.T * wq) @ Wg
        - m * d * ((Wg.T * wq) @ Tg + (Tg.T * wq) @ Wg)
        + I_ea * (Tg.T * wq) @ Tg
    )
    diag_mass = np.array([m * L] * nb + [I_ea * L] * nt)
    K = np.diag(om2 * diag_mass)
    idx = np.argsort(om2, kind="stable") if order is None else np.asarray(order, dtype=int)
    rn = np.linspace(0.0, L, n_nodes)
    Wn, Tn = shapes(rn)[:2]
    basis = ModalBasis(rn, Wn, Tn, 0.5 * (M + M.T), K, None, tuple(names))
    return basis.select(idx)


@dataclass(frozen=True)
class FlapSegment:
    """A flap over a span range, the same chordwise mode(s) along it (docs/wing.md §4).

    Parameters
    ----------
    r_start, r_end : float
        Span range [m], ``0 <= r_start < r_end <= L``.
    flap : Flap or Flaps
        Chordwise mode shape(s), frequency, damping and inertia terms per unit span (the
        section's :class:`~aeroservo.model.section.Flap`); the segment's coordinate ``β_j`` is
        the flap coordinate of every strip it covers.
    t_half : float
        Actuator half time [s] (0: no lag).
    name : str
    """

    r_start: float
    r_end: float
    flap: Flap | Flaps
    t_half: float = 0.0
    name: str = ""

    def __post_init__(self):
        for k in ("r_start", "r_end", "t_half"):
            check_scalar(k, getattr(self, k))
            object.__setattr__(self, k, float(getattr(self, k)))
        check_nonnegative("r_start", self.r_start)
        if not self.r_end > self.r_start:
            raise ValueError(f"r_end={self.r_end} must exceed r_start={self.r_start}")
        check_nonnegative("t_half", self.t_half)
        if not isinstance(self.flap, (Flap, Flaps)):
            raise TypeError(f"flap must be a Flap or Flaps, got {type(self.flap).__name__}")

    @property
    def nf(self) -> int:
        """Number of chordwise modes."""
        return self.flap.n if isinstance(self.flap, Flaps) else 1

    def replace(self, **changes) -> FlapSegment:
        """A copy with some fields changed (validated again)."""
        from dataclasses import replace

        return replace(self, **changes)


@dataclass(frozen=True)
class Strips:
    """Strip centres ``r`` [m], widths ``dr`` [m] and the flap segment of each (-1: none)."""

    r: np.ndarray
    dr: np.ndarray
    segment: np.ndarray

    @property
    def n(self) -> int:
        return self.r.size


STRIP_RULES = ("midpoint", "gauss")


def strip_layout(length, n_strips, segments=(), rule="gauss") -> Strips:
    """Strips over ``[0, L]`` whose edges include every flap segment's ends (docs/wing.md §3).

    The span is cut at the segment ends into panels; each panel gets strips in proportion to
    its length (at least one): ``'midpoint'`` equal strips at their centres (the classical
    strip theory, error ``O(n⁻²)``), ``'gauss'`` Gauss-Legendre points with their weights as
    widths (exact for polynomial integrands of degree ``2n - 1`` per panel).

    Parameters
    ----------
    length : float
        Semi-span [m].
    n_strips : int
        Number of strips over the span (before the per-panel rounding).
    segments : sequence of FlapSegment
    rule : str
        ``'gauss'`` or ``'midpoint'``.
    """
    check_positive("length", length)
    n_strips = check_int("n_strips", n_strips, minimum=1)
    if rule not in STRIP_RULES:
        raise ValueError(f"rule={rule!r} must be one of {STRIP_RULES}")
    cuts = [0.0, float(length)]
    for g in segments:
        if g.r_end > length * (1 + 1e-12):
            raise ValueError(f"flap segment r_end={g.r_end} lies beyond the tip r={length}")
        cuts += [g.r_start, min(g.r_end, length)]
    cuts = np.unique(np.round(cuts, 12))
    spans = np.diff(cuts)
    counts = np.maximum(1, np.round(n_strips * spans / length).astype(int))
    r, dr = [], []
    for a, h, k in zip(cuts[:-1], spans, counts):
        if rule == "midpoint":
            r.append(a + h * (np.arange(k) + 0.5) / k)
            dr.append(np.full(k, h / k))
        else:
            x, w = np.polynomial.legendre.leggauss(int(k))
            r.append(a + 0.5 * h * (x + 1))
            dr.append(0.5 * h * w)
    r, dr = np.concatenate(r), np.concatenate(dr)
    seg = np.full(r.size, -1)
    for j, g in enumerate(segments):
        inside = (r > g.r_start) & (r < g.r_end)
        if np.any(seg[inside] >= 0):
            raise ValueError(f"flap segment {j} overlaps another segment")
        seg[inside] = j
    return Strips(r, dr, seg)
