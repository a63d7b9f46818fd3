"""Thin-airfoil unsteady aerodynamics with a flat wake (docs/theory.md §3, paper P.9-P.16).

The loads are written as linear functions of the motion with explicit powers of the flow
speed ``U0``, so that the matrices for many speeds are built by broadcasting:

    F = [L, M, GF] = N_acc q̈ + U0 N_rate q̇ + U0² N_disp q + U0 n_w w_eff
    w_3/4 = d_w · q̇ + U0 e_w · q (+ w_g)
    w_eff = (1 - Σ A_i) w_3/4 + Σ z_i,   ż_i = (U0/b) b_i (A_i w_3/4 - z_i)

with ``q = [y, α, β]`` (``[y, α]`` for the rigid airfoil).  ``M`` is the moment about the
elastic axis, ``M = M_mid + b ε_ea L``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import check_finite, check_real
from ..errors import plain

__all__ = [
    "IndicialSet",
    "FLAT_PLATE",
    "JONES",
    "RISO_B1_18",
    "QUASI_STEADY",
    "INDICIAL_SETS",
    "LoadCoefficients",
    "load_coefficients",
    "PressureCoefficients",
    "pressure_coefficients",
]


@dataclass(frozen=True)
class IndicialSet:
    """Indicial (Wagner-type) lift response ``φ(τ) ≈ 1 - Σ A_i exp(-b_i τ)``, ``τ = U0 t / b``.

    One lag state per term (P.10-P.11).  An empty set is quasi-steady aerodynamics
    (``w_eff = w_3/4``).
    """

    A: tuple = ()
    b: tuple = ()
    name: str = "user"

    def __post_init__(self):
        A = np.atleast_1d(check_real("A", self.A))
        bb = np.atleast_1d(check_real("b", self.b))
        if A.shape != bb.shape or A.ndim != 1:
            raise ValueError(
                f"A and b must be 1-D of equal length, got {plain(self.A)}, {plain(self.b)}"
            )
        check_finite("A", A)
        check_finite("b", bb)
        if np.any(bb <= 0):
            raise ValueError(f"every b_i must be > 0 (a decaying lag), got b={tuple(bb)}")
        if A.size and not 0.0 <= A.sum() <= 1.0:
            raise ValueError(f"sum(A)={A.sum()} must lie in [0, 1] (φ(0) = 1 - ΣA >= 0)")
        object.__setattr__(self, "A", tuple(float(x) for x in A))
        object.__setattr__(self, "b", tuple(float(x) for x in bb))

    @property
    def n(self) -> int:
        return len(self.A)

    def phi(self, tau):
        """The indicial function ``φ(τ) ≈ 1 - Σ A_i exp(-b_i τ)``, docs/theory.md (T.21).

        Parameters
        ----------
        tau : array_like
            Nondimensional time ``τ = U0 t / b``.

        Returns
        -------
        numpy.ndarray
            ``φ(τ)`` (nondimensional).
        """
        tau = np.asarray(tau, dtype=float)
        return 1.0 - sum(a * np.exp(-bi * tau) for a, bi in zip(self.A, self.b))

    def C(self, k):
        """The equivalent Theodorsen function ``C(k) = 1 - Σ A_i ik / (ik + b_i)``.

        docs/theory.md (T.24).

        Parameters
        ----------
        k : array_like
            Reduced frequency ``k = ω b / U0``.

        Returns
        -------
        numpy.ndarray of complex
            ``C_lag(k)``.
        """
        k = np.asarray(k, dtype=float)
        return 1.0 - sum(a * 1j * k / (1j * k + bi) for a, bi in zip(self.A, self.b))


FLAT_PLATE = IndicialSet((0.0182, 0.2411, 0.2407), (3.02e-6, 0.3989, 0.0818), "flat plate")
JONES = IndicialSet((0.165, 0.335), (0.0455, 0.3), "Jones")
RISO_B1_18 = IndicialSet((0.0821, 0.1429, 0.3939), (0.0199, 0.7817, 0.1453), "Risø B1-18")
QUASI_STEADY = IndicialSet((), (), "quasi-steady")
INDICIAL_SETS = {
    "flat_plate": FLAT_PLATE,
    "jones": JONES,
    "b1-18": RISO_B1_18,
    "quasi_steady": QUASI_STEADY,
}


@dataclass(frozen=True)
class LoadCoefficients:
    """Coefficients of the loads ``[L, M, GF]`` in powers of ``U0`` (module docstring).

    Attributes are arrays over the degrees of freedom ``q``: ``N_acc``, ``N_rate``,
    ``N_disp`` of shape ``(nq, nq)`` (rows L, M, GF), ``n_w`` of shape ``(nq,)``, and the
    3/4-chord downwash vectors ``d_w``, ``e_w`` of shape ``(nq,)``.
    """

    N_acc: np.ndarray
    N_rate: np.ndarray
    N_disp: np.ndarray
    n_w: np.ndarray
    d_w: np.ndarray
    e_w: np.ndarray


def _mode_arrays(integrals):
    """``(nf, ModeIntegrals)`` from None, :class:`ShapeIntegrals` or :class:`ModeIntegrals`."""
    from .integrals import ModeIntegrals

    if integrals is None:
        return 0, None
    if isinstance(integrals, ModeIntegrals):
        return integrals.n, integrals
    return 1, ModeIntegrals.from_single(integrals)


def load_coefficients(section, integrals=None, acceleration_terms=True) -> LoadCoefficients:
    """Load coefficients of docs/theory.md §3 (paper P.12-P.14, with the P.14 erratum fixed).

    ::

        L     = 2πρU0 b w_eff + πρb² (U0 α̇ - ÿ - b ε_ea α̈) + (ρb²/π)(U0 F_dydx β̇ + b F_y β̈)
        M_mid = πρU0 b² w_eff - (π/2)ρU0 b³ α̇ - (π/8)ρb⁴ α̈ + ρU0² b² (H_dydx/2 + F_dydx/π) β
                + ρU0 b² [H_y/2 + (b/π)(F_y - G_dydx)] β̇ - (ρb⁴/π) G_y β̈
        M     = M_mid + b ε_ea L
        GF    = (ρb³/π) F_y ÿ + (ρU0 b³/π)(G_dydx - F_y - F_dydx/2) α̇ + (ρb⁴/π)(ε_ea F_y - G_y) α̈
                + (ρU0² b²/π)[F_dydx H_dydx/(2π) - P_xx] β + (ρU0 b²/(2π²)) F_dydx H_y β̇
                + (ρb⁴/π) P_yy β̈ + ρU0 b (H_y + 2 b F_dydx/π) w_eff
        w_3/4 = U0 α - ẏ + b (1/2 - ε_ea) α̇ - (1/2π)(U0 H_dydx β + H_y β̇)

    With several modes ``β_j`` every ``β`` term is a sum over the modes; in the generalized
    force ``GF_i`` of mode ``i`` the integrals weighted by ``ū_i`` (``F_y, G_y, F_dydx`` of the
    ``ÿ, α̈, α̇, w_eff`` terms and the first factor of the products) are mode ``i``'s, those of
    the motion (``H_y, H_dydx``) mode ``j``'s, ``P → P[i, j]``, and the rate term gains
    ``(ρU0 b³/π) Q[i, j] β̇_j`` (zero for one mode), from ``GF_i = b² ∫ Δp ū_i dε``.

    Parameters
    ----------
    section : Section
    integrals : ShapeIntegrals, ModeIntegrals or None
        The flap modes' shape integrals; ``None`` gives the rigid airfoil (``q = [y, α]``,
        every flap term removed).
    acceleration_terms : bool
        ``False`` drops every ``ÿ, α̈, β̈`` term (the paper's "no acceleration terms"
        variant), rate terms kept.
    """
    rho, b, e = section.rho, section.b, section.eps_ea
    pi = math.pi
    nf, I = _mode_arrays(integrals)
    nq = 2 + nf
    N_acc, N_rate, N_disp = np.zeros((3, nq, nq)), np.zeros((3, nq, nq)), np.zeros((3, nq, nq))
    n_w = np.zeros(nq)
    d_w = np.zeros(nq)
    e_w = np.zeros(nq)
    L_acc, L_rate = [-pi * rho * b**2, -pi * rho * b**3 * e], [0.0, pi * rho * b**2]
    Mm_acc, Mm_rate = [0.0, -pi / 8 * rho * b**4], [0.0, -pi / 2 * rho * b**3]
    L_disp, Mm_disp = [0.0, 0.0], [0.0, 0.0]
    GF_acc, GF_rate, GF_disp, GF_w = [], [], [], []
    for j in range(nf):
        Hy, Hd, Fd, Fy = I.H_y[j], I.H_dydx[j], I.F_dydx[j], I.F_y[j]
        Gd, Gy = I.G_dydx[j], I.G_y[j]
        L_acc.append(rho * b**3 * Fy / pi)
        L_rate.append(rho * b**2 * Fd / pi)
        L_disp.append(0.0)
        Mm_acc.append(-rho * b**4 / pi * Gy)
        Mm_rate.append(rho * b**2 * (Hy / 2 + b / pi * (Fy - Gd)))
        Mm_disp.append(rho * b**2 * (Hd / 2 + Fd / pi))
        # generalized force of mode j (weighted by ū_j) per motion of mode l
        GF_acc.append(
            [rho * b**3 / pi * Fy, rho * b**4 / pi * (e * Fy - Gy)]
            + [rho * b**4 / pi * I.P_yy[j, l] for l in range(nf)]
        )
        GF_rate.append(
            [0.0, rho * b**3 / pi * (Gd - Fy - Fd / 2)]
            + [
                rho * b**2 / (2 * pi**2) * Fd * I.H_y[l] + rho * b**3 / pi * I.Q[j, l]
                for l in range(nf)
            ]
        )
        GF_disp.append(
            [0.0, 0.0]
            + [rho * b**2 / pi * (Fd * I.H_dydx[l] / (2 * pi) - I.P_xx[j, l]) for l in range(nf)]
        )
        GF_w.append(rho * b * (Hy + 2 * b * Fd / pi))
        d_w[2 + j] = -Hy / (2 * pi)
        e_w[2 + j] = -Hd / (2 * pi)
    L_w = 2 * pi * rho * b
    Mm_w = pi * rho * b**2

    def stack(Lr, Mr, Gr):
        Lr, Mr = np.asarray(Lr, float), np.asarray(Mr, float)
        return np.vstack([Lr, Mr + b * e * Lr] + [np.asarray(g, float) for g in Gr])

    N_acc = stack(L_acc, Mm_acc, GF_acc)
    N_rate = stack(L_rate, Mm_rate, GF_rate)
    N_disp = stack(L_disp, Mm_disp, GF_disp)
    n_w = np.array([L_w, Mm_w + b * e * L_w] + GF_w)
    d_w[:2] = [-1.0, b * (0.5 - e)]
    e_w[:2] = [0.0, 1.0]
    if not acceleration_terms:
        N_acc = np.zeros_like(N_acc)
    return LoadCoefficients(N_acc, N_rate, N_disp, n_w, d_w, e_w)


@dataclass(frozen=True)
class PressureCoefficients:
    """Coefficients of ``Δp(ε_p)`` in powers of ``U0`` (see :func:`pressure_coefficients`).

    ``Δp = p_acc·q̈ + U0 p_rate·q̇ + U0² p_disp·q + U0 (p_weff w_eff + p_w34 w_3/4 + p_gust w_g)``.
    ``steady_per_beta`` is ``∂f_dydx/∂ε - H_dydx/√(1-ε_p²)``: the steady ``Δp`` per unit
    ``β`` divided by ``ρU0²/π`` (the bracket of the pressure controller's gain).
    """

    eps_p: float
    p_acc: np.ndarray
    p_rate: np.ndarray
    p_disp: np.ndarray
    p_weff: float
    p_w34: float
    p_gust: float
    steady_per_beta: float

    def terms(self, U):
        """The coefficients at speeds ``U`` (shape ``(k,)``), keyed by the signal they multiply.

        ``{'qdd': (k, nq), 'qd': (k, nq), 'q': (k, nq), 'w_eff': (k,), 'w34': (k,),
        'w_g': (k,)}``; ``Δp`` is their sum times the signals, docs/theory.md (T.35).

        Parameters
        ----------
        U : array_like, shape (k,)
            Flow speeds U0 [m/s].

        Returns
        -------
        dict
            Signal name -> coefficient array.
        """

        U = np.asarray(U, dtype=float)[:, None]
        return {
            "qdd": np.broadcast_to(self.p_acc, (U.shape[0], self.p_acc.size)),
            "qd": U * self.p_rate,
            "q": U**2 * self.p_disp,
            "w_eff": U[:, 0] * self.p_weff,
            "w34": U[:, 0] * self.p_w34,
            "w_g": U[:, 0] * self.p_gust,
        }


def pressure_coefficients(section, integrals, sensor) -> PressureCoefficients:
    """Pressure jump ``Δp = p_lower - p_upper`` at ``ε_p`` (docs/theory.md §3, paper P.16).

    ::

        Δp = ρ{ -2U0 A_r ε/√(1-ε²) + U0 b α̇ (1-2ε²)/√(1-ε²)
                + 2b (U0 α̇ - ÿ - b ε_ea α̈) √(1-ε²) + b² α̈ ε √(1-ε²) }
             + (ρ/π){ U0² β ∂f_dydx/∂ε + U0 b β̇ [∂f_y/∂ε + f_dydx] + b² β̈ f_y }
             + 2ρU0 w_eff √((1-ε)/(1+ε)) + 2ρU0 w_3/4 ε/√(1-ε²),
        A_r = U0 α - ẏ - b ε_ea α̇ + w_g

    A uniform vertical gust ``w_g`` is, for the pressure, the same as a heave velocity
    ``-ẏ``: it enters ``A_r`` as well as ``w_3/4``.  (docs/theory.md adds ``w_g`` to ``w_3/4``
    only; then the ``ε/√(1-ε²)`` terms of a gust do not cancel and ``Δp`` integrates to
    a pitching moment the loads do not have.  With ``w_g`` in ``A_r``, ``b∫Δp dε``,
    ``-b²∫Δp (ε-ε_ea) dε`` and ``b²∫Δp ū dε`` equal ``L``, ``M`` and ``GF`` for every
    term, gust included; ``tests/test_model.py`` checks it by quadrature.)

    Parameters
    ----------
    section : Section
    integrals : ShapeIntegrals
    sensor : SensorIntegrals
        ``f_y, f_dydx, ∂f_y/∂ε, ∂f_dydx/∂ε`` at the sensor point ``sensor.eps_p``.
    """
    rho, b, e = section.rho, section.b, section.eps_ea
    x = sensor.eps_p
    s = math.sqrt(1.0 - x * x)
    pi = math.pi
    fy, fx = np.atleast_1d(sensor.f_y), np.atleast_1d(sensor.f_dydx)
    dfy, dfx = np.atleast_1d(sensor.df_y), np.atleast_1d(sensor.df_dydx)
    p_acc = rho * np.array(
        [-2 * b * s, -2 * b**2 * e * s + b**2 * x * s] + [b**2 * v / pi for v in fy]
    )
    p_rate = rho * np.array(
        [
            2 * x / s,
            2 * b * x * e / s + b * (1 - 2 * x * x) / s + 2 * b * s,
        ]
        + [b * (a + c) / pi for a, c in zip(dfy, fx)]
    )
    p_disp = rho * np.array([0.0, -2 * x / s] + [v / pi for v in dfx])
    H = integrals.H_dydx
    steady = sensor.df_dydx - np.asarray(H) / s if np.ndim(H) else sensor.df_dydx - H / s
    return PressureCoefficients(
        eps_p=x,
        p_acc=p_acc,
        p_rate=p_rate,
        p_disp=p_disp,
        p_weff=2 * rho * math.sqrt((1 - x) / (1 + x)),
        p_w34=2 * rho * x / s,
        p_gust=-2 * rho * x / s,
        steady_per_beta=steady,
    )
