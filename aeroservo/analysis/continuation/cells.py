"""Cell tests (continuability, module notes of :mod:`.`) and eigenpair matching."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..._assign import greedy_assignment
from .problem import (
    CHORD_MAX,
    FLIP_BEND,
    MAC_MIN,
    MAX_SPLIT,
    NEAR_FACTOR,
    NEUTRAL_TOL,
    _chord,
    unstable,
)


class CellBatch(NamedTuple):
    """A request of a continuation to its driver: the test (:func:`_judge`) of a batch of
    ``c`` cells ``[pa, pb]`` with the eigenvalues ``la, lb`` (c, n), the weighted vectors
    ``Wa, Wb`` (c, m, n) and the slopes ``dla, dlb`` (c, n; None without derivatives) at
    their ends."""

    problem: object
    pa: np.ndarray
    pb: np.ndarray
    la: np.ndarray
    lb: np.ndarray
    Wa: np.ndarray
    Wb: np.ndarray
    dla: np.ndarray | None
    dlb: np.ndarray | None


def _judge_all(requests):
    """Serve :class:`CellBatch` requests of one or many problems with one :func:`_judge`
    call per shape (the cells of all of them side by side)."""
    out = [None] * len(requests)
    groups = {}
    for i, r in enumerate(requests):
        groups.setdefault((r.Wa.shape[1:], r.dla is None), []).append(i)
    for idx in groups.values():
        if len(idx) == 1:
            out[idx[0]] = _judge(*requests[idx[0]])
            continue
        cols = list(zip(*(requests[i] for i in idx)))
        args = [np.concatenate(c) if c[0] is not None else None for c in cols[1:]]
        perm, doubt, flip, sev = _judge(None, *args)
        start = 0
        for i in idx:
            c = requests[i].pa.shape[0]
            sl = slice(start, start + c)
            start += c
            out[i] = (perm[sl], doubt[sl], flip[sl], sev[sl])
    return out


def _match(Wa, Wb, la, lb):
    """Which eigenpair at ``b`` continues each one at ``a``, for a batch of cells.

    The cost is ``1 - MAC`` plus half the relative eigenvalue distance; conjugate
    partners (opposite signs of ``Im λ``, both clearly complex) are kept apart.  Rows
    whose best match is not a permutation get a greedy one-to-one assignment (the cell
    is then in doubt).  Returns ``perm`` (c, n), the MAC of each matched pair (c, n) and
    whether the best match was a permutation (c,).
    """
    # contiguous operands (a strided complex view can take numpy's slow non-BLAS loop),
    # the conjugate transpose written in one pass
    Wh = np.empty((Wa.shape[0], Wa.shape[2], Wa.shape[1]), dtype=Wa.dtype)
    np.conjugate(np.swapaxes(Wa, 1, 2), out=Wh)
    G = np.matmul(Wh, np.ascontiguousarray(Wb))
    mac = G.real**2 + G.imag**2  # (c, n, n)
    sa, sb = np.abs(la), np.abs(lb)
    # clearly complex: |Im λ| > 2e-8 |λ|; +1 / -1 by the sign of Im λ, else 0
    ca = np.sign(la.imag) * (np.abs(la.imag) > 2e-8 * sa)
    cb = np.sign(lb.imag) * (np.abs(lb.imag) > 2e-8 * sb)
    cost = np.abs(la[:, :, None] - lb[:, None, :])
    cost /= sa[:, :, None] + sb[:, None, :] + 1e-300
    cost *= 0.5
    cost += 1.0 - mac
    np.add(cost, 10.0, out=cost, where=ca[:, :, None] * cb[:, None, :] < 0)
    perm = np.argmin(cost, axis=2)
    n = la.shape[1]
    ok = (np.sort(perm, axis=1) == np.arange(n)).all(axis=1)
    if not ok.all():
        perm[~ok] = greedy_assignment(cost[~ok])
    rows = np.arange(perm.shape[0])[:, None]
    return perm, mac[rows, np.arange(n)[None, :], perm], ok


def _judge(problem, pa, pb, la, lb, Wa, Wb, dla, dlb):
    """Continuability of a batch of cells (module notes).

    Returns ``perm`` (c, n), ``doubt`` (c,), ``flip`` (c, n) (indexed at ``a``) and the
    severity (c,): the number of sub-cells the test asks for.  A branch that does not
    cross is in doubt when the cubic (Hermite) model of its path, from the values and the
    closed-form derivatives ``dλ/dp`` at both ends, departs from the straight chord by
    more than ``1/NEAR_FACTOR`` of its distance from the boundary (a straight chord
    between two points on one side never crosses it); without derivatives, when it is
    closer to the boundary than :data:`NEAR_FACTOR` chordal steps.
    """
    perm, mac, ok = _match(Wa, Wb, la, lb)
    rows = np.arange(perm.shape[0])[:, None]
    lbm = lb[rows, perm]
    # the median |λ| of the two ends (2n values: the mean of the middle two)
    srt = np.sort(np.abs(np.concatenate([la, lb], axis=1)), axis=1)
    m = la.shape[1]
    s = ((srt[:, m - 1] + srt[:, m]) / 2)[:, None]
    s = np.where(s > 0, s, 1.0)
    za, zb = la / s, lbm / s
    chord = _chord(za, zb)
    ua, ub = unstable(la), unstable(lbm)
    flip = ua != ub
    neutral = (np.abs(la.real) <= NEUTRAL_TOL * np.abs(la)) & (
        np.abs(lbm.real) <= NEUTRAL_TOL * np.abs(lbm)
    )
    if dla is None:
        h = np.minimum(
            np.abs(za.real) / (1 + np.abs(za) ** 2), np.abs(zb.real) / (1 + np.abs(zb) ** 2)
        )
        near = ~flip & ~neutral & (h < NEAR_FACTOR * chord)
        need = 2.0 * near
    else:
        dlbm = dlb[rows, perm]
        w = (pb - pa)[:, None]
        ta, tb = dla * w / s, dlbm * w / s
        inv = (np.abs(za) > 1) & (np.abs(zb) > 1)  # near infinity: work in 1/z
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            ia, ib = 1 / za, 1 / zb
            a2, b2 = np.where(inv, ia, za), np.where(inv, ib, zb)
            ta2, tb2 = np.where(inv, -ta * ia**2, ta), np.where(inv, -tb * ib**2, tb)
            step = b2 - a2
            dev = np.maximum(np.abs(ta2 - step), np.abs(tb2 - step))
            dist = np.minimum(np.abs(a2.real), np.abs(b2.real))
            need = np.where(~flip & ~neutral, NEAR_FACTOR * dev / dist, 0.0)
            # a branch that changes sign once between the ends may change it three times
            # inside if its path bends away from the chord (through an exceptional point,
            # where a pair becomes real and one of them dips back): its tangents then
            # depart from the chord by more than FLIP_BEND chords
            bent = flip & (dev > FLIP_BEND * np.abs(step))
            need = np.where(bent, 2.0, need)
        need = np.where(np.isnan(need), 2.0, np.minimum(need, float(MAX_SPLIT)))
        near = need > 1
    # (the eigenvalues as a set vary continuously: an ambiguous eigenvector match only
    # matters where a branch is near the boundary or crosses it)
    ambiguous = ((mac.min(axis=1) < MAC_MIN) | ~ok) & (flip | near).any(axis=1)
    sev = np.maximum.reduce(
        [chord.max(axis=1) / CHORD_MAX, 2.0 * ambiguous, need.max(axis=1, initial=0.0)]
    )
    return perm, sev > 1, flip, sev


def _split(a, b, m):
    """``m - 1`` values dividing each ``[a, b]`` into ``m`` cells (geometric for a wide
    ratio), for arrays of cells: the values of all of them in order."""
    cell = np.repeat(np.arange(m.size), m - 1)
    first = np.cumsum(m - 1) - (m - 1)
    t = (np.arange(cell.size) - first[cell] + 1) / m[cell]
    a, b = a[cell], b[cell]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = b / a
        out = np.where((a > 0) & (b > 2 * a), a * r**t, a + (b - a) * t)
        return np.where((b < 0) & (a < 2 * b), -((-a) * r**t), out)


class _Store:
    """Values evaluated with their vectors kept: the ends of the grid cells in doubt or
    with a sign change (ids ``0 .. n_kept - 1``), then every value the subdivision adds.
    The arrays grow by doubling; ``p``, ``lam``, ``lab``, ``W``, ``dl`` are views."""

    def __init__(self, grid, lam_g, lab_g, kept, W0, dl0):
        if kept:
            gi = np.concatenate([g for g, _, _ in kept])
            gi, first = np.unique(gi, return_index=True)  # chunks share an end
            W = np.concatenate([w for _, w, _ in kept])[first]
            dl = None if dl0 is None else np.concatenate([d for *_, d in kept])[first]
        else:
            gi, W, dl = np.zeros(0, dtype=np.intp), W0[:0], None if dl0 is None else dl0[:0]
        self.grid_index, self.n_kept, self.k = gi, gi.size, grid.size
        self._a = [grid[gi], lam_g[gi], lab_g[gi], W, dl]
        self.size = gi.size

    p = property(lambda self: self._a[0][: self.size])
    lam = property(lambda self: self._a[1][: self.size])
    lab = property(lambda self: self._a[2][: self.size])
    W = property(lambda self: self._a[3][: self.size])
    dl = property(lambda self: None if self._a[4] is None else self._a[4][: self.size])

    def id_of(self, c):
        """Store ids of kept grid indices ``c``."""
        return np.searchsorted(self.grid_index, c)

    def add(self, p, lam, lab, W, dl):
        """Append values; their ids."""
        n, new = self.size, p.size
        for j, x in enumerate((p, lam, lab, W, dl)):
            arr = self._a[j]
            if arr is None:
                continue
            if n + new > arr.shape[0]:
                grown = np.empty((max(2 * arr.shape[0], n + new),) + arr.shape[1:], arr.dtype)
                grown[:n] = arr[:n]
                self._a[j] = arr = grown
            arr[n : n + new] = x
        self.size = n + new
        return np.arange(n, n + new)

    def point_of(self, ids):
        """Index of each id in the grid followed by the added values."""
        gi = self.grid_index[np.minimum(ids, self.n_kept - 1)]
        return np.where(ids < self.n_kept, gi, self.k + ids - self.n_kept)


class _Leaves:
    """The cells of the subdivision: store ids of their ends, depth, and their test
    (:func:`_judge`: permutation, sign changes, severity)."""

    def __init__(self, ia, ib, perm, flip, sev):
        self.ia, self.ib, self.perm, self.flip, self.sev = ia, ib, perm, flip, sev
        self.depth = np.zeros(ia.size, dtype=int)

    def split(self, todo, m, ids):
        """Replace the leaves ``todo`` by ``m`` sub-cells each, whose inner ends are the
        new ``ids`` in order; the ends of the new leaves (they come last)."""
        first = np.cumsum(m) - m
        inner = np.ones(int(m.sum()), dtype=bool)
        inner[first] = False  # a sub-cell's start is a new value except the first one's
        ia = np.empty(inner.size, dtype=np.intp)
        ia[first], ia[inner] = self.ia[todo], ids
        ib = np.empty_like(ia)
        last = first + m - 1
        inner[:] = True
        inner[last] = False
        ib[last], ib[inner] = self.ib[todo], ids
        keep = np.ones(self.ia.size, dtype=bool)
        keep[todo] = False
        self.n_new = ia.size
        self.ia, self.ib = np.concatenate([self.ia[keep], ia]), np.concatenate([self.ib[keep], ib])
        self.depth = np.concatenate([self.depth[keep], np.repeat(self.depth[todo] + 1, m)])
        pad = (ia.size,)
        self.perm = np.concatenate([self.perm[keep], np.empty(pad + self.perm.shape[1:], np.intp)])
        self.flip = np.concatenate([self.flip[keep], np.empty(pad + self.flip.shape[1:], bool)])
        self.sev = np.concatenate([self.sev[keep], np.empty(pad)])
        return ia, ib

    def set_new(self, perm, flip, sev):
        """The test of the leaves :meth:`split` added."""
        sl = slice(self.ia.size - self.n_new, None)
        self.perm[sl], self.flip[sl], self.sev[sl] = perm, flip, sev
