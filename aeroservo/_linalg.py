"""The one solve of a descriptor pencil, ``M = E⁻¹A`` and its slope, and the one
condition number of its ``E``.

Used by the Laurent pencil (:meth:`aeroservo.model.descriptor.LaurentPencil.operator`,
where ``E`` varies in many rows or the low-rank update would cancel), by the model's
diagnostics and by the continuation engine.  Base layer: numpy only.
"""

from __future__ import annotations

import numpy as np

__all__ = ["solve_pencil", "equilibrated_cond"]


def solve_pencil(E, A, dE=None, dA=None):
    """``M = E⁻¹A`` and, given the slopes, ``dM = E⁻¹(A' - E' M)``, for stacks of matrices.

    One factorization of each ``E`` solves for ``E⁻¹[A, A', E']`` at once.

    Parameters
    ----------
    E, A : ndarray, shape (k, n, n)
        The pencil at ``k`` parameter values.
    dE, dA : ndarray, shape (k, n, n), optional
        Their derivatives with respect to the parameter (both or neither).

    Returns
    -------
    M : ndarray, shape (k, n, n)
    dM : ndarray or None
        ``dM/dp`` (None without the slopes).

    Raises
    ------
    numpy.linalg.LinAlgError
        Where an ``E`` is exactly singular.
    """
    if dE is None:
        return np.linalg.solve(E, A), None
    n = A.shape[-1]
    X = np.linalg.solve(E, np.concatenate([A, dA, dE], axis=-1))
    M = X[..., :n]
    return M, X[..., n : 2 * n] - X[..., 2 * n :] @ M


def equilibrated_cond(E):
    """The 2-norm condition numbers of ``D⁻¹ E D⁻¹``, ``D = diag(√|E_ii|)`` (a zero
    diagonal entry scaled by 1): free of the units of the states (m, rad, flap units).

    Parameters
    ----------
    E : ndarray, shape (k, n, n) or (n, n)

    Returns
    -------
    ndarray, shape (k,) or float
        ``inf`` (or NaN) where ``E`` is singular.
    """
    E = np.asarray(E)
    d = np.sqrt(np.abs(np.diagonal(E, axis1=-2, axis2=-1)))
    d = np.where(d == 0, 1.0, d)
    with np.errstate(all="ignore"):
        return np.linalg.cond(E / d[..., :, None] / d[..., None, :])
