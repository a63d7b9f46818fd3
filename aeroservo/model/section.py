"""The blade section and its flap: geometry, mass, stiffness (docs/theory.md §1, §2, §6).

All quantities are per unit span, SI units: lengths in m, masses in kg/m, inertias in
kg m (= kg m²/m), frequencies in rad/s.  Chordwise positions are ``ε = x/b`` with the
origin at mid-chord (``-1`` leading edge, ``+1`` trailing edge).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import (
    check_finite,
    check_in_open_interval,
    check_int,
    check_nonnegative,
    check_positive,
    check_scalar,
)
from ..errors import plain
from .shapes import ModeShape, hinged_flap

__all__ = ["Section", "Flap", "Flaps", "typical_section", "least_flap_mass"]


@dataclass(frozen=True)
class Section:
    """Rigid airfoil section with heave and pitch springs (paper eqs. P.1-P.8).

    Parameters
    ----------
    b : float
        Half chord [m].
    eps_ea, eps_cg : float
        Elastic axis and centre of gravity in half chords from mid-chord, inside (-1, 1).
    m : float
        Total mass per span ``m_tot`` [kg/m], flap included.
    I_cg : float
        Pitch inertia about the centre of gravity [kg m].
    omega_y, omega_alpha : float
        Uncoupled heave and pitch natural frequencies [rad/s].
    zeta_y, zeta_alpha : float
        Viscous damping ratios; ``c = 2 ζ ω × (the DOF's own mass or inertia)``.
    rho : float
        Air density [kg/m³].

    Notes
    -----
    Derived (docs/theory.md §2): ``S_α = m b (ε_cg - ε_ea)``, ``I_ea = I_cg + m b² (ε_cg - ε_ea)²``,
    ``k_y = m ω_y²``, ``k_α = I_ea ω_α²``, ``c_y = 2 ζ_y ω_y m``, ``c_α = 2 ζ_α ω_α I_ea``.
    """

    b: float
    eps_ea: float
    eps_cg: float
    m: float
    I_cg: float
    omega_y: float
    omega_alpha: float
    zeta_y: float = 0.0
    zeta_alpha: float = 0.0
    rho: float = 1.225

    def __post_init__(self):
        for name in ("b", "eps_ea", "eps_cg", "m", "I_cg", "omega_y", "omega_alpha"):
            check_scalar(name, getattr(self, name))
        for name in ("zeta_y", "zeta_alpha", "rho"):
            check_scalar(name, getattr(self, name))
        check_positive("b", self.b)
        check_in_open_interval("eps_ea", self.eps_ea, -1.0, 1.0, "the chord (-1, 1)")
        check_in_open_interval("eps_cg", self.eps_cg, -1.0, 1.0, "the chord (-1, 1)")
        check_positive("m", self.m)
        check_nonnegative("I_cg", self.I_cg)
        check_nonnegative("omega_y", self.omega_y)
        check_positive("omega_alpha", self.omega_alpha)
        check_nonnegative("zeta_y", self.zeta_y)
        check_nonnegative("zeta_alpha", self.zeta_alpha)
        check_positive("rho", self.rho)
        for name in (
            "b",
            "eps_ea",
            "eps_cg",
            "m",
            "I_cg",
            "omega_y",
            "omega_alpha",
            "zeta_y",
            "zeta_alpha",
            "rho",
        ):
            object.__setattr__(self, name, float(getattr(self, name)))

    @property
    def S_alpha(self) -> float:
        """Static unbalance about the elastic axis, ``m b (ε_cg - ε_ea)`` [kg]."""
        return self.m * self.b * (self.eps_cg - self.eps_ea)

    @property
    def I_ea(self) -> float:
        """Pitch inertia about the elastic axis [kg m]."""
        return self.I_cg + self.m * self.b**2 * (self.eps_cg - self.eps_ea) ** 2

    @property
    def k_y(self) -> float:
        return self.m * self.omega_y**2

    @property
    def k_alpha(self) -> float:
        return self.I_ea * self.omega_alpha**2

    @property
    def c_y(self) -> float:
        return 2.0 * self.zeta_y * self.omega_y * self.m

    @property
    def c_alpha(self) -> float:
        return 2.0 * self.zeta_alpha * self.omega_alpha * self.I_ea

    def divergence_speed(self) -> float | None:
        """Static divergence speed of the rigid section [m/s] (docs/theory.md §5).

        ``ρ U_D² = k_α / (π b² (1 + 2 ε_ea))``; ``None`` where ``ε_ea <= -1/2`` (the
        elastic axis at or ahead of the quarter chord never diverges).
        """
        if self.eps_ea <= -0.5:
            return None
        return math.sqrt(self.k_alpha / (self.rho * math.pi * self.b**2 * (1 + 2 * self.eps_ea)))


@dataclass(frozen=True)
class Flap:
    """Deformable trailing-edge flap: mode shape, stiffness and inertia terms.

    Parameters
    ----------
    shape : ModeShape
        ``ū(ε) = u/b`` per unit flap coordinate ``β`` (its ``unit`` says what ``β = 1`` is).
    omega_fl : float
        Flap natural frequency [rad/s]; ``k_fl = m_mod ω_fl²``.
    m_mod : float
        Modal mass ``∫ u ρ2D u b dε`` [kg m per unit β²].
    Ins, Ims : float
        Coupling terms ``∫ u ρ2D dε`` and ``∫ u ρ2D ε dε`` [kg/m per unit β] (no ``b``).
    zeta_fl : float
        Flap damping ratio, ``c_fl = 2 ζ_fl ω_fl m_mod``.

    Notes
    -----
    Use :meth:`from_mass_distribution` to compute ``m_mod``, ``Ins``, ``Ims`` from a
    chordwise mass distribution ``ρ2D(ε)``.
    """

    shape: ModeShape
    omega_fl: float
    m_mod: float
    Ins: float
    Ims: float
    zeta_fl: float = 0.0

    def __post_init__(self):
        if not isinstance(self.shape, ModeShape):
            raise TypeError(f"shape must be a ModeShape, got {type(self.shape).__name__}")
        for name in ("omega_fl", "m_mod", "Ins", "Ims", "zeta_fl"):
            check_scalar(name, getattr(self, name))
        check_nonnegative("omega_fl", self.omega_fl)
        check_positive("m_mod", self.m_mod)
        check_finite("Ins", self.Ins)
        check_finite("Ims", self.Ims)
        check_nonnegative("zeta_fl", self.zeta_fl)
        for name in ("omega_fl", "m_mod", "Ins", "Ims", "zeta_fl"):
            object.__setattr__(self, name, float(getattr(self, name)))

    @property
    def eps_hp(self) -> float:
        return self.shape.eps_hp

    @property
    def k_fl(self) -> float:
        return self.m_mod * self.omega_fl**2

    @property
    def c_fl(self) -> float:
        return 2.0 * self.zeta_fl * self.omega_fl * self.m_mod

    def replace(self, **changes) -> Flap:
        """A copy with some fields changed (validated again)."""
        from dataclasses import replace

        return replace(self, **changes)

    @classmethod
    def from_mass_distribution(cls, shape, b, omega_fl, rho2d, zeta_fl=0.0, n=200):
        """Flap with inertia terms integrated from a mass distribution (docs/theory.md §2).

        ``Ins = b ∫ ū ρ2D dε``, ``Ims = b ∫ ū ρ2D ε dε``, ``m_mod = b³ ∫ ū² ρ2D dε`` over the
        flap, by Gauss-Legendre quadrature with ``n`` nodes.

        Parameters
        ----------
        rho2d : callable
            ``ρ2D(ε)`` [kg/m²], mass per unit chordwise length and span, vectorized.
        """
        if not isinstance(shape, ModeShape):
            raise TypeError(f"shape must be a ModeShape, got {type(shape).__name__}")
        check_scalar("b", b)
        check_positive("b", b)
        n = check_int("n", n, minimum=2)
        if not callable(rho2d):
            raise TypeError(f"rho2d must be a callable rho2d(eps), got {type(rho2d).__name__}")
        x, w = np.polynomial.legendre.leggauss(n)
        eps = shape.eps_hp + (x + 1.0) * 0.5 * (1.0 - shape.eps_hp)
        w = w * 0.5 * (1.0 - shape.eps_hp)
        r = np.asarray(rho2d(eps), dtype=float)
        if r.shape != eps.shape or not np.all(np.isfinite(r)) or np.any(r < 0):
            raise ValueError("rho2d must return finite, non-negative densities on the flap")
        u = shape.u(eps)
        return cls(
            shape=shape,
            omega_fl=omega_fl,
            m_mod=b**3 * np.sum(w * u * u * r),
            Ins=b * np.sum(w * u * r),
            Ims=b * np.sum(w * u * r * eps),
            zeta_fl=zeta_fl,
        )

    @staticmethod
    def linear_density(mass, b, eps_hp, ratio_hinge, ratio_te):
        """``ρ2D(ε)`` of a flap of ``mass`` [kg/m] whose density falls linearly along it.

        The density at the hinge and at the trailing edge is ``ratio_hinge`` and
        ``ratio_te`` times the mean ``mass / (b (1 - ε_hp))``; the two ratios must average 1.
        """
        for name, v in (("mass", mass), ("b", b), ("eps_hp", eps_hp)):
            check_scalar(name, v)
        for name, v in (("ratio_hinge", ratio_hinge), ("ratio_te", ratio_te)):
            check_scalar(name, v)
            check_nonnegative(name, v)
        check_nonnegative("mass", mass)
        check_positive("b", b)
        check_in_open_interval("eps_hp", eps_hp, -1.0, 1.0, "the chord (-1, 1)")
        if not math.isclose(0.5 * (ratio_hinge + ratio_te), 1.0, rel_tol=1e-12):
            raise ValueError(
                f"ratio_hinge={ratio_hinge} and ratio_te={ratio_te} must average 1 so that "
                "the flap mass is kept"
            )
        mean = mass / (b * (1.0 - eps_hp))

        def rho2d(eps):
            t = (np.asarray(eps) - eps_hp) / (1.0 - eps_hp)
            return mean * (ratio_hinge + (ratio_te - ratio_hinge) * t)

        return rho2d


def least_flap_mass(flap, b):
    """The least flap mass per span a flap with these inertia terms and shape can have.

    With ``M = b ∫ ρ2D dε`` the flap's mass per span and ``ū_max = max |ū|`` on the flap,
    ``|Ins| <= ū_max M``, ``|Ims| <= ū_max M`` (``|ε| <= 1``) and ``m_mod <= b² ū_max² M``
    (the definitions of docs/theory.md §2 with ``ρ2D >= 0``), so ``M`` is at least the largest
    of ``|Ins|/ū_max``, ``|Ims|/ū_max`` and ``m_mod/(b² ū_max²)``.  The section's ``m``
    includes the flap: a flap whose least mass exceeds it is inconsistent.

    Parameters
    ----------
    flap : Flap
    b : float
        Half chord [m].

    Returns
    -------
    (float, str, float) or None
        The least mass [kg/m], the term that sets it (``'Ins'``, ``'Ims'`` or ``'m_mod'``)
        and ``ū_max``; ``None`` for a shape that is zero on the whole flap.
    """
    if not isinstance(flap, Flap):
        raise TypeError(f"flap must be a Flap, got {type(flap).__name__}")
    check_scalar("b", b)
    check_positive("b", b)
    eps = np.linspace(flap.eps_hp, 1.0, 4097)
    with np.errstate(all="ignore"):
        u = np.abs(np.asarray(flap.shape.u(eps), dtype=float))
    if not (u.size and np.all(np.isfinite(u))) or not np.max(u) > 0:
        return None
    umax = float(np.max(u))
    with np.errstate(over="ignore"):  # a shape of 1e-200 per unit β: an infinite bound
        bu = np.float64(b) * umax
        bounds = (
            (float(abs(flap.Ins) / np.float64(umax)), "Ins"),
            (float(abs(flap.Ims) / np.float64(umax)), "Ims"),
            (float(flap.m_mod / bu / bu) if bu > 0 else math.inf, "m_mod"),
        )
    mass, term = max(bounds)
    return mass, term, umax


def _matrix(name, value, n):
    """``value`` as a symmetric finite ``(n, n)`` tuple of tuples (``None`` -> zeros)."""
    if value is None:
        return tuple((0.0,) * n for _ in range(n))
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(
            f"{name} must be an ({n}, {n}) array of numbers, got {plain(value)}"
        ) from None
    if a.shape != (n, n):
        raise ValueError(f"{name} must have shape ({n}, {n}) (one row per mode), got {a.shape}")
    check_finite(name, a)
    if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
        raise ValueError(f"{name}={a.tolist()} must be symmetric")
    return tuple(tuple(float(x) for x in row) for row in a)


@dataclass(frozen=True)
class Flaps:
    """Several flap modes ``z = y - b(ε - ε_ea)α + Σ_j β_j u_j(ε)`` (docs/theory.md §2).

    Parameters
    ----------
    modes : tuple of Flap
        One :class:`Flap` per mode: its shape, its own stiffness, damping and inertia terms
        (the diagonal of the modal matrices and the couplings to heave and pitch).
    mass, damping, stiffness : array_like (n, n), optional
        Symmetric additions to the modal mass ``diag(m_mod)``, damping ``diag(c_fl)`` and
        stiffness ``diag(k_fl)`` matrices: the mode-mode couplings
        (``b³ ∫ ū_i ū_j ρ2D dε`` for the mass; a spring ``k (β_1 - β_2)²/2`` between two
        modes is ``k [[1, -1], [-1, 1]]``).

    Notes
    -----
    The actuators set the springs' undeformed positions: the modal spring force is
    ``K_ff (β - β_ctrl)`` with the full flap stiffness matrix ``K_ff``.
    """

    modes: tuple
    mass: tuple | None = None
    damping: tuple | None = None
    stiffness: tuple | None = None

    def __post_init__(self):
        modes = tuple(self.modes) if isinstance(self.modes, (tuple, list)) else None
        if not modes or not all(isinstance(f, Flap) for f in modes):
            raise TypeError(f"modes must be a non-empty sequence of Flap, got {self.modes!r}")
        n = len(modes)
        object.__setattr__(self, "modes", modes)
        for name in ("mass", "damping", "stiffness"):
            object.__setattr__(self, name, _matrix(name, getattr(self, name), n))
        if np.any(np.linalg.eigvalsh(self.M) <= 0):
            raise ValueError("the modal mass matrix diag(m_mod) + mass must be positive definite")

    @property
    def n(self) -> int:
        return len(self.modes)

    @property
    def shapes(self) -> tuple:
        return tuple(f.shape for f in self.modes)

    @property
    def M(self) -> np.ndarray:
        """Modal mass matrix ``(n, n)``."""
        return np.diag([f.m_mod for f in self.modes]) + np.asarray(self.mass)

    @property
    def C(self) -> np.ndarray:
        """Modal damping matrix ``(n, n)``."""
        return np.diag([f.c_fl for f in self.modes]) + np.asarray(self.damping)

    @property
    def K(self) -> np.ndarray:
        """Modal stiffness matrix ``(n, n)``; also the actuators' force per unit ``β_ctrl``."""
        return np.diag([f.k_fl for f in self.modes]) + np.asarray(self.stiffness)

    def replace(self, **changes) -> Flaps:
        """A copy with some fields changed (validated again)."""
        from dataclasses import replace

        return replace(self, **changes)

    @classmethod
    def from_mass_distribution(cls, shapes, b, omegas, rho2d, zetas=0.0, stiffness=None, n=200):
        """Modes with the whole modal mass matrix from a mass distribution (docs/theory.md §2).

        ``M_ij = b³ ∫ ū_i ū_j ρ2D dε``, ``Ins_j = b ∫ ū_j ρ2D dε``, ``Ims_j = b ∫ ū_j ρ2D ε dε``
        by Gauss-Legendre quadrature (``n`` nodes per panel between the hinges);
        ``k_fl,j = M_jj ω_j²``.

        Parameters
        ----------
        shapes : sequence of ModeShape
        b : float
        omegas, zetas : float or sequence of float
            Natural frequency [rad/s] and damping ratio of each mode on its own.
        rho2d : callable
            ``ρ2D(ε)`` [kg/m²], vectorized.
        stiffness : array_like, optional
            Mode-mode stiffness couplings (see the class).
        """
        check_positive("b", b)
        shapes = tuple(shapes)
        k = len(shapes)
        omegas = np.broadcast_to(np.asarray(omegas, dtype=float), (k,))
        zetas = np.broadcast_to(np.asarray(zetas, dtype=float), (k,))
        cuts = [min(s.eps_hp for s in shapes)]
        for s in shapes:
            cuts += list(getattr(s, "breaks", ())) + [s.eps_hp]
        cuts = np.unique(np.r_[cuts, 1.0])
        x, w = np.polynomial.legendre.leggauss(n)
        eps = np.concatenate([a + (x + 1) * 0.5 * (c - a) for a, c in zip(cuts[:-1], cuts[1:])])
        wt = np.concatenate([w * 0.5 * (c - a) for a, c in zip(cuts[:-1], cuts[1:])])
        r = np.asarray(rho2d(eps), dtype=float)
        if r.shape != eps.shape or not np.all(np.isfinite(r)) or np.any(r < 0):
            raise ValueError("rho2d must return finite, non-negative densities on the flap")
        U = np.array([s.u(eps) for s in shapes])
        M = b**3 * (U * (wt * r)) @ U.T
        modes = tuple(
            Flap(
                shape=s,
                omega_fl=omegas[j],
                m_mod=M[j, j],
                Ins=b * np.sum(wt * U[j] * r),
                Ims=b * np.sum(wt * U[j] * r * eps),
                zeta_fl=zetas[j],
            )
            for j, s in enumerate(shapes)
        )
        return cls(modes, mass=M - np.diag(np.diag(M)), stiffness=stiffness)


def typical_section(
    a,
    x_alpha,
    r_alpha2,
    mu,
    omega_h_ratio,
    *,
    c=None,
    x_beta=0.0,
    r_beta2=None,
    omega_beta_ratio=None,
    b=1.0,
    omega_alpha=1.0,
    rho=1.0,
    g=0.0,
):
    """Section (and rigid hinged flap) from Theodorsen's nondimensional parameters.

    Parameters follow docs/theory.md §9: ``a`` elastic axis, ``c`` hinge (half chords aft of
    mid-chord), ``x_α = S_α/(m b)``, ``x_β = S_β/(m b)``, ``r_α² = I_α/(m b²)``,
    ``r_β² = I_β/(m b²)``, mass ratio ``μ = m/(π ρ b²) = 1/κ``, frequency ratios
    ``ω_h/ω_α`` and ``ω_β/ω_α``.  Dimensional scale from ``b``, ``ω_α`` and ``ρ``.
    ``g`` is accepted for symmetry with the Theodorsen module but must be 0 (the
    state-space model uses viscous damping ratios instead).

    Parameters
    ----------
    a : float
        Elastic axis position (half chords aft of mid-chord).
    x_alpha : float
        Static unbalance ``x_α = S_α/(m b)`` (nondimensional).
    r_alpha2 : float
        Squared radius of gyration ``r_α² = I_α/(m b²)`` about the elastic axis, > ``x_α²``.
    mu : float
        Mass ratio ``μ = m/(π ρ b²)``, > 0.
    omega_h_ratio : float
        Frequency ratio ``ω_h/ω_α``.
    c : float, optional
        Hinge position (half chords aft of mid-chord); without it there is no flap.
    x_beta : float, optional
        Flap static unbalance ``x_β = S_β/(m b)``.
    r_beta2 : float, optional
        Flap ``r_β² = I_β/(m b²)`` about the hinge; needed with ``c``.
    omega_beta_ratio : float, optional
        Frequency ratio ``ω_β/ω_α``; needed with ``c``.
    b : float, optional
        Half chord [m].
    omega_alpha : float, optional
        Pitch natural frequency ``ω_α`` [rad/s].
    rho : float, optional
        Air density [kg/m³].
    g : float, optional
        Structural damping; must be 0.

    Returns
    -------
    section : Section
    flap : Flap or None
        The rigid hinged flap per radian, ``u = -b (ε - c)``, with (docs/theory.md §2)
        ``m_mod = I_β``, ``Ins = -m x_β``, ``Ims = c Ins - I_β / b²``; ``None`` without ``c``.
    """
    _check_typical_parameters(
        a=a,
        x_alpha=x_alpha,
        r_alpha2=r_alpha2,
        mu=mu,
        omega_h_ratio=omega_h_ratio,
        c=c,
        x_beta=x_beta,
        r_beta2=r_beta2,
        omega_beta_ratio=omega_beta_ratio,
        b=b,
        omega_alpha=omega_alpha,
        rho=rho,
        g=g,
    )
    m = mu * math.pi * rho * b**2
    section = Section(
        b=b,
        eps_ea=a,
        eps_cg=a + x_alpha,
        m=m,
        I_cg=m * b**2 * (r_alpha2 - x_alpha**2),
        omega_y=omega_h_ratio * omega_alpha,
        omega_alpha=omega_alpha,
        rho=rho,
    )
    if c is None:
        return section, None
    return section, _typical_flap(
        m, b, omega_alpha, c, x_beta=x_beta, r_beta2=r_beta2, omega_beta_ratio=omega_beta_ratio
    )


def _check_typical_parameters(
    *,
    a,
    x_alpha,
    r_alpha2,
    mu,
    omega_h_ratio,
    c,
    x_beta,
    r_beta2,
    omega_beta_ratio,
    b,
    omega_alpha,
    rho,
    g,
):
    """Check the arguments of :func:`typical_section` (the flap's own limits are checked by
    :func:`_typical_flap`)."""
    for name, v in (("a", a), ("x_alpha", x_alpha), ("r_alpha2", r_alpha2), ("mu", mu)):
        check_scalar(name, v)
    for name, v in (("omega_h_ratio", omega_h_ratio), ("x_beta", x_beta), ("b", b)):
        check_scalar(name, v)
    for name, v in (("omega_alpha", omega_alpha), ("rho", rho), ("g", g)):
        check_scalar(name, v)
    for name, v in (("c", c), ("r_beta2", r_beta2), ("omega_beta_ratio", omega_beta_ratio)):
        if v is not None:
            check_scalar(name, v)
    if g != 0.0:
        raise ValueError(
            f"g={plain(g)}: structural damping g is not part of the time-domain "
            "model; use zeta_* damping ratios"
        )
    check_positive("mu", mu)
    check_positive("r_alpha2", r_alpha2)
    check_in_open_interval("a", a, -1.0, 1.0, "the chord (-1, 1)")
    if not -1.0 < a + x_alpha < 1.0:
        raise ValueError(
            f"x_alpha={plain(x_alpha)} puts the centre of gravity a + x_alpha = {plain(a + x_alpha)} "
            "off the chord: need -1 < a + x_alpha < 1"
        )
    check_nonnegative("omega_h_ratio", omega_h_ratio)
    check_positive("b", b)
    check_positive("omega_alpha", omega_alpha)
    check_positive("rho", rho)
    if r_alpha2 <= x_alpha**2:
        raise ValueError(
            f"r_alpha2={r_alpha2} must exceed x_alpha**2={x_alpha**2} "
            "(positive inertia about the centre of gravity)"
        )


def _typical_flap(m, b, omega_alpha, c, *, x_beta, r_beta2, omega_beta_ratio):
    """The rigid hinged flap of :func:`typical_section` (docs/theory.md §2), per radian."""
    if r_beta2 is None or omega_beta_ratio is None:
        raise ValueError("a flap (c given) needs r_beta2 and omega_beta_ratio")
    check_in_open_interval("c", c, -1.0, 1.0, "the chord (-1, 1)")
    check_positive("r_beta2", r_beta2)
    check_nonnegative("omega_beta_ratio", omega_beta_ratio)
    I_beta = m * r_beta2 * b**2
    Ins = -m * x_beta
    flap = Flap(
        shape=hinged_flap(c),
        omega_fl=omega_beta_ratio * omega_alpha,
        m_mod=I_beta,
        Ins=Ins,
        Ims=c * Ins - I_beta / b**2,
    )
    return flap
