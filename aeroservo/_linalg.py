"""The one solve of a descriptor pencil: ``M = E⁻¹A`` and its slope.

Used by the Laurent pencil (:meth:`aeroservo.model.descriptor.LaurentPencil.operator`,
where ``E`` varies in many rows or the low-rank update would cancel) and by the
continuation engine for problems without a fast operator.  Base layer: numpy only.
"""

from __future__ import annotations

import numpy as np

__all__ = ["solve_pencil"]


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
