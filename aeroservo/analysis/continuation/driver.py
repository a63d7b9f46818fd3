"""The driver: :func:`continuation` and :func:`continuation_many` (docs/theory.md §5).

A continuation is a generator of requests (:class:`~.eigen.EvalRequest`,
:class:`~.cells.CellBatch`); :func:`_drive` serves the requests of all the continuations
of one round together.  One continuation runs in four phases: the grid scan, the
subdivision of the cells in doubt, the assembly of the branches, and the crossings.
"""

from __future__ import annotations

import warnings
from typing import NamedTuple

import numpy as np

from ...errors import UnresolvedCrossingWarning
from .cells import CellBatch, _judge_all, _Leaves, _split, _Store
from .eigen import EvalRequest, _evaluate, _Points
from .problem import (
    CHUNK,
    CLUSTER_MAX,
    MAX_NEW_POINTS,
    MAX_ROUNDS,
    MAX_SPLIT,
    XTOL_REL,
    check_xtol_rel,
    unstable,
    unstable_count,
)
from .refine import _refine
from .results import ContinuationResult, StableInterval


def _drive(gens, progress=None):
    """Run continuations (generators of :class:`EvalRequest`/:class:`CellBatch` requests) in
    lockstep: every round, the requests of all of them are served together (``progress``
    as for :func:`continuation_many`)."""
    results = [None] * len(gens)
    pending = {}

    def advance(i, value):
        g = gens[i]
        try:
            req = g.throw(value) if isinstance(value, BaseException) else g.send(value)
        except StopIteration as stop:
            results[i] = stop.value
            return
        pending[i] = req

    for i in range(len(gens)):
        advance(i, None)
    while pending:
        current = list(pending.items())
        pending.clear()
        ev = [(i, r) for i, r in current if isinstance(r, EvalRequest)]
        ju = [(i, r) for i, r in current if isinstance(r, CellBatch)]
        if ev:
            for (i, _), res in zip(ev, _evaluate([r for _, r in ev], progress)):
                advance(i, res)
        if ju:
            for (i, _), res in zip(ju, _judge_all([r for _, r in ju])):
                advance(i, res)
    return results


def continuation(problem, grid, *, xtol_rel=XTOL_REL, range_=None, stacklevel=2):
    """Continue the eigenvalues of ``problem`` over ``grid``; crossings and intervals.

    Parameters
    ----------
    problem : Problem
    grid : array_like
        Increasing starting values (at least 2): only a start, cells that are not
        continuable are subdivided (module notes).
    xtol_rel : float
        Relative tolerance of every crossing, in ``(0, 1)``.
    range_ : (float, float), optional
        Stored as :attr:`ContinuationResult.value_range` (default the grid's ends).
    stacklevel : int
        Of the warnings, counted from the caller of this function.

    Returns
    -------
    ContinuationResult
    """
    return continuation_many(
        [problem], [grid], xtol_rel=xtol_rel, ranges=[range_], stacklevel=stacklevel + 1
    )[0]


def continuation_many(
    problems, grids, *, xtol_rel=XTOL_REL, ranges=None, stacklevel=2, progress=None
):
    """:func:`continuation` of several problems at once, in lockstep.

    The continuations are independent (each gives exactly the result of
    :func:`continuation` alone); their evaluations and cell tests of one round are served
    together, one batched LAPACK call for all the problems whose matrices have the same
    size, so that many small problems (a parameter study) cost little more than their
    eigenvalues.

    Parameters
    ----------
    problems : sequence of Problem
    grids : sequence of array_like
        One starting grid per problem (or one shared by all).
    xtol_rel : float
        Relative tolerance of every crossing, in ``(0, 1)``.
    ranges : sequence of (float, float) or None, optional
        :attr:`ContinuationResult.value_range` of each result (default the grids' ends).
    stacklevel : int
        Of the warnings, counted from the caller of this function.
    progress : object, optional
        Told of the work done: ``progress.update(k)`` after every ``k`` eigenproblems
        solved (e.g. a progress bar).

    Returns
    -------
    list of ContinuationResult
        In the order of ``problems``.
    """
    xtol_rel = check_xtol_rel(xtol_rel)
    problems = list(problems)
    grids = list(grids)
    if len(grids) == 1 and len(problems) != 1:
        grids = grids * len(problems)
    ranges = [None] * len(problems) if ranges is None else list(ranges)
    if len(grids) != len(problems) or len(ranges) != len(problems):
        raise ValueError(
            f"one grid and range per problem: {len(problems)} problems, {len(grids)} "
            f"grids, {len(ranges)} ranges"
        )
    checked = []
    for g in grids:
        g = np.array(g, dtype=float)
        if g.ndim != 1 or g.size < 2 or np.any(np.diff(g) <= 0):
            raise ValueError("grid must be a 1-D increasing array of at least 2 values")
        checked.append(g)
    # frames between a warning and this function's caller: the continuation's generator,
    # the driver's advance() and _drive(), and this function
    gens = [
        _continue(p, g, xtol_rel, r, stacklevel + 3) for p, g, r in zip(problems, checked, ranges)
    ]
    return _drive(gens, progress)


class _Scan(NamedTuple):
    """Phase 1's outcome: per grid value the eigenvalues and labels, per grid cell the
    matching, severity and sign changes, and the store of the kept ends."""

    lam: np.ndarray
    lab: np.ndarray
    perm: np.ndarray
    sev: np.ndarray
    flip: np.ndarray
    store: _Store


class _Branches(NamedTuple):
    """Phase 3's outcome: the values in order ``P`` with their eigenvalues ``L`` and
    labels ``LAB`` as computed, the cell permutations ``PERM``, the crossing candidates,
    the column of each eigenvalue (``branch_of``) and the tracked branches."""

    P: np.ndarray
    L: np.ndarray
    LAB: np.ndarray
    PERM: np.ndarray
    cand: list
    branch_of: np.ndarray
    lam_t: np.ndarray
    lab_t: np.ndarray


def _continue(problem, grid, xtol_rel, range_, stacklevel):
    """The continuation of one problem, as a generator of requests to :func:`_drive`."""
    pts = _Points(problem)
    scan = yield from _scan_grid(problem, pts, grid)
    leaf, new_points = yield from _subdivide(problem, pts, scan, xtol_rel, stacklevel + 1)
    br = _assemble(grid, scan, leaf, new_points, pts)
    return (yield from _crossings(problem, pts, grid, br, xtol_rel, range_, stacklevel + 1))


def _cells(problem, S, ia, ib):
    """The :class:`CellBatch` of the cells from store ids ``ia`` to ``ib``."""
    dl = S.dl
    return CellBatch(
        problem,
        S.p[ia],
        S.p[ib],
        S.lam[ia],
        S.lam[ib],
        S.W[ia],
        S.W[ib],
        None if dl is None else dl[ia],
        None if dl is None else dl[ib],
    )


def _scan_grid(problem, pts, grid):
    """Phase 1, the grid scan: eigenpairs and cell tests chunk by chunk.

    Only the ends of cells in doubt or with a sign change keep their vectors (memory
    stays bounded for any grid): they become the first points of the store.
    """
    k = grid.size
    lam_parts, lab_parts, perm_parts, sev_parts, flip_parts = [], [], [], [], []
    kept = []  # (grid indices, W, dλ) of those ends, per chunk
    prev = None
    for s in range(0, k, CHUNK):
        q = grid[s : s + CHUNK]
        lam, V, W, lab, dl = yield EvalRequest(pts, q)
        if prev is not None:
            lam_c = np.concatenate([prev[0], lam])
            W_c = np.concatenate([prev[1], W])
            dl_c = None if dl is None else np.concatenate([prev[2], dl])
            off = s - 1
        else:
            lam_c, W_c, dl_c, off = lam, W, dl, s
        p_c = grid[off : s + q.size]
        perm, doubt, flip, sev = yield CellBatch(
            problem,
            p_c[:-1],
            p_c[1:],
            lam_c[:-1],
            lam_c[1:],
            W_c[:-1],
            W_c[1:],
            None if dl_c is None else dl_c[:-1],
            None if dl_c is None else dl_c[1:],
        )
        c = np.nonzero(doubt | flip.any(axis=1))[0]
        if c.size:
            e = np.union1d(c, c + 1)
            kept.append((off + e, W_c[e], None if dl_c is None else dl_c[e]))
        lam_parts.append(lam)
        lab_parts.append(lab)
        perm_parts.append(perm)
        sev_parts.append(sev)
        flip_parts.append(flip)
        prev = (lam[-1:], W[-1:], None if dl is None else dl[-1:])
    cat = np.concatenate
    lam_g, lab_g = cat(lam_parts), cat(lab_parts)
    S = _Store(grid, lam_g, lab_g, kept, W, dl)
    return _Scan(lam_g, lab_g, cat(perm_parts), cat(sev_parts), cat(flip_parts), S)


def _subdivide(problem, pts, scan, xtol_rel, stacklevel):
    """Phase 2, the subdivision: returns the leaves and the number of new values.

    The cells in doubt are leaves (store ids of their ends, depth, test); every round
    splits the leaves still in doubt, evaluates only the new values and tests only the
    new leaves.
    """
    S = scan.store
    c = np.nonzero(scan.sev > 1)[0]
    leaf = _Leaves(S.id_of(c), S.id_of(c + 1), scan.perm[c], scan.flip[c], scan.sev[c])
    new_points, rounds, unresolved = 0, 0, None
    while True:
        a, b = S.p[leaf.ia], S.p[leaf.ib]
        todo = np.nonzero((leaf.sev > 1) & (b - a > xtol_rel * np.maximum(abs(a), abs(b))))[0]
        if not todo.size:
            break
        # a cell still in doubt after splits (a branch point, where the test is
        # scale-free) is split finer each time: 2, 2, 4, 8 ... sub-cells
        m = np.maximum(np.ceil(leaf.sev[todo]), 2)
        m = np.minimum(np.maximum(m, 2.0 ** leaf.depth[todo] // 2), MAX_SPLIT).astype(int)
        if rounds >= MAX_ROUNDS or new_points + int((m - 1).sum()) > MAX_NEW_POINTS:
            unresolved = a[todo].min(), b[todo].max(), todo.size
            break
        rounds += 1
        mids = _split(a[todo], b[todo], m)
        lam, V, W, lab, dl = yield EvalRequest(pts, mids)
        new_points += mids.size
        ids = S.add(mids, lam, lab, W, dl)
        # sub-cell j of leaf i runs from chain[j] to chain[j + 1], chain = [a, mids, b]
        ia, ib = leaf.split(todo, m, ids)
        perm, doubt, flip, sev = yield _cells(problem, S, ia, ib)
        leaf.set_new(perm, flip, sev)
    if unresolved:
        lo, hi, cnt = unresolved
        warnings.warn(
            f"{problem.label}: the eigenvalues in {cnt} cells between "
            f"{problem.parameter} = {lo:.6g} and {hi:.6g} could not be followed within the "
            f"bounds of the subdivision ({MAX_ROUNDS} rounds, {MAX_NEW_POINTS} values); "
            "the stability there is uncertain",
            UnresolvedCrossingWarning,
            stacklevel=stacklevel + 1,
        )
    return leaf, new_points


def _assemble(grid, scan, leaf, new_points, pts):
    """Phase 3, the assembly: the values in order, the candidates and the branches.

    The leaves partition the cells in doubt, so the values in order are the grid and the
    new values sorted together; each cell's permutation and sign changes come from the
    grid scan or from its leaf.
    """
    S, k, cat = scan.store, grid.size, np.concatenate
    lam_g, lab_g, perm_g, flip_g, sev_g = scan.lam, scan.lab, scan.perm, scan.flip, scan.sev
    if new_points:
        values = cat([grid, S.p[S.n_kept :]])
        order = np.argsort(values, kind="stable")
        pos = np.empty(order.size, dtype=np.intp)
        pos[order] = np.arange(order.size)
        P = values[order]
        L = cat([lam_g, S.lam[S.n_kept :]])[order]
        LAB = cat([lab_g, S.lab[S.n_kept :]])[order]
        PERM = np.empty((P.size - 1, lam_g.shape[1]), dtype=np.intp)
        FLIP = np.zeros(PERM.shape, dtype=bool)
        keep_g = sev_g <= 1
        PERM[pos[: k - 1][keep_g]] = perm_g[keep_g]
        FLIP[pos[: k - 1][keep_g]] = flip_g[keep_g]
        at = pos[S.point_of(leaf.ia)]
        PERM[at], FLIP[at] = leaf.perm, leaf.flip
        sid = np.full(P.size, -1, dtype=np.intp)  # store id of each value (or -1)
        sid[pos[S.point_of(np.arange(S.p.size))]] = np.arange(S.p.size)
    else:
        P, L, LAB, PERM, FLIP = grid, lam_g, lab_g, perm_g.astype(np.intp), flip_g
        sid = np.full(k, -1, dtype=np.intp)
        sid[S.grid_index] = np.arange(S.n_kept)
    # crossing candidates: (cell, eigen index at its start, W and dλ at both ends)
    cand = []
    for cell, r in zip(*np.nonzero(FLIP)):
        ia, ib = sid[cell], sid[cell + 1]
        da, db = (None, None) if S.dl is None else (S.dl[ia], S.dl[ib])
        cand.append((cell, r, S.W[ia], S.W[ib], da, db))
    order = _compose(L, PERM)
    branch_of = np.empty_like(order)  # eigen index at point i -> column
    np.put_along_axis(branch_of, order, np.arange(L.shape[1])[None, :], 1)
    lam_t = np.take_along_axis(L, order, 1)
    lab_t = pts.names[np.take_along_axis(LAB, order, 1)]
    return _Branches(P, L, LAB, PERM, cand, branch_of, lam_t, lab_t)


def _compose(L, PERM):
    """The eigen index of each branch at each value: ``order[i] = PERM[i-1][order[i-1]]``,
    as an inclusive scan of the composition (Hillis-Steele: log2 of the number of values
    in steps), from the branches at the first value sorted by real part."""
    n_p, nb = L.shape
    order = np.empty((n_p, nb), dtype=np.intp)
    order[0] = np.lexsort((-L[0].imag, L[0].real))
    order[1:] = PERM[: n_p - 1]
    d, flat = 1, order.reshape(-1)
    base = np.arange(n_p)[:, None] * nb  # row offsets into the flat array
    while d < n_p:
        order[d:] = flat[order[:-d] + base[d:]]
        d *= 2
    return order


def _crossings(problem, pts, grid, br, xtol_rel, range_, stacklevel):
    """Phase 4, the crossings: located, the stable intervals, the result."""
    crossings = yield from _refine(
        problem, pts, br.P, br.L, br.LAB, br.PERM, br.branch_of, br.cand, xtol_rel, stacklevel
    )
    _warn_clusters(problem, crossings, stacklevel)
    count = unstable_count(br.L)
    intervals = yield from _intervals(pts, br.P, count, crossings, range_)
    lam_t, lab_t = br.lam_t, br.lab_t
    start = []
    for j in np.nonzero(unstable(lam_t[0]))[0]:
        l0 = lam_t[0, j]
        if l0.imag < -1e-9 * (abs(l0) + 1):
            continue
        kind = "flutter" if abs(l0.imag) > 1e-9 * (abs(l0) + 1) else "divergence"
        start.append((kind, str(lab_t[0, j]), complex(l0)))
    rng = tuple(float(x) for x in (range_ or (grid[0], grid[-1])))
    res = ContinuationResult(
        problem.label,
        br.P,
        lam_t,
        lab_t,
        crossings,
        intervals,
        start,
        value_range=rng,
        parameter=problem.parameter,
        unit=problem.unit,
        state_names=tuple(problem.state_names),
        evaluations=pts.evaluations,
    )
    # a branch is named by its identity where it starts: its dominant group there
    res.rename_branches(lab_t[0])
    return res


def _warn_clusters(problem, crossings, stacklevel):
    """Warn where more than :data:`CLUSTER_MAX` sign changes fall within 1e-6 relative of
    each other: eigenvalues at the rounding of the eigenproblem (a model whose ``E`` and
    ``A`` are both close to singular there), not stability changes one can trust."""
    vals = [c.value for c in crossings]
    i = 0
    while i < len(vals):
        j = i
        while j + 1 < len(vals) and vals[j + 1] - vals[j] <= 1e-6 * abs(vals[j + 1]):
            j += 1
        if j - i + 1 > CLUSTER_MAX:
            warnings.warn(
                f"{problem.label}: {j - i + 1} sign changes of Re λ between "
                f"{problem.parameter} = {vals[i]:.9g} and {vals[j]:.9g}: the eigenvalues "
                "there are at the rounding of the eigenproblem; the stability there is "
                "uncertain",
                UnresolvedCrossingWarning,
                stacklevel=stacklevel + 1,
            )
        i = j + 1


def _intervals(pts, P, count, crossings, range_):
    """Stable intervals between consecutive crossings (count from the evaluated values)."""
    lo_end, hi_end = range_ or (P[0], P[-1])
    edges = [float(P[0])] + [c.value for c in crossings] + [float(P[-1])]
    ends = [None] + list(crossings) + [None]
    stable = np.zeros(len(edges) - 1, dtype=bool)
    missing = []
    cuts = np.searchsorted(P, edges, side="right"), np.searchsorted(P, edges, side="left")
    last = len(edges) - 2
    for s in range(len(edges) - 1):
        # a value strictly inside the segment tells its count (the first segment also
        # owns the first value, the last one the last value): the middle one of them
        i0, i1 = int(cuts[0][s]), int(cuts[1][s + 1])
        if s == 0 and count.size:
            i0 = 0
        if s == last:
            i1 = len(P)
        if i1 > i0:
            stable[s] = count[i0 + (i1 - i0) // 2] == 0
        else:
            missing.append(s)
    if missing:
        mids = np.array([0.5 * (edges[s] + edges[s + 1]) for s in missing])
        lam = (yield EvalRequest(pts, mids, False))[0]
        for s, cnt in zip(missing, unstable_count(lam)):
            stable[s] = cnt == 0
    out = []
    i = 0
    while i < len(stable):
        if not stable[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(stable) and stable[j + 1]:
            j += 1
        out.append(StableInterval(edges[i], edges[j + 1], ends[i], ends[j + 1]))
        i = j + 1
    return out
