"""Theodorsen's function ``C(k)``, its rational (indicial) approximations and Theodorsen's
T-functions (NACA Report 496; docs/theory.md §3 and §9).

The bottom of the frequency-domain reference: the typical section, the determinant method
and the k-method build on these.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.special import hankel2

from ..._checks import check_finite, check_in_open_interval

__all__ = ["theodorsen_function", "jones_function", "TFunctions", "T_functions"]

#: Jones' two-term flat-plate approximation of Wagner's function (docs/theory.md §3).
JONES_A = (0.165, 0.335)
JONES_B = (0.0455, 0.3)


def _renamed(old, new):
    warnings.warn(
        f"{old} is deprecated (it is U/(bω_α), not m/s); use {new}",
        DeprecationWarning,
        stacklevel=3,
    )


def _check_k(k):
    """Return ``k`` as a float array, raising unless every value is finite and > 0."""
    try:
        karr = np.asarray(k, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"reduced frequency k must be real, got {k!r}") from None
    if not np.all(np.isfinite(karr)) or np.any(karr <= 0):
        raise ValueError(f"reduced frequency k must be finite and > 0, got {k!r}")
    return karr


def theodorsen_function(k):
    """Theodorsen's function ``C(k) = F + iG`` (NACA 496, exp(iωt) convention).

    ``C(k) = H1⁽²⁾(k) / (H1⁽²⁾(k) + i H0⁽²⁾(k))`` with the Hankel functions of the second
    kind (docs/theory.md §9).  ``C → 1`` as ``k → 0`` and ``C → 1/2`` as ``k → ∞``; its
    imaginary part is negative (the circulatory lift lags the motion).

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ``ωb/U`` (> 0).

    Returns
    -------
    complex or ndarray of complex
        ``C(k)``, same shape as ``k``.

    Raises
    ------
    ValueError
        If any ``k`` is not finite or ``<= 0``.
    """
    karr = _check_k(k)
    h1 = hankel2(1, karr)
    h0 = hankel2(0, karr)
    out = h1 / (h1 + 1j * h0)
    return out[()] if out.ndim == 0 else out


def jones_function(k, A=JONES_A, b=JONES_B):
    """Rational approximation of ``C(k)`` from an indicial function ``φ(τ) = 1 - Σ A_i e^{-b_i τ}``.

    The harmonic response of the lag states of docs/theory.md §3 (P.10-P.11) is exactly::

        C(k) ≈ 1 - Σ_i A_i (ik) / (ik + b_i)

    so running the frequency-domain solver with this function reproduces what the state-space
    tool computes with the same coefficients.  The defaults are R.T. Jones' two flat-plate
    terms ``A = (0.165, 0.335)``, ``b = (0.0455, 0.3)``.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency (> 0).
    A, b : sequence of float
        Amplitudes and exponents (``b_i > 0``) of the indicial function.

    Returns
    -------
    complex or ndarray of complex
    """
    karr = _check_k(k)
    A = np.atleast_1d(np.asarray(A, dtype=float))
    bb = np.atleast_1d(np.asarray(b, dtype=float))
    if A.shape != bb.shape or A.ndim != 1:
        raise ValueError(f"A and b must be 1-D sequences of equal length, got {A!r} and {bb!r}")
    if not np.all(np.isfinite(A)) or not np.all(np.isfinite(bb)) or np.any(bb <= 0):
        raise ValueError(f"A must be finite and b finite and > 0, got A={A!r}, b={bb!r}")
    ik = 1j * karr[..., None]
    out = 1.0 - np.sum(A * ik / (ik + bb), axis=-1)
    return out[()] if out.ndim == 0 else out


# --------------------------------------------------------------------------------------------
# Theodorsen's T-functions (NACA 496)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TFunctions:
    """Theodorsen's T-functions of hinge ``c`` and elastic axis ``a`` (NACA 496).

    Closed forms as in docs/theory.md §9, ``s = √(1-c²)``, ``θ = arccos c``.  Their thin-airfoil
    meaning for the rigid flap ``u = -(x - c)`` on ``x > c`` (``Λ`` the kernel of docs/theory.md
    §3, all integrals over ``[c, 1]``)::

        T1  = -2 ∫ (x-c) √(1-x²) dx                 T4  = -2 ∫ √(1-x²) dx
        T8  = T1 + ∫ x √(1-x²) dx                    T7  = -∫ (x-c) x √(1-x²) dx - c T1
        T9  = ½ ∫ (x - 2a) √(1-x²) dx                T13 = ½ ∫ (x-c)(x-2a) √(1-x²) dx
        T10 = ∫ √((1+x)/(1-x)) dx                    T11 = 2 ∫ (x-c) √((1+x)/(1-x)) dx
        T12 = T11 + 2 T4
        T5  = ∫∫ Λ(x, ξ) dx dξ                       T3  = ∫∫ (x-c)(ξ-c) Λ(x, ξ) dx dξ
        T2  = ∫∫ (x-c) Λ(x, ξ) dx dξ

    ``T14 = 1/16 + ac/2`` is kept for completeness; the loads of docs/theory.md §9 do not use it.
    """

    a: float
    c: float
    T1: float
    T2: float
    T3: float
    T4: float
    T5: float
    T7: float
    T8: float
    T9: float
    T10: float
    T11: float
    T12: float
    T13: float
    T14: float


def T_functions(a, c):
    """Evaluate Theodorsen's T-functions (docs/theory.md §9, NACA 496).

    Parameters
    ----------
    a : float
        Elastic axis, half chords aft of mid-chord.
    c : float
        Flap hinge, half chords aft of mid-chord, ``-1 < c < 1``.

    Returns
    -------
    TFunctions

    Raises
    ------
    ValueError
        If ``c`` is not inside the chord or ``a`` is not finite.
    """
    check_finite("a", a)
    check_in_open_interval("c", c, -1.0, 1.0, "the chord (hinge between LE and TE)")
    a = float(a)
    c = float(c)
    s = math.sqrt(1.0 - c * c)
    th = math.acos(c)
    T1 = -s * (2.0 + c * c) / 3.0 + c * th
    T2 = c * (1.0 - c * c) - s * (1.0 + c * c) * th + c * th * th
    T3 = (
        -(0.125 + c * c) * th * th
        + c * s * th * (7.0 + 2.0 * c * c) / 4.0
        - (1.0 - c * c) * (5.0 * c * c + 4.0) / 8.0
    )
    T4 = -th + c * s
    T5 = -(1.0 - c * c) - th * th + 2.0 * c * s * th
    T7 = -(0.125 + c * c) * th + c * s * (7.0 + 2.0 * c * c) / 8.0
    T8 = -s * (2.0 * c * c + 1.0) / 3.0 + c * th
    T9 = 0.5 * (s**3 / 3.0 + a * T4)
    T10 = s + th
    T11 = th * (1.0 - 2.0 * c) + s * (2.0 - c)
    T12 = s * (2.0 + c) - th * (2.0 * c + 1.0)
    T13 = 0.5 * (-T7 - (c - a) * T1)
    T14 = 1.0 / 16.0 + 0.5 * a * c
    return TFunctions(a, c, T1, T2, T3, T4, T5, T7, T8, T9, T10, T11, T12, T13, T14)
