"""Theodorsen & Garrick's determinant method (NACA Report 685): flutter where the real and
the imaginary part of the flutter determinant share a real positive root (docs/theory.md §9).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .functions import _renamed, theodorsen_function
from .section import TypicalSection, determinant_coefficients

__all__ = ["FlutterPoint", "TheodorsenFlutterResult", "flutter"]


@dataclass(frozen=True)
class FlutterPoint:
    """One neutral-stability point: ``U/(bω_α)``, ``k``, ``ω/ω_α`` and ``X = (ω_α/ω)²``."""

    U_reduced: float
    k: float
    omega_ratio: float
    X: float


def _sylvester_resultant(f, g):
    """Resultant of the polynomials with descending coefficients ``f[..., :]``, ``g[..., :]``."""
    p = f.shape[-1] - 1
    q = g.shape[-1] - 1
    if p == 0 or q == 0:
        return f[..., 0] ** q * g[..., 0] ** p
    size = p + q
    S = np.zeros(f.shape[:-1] + (size, size))
    for r in range(q):
        S[..., r, r : r + p + 1] = f
    for r in range(p):
        S[..., q + r, r : r + q + 1] = g
    return np.linalg.det(S)


@dataclass(frozen=True, eq=False)
class TheodorsenFlutterResult:
    """Result of :func:`flutter` (Theodorsen & Garrick's determinant method).

    Attributes
    ----------
    section : TypicalSection
    points : list of FlutterPoint
        Every neutral point found in the ``1/k`` range, sorted by ``U_reduced``.
    inv_k : ndarray
        The ``1/k`` grid scanned.
    sqrtX_re, sqrtX_im : ndarray, shape ``(len(inv_k), n)``
        ``√X`` of the real positive roots of ``Re D`` and ``Im D`` (ascending; NaN where a
        root is complex, negative or absent): Theodorsen & Garrick's branch curves.
    message : str
    """

    section: TypicalSection
    points: list
    inv_k: np.ndarray
    sqrtX_re: np.ndarray
    sqrtX_im: np.ndarray
    message: str

    @property
    def reduced_flutter_speed(self) -> float | None:
        """Lowest ``U/(bω_α)`` at which ``Re D`` and ``Im D`` share a positive root, or None."""
        return self.points[0].U_reduced if self.points else None

    @property
    def flutter_speed(self) -> float | None:
        """Deprecated name of :attr:`reduced_flutter_speed` (a reduced speed, not m/s)."""
        _renamed("flutter_speed", "reduced_flutter_speed")
        return self.reduced_flutter_speed

    @property
    def k(self) -> float | None:
        """Reduced frequency of the lowest flutter point, or None."""
        return self.points[0].k if self.points else None

    @property
    def omega_ratio(self) -> float | None:
        """``ω/ω_α`` of the lowest flutter point, or None."""
        return self.points[0].omega_ratio if self.points else None

    @property
    def X(self) -> float | None:
        """``X = (ω_α/ω)²`` of the lowest flutter point, or None."""
        return self.points[0].X if self.points else None

    def plot(self, ax=None):
        """``√X`` of the roots of ``Re D`` and ``Im D`` against ``1/k``, flutter points marked.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure if None.

        Returns
        -------
        matplotlib.axes.Axes
        """
        from ...plotting.theodorsen import plot_determinant_roots

        return plot_determinant_roots(self, ax=ax)


def _positive_real_roots(desc, tol=1e-7):
    """Real positive roots (ascending) of the polynomial with descending coefficients ``desc``."""
    if not np.any(desc):
        return np.array([])
    r = np.roots(desc)
    r = r[np.abs(r.imag) <= tol * np.maximum(1.0, np.abs(r))].real
    return np.sort(r[r > 0])


def flutter(
    section: TypicalSection, k_range=(0.05, 20.0), n_k=2000, C=theodorsen_function, xtol=1e-13
):
    """Flutter by Theodorsen & Garrick's method (NACA 685): common root of ``Re D`` and ``Im D``.

    For each ``1/k`` on a geometric grid, the exact coefficients of ``D(X)`` are formed
    (:func:`determinant_coefficients`); ``Re D`` and ``Im D`` are real polynomials in ``X``
    (degree ≤ 2 for two DOF, ≤ 3 for three; the imaginary part loses its top power when
    ``g = 0``).  They share a root exactly where their Sylvester resultant vanishes; a sign
    change of the resultant (each polynomial normalized by the largest coefficient modulus at
    that ``k``, which keeps the sign) between grid points brackets a common root, which is
    refined by :func:`scipy.optimize.brentq` on ``1/k`` (``xtol``), not read off the grid.
    The common root ``X_f`` must be real and positive (brackets from a common negative root
    are dropped).  Then ``U/(bω_α) = (1/k_f)/√X_f``, ``ω/ω_α = 1/√X_f``.

    With structural damping ``g``, the structural terms carry ``X (1 + ig)`` (NACA 685), so
    ``X`` is still the real unknown and ``d_j`` carries ``(1 + ig)^j``: the result is the
    neutral point of the section *with* that damping.

    Parameters
    ----------
    section : TypicalSection
    k_range : (float, float)
        Reduced frequencies scanned, ``k_min < k_max``; the grid runs in ``1/k`` from
        ``1/k_max`` to ``1/k_min`` (default 0.05 to 20).
    n_k : int
        Number of grid points (geometric in ``1/k``).
    C : callable
        ``C(k)``; :func:`theodorsen_function` (exact) or e.g. :func:`jones_function`.
    xtol : float
        Absolute tolerance on ``1/k`` of the root refinement.

    Returns
    -------
    TheodorsenFlutterResult
        All neutral points, sorted by speed (the lowest is the flutter speed of a section
        stable at low speed; the method itself does not tell onset from recovery).
    """
    inv_k = _inverse_k_grid(k_range, n_k)
    det = _SplitDeterminant(section, C, inv_k)
    res = det.resultant(det.re, det.im)
    sgn = np.sign(res)
    points = []
    for inv in inv_k[np.nonzero(sgn == 0)[0]]:  # resultant exactly zero on a grid point (rare)
        X = det.common_root(inv)
        if X is not None:
            points.append(_point(inv, X))
    for i in np.nonzero(sgn[:-1] * sgn[1:] < 0)[0]:
        inv = brentq(det.at, inv_k[i], inv_k[i + 1], xtol=xtol, rtol=4 * np.finfo(float).eps)
        X = det.common_root(inv)
        if X is not None:
            points.append(_point(inv, X))
    points.sort(key=lambda pt: pt.U_reduced)
    sq_re, sq_im = det.branch_curves(section.n_dof)
    return TheodorsenFlutterResult(section, points, inv_k, sq_re, sq_im, _message(points, inv_k))


def _inverse_k_grid(k_range, n_k):
    """The geometric ``1/k`` grid of :func:`flutter`, its arguments checked."""
    k_min, k_max = (float(v) for v in k_range)
    if not (0 < k_min < k_max and math.isfinite(k_max)):
        raise ValueError(f"k_range={k_range!r} must satisfy 0 < k_min < k_max")
    if int(n_k) < 3:
        raise ValueError(f"n_k={n_k!r} must be at least 3")
    return np.geomspace(1.0 / k_max, 1.0 / k_min, int(n_k))


def _degree(c):
    """Formal degree of coefficient rows ``c`` (ascending): powers that vanish over the whole
    grid dropped (``Im d_n = 0`` when ``g = 0``, ``d_n = 0`` when ``ω_h = 0`` or ``ω_β = 0``)."""
    big = np.max(np.abs(c), axis=0) > 1e-12
    return int(np.nonzero(big)[0].max()) if big.any() else 0


class _SplitDeterminant:
    """``Re D`` and ``Im D`` of one section as real polynomials in ``X`` over a ``1/k`` grid:
    normalized coefficients ``re``, ``im`` (ascending), formal degrees ``p``, ``q``."""

    def __init__(self, section, C, inv_k):
        self.section, self.C, self.inv_k = section, C, inv_k
        self.re, self.im = self.split(inv_k)
        self.p, self.q = _degree(self.re), _degree(self.im)

    def split(self, inv):
        """Normalized real and imaginary coefficient arrays (ascending) at ``1/k = inv``."""
        d = determinant_coefficients(self.section, 1.0 / np.asarray(inv), self.C)
        d = d / np.max(np.abs(d), axis=-1, keepdims=True)
        return d.real, d.imag

    def resultant(self, re_c, im_c):
        """Sylvester resultant of ``Re D`` and ``Im D`` (zero where they share a root)."""
        return _sylvester_resultant(re_c[..., self.p :: -1], im_c[..., self.q :: -1])

    def at(self, inv):
        """The resultant at one ``1/k``."""
        r, i = self.split(np.array([inv]))
        return float(self.resultant(r, i)[0])

    def common_root(self, inv):
        """The real positive root ``X`` shared by ``Re D`` and ``Im D`` at ``1/k = inv``, or
        None."""
        p, q = self.p, self.q
        r, i = self.split(np.array([inv]))
        rr = np.roots(r[0, p::-1]) if p > 0 else np.array([])
        ri = np.roots(i[0, q::-1]) if q > 0 else np.array([])
        if rr.size == 0 or ri.size == 0:
            return None
        dist = np.abs(rr[:, None] - ri[None, :])
        a_, b_ = np.unravel_index(np.argmin(dist), dist.shape)
        x = rr[a_]
        if abs(x.imag) > 1e-6 * abs(x) or x.real <= 0 or dist[a_, b_] > 1e-5 * abs(x):
            return None
        return float(x.real)

    def branch_curves(self, n):
        """``√X`` of the real positive roots of ``Re D`` and ``Im D`` on the grid (NaN-padded
        to ``n`` columns): Theodorsen & Garrick's branch curves."""
        sq_re = np.full((self.inv_k.size, n), np.nan)
        sq_im = np.full((self.inv_k.size, n), np.nan)
        for j in range(self.inv_k.size):
            for arr, out, deg in ((self.re, sq_re, self.p), (self.im, sq_im, self.q)):
                r = _positive_real_roots(arr[j, deg::-1]) if deg > 0 else np.array([])
                out[j, : r.size] = np.sqrt(r)
        return sq_re, sq_im


def _message(points, inv_k):
    """The summary line of :func:`flutter`."""
    if points:
        return (
            f"{len(points)} flutter point(s); lowest U/(bω_α) = {points[0].U_reduced:.6g} "
            f"at k = {points[0].k:.6g}, ω/ω_α = {points[0].omega_ratio:.6g}"
        )
    return (
        f"no flutter point for 1/k in [{inv_k[0]:.4g}, {inv_k[-1]:.4g}]: Re D and Im D "
        "share no positive root there (widen k_range)"
    )


def _point(inv_k, X):
    return FlutterPoint(
        U_reduced=inv_k / math.sqrt(X), k=1.0 / inv_k, omega_ratio=1.0 / math.sqrt(X), X=X
    )
