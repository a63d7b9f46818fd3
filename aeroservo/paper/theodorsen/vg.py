"""The k-method (V-g): the eigenvalues of the flutter equations (1) at each reduced frequency,
modes followed by their eigenvectors, a second opinion on the determinant method
(docs/theory.md §9).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .determinant import _point
from .functions import _check_k, _renamed, theodorsen_function
from .section import TypicalSection, _system_matrix

__all__ = ["VgResult", "vg_method"]


@dataclass(frozen=True, eq=False)
class VgResult:
    """Result of :func:`vg_method`.

    Attributes
    ----------
    k : ndarray, shape ``(n_k,)``
        Reduced frequencies (descending, so speed mostly increases along the arrays).
    Z : ndarray of complex, shape ``(n_k, n)``
        Eigenvalues ``Z = (1 + ig)(ω_α/ω)²`` per mode, tracked from ``k`` to ``k``.
    V, g, omega_ratio : ndarray, shape ``(n_k, n)``
        ``U/(bω_α) = (1/k)/√Re Z``, required damping ``g = Im Z/Re Z``, ``ω/ω_α = 1/√Re Z``
        (NaN where ``Re Z <= 0`` or ``Z`` is infinite).
    points : list of FlutterPoint
        Where a mode's ``g`` crosses the section's structural damping, refined, by speed.
    onset : list of bool
        For each point, ``True`` if ``g`` rises through the structural damping with speed.
    """

    section: TypicalSection
    k: np.ndarray
    Z: np.ndarray
    V: np.ndarray
    g: np.ndarray
    omega_ratio: np.ndarray
    points: list
    onset: list

    @property
    def reduced_flutter_speed(self) -> float | None:
        """Lowest ``U/(bω_α)`` at which a mode's required damping rises through ``section.g``."""
        ups = [p.U_reduced for p, up in zip(self.points, self.onset) if up]
        return min(ups) if ups else None

    @property
    def flutter_speed(self) -> float | None:
        """Deprecated name of :attr:`reduced_flutter_speed` (a reduced speed, not m/s)."""
        _renamed("flutter_speed", "reduced_flutter_speed")
        return self.reduced_flutter_speed

    def plot(self, axes=None):
        """V-g and V-ω/ω_α diagrams.

        Parameters
        ----------
        axes : pair of matplotlib axes, optional
            For ``g`` and ``ω/ω_α`` against ``U/(bω_α)``; a new figure if None.

        Returns
        -------
        pair of matplotlib axes
        """
        from ...plotting.theodorsen import plot_vg

        return plot_vg(self, axes=axes)


def _vg_eig(section, k, C):
    """Eigenvalues ``Z`` and eigenvectors of ``B q = Z Ω q`` (via ``Ω q = (1/Z) B q``) per k."""
    B = _system_matrix(section, k, C)
    Om = np.diag(section.stiffness_diagonal()).astype(complex)
    lam, vec = np.linalg.eig(np.linalg.solve(B, np.broadcast_to(Om, B.shape)))
    with np.errstate(divide="ignore", invalid="ignore"):
        Z = np.where(
            np.abs(lam) > 1e-14 * np.max(np.abs(lam), axis=-1, keepdims=True), 1.0 / lam, np.inf
        )
    return Z, vec


def _mac(u, v):
    return abs(np.vdot(u, v)) ** 2 / (np.vdot(u, u).real * np.vdot(v, v).real)


def vg_method(section: TypicalSection, k_values=None, C=theodorsen_function):
    """k-method (V-g): eigenvalues ``Z = (1 + ig)(ω_α/ω)²`` of (1) at each ``k``.

    At each ``k``, ``[Z Ω - M - A(k)] q = 0`` is a complex generalized eigenproblem; each
    eigenvalue gives ``ω/ω_α = 1/√Re Z``, ``U/(bω_α) = (1/k)/√Re Z`` and the damping
    ``g = Im Z/Re Z`` that a neutral oscillation would need.  Modes are followed from ``k``
    to ``k`` by the modal assurance criterion of the eigenvectors.  Flutter is where ``g``
    of a mode reaches the section's structural damping ``section.g``, refined by brentq on
    ``1/k``.  A second opinion on :func:`flutter`, solving the same equations.

    Parameters
    ----------
    section : TypicalSection
    k_values : array_like, optional
        Reduced frequencies (> 0); default 1500 values geometric from 20 down to 0.05.
    C : callable
        ``C(k)``.

    Returns
    -------
    VgResult
    """
    if k_values is None:
        k_values = np.geomspace(20.0, 0.05, 1500)
    k = np.sort(_check_k(np.atleast_1d(k_values)).ravel())[::-1]
    if k.size < 2:
        raise ValueError("k_values needs at least two reduced frequencies")
    Z, vec = _vg_eig(section, k, C)
    n = section.n_dof
    perms = list(itertools.permutations(range(n)))
    for i in range(1, k.size):
        score = [
            sum(_mac(vec[i - 1][:, j], vec[i][:, perm[j]]) for j in range(n)) for perm in perms
        ]
        perm = list(perms[int(np.argmax(score))])
        Z[i] = Z[i][perm]
        vec[i] = vec[i][:, perm]
    with np.errstate(invalid="ignore", divide="ignore"):
        ok = np.isfinite(Z) & (Z.real > 0)
        X = np.where(ok, Z.real, np.nan)
        g = np.where(ok, Z.imag / Z.real, np.nan)
        V = (1.0 / k)[:, None] / np.sqrt(X)
        w = 1.0 / np.sqrt(X)

    points, onset = [], []
    gs = section.g
    for j in range(n):
        f = g[:, j] - gs
        for i in np.nonzero(f[:-1] * f[1:] < 0)[0]:
            ref = vec[i][:, j]

            def g_of(inv):
                Zi, vi = _vg_eig(section, np.array([1.0 / inv]), C)
                m = int(np.argmax([_mac(ref, vi[0][:, jj]) for jj in range(n)]))
                return Zi[0, m]

            inv = brentq(
                lambda s: (lambda z: z.imag / z.real - gs)(g_of(s)),
                1.0 / k[i],
                1.0 / k[i + 1],
                xtol=1e-13,
            )
            z = g_of(inv)
            points.append(_point(inv, float(z.real)))
            onset.append(bool(V[i + 1, j] > V[i, j]) == bool(f[i + 1] > 0))
    order = np.argsort([p.U_reduced for p in points])
    points = [points[o] for o in order]
    onset = [onset[o] for o in order]
    return VgResult(section, k, Z, V, g, w, points, onset)
