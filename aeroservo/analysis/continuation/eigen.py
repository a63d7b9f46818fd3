"""Eigenpairs of the pencil at batches of parameter values, their slopes, and the
inverse form where ``E`` is close to singular (docs/theory.md §5, §5.5, T.119)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..._linalg import solve_pencil
from .problem import CHUNK, FAR_OUT_RATIO


def _operator(problem, q, derivatives):
    """``M = E⁻¹A`` (and ``dM/dp``) at values ``q``: the problem's fast path, or solves."""
    if problem.operator is not None:
        return problem.operator(q, derivatives)
    E, A = problem.matrices(q)[:2]
    if not derivatives:
        return solve_pencil(E, A)
    dE, dA = problem.derivative(q)[:2]
    return solve_pencil(E, A, dE, dA)


def _operator_safely(problem, q, derivatives):
    """:func:`_operator`, moving a value where ``det E = 0`` exactly off it by 1e-9
    relative; returns ``(q, M, dM)`` with the values used."""
    try:
        return (q, *_operator(problem, q, derivatives))
    except np.linalg.LinAlgError:
        E = problem.matrices(q)[0]
        q = np.where(np.abs(np.linalg.det(E)) == 0, q * (1 + 1e-9) + 1e-300, q)
        return (q, *_operator(problem, q, derivatives))


@dataclass(frozen=True)
class EvalRequest:
    """A request of a continuation to its driver: the eigenpairs at values ``p``.

    Attributes
    ----------
    pts : _Points
        The problem's evaluated values (its problem, weights and labels).
    p : ndarray
        The parameter values; moved in place off a value where ``det E = 0`` exactly.
    derivatives : bool
        Whether the slopes ``dλ/dp`` are wanted.
    """

    pts: object
    p: np.ndarray
    derivatives: bool = True


#: The former name of :class:`EvalRequest`.
_Eval = EvalRequest


#: Matrix entries cubed per batched ``eig`` call: large matrices go a few at a time (the
#: same eigenpairs, LAPACK solves each alone), so that a progress bar can follow them.
EIG_WORK = 2e7


def _evaluate(requests, progress=None):
    """Serve :class:`EvalRequest` s of one or many problems with shared LAPACK calls.

    Each problem forms its own ``M = E⁻¹A`` (its operator, a few µs); the eigenpairs of
    all of them and the slopes ``dλ/dp`` (T.119) are then computed in single batched
    calls (chunks of :data:`CHUNK` matrices).  Returns, per request, ``(lam, V, W,
    labels, dλ or None)`` or the exception to raise in its continuation; the values of a
    request moved off ``det E = 0`` are changed in place.  ``progress``: an object whose
    ``update(k)`` is told of every ``k`` eigenproblems solved, or None.
    """
    out = [None] * len(requests)
    groups = {}
    for i, r in enumerate(requests):
        prob = r.pts.problem
        d = r.derivatives and prob.derivative is not None
        try:
            q, M, dM = _operator_safely(prob, r.p, d)
        except (np.linalg.LinAlgError, ValueError) as exc:
            out[i] = exc
            continue
        r.p[:] = q
        key = (M.shape[-1], M.dtype.kind, d)
        groups.setdefault(key, []).append((i, M, dM))
    for (_, kind, d), members in groups.items():
        M = np.concatenate([m for _, m, _ in members]) if len(members) > 1 else members[0][1]
        lam, V, dl = [], [], []
        step = int(min(CHUNK, max(1, EIG_WORK // M.shape[-1] ** 3)))
        for s in range(0, M.shape[0], step):
            lc, Vc = np.linalg.eig(M[s : s + step])
            lam.append(lc)
            V.append(Vc)
            if progress is not None:
                progress.update(lc.shape[0])
        lam = lam[0] if len(lam) == 1 else np.concatenate(lam)
        V = V[0] if len(V) == 1 else np.concatenate(V)
        if d:
            dM = np.concatenate([x for *_, x in members]) if len(members) > 1 else members[0][2]
            dl = np.concatenate(
                [
                    _dlam_grid(lam[s : s + CHUNK], V[s : s + CHUNK], dM[s : s + CHUNK], kind != "c")
                    for s in range(0, M.shape[0], CHUNK)
                ]
            )
        bounds = np.cumsum([0] + [m.shape[0] for _, m, _ in members])
        member_rows = [(i, slice(lo, hi)) for (i, _, _), lo, hi in zip(members, bounds, bounds[1:])]
        lam, V, dl = _near_singular(
            [(requests[i].pts.problem, requests[i].p, sl) for i, sl in member_rows],
            lam,
            V,
            dl if d else None,
        )
        finite = np.isfinite(lam).all(axis=1)
        ok, slices = [], []
        for i, sl in member_rows:
            r = requests[i]
            if not finite[sl].all():
                prob = r.pts.problem
                bad = r.p[~finite[sl]][0]
                out[i] = ValueError(
                    f"{prob.label}: the eigenvalues at {prob.parameter}={bad:g} are not "
                    "finite: the model has no meaning there (choose another range)"
                )
                continue
            ok.append(i)
            slices.append(sl)
        # weighted vectors and labels in one pass for the problems of one structure
        by_struct = {}
        for i, sl in zip(ok, slices):
            by_struct.setdefault(requests[i].pts.struct, []).append((i, sl))
        for part in by_struct.values():
            if len(part) == len(members):  # the whole batch: no gathering needed
                Vp, lp_ = V, lam
            else:
                rows = np.concatenate([np.arange(sl.start, sl.stop) for _, sl in part])
                Vp, lp_ = V[rows], lam[rows]
            pts0 = requests[part[0][0]].pts
            w = np.concatenate([requests[i].pts.weights_at(requests[i].p) for i, _ in part])
            W, labels = pts0.weighted(Vp, w)
            at = 0
            for i, sl in part:
                r, k = requests[i], sl.stop - sl.start
                cut = slice(at, at + k)
                at += k
                r.pts.evaluations += k
                dli = dl[sl] if d and r.derivatives else None
                out[i] = (lp_[cut], Vp[cut], W[cut], labels[cut], dli)
    return out


def _median_rows(a):
    """``np.median(a, axis=1)`` of a real 2-D array by one sort (the same values, NaN for a
    row with NaN), without numpy's generic reduction machinery."""
    n = a.shape[1]
    s = np.sort(a, axis=1)
    med = s[:, n // 2] if n % 2 else 0.5 * (s[:, n // 2 - 1] + s[:, n // 2])
    nan = np.isnan(s[:, -1])
    return np.where(nan, np.nan, med) if nan.any() else med


def _near_singular(members, lam, V, dl, forms=None):
    """Replace the eigenpairs (and slopes) of the values where ``E`` is close to singular
    (:data:`FAR_OUT_RATIO`) by those of the inverse form ``A⁻¹E`` (docs/theory.md §5.5):
    the far-out eigenvalues, which ``E⁻¹A`` gets right, are kept from it.  ``members``:
    ``(problem, its values, its rows of lam)`` of each problem.  Returns ``(lam, V, dl)``:
    the arrays given, changed in place, or complex copies of them where the inverse form
    has complex values and they were real (all eigenvalues of ``E⁻¹A`` real).

    ``forms``, if given, a pair ``(from_N, norm_N)`` of arrays ``(rows, n)`` of False and
    ``(rows,)`` of NaN, filled where an eigenvalue is taken from ``N = A⁻¹E`` (with the
    Frobenius norm of that ``N``): what the rounding of each eigenvalue is.
    """
    if not any(prob.inverse_form for prob, _, _ in members):
        return lam, V, dl
    a = np.abs(lam)
    med = _median_rows(a)
    with np.errstate(invalid="ignore", divide="ignore"):
        far_out = a > FAR_OUT_RATIO * med[:, None]
    far = far_out.any(axis=1)
    if not far.any():
        return lam, V, dl
    for prob, p, sl in members:
        rows = np.nonzero(far[sl])[0]
        if not prob.inverse_form or not rows.size:
            continue
        at = sl.start + rows
        try:
            lq, Vq, dq, nN = _inverse_form(prob, p[rows], dl is not None)
        except np.linalg.LinAlgError:  # A singular there too: keep E⁻¹A's values
            continue
        # the better conditioned of the two forms: the smaller spread of |eigenvalue|
        # (where A is close to singular as well, A⁻¹E has the far-out eigenvalue 1/λ)
        with np.errstate(invalid="ignore", divide="ignore"):
            aq = np.abs(lq)
            spread_N = _median_rows(aq) / aq.min(axis=1)
            spread_M = a[at].max(axis=1) / med[at]
        better = spread_N < spread_M
        if not better.any():
            continue
        rows, at, lq, Vq, nN = rows[better], at[better], lq[better], Vq[better], nN[better]
        dq = None if dq is None else dq[better]
        for k, j in enumerate(at):
            big = np.nonzero(far_out[j])[0]  # E⁻¹A's far-out ones for A⁻¹E's smallest 1/λ
            mine = np.argsort(-np.abs(lq[k]))[: big.size]
            lq[k, mine] = lam[j, big]
            if dl is not None:
                dq[k, mine] = dl[j, big]
            if forms is not None:
                forms[0][j] = True
                forms[0][j, mine] = False
                forms[1][j] = nN[k]
        lam, V = _room_for(lam, lq), _room_for(V, Vq)
        lam[at], V[at] = lq, Vq
        if dl is not None:
            dl = _room_for(dl, dq)
            dl[at] = dq
    return lam, V, dl


def _room_for(a, b):
    """``a``, or a complex copy of it if ``b`` is complex and ``a`` real (so that ``b``
    can be stored into it without losing its imaginary part)."""
    return a.astype(complex) if np.iscomplexobj(b) and not np.iscomplexobj(a) else a


def _inverse_form(problem, q, derivatives):
    """Eigenpairs ``λ = 1/μ`` from ``N = A⁻¹E`` (``N v = μ v``, the same eigenvectors) at
    values ``q``, the slopes ``dλ = -dμ/μ²`` with ``dN = A⁻¹(E' - A'N)`` (T.119), and the
    Frobenius norm of each ``N``: an eigenvalue on its way through infinity is a small
    ``μ``, and the others keep their digits however singular ``E`` is."""
    E, A = problem.matrices(q)[:2]
    N = np.linalg.solve(A, E)
    mu, V = np.linalg.eig(N)
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = 1.0 / mu
        dl = None
        if derivatives:
            dE, dA = problem.derivative(q)[:2]
            dN = np.linalg.solve(A, dE - dA @ N)
            dl = -_dlam_grid(mu, V, dN, not np.iscomplexobj(N)) / mu**2
    return lam, V, dl, np.linalg.norm(N, axis=(1, 2))


def eigenvalues_with_rounding(problems, values):
    """The eigenvalues the engine takes at one value of each problem, and their rounding.

    As in a continuation: those of ``M = E⁻¹A``, or of the inverse form ``N = A⁻¹E`` where
    ``E`` is close to singular (:data:`FAR_OUT_RATIO`, docs/theory.md §5.5); the rounding
    of each eigenvalue is ``eps ‖M‖``, or ``eps ‖N‖ |λ|²`` for one taken from ``N``
    (``δλ = -δμ/μ²``).  One eigenvalue call for all the problems whose matrices have one
    size.

    Parameters
    ----------
    problems : sequence of Problem
    values : sequence of float
        One parameter value per problem.

    Returns
    -------
    list of (ndarray, ndarray)
        Per problem, the eigenvalues ``(n,)`` and the rounding of each ``(n,)``.
    """
    eps = np.finfo(float).eps
    q = [np.array([float(v)]) for v in values]
    mats = [_operator(p, qi, False)[0][0] for p, qi in zip(problems, q)]
    out = [None] * len(mats)
    by_size = {}
    for i, M in enumerate(mats):
        by_size.setdefault(M.shape, []).append(i)
    for idx in by_size.values():
        M = np.stack([mats[i] for i in idx])
        lam, V = np.linalg.eig(M)
        from_N = np.zeros(lam.shape, dtype=bool)
        norm_N = np.full(len(idx), np.nan)
        members = [(problems[i], q[i], slice(k, k + 1)) for k, i in enumerate(idx)]
        lam, V, _ = _near_singular(members, lam, V, None, forms=(from_N, norm_N))
        noise = np.repeat(eps * np.linalg.norm(M, axis=(1, 2))[:, None], lam.shape[1], axis=1)
        with np.errstate(over="ignore", invalid="ignore"):
            noise = np.where(from_N, eps * norm_N[:, None] * np.abs(lam) ** 2, noise)
        for k, i in enumerate(idx):
            out[i] = (lam[k], noise[k])
    return out


def _dlam_grid(lam, V, dM, real=True):
    """``dλ = diag(V⁻¹ M' V)`` for a batch, in real arithmetic (docs/theory.md T.119).

    For a real ``M`` LAPACK's real eigenvector basis ``V_R`` (the real vectors, and
    ``Re v, Im v`` of each conjugate pair, ``Im λ > 0`` first) is recovered from ``V``;
    with ``K = V_R⁻¹ M' V_R`` the derivative of a real eigenvalue is ``K_jj``, and that of
    the pair ``(j, j+1)`` is ``(K_jj + K_j+1,j+1)/2 + i (K_j,j+1 - K_j+1,j)/2``: one real
    inverse instead of a complex one (``real``: ``M`` is real).  NaN where ``V`` is
    singular (defective).
    """
    if not real or np.iscomplexobj(dM) or lam.shape[0] <= 16:  # few: fewer calls
        try:
            return np.einsum("kji,kij->kj", np.linalg.inv(V), dM @ V)
        except np.linalg.LinAlgError:
            return np.full(lam.shape, np.nan + 0j)
    neg = lam.imag < 0
    VR = np.where(neg[:, None, :], -V.imag, V.real)
    try:
        Ri = np.linalg.inv(VR)
    except np.linalg.LinAlgError:
        return np.full(lam.shape, np.nan + 0j)
    X = dM @ VR
    Kd = np.einsum("kji,kij->kj", Ri, X)
    dl = Kd.astype(complex)
    if lam.shape[1] > 1:
        up = np.einsum("kji,kij->kj", Ri[:, :-1], X[:, :, 1:])  # K[j, j+1]
        lo = np.einsum("kji,kij->kj", Ri[:, 1:], X[:, :, :-1])  # K[j+1, j]
        first = lam.imag[:, :-1] > 0
        pair = 0.5 * (Kd[:, :-1] + Kd[:, 1:]) + 0.5j * (up - lo)
        dl[:, :-1] = np.where(first, pair, dl[:, :-1])
        dl[:, 1:] = np.where(first, pair.conj(), dl[:, 1:])
    return dl


class _Points:
    """Evaluated values: eigenvalues, weighted unit eigenvectors, labels, sign det E."""

    def __init__(self, problem):
        self.problem = problem
        self.keep = np.asarray(problem.keep)
        groups = np.asarray(problem.groups)
        self.names = np.asarray(list(dict.fromkeys(problem.groups)), dtype=object)
        # group membership matrix (m, g): energies of all groups in one product
        self.G = (groups[:, None] == self.names[None, :]).astype(float)
        self.evaluations = 0
        # problems with this key share keep, transform and groups (batched together)
        T = problem.transform
        self.struct = (problem.keep, problem.groups, None if T is None else id(T))

    def weights_at(self, p):
        """The state weights ``(k, m)`` at values ``p``."""
        return np.asarray(self.problem.weights(p), dtype=float)

    def weighted(self, V, w):
        """Weighted unit vectors ``W`` (k, m, n) and label indices (k, n) of ``V``."""
        T = self.problem.transform
        X = V if T is None else T @ V
        W = X[:, self.keep, :] * w[:, :, None]
        a2 = W.real**2 + W.imag**2
        nrm = np.sqrt(a2.sum(axis=1, keepdims=True))
        W /= np.where(nrm > 0, nrm, 1.0)
        labels = np.argmax(np.swapaxes(a2, 1, 2) @ self.G, axis=-1)  # group index
        return W, labels
