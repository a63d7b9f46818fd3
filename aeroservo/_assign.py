"""A one-to-one assignment of small cost matrices, cheapest free pairs first.

:func:`greedy_assignment` pairs the rows and columns of a square cost matrix by walking its
entries from the cheapest up and keeping every pair whose row and column are both still
free.  It is not the optimal (Hungarian) assignment of
``scipy.optimize.linear_sum_assignment`` in general, but it is exact where the package uses
it: pairing two sets of eigenvalues (or eigenvectors) that should agree, either to rounding
or to a small step of a continuation.  There every element has one partner much closer than
any other element, the cheapest entry of the whole matrix is such a true pair, and removing
it leaves a smaller problem of the same kind, so cheapest-first finds exactly the true
pairs.  (A repeated eigenvalue has several partners within rounding; any pairing among them
gives distances at rounding level too.)

The pencil diagnostic (:mod:`aeroservo.model.diagnostics`) is that case: the eigenvalues
of the fast Laurent pencil and of the direct descriptor agree to rounding for a sound
model, and then the pairs found are the optimal ones.  When they do *not* agree, no
pairing is "right": the largest distance of the pairs is large under any assignment,
larger than the tolerance, and the diagnostic warns either way.

It needs only numpy, so the callers do not load scipy (about 0.3 s of imports) for a
9x9 matrix.
"""

from __future__ import annotations

import numpy as np

__all__ = ["greedy_assignment"]


def greedy_assignment(cost):
    """A one-to-one assignment of the rows of ``cost`` to its columns, cheapest first.

    The cheapest entry ``(i, j)`` whose row ``i`` and column ``j`` are both free is kept,
    ``n`` times (the same pairs as walking the entries in increasing order, equal entries
    in row-major order, and keeping those with a free row and column).  The result is the optimal assignment whenever each
    row's true partner is cheaper than every other entry of its row and column that is
    still free (module notes); otherwise it is a valid, possibly suboptimal, one-to-one
    assignment.  A stack of matrices is assigned matrix by matrix in one pass.

    Parameters
    ----------
    cost : array_like, shape (n, n) or (c, n, n)
        Real costs (e.g. distances between two sets of ``n`` eigenvalues); NaN and
        infinite entries are taken last.

    Returns
    -------
    numpy.ndarray of int, shape (n,) or (c, n)
        ``out[..., i]`` is the column assigned to row ``i`` (a permutation of ``0..n-1``).

    Examples
    --------
    >>> greedy_assignment([[0.1, 5.0], [0.2, 3.0]]).tolist()
    [0, 1]
    """
    cost = np.asarray(cost, dtype=float)
    if cost.ndim not in (2, 3) or cost.shape[-1] != cost.shape[-2]:
        raise ValueError(f"cost must be a square matrix or a stack of them, got shape {cost.shape}")
    single = cost.ndim == 2
    work = np.array(cost[None] if single else cost)
    work[~np.isfinite(work)] = np.finfo(float).max  # after every finite entry
    c, n = work.shape[:2]
    out = np.empty((c, n), dtype=int)
    at = np.arange(c)
    flat = work.reshape(c, n * n)
    for _ in range(n):
        i, j = np.divmod(np.argmin(flat, axis=1), n)
        out[at, i] = j
        work[at, i, :] = np.inf  # row i and column j are taken
        work[at, :, j] = np.inf
    return out[0] if single else out
