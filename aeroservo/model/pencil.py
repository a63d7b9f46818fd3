"""The Laurent pencil: a model's descriptor as a polynomial in ``U0`` (docs/theory.md §8).

Every term of the section model is a power ``U0^p``, ``p = -2..2``, so ``E, A, B`` are
recovered exactly from five evaluations of the descriptor; :class:`LaurentPencil`
evaluates them, their derivative in ``U0`` and ``E⁻¹A`` for many speeds at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._linalg import solve_pencil

__all__ = ["LaurentPencil"]


@dataclass(frozen=True)
class LaurentPencil:
    """``E(U), A(U), B(U) = Σ_p U^p (E_p, A_p, B_p)``, ``p = powers``, batched evaluation.

    The coefficients are stored flattened side by side, so that one evaluation at ``k``
    speeds is a single ``(k, n_p) @ (n_p, size)`` matrix product.
    """

    powers: np.ndarray
    coef: np.ndarray
    shapes: tuple

    #: Relative size below which a fitted term is rounding residue (see :meth:`fit`).
    RESIDUE = 1e-11

    @classmethod
    def fit(cls, descriptor, nodes, powers=(-2, -1, 0, 1, 2)):
        """Coefficients from ``descriptor`` at ``len(powers)`` nodes (Vandermonde solve)."""
        powers = np.asarray(powers)
        V = nodes[:, None] ** powers[None, :]
        mats = descriptor(nodes)
        flat = np.hstack([M.reshape(len(nodes), -1) for M in mats])
        coef = np.linalg.solve(V, flat)
        # Rounding leaves ~1e-14 residues in powers an entry does not have; far from the
        # nodes (U0 -> 0 for p < 0, U0 -> inf for p > 0) they would grow without bound,
        # so a term below RESIDUE of the entry's largest term at the middle node is zero.
        mid = float(np.sqrt(nodes.min() * nodes.max()))
        term = np.abs(coef) * mid ** powers[:, None].astype(float)
        coef[term <= cls.RESIDUE * term.max(axis=0, keepdims=True)] = 0.0
        return cls(powers, coef, tuple(M.shape[1:] for M in mats))

    def __call__(self, U):
        """``(E, A, B)`` at speeds ``U``, each of shape ``(len(U),) + shape`` (T.80)."""
        U = np.atleast_1d(np.asarray(U, dtype=float))
        return self._split(np.power.outer(U, self.powers.astype(float)) @ self.coef, U.size)

    def derivative(self, U):
        """``(dE/dU0, dA/dU0, dB/dU0)`` at speeds ``U``: ``Σ_p p U^(p-1) (E_p, A_p, B_p)``.

        The closed-form derivative of the Laurent polynomial docs/theory.md (T.80), for the
        Newton refinement of the crossings (``dλ/dU0`` from left and right eigenvectors).

        Parameters
        ----------
        U : float or array_like
            Flow speeds ``U0`` [m/s], > 0 (negative powers ``p`` are singular at 0).

        Returns
        -------
        tuple of ndarray
            ``(dE/dU0, dA/dU0, dB/dU0)``, each of shape ``(len(U),) + shape``, in the units
            of ``E``, ``A``, ``B`` per m/s.
        """
        U = np.atleast_1d(np.asarray(U, dtype=float))
        p = self.powers.astype(float)
        V = p[None, :] * np.power.outer(U, p - 1.0)
        return self._split(V @ self.coef, U.size)

    def operator(self, U, derivative=False):
        """``M = E⁻¹A`` at speeds ``U`` and, if asked, ``dM/dU0 = E⁻¹(A' - E' M)`` (T.80).

        Where ``E`` does not depend on the speed (every model without the acceleration
        feed-through of a pressure controller), ``M = Σ_p U0^p E⁻¹A_p`` with the products
        ``E⁻¹A_p`` computed once: one matrix product per batch, no factorization; where
        ``E`` varies in a few rows, the low-rank update docs/theory.md (T.118).

        Parameters
        ----------
        U : float or array_like
            Flow speeds ``U0`` [m/s].
        derivative : bool
            Also return ``dM/dU0``.

        Returns
        -------
        M : ndarray
            Shape ``(len(U), n, n)``, in 1/s.
        dM : ndarray or None
            ``dM/dU0``, same shape, in 1/m (``None`` unless asked).

        Raises
        ------
        numpy.linalg.LinAlgError
            Where ``E`` is exactly singular.
        """
        U = np.atleast_1d(np.asarray(U, dtype=float))
        n, k = self.shapes[1][0], U.size
        res = self._resolvent
        if res is None:  # E varies in too many rows: one factorization per speed
            return self._direct(U, derivative)
        K, pw, Z, NR, pn = res
        Y = (np.power.outer(U, pw) @ K).reshape(k, n, n)  # E0⁻¹ A(U)
        dY = None
        if derivative:
            dY = ((pw[None, :] * np.power.outer(U, pw - 1.0)) @ K).reshape(k, n, n)
        if Z is None:
            return Y, dY
        # E(U) = E0 + S N(U) with S the r rows where E varies: Woodbury,
        # E⁻¹ = (I - Z C⁻¹ N) E0⁻¹, Z = E0⁻¹ S, C = I + N Z (docs/theory.md T.118)
        r = Z.shape[1]
        N = (np.power.outer(U, pn) @ NR).reshape(k, r, n)
        NZ = N @ Z
        # where the varying part dominates (|N Z| large) the update cancels: factorize
        far = np.abs(NZ).max(axis=(1, 2)) > self.WOODBURY_MAX
        if far.all():
            return self._direct(U, derivative)
        C = np.eye(r) + NZ
        C[far] = np.eye(r)
        Cinv = np.linalg.inv(C)  # (k, r, r)
        if not np.all(np.isfinite(Cinv)):  # det E = 0 exactly at some speed
            raise np.linalg.LinAlgError("E is singular")
        ZC = Z @ Cinv  # (k, n, r)
        M = Y - ZC @ (N @ Y)
        if derivative:
            dN = ((pn[None, :] * np.power.outer(U, pn - 1.0)) @ NR).reshape(k, r, n)
            dM = dY - ZC @ (N @ dY + dN @ M)
        else:
            dM = None
        if far.any():
            Mf, dMf = self._direct(U[far], derivative)
            M[far] = Mf
            if derivative:
                dM[far] = dMf
        return M, dM

    @property
    def constant_E(self) -> bool:
        """Whether ``E`` is the same at every speed (no acceleration feed-through of a
        zero-lag pressure loop): then :meth:`operator` is one matrix product."""
        res = self._resolvent
        return res is not None and res[2] is None

    #: Largest ``|N Z|`` of the low-rank update of :meth:`operator` (above it, the
    #: update's cancellation would cost digits: the speed is factorized directly).
    WOODBURY_MAX = 10.0

    def _direct(self, U, derivative):
        """:meth:`operator` by one factorization of ``E`` per speed."""
        E, A = self(U)[:2]
        if not derivative:
            return solve_pencil(E, A)
        dE, dA = self.derivative(U)[:2]
        return solve_pencil(E, A, dE, dA)

    @cached_property
    def _resolvent(self):
        """Precomputed pieces of :meth:`operator`, or None (``E`` varies in many rows).

        ``(K, pw, Z, NR, pn)``: ``K`` the products ``E0⁻¹A_p`` (``(n_p, n²)``) of the
        powers ``pw``; for an ``E`` that varies in ``r`` rows ``R``, ``Z = E0⁻¹ S``
        (``S`` the columns ``R`` of the identity) and ``NR`` the rows ``R`` of ``E_p``
        (``(n_p', r n)``) of the powers ``pn ≠ 0``; ``Z = NR = pn = None`` if ``E`` is
        constant.
        """
        nE, nA = self._sizes[0], self._sizes[1]
        cE, cA = self.coef[:, :nE], self.coef[:, nE : nE + nA]
        n = self.shapes[1][0]
        zero = self.powers == 0
        if zero.sum() != 1:
            return None
        var = np.any(cE, axis=1) & ~zero
        rows = np.nonzero(np.any(cE[var].reshape(-1, n, n) != 0, axis=(0, 2)))[0]
        if 3 * rows.size > n:
            return None
        E0 = cE[zero].reshape(n, n)
        use = np.any(cA, axis=1)
        try:
            K = np.linalg.solve(E0, cA[use].reshape(-1, n, n))
            Z = np.linalg.solve(E0, np.eye(n)[:, rows]) if rows.size else None
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(K)) or (Z is not None and not np.all(np.isfinite(Z))):
            return None
        pw = self.powers[use].astype(float)
        if Z is None:
            return K.reshape(int(use.sum()), n * n), pw, None, None, None
        NR = cE[var].reshape(-1, n, n)[:, rows, :].reshape(int(var.sum()), rows.size * n)
        return K.reshape(int(use.sum()), n * n), pw, Z, NR, self.powers[var].astype(float)

    def _split(self, flat, k):
        out, start = [], 0
        for shape, size in zip(self.shapes, self._sizes):
            out.append(flat[:, start : start + size].reshape((k,) + shape))
            start += size
        return tuple(out)

    @cached_property
    def _sizes(self):
        return [math.prod(shape) for shape in self.shapes]
