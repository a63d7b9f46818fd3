"""Theodorsen's typical section: its structure, the aerodynamic matrix ``A(k)``, the flutter
determinant of (1) and its exact coefficients, and the static limits (divergence, control
reversal) in closed form (docs/theory.md §5 and §9).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..._checks import check_finite, check_in_open_interval, check_nonnegative, check_positive
from .functions import T_functions, _check_k, theodorsen_function

__all__ = [
    "TypicalSection",
    "aerodynamic_matrix",
    "flutter_determinant",
    "determinant_coefficients",
    "divergence_speed",
    "reversal_speed",
]


@dataclass(frozen=True)
class TypicalSection:
    """Theodorsen's typical section, two DOF (``h``, ``α``) or three (with a hinged flap).

    Parameters
    ----------
    a : float
        Elastic axis, half chords aft of mid-chord, ``-1 < a < 1``.
    x_alpha : float
        ``S_α/(mb)``: centre of gravity aft of the elastic axis, half chords.
    r_alpha2 : float
        ``I_α/(mb²)``, squared radius of gyration about the elastic axis.
    mu : float
        Mass ratio ``m/(πρb²) = 1/κ`` (> 0).
    omega_h_ratio : float
        ``ω_h/ω_α`` (>= 0; 0 is a free heave DOF).
    c : float or None
        Flap hinge (half chords aft of mid-chord, ``-1 < c < 1``); ``None`` for no flap.
    x_beta : float
        ``S_β/(mb)``, flap static unbalance about the hinge (positive aft).
    r_beta2 : float or None
        ``I_β/(mb²)`` (> 0; required with a flap).
    omega_beta_ratio : float or None
        ``ω_β/ω_α`` (>= 0; required with a flap).
    g : float
        Structural damping (>= 0), the same on every DOF: stiffness ``K (1 + ig)``.

    Notes
    -----
    The nondimensional mass matrix ``M/μ`` of (1) must be positive definite; for two DOF this
    is ``r_α² > x_α²``.  Violations raise :class:`ValueError`.
    """

    a: float
    x_alpha: float
    r_alpha2: float
    mu: float
    omega_h_ratio: float
    c: float | None = None
    x_beta: float = 0.0
    r_beta2: float | None = None
    omega_beta_ratio: float | None = None
    g: float = 0.0

    def __post_init__(self):
        check_in_open_interval("a", self.a, -1.0, 1.0, "the chord (elastic axis between LE and TE)")
        check_finite("x_alpha", self.x_alpha)
        check_positive("r_alpha2", self.r_alpha2)
        check_positive("mu", self.mu)
        check_nonnegative("omega_h_ratio", self.omega_h_ratio)
        check_nonnegative("g", self.g)
        check_finite("x_beta", self.x_beta)
        if not self.r_alpha2 > self.x_alpha**2:
            raise ValueError(
                f"r_alpha2={self.r_alpha2!r} must exceed x_alpha**2={self.x_alpha**2!r} "
                "(radius of gyration about the elastic axis at least the c.g. offset), "
                "otherwise the inertia is not positive definite"
            )
        if self.c is None:
            extra = {
                n: v
                for n, v in (
                    ("x_beta", self.x_beta),
                    ("r_beta2", self.r_beta2),
                    ("omega_beta_ratio", self.omega_beta_ratio),
                )
                if v not in (None, 0.0)
            }
            if extra:
                raise ValueError(
                    f"flap parameters {extra} given without a hinge: set c "
                    "(-1 < c < 1) for a three-DOF section"
                )
            return
        check_in_open_interval("c", self.c, -1.0, 1.0, "the chord (hinge between LE and TE)")
        if self.r_beta2 is None or self.omega_beta_ratio is None:
            raise ValueError(
                "a flap (c given) needs r_beta2 (> 0) and omega_beta_ratio (>= 0), "
                f"got r_beta2={self.r_beta2!r}, omega_beta_ratio={self.omega_beta_ratio!r}"
            )
        check_positive("r_beta2", self.r_beta2)
        check_nonnegative("omega_beta_ratio", self.omega_beta_ratio)
        eig = np.linalg.eigvalsh(self.mass_matrix() / self.mu)
        if not eig.min() > 0:
            raise ValueError(
                "the three-DOF mass matrix [[1, x_alpha, x_beta], [x_alpha, r_alpha2, "
                "r_beta2 + (c-a) x_beta], [x_beta, r_beta2 + (c-a) x_beta, r_beta2]] is not "
                f"positive definite (eigenvalues {eig}): for x_beta = 0 this needs "
                "r_alpha2 > x_alpha**2 + r_beta2"
            )

    @property
    def kappa(self) -> float:
        """Theodorsen's ``κ = πρb²/m = 1/μ``."""
        return 1.0 / self.mu

    @property
    def has_flap(self) -> bool:
        """``True`` for the three-DOF section (hinge ``c`` given)."""
        return self.c is not None

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom: 2 (``h, α``) or 3 (``h, α, β``)."""
        return 3 if self.has_flap else 2

    def mass_matrix(self) -> np.ndarray:
        """Structural mass matrix divided by ``πρb⁴`` (``πρb³`` for the force row): ``M`` of (1)."""
        m = [[1.0, self.x_alpha], [self.x_alpha, self.r_alpha2]]
        if self.has_flap:
            coup = self.r_beta2 + (self.c - self.a) * self.x_beta  # [I_β + b(c-a) S_β]/(mb²)
            m = [
                [1.0, self.x_alpha, self.x_beta],
                [self.x_alpha, self.r_alpha2, coup],
                [self.x_beta, coup, self.r_beta2],
            ]
        return self.mu * np.array(m, dtype=float)

    def stiffness_diagonal(self) -> np.ndarray:
        """``diag(Ω)`` of (1): stiffnesses over ``πρb⁴ω_α²``, without the ``(1 + ig)``."""
        d = [self.omega_h_ratio**2, self.r_alpha2]
        if self.has_flap:
            d.append(self.r_beta2 * self.omega_beta_ratio**2)
        return self.mu * np.array(d, dtype=float)


# --------------------------------------------------------------------------------------------
# Aerodynamic matrix and flutter determinant
# --------------------------------------------------------------------------------------------


def aerodynamic_matrix(section: TypicalSection, k, C=theodorsen_function):
    """Nondimensional aerodynamic matrix ``A(k)`` of (1).

    ``(P/(πρb³ω²), M_α/(πρb⁴ω²), M_β/(πρb⁴ω²)) = A(k) (h/b, α, β)`` for harmonic motion,
    obtained from docs/theory.md §9's loads with ``d/dt → iω`` and ``U = ωb/k``.  Writing
    ``Q/(bω) = i h/b + [1/k + i(½-a)] α + [T10/(πk) + i T11/(2π)] β``::

        P/(πρb³ω²)   = h/b - (a + i/k) α + (i T4/(πk) - T1/π) β - (2C/k) Q/(bω)
        M_α/(πρb⁴ω²) = -a h/b + (⅛ + a² - i(½-a)/k) α
                       - [(T4+T10)/(πk²) + i(T1 - T8 - (c-a)T4 + T11/2)/(πk) + (T7 + (c-a)T1)/π] β
                       + (2(a+½)C/k) Q/(bω)
        M_β/(πρb⁴ω²) = -T1/π h/b + [2T13/π + i(2T9 + T1 - T4(a-½))/(πk)] α
                       - [(T5 - T4T10)/(π²k²) - i T4T11/(2π²k) + T3/π²] β
                       - (T12 C/(πk)) Q/(bω)

    Parameters
    ----------
    section : TypicalSection
    k : float or array_like
        Reduced frequency (> 0).
    C : callable
        ``C(k)``, Theodorsen's function by default (e.g. :func:`jones_function` instead).

    Returns
    -------
    ndarray of complex, shape ``k.shape + (n, n)``
    """
    karr = _check_k(k)
    Ck = np.asarray(C(karr), dtype=complex)
    a = section.a
    n = section.n_dof
    A = np.zeros(karr.shape + (n, n), dtype=complex)
    ik = 1j / karr
    # circulation term Q/(bω) as a row over (h/b, α, β)
    Q = [np.full(karr.shape, 1j), 1.0 / karr + 1j * (0.5 - a)]
    if section.has_flap:
        T = T_functions(a, section.c)
        cma = section.c - a
        Q.append(T.T10 / (np.pi * karr) + 1j * T.T11 / (2 * np.pi))
    lift_w = -2.0 * Ck / karr  # P multiplies Q
    mom_w = 2.0 * (a + 0.5) * Ck / karr  # M_α multiplies Q
    # P (force positive down)
    A[..., 0, 0] = 1.0
    A[..., 0, 1] = -a - ik
    # M_α
    A[..., 1, 0] = -a
    A[..., 1, 1] = 0.125 + a * a - (0.5 - a) * ik
    if section.has_flap:
        pi = np.pi
        A[..., 0, 2] = T.T4 * ik / pi - T.T1 / pi
        A[..., 1, 2] = -(
            (T.T4 + T.T10) / (pi * karr**2)
            + (T.T1 - T.T8 - cma * T.T4 + 0.5 * T.T11) * ik / pi
            + (T.T7 + cma * T.T1) / pi
        )
        A[..., 2, 0] = -T.T1 / pi
        A[..., 2, 1] = 2 * T.T13 / pi + (2 * T.T9 + T.T1 - T.T4 * (a - 0.5)) * ik / pi
        A[..., 2, 2] = -(
            (T.T5 - T.T4 * T.T10) / (pi**2 * karr**2)
            - T.T4 * T.T11 * ik / (2 * pi**2)
            + T.T3 / pi**2
        )
        hinge_w = -T.T12 * Ck / (pi * karr)
    for j in range(n):
        A[..., 0, j] += lift_w * Q[j]
        A[..., 1, j] += mom_w * Q[j]
        if section.has_flap:
            A[..., 2, j] += hinge_w * Q[j]
    return A


def _system_matrix(section, k, C):
    """``B(k) = M + A(k)``, so that (1) reads ``[X (1+ig) Ω - B] q = 0``."""
    return section.mass_matrix() + aerodynamic_matrix(section, k, C)


def flutter_determinant(section: TypicalSection, k, X, C=theodorsen_function):
    """The complex flutter determinant ``D = det[X (1 + ig) Ω - M - A(k)]`` of (1).

    Parameters
    ----------
    section : TypicalSection
    k : float or array_like
        Reduced frequency (> 0).
    X : float or array_like
        ``(ω_α/ω)²``, broadcast against ``k``.
    C : callable
        ``C(k)``.

    Returns
    -------
    complex or ndarray of complex
    """
    B = _system_matrix(section, k, C)
    X = np.asarray(X, dtype=float)
    W = section.stiffness_diagonal() * (1.0 + 1j * section.g)
    X, B = np.broadcast_arrays(X[..., None, None], B)
    out = np.linalg.det(X * np.diag(W) - B)
    return out[()] if out.ndim == 0 else out


def determinant_coefficients(section: TypicalSection, k, C=theodorsen_function):
    """Exact coefficients of ``D(X) = Σ_j d_j X^j`` (ascending powers), shape ``k.shape + (n+1,)``.

    With the diagonal ``W = (1 + ig) Ω``, the expansion of ``det(XW - B)`` over principal
    minors gives ``d_j = Σ_{|S| = j} Π_{i∈S} W_i · det(-B)[S̄, S̄]`` (``S̄`` the complement of
    the index set ``S``; the empty minor is 1).  The structural damping is thus carried by
    the factor ``(1 + ig)^j`` and ``X`` stays the real unknown ``(ω_α/ω)²``
    (docs/theory.md (T.104)-(T.107)).

    Parameters
    ----------
    section : TypicalSection
        Two- or three-DOF typical section (``n`` = 2 or 3 DOF).
    k : float or array_like
        Reduced frequency ``k = ωb/U`` (nondimensional, > 0).
    C : callable
        ``C(k)``: :func:`theodorsen_function` (exact, docs/theory.md (T.85)) or a rational
        approximation such as :func:`jones_function` (docs/theory.md (T.24)).

    Returns
    -------
    ndarray of complex, shape ``k.shape + (n+1,)``
        ``d_0, ..., d_n``, ascending powers of ``X``.
    """
    B = _system_matrix(section, k, C)
    W = section.stiffness_diagonal() * (1.0 + 1j * section.g)
    n = section.n_dof
    d = np.zeros(B.shape[:-2] + (n + 1,), dtype=complex)
    for j in range(n + 1):
        for S in itertools.combinations(range(n), j):
            rest = [i for i in range(n) if i not in S]
            minor = np.linalg.det(-B[..., rest, :][..., :, rest]) if rest else np.ones(B.shape[:-2])
            d[..., j] += np.prod(W[list(S)]) * minor
    return d


# --------------------------------------------------------------------------------------------
# Static limits
# --------------------------------------------------------------------------------------------


def divergence_speed(section: TypicalSection) -> float | None:
    """Torsional divergence speed ``U_D/(bω_α)``, or None if the section does not diverge.

    Static moment about the elastic axis with ``C = 1`` (docs/theory.md §9's ``M_α`` at ``k → 0``,
    ``Q = Uα``): ``M_α = 2πρU²b²(a + ½) α``.  Setting it equal to ``K_α α = m b² r_α² ω_α² α``::

        U_D/(bω_α) = √( μ r_α² / (1 + 2a) )

    For ``a <= -1/2`` (elastic axis at or ahead of the quarter chord) the aerodynamic moment
    restores and there is no divergence: **None** is returned.  For a three-DOF section the
    flap is a second static DOF: the smallest positive ``V²`` of
    ``det[K̃ - V²/(πμ) Ã] = 0`` in ``(α, β)`` is returned, with ``K̃ = diag(r_α²,
    r_β²(ω_β/ω_α)²)`` and ``Ã`` the ``U²`` terms of ``M_α``, ``M_β`` at ``C = 1``::

        Ã = [[π(1+2a),  2a T10 - T4],
             [-T12,     -(T5 - T4 T10 + T10 T12)/π]]

    The two-DOF value is docs/theory.md (T.57) in reduced form.

    Parameters
    ----------
    section : TypicalSection
        Two- or three-DOF typical section (nondimensional parameters).

    Returns
    -------
    float or None
        Reduced divergence speed ``U_D/(bω_α)`` (nondimensional; multiply by ``bω_α`` for
        m/s), or None if the section does not diverge.
    """
    a = section.a
    if not section.has_flap:
        if a <= -0.5:
            return None
        return math.sqrt(section.mu * section.r_alpha2 / (1.0 + 2.0 * a))
    T = T_functions(a, section.c)
    K = np.diag([section.r_alpha2, section.r_beta2 * section.omega_beta_ratio**2])
    At = np.array(
        [
            [np.pi * (1 + 2 * a), 2 * a * T.T10 - T.T4],
            [-T.T12, -(T.T5 - T.T4 * T.T10 + T.T10 * T.T12) / np.pi],
        ]
    )
    # K q = λ Ã q with λ = V²/(πμ): generalized eigenvalues (a free flap, ω_β = 0, gives a
    # spurious λ = 0, excluded: the floating flap is then eliminated by its own equation)
    lam = scipy.linalg.eigvals(K, At)
    real_pos = [
        v.real for v in lam if np.isfinite(v) and abs(v.imag) <= 1e-12 * abs(v) and v.real > 1e-14
    ]
    if not real_pos:
        return None
    return math.sqrt(np.pi * section.mu * min(real_pos))


def reversal_speed(section: TypicalSection) -> float:
    """Control reversal speed ``U_R/(bω_α)`` of a rigid hinged flap held at a fixed ``β``.

    Static loads (docs/theory.md §9 at ``k → 0``, ``C = 1``, ``Q = Uα + (U/π) T10 β``)::

        P   = -2ρU²b (π α + T10 β)
        M_α = ρU²b² [π(1+2a) α + (2a T10 - T4) β]

    Zero lift needs ``α = -T10 β/π``; pitch equilibrium ``K_α α = M_α`` then gives
    ``r_α² T10 = V² (T10 + T4)/μ``, i.e.::

        U_R/(bω_α) = √( μ r_α² T10 / (T10 + T4) ) = √( μ r_α² (s + θ) / (s (1 + c)) )

    (independent of ``a``; docs/theory.md §5's ``ρU_R² = k_α H_dydx/(πb²(H_dydx + 2F_dydx/π))``
    with ``H_dydx = -2T10``, ``F_dydx = -πT4``).  The heave spring does not enter.
    This is docs/theory.md (T.56) for the rigid hinged flap.

    Parameters
    ----------
    section : TypicalSection
        Three-DOF typical section (hinge ``c`` given).

    Returns
    -------
    float
        Reduced reversal speed ``U_R/(bω_α)`` (nondimensional; multiply by ``bω_α`` for m/s).

    Raises
    ------
    ValueError
        For a section without a flap.
    """
    if not section.has_flap:
        raise ValueError("reversal_speed needs a flap: give the section a hinge c")
    T = T_functions(section.a, section.c)
    return math.sqrt(section.mu * section.r_alpha2 * T.T10 / (T.T10 + T.T4))
