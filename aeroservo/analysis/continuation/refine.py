"""Location of the sign changes of ``Re λ``: safeguarded Newton with the closed-form
``dλ/dp`` from the root of the bracket's Hermite cubic (docs/theory.md T.120)."""

from __future__ import annotations

import math
import warnings

import numpy as np

from ...errors import UnresolvedCrossingWarning
from .eigen import EvalRequest
from .problem import MAX_ITERATIONS, NEUTRAL_TOL, NEWTON_SAFETY, unstable
from .results import Crossing


def _normalise(v, w_keep, keep):
    """Unit eigenvector with its largest weighted component real and positive."""
    vk = v[keep]
    j = int(np.argmax(np.abs(vk * w_keep)))
    a = abs(vk[j])
    v = v * (a / vk[j]) if a > 0 else v.copy()
    return v / math.sqrt(float(np.vdot(v, v).real))


def _refine(problem, pts, P, L, LAB, PERM, branch_of, cand, xtol_rel, stacklevel):
    """Locate every candidate sign change (all together, one batch per iteration)."""
    items = _brackets(problem, pts, P, L, LAB, PERM, branch_of, cand)
    if not items:
        return []
    _first_steps(problem, items)
    for _ in range(MAX_ITERATIONS):
        live = [it for it in items if not it["done"]]
        if not live:
            break
        x = np.array([it["next"] for it in live])
        yield from _evaluate_safely(problem, pts, live, x, xtol_rel)
        for it in live:
            _step(it, xtol_rel)
    for it in items:
        if it["singular"] and it["done"] and problem.derivative is not None:
            it["x"] = _polish_singular(problem, it["x"], it["a0"], it["b0"])
    return _located(problem, items, xtol_rel, stacklevel + 1)


def _brackets(problem, pts, P, L, LAB, PERM, branch_of, cand):
    """The state of the location of each candidate sign change (one dict per bracket)."""
    items = []
    for cell, r, Wa, Wb, da, db in cand:
        la = L[cell, r]
        rb = PERM[cell, r]
        lb = L[cell + 1, rb]
        if la.imag < -1e-9 * (abs(la) + 1) and lb.imag < -1e-9 * (abs(lb) + 1):
            continue  # the conjugate of a branch handled with Im > 0
        big = abs(la) >= np.abs(L[cell]).max() * (1 - 1e-12) and abs(lb) >= np.abs(
            L[cell + 1]
        ).max() * (1 - 1e-12)
        real = abs(la.imag) <= 1e-9 * (abs(la) + 1) and abs(lb.imag) <= 1e-9 * (abs(lb) + 1)
        singular = False
        if big and real:  # a real eigenvalue through infinity where det E changes sign
            sa, sb = np.linalg.slogdet(problem.matrices(np.array([P[cell], P[cell + 1]]))[0])[0]
            singular = sa != sb
        items.append(
            dict(
                a=P[cell],
                b=P[cell + 1],
                a0=P[cell],
                b0=P[cell + 1],
                fa=None,
                fb=None,
                la=la,
                lb=lb,
                Wa=Wa[:, r],
                Wb=Wb[:, rb],
                singular=singular,
                da=None if da is None else da[r].real,
                db=None if db is None else db[rb].real,
                direction=1 if unstable(lb) else -1,
                branch=int(branch_of[cell, r]),
                label=str(pts.names[LAB[cell, r]]),
                x=None,
                lam=None,
                v=None,
                done=False,
                side=0,
            )
        )
    return items


def _first_steps(problem, items):
    """The function values at the bracket ends and the first iterate of each bracket."""
    for it in items:
        if it["singular"]:
            it["fa"], it["fb"] = None, None
        else:
            # f = Re λ; where that has one sign at both ends (an end within NEUTRAL_TOL of
            # the axis), f = Re λ - NEUTRAL_TOL |λ|, the test of `unstable` itself
            it["shift"] = (it["la"].real > 0) == (it["lb"].real > 0)
            it["fa"], it["fb"] = _f(it["la"], it["shift"]), _f(it["lb"], it["shift"])
    # singular: values of det E at the ends
    sing = [it for it in items if it["singular"]]
    if sing:
        ends = np.array([[it["a"], it["b"]] for it in sing]).ravel()
        E = problem.matrices(ends)[0]
        sgn, logd = np.linalg.slogdet(E)
        for i, it in enumerate(sing):
            ref = 0.5 * (logd[2 * i] + logd[2 * i + 1])
            it["ref"] = ref
            it["fa"] = sgn[2 * i] * math.exp(logd[2 * i] - ref)
            it["fb"] = sgn[2 * i + 1] * math.exp(logd[2 * i + 1] - ref)
    for it in items:  # first step: root of the Hermite cubic, else regula falsi
        a, b, fa, fb = it["a"], it["b"], it["fa"], it["fb"]
        it["next"] = a - fa * (b - a) / (fb - fa)
        if not it["singular"] and it["da"] is not None:
            root = _hermite_root(a, b, fa, fb, it["da"], it["db"])
            if root is not None:
                it["next"], it["K"] = root


def _located(problem, items, xtol_rel, stacklevel):
    """The crossings of the located brackets, sorted, one of each conjugate pair."""
    out = []
    for it in items:
        if not it["done"]:
            warnings.warn(
                f"{problem.label}: the crossing between {problem.parameter} = "
                f"{it['a']:.6g} and {it['b']:.6g} was not located to xtol_rel={xtol_rel:g} "
                f"in {MAX_ITERATIONS} iterations",
                UnresolvedCrossingWarning,
                stacklevel=stacklevel + 2,
            )
        if it["singular"]:
            out.append(
                Crossing(
                    float(it["x"]),
                    "singular",
                    it["direction"],
                    0.0,
                    it["label"],
                    complex(np.inf),
                    it["branch"],
                    bool(it["done"]),
                    it["v"],
                    problem.parameter,
                    problem.unit,
                    it.get("part"),
                )
            )
            continue
        lam0 = complex(it["lam"])
        flutter = abs(lam0.imag) > 1e-6 * max(abs(lam0), 1.0)
        out.append(
            Crossing(
                float(it["x"]),
                "flutter" if flutter else "divergence",
                it["direction"],
                float(abs(lam0.imag)) if flutter else 0.0,
                it["mode"],
                lam0 if flutter else complex(lam0.real),
                it["branch"],
                bool(it["done"]),
                it["v"],
                problem.parameter,
                problem.unit,
                it.get("part"),
            )
        )
    out.sort(key=lambda c: c.value)
    # the two halves of a conjugate pair found from two branches in one cell: keep one
    dedup = []
    for c in out:
        if dedup and (
            abs(c.value - dedup[-1].value) <= 4 * xtol_rel * abs(c.value)
            and c.kind == dedup[-1].kind == "flutter"
            and abs(c.eigenvalue - dedup[-1].eigenvalue.conjugate())
            <= 1e-6 * (abs(c.eigenvalue) + 1)
        ):
            continue
        dedup.append(c)
    return dedup


def _polish_singular(problem, x, a, b):
    """A root of ``det E`` located to rounding: Newton on ``det E`` alone.

    The step is ``-1/tr(E⁻¹ E')`` (``d det E/dp = det E tr(E⁻¹E')``); no eigenvalues are
    needed, so the few steps cost microseconds.  The located value is kept if a step
    leaves the bracket ``[a, b]`` or does not converge.
    """
    y = x
    for _ in range(8):
        q = np.array([y])
        E, dE = problem.matrices(q)[0][0], problem.derivative(q)[0][0]
        try:
            t = float(np.trace(np.linalg.solve(E, dE)))
        except np.linalg.LinAlgError:  # exactly singular: the root itself
            return y
        if not (math.isfinite(t) and t != 0):
            return x
        yn = y - 1.0 / t
        if not a <= yn <= b:
            return x
        if abs(yn - y) <= 4 * np.finfo(float).eps * abs(y):
            return yn
        y = yn
    return x


def _evaluate_safely(problem, pts, live, x, xtol_rel):
    """:func:`_evaluate_iterates`, stepping off values where the model is undefined.

    A linearized model may have no equilibrium exactly at its static divergence; an
    iterate that lands there is moved by half the tolerance into the bracket.
    """
    try:
        return (yield from _evaluate_iterates(problem, pts, live, x))
    except ValueError:
        if len(live) > 1:
            for it, xi in zip(live, x):
                yield from _evaluate_safely(problem, pts, [it], np.array([xi]), xtol_rel)
            return None
        it, xi = live[0], float(x[0])
        for j in range(1, 4):
            nudged = xi - 0.5**j * xtol_rel * abs(xi) * (1 if xi > it["a"] else -1)
            try:
                return (yield from _evaluate_iterates(problem, pts, live, np.array([nudged])))
            except ValueError:
                continue
        raise


def _evaluate_iterates(problem, pts, live, x):
    """Eigenpairs at the iterates; select each item's branch; ``f`` and ``df/dp``."""
    asked = x.copy()  # det E = 0 exactly: the eigenpairs are taken just beside it
    lam, V, W, lab, dl = yield EvalRequest(pts, x, True)
    if any(it["singular"] for it in live):
        E0 = problem.matrices(asked)[0]
        der = problem.derivative(x) if problem.derivative is not None else None
        E = E0 if np.array_equal(asked, x) else problem.matrices(x)[0]
    for i, it in enumerate(live):
        if it["singular"]:
            s, ld = np.linalg.slogdet(E0[i])
            it["f"] = s * math.exp(ld - it["ref"]) if s != 0 else 0.0
            x[i] = asked[i]
            j = int(np.argmax(np.abs(lam[i])))
            it["lam_x"], it["j"] = lam[i, j], j
            it["df"] = None
            if der is not None:  # d det E/dp = det E tr(E⁻¹ E')
                try:
                    it["df"] = it["f"] * np.trace(np.linalg.solve(E[i], der[0][i]))
                except np.linalg.LinAlgError:
                    pass
        else:
            t = (x[i] - it["a"]) / (it["b"] - it["a"])
            pred = it["la"] + t * (it["lb"] - it["la"])
            Wi = W[i]
            mac = (
                np.abs(it["Wa"].conj() @ Wi) ** 2 * (1 - t) + np.abs(it["Wb"].conj() @ Wi) ** 2 * t
            )
            scale = abs(it["la"]) + abs(it["lb"]) + 1e-300
            cost = (1 - mac) + np.abs(lam[i] - pred) / scale
            if it["la"].imag > 0 or it["lb"].imag > 0:
                cost = cost + 10.0 * (lam[i].imag < -1e-12 * np.abs(lam[i]))
            j = int(np.argmin(cost))
            it["lam_x"], it["j"] = lam[i, j], j
            it["f"] = _f(lam[i, j], it["shift"])
            it["df"] = None
            if dl is not None and np.isfinite(dl[i, j]):
                it["df"] = float(dl[i, j].real)
                it["dlam_x"] = complex(dl[i, j])
        it["x_now"] = x[i]
        it["lab_x"] = str(pts.names[lab[i, it["j"]]])
        it["part_x"] = _participation(pts, W[i][:, it["j"]])
    w = np.asarray(problem.weights(x), dtype=float)
    for i, it in enumerate(live):  # the critical eigenvector, normalised
        vfull = V[i][:, it["j"]]
        if problem.transform is not None:
            vfull = problem.transform @ vfull
        it["v_x"] = _normalise(vfull, w[i], pts.keep)


def _participation(pts, w):
    """``{group: fraction}`` of the weighted energy ``|w|²`` of one weighted eigenvector
    (docs/theory.md T.121)."""
    e = (w.real**2 + w.imag**2) @ pts.G
    tot = float(e.sum())
    e = e / tot if tot > 0 else e
    return {str(g): float(f) for g, f in zip(pts.names, e)}


def _hermite_root(a, b, fa, fb, da, db):
    """The root in ``(a, b)`` of the cubic with values ``fa, fb`` and slopes ``da, db``.

    ``fa`` and ``fb`` have opposite signs; a safeguarded Newton iteration on the cubic
    (a few scalar steps, no evaluation of the problem).  Returns ``(root, K)`` with ``K``
    the cubic's ``|f''/(2f')|`` there, or None if the slopes are not finite.
    """
    if not (math.isfinite(da) and math.isfinite(db)):
        return None
    h = b - a
    ma, mb = da * h, db * h
    c0, c1 = fa, ma  # p(t) = c0 + c1 t + c2 t² + c3 t³ on t in [0, 1]
    c2 = 3 * (fb - fa) - 2 * ma - mb
    c3 = 2 * (fa - fb) + ma + mb
    lo, hi = 0.0, 1.0
    t = fa / (fa - fb)
    for _ in range(30):
        p = c0 + t * (c1 + t * (c2 + t * c3))
        if p == 0:
            break
        if (p > 0) == (fa > 0):
            lo = t
        else:
            hi = t
        dp = c1 + t * (2 * c2 + 3 * t * c3)
        tn = t - p / dp if dp != 0 else 0.5 * (lo + hi)
        if not lo < tn < hi:
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= 1e-15:
            t = tn
            break
        t = tn
    if not 0.0 < t < 1.0:
        return None
    # curvature of the cubic at the root, f''/(2 f') in units of 1/p: a Newton step s
    # from near the root leaves an error of about K s² (quadratic convergence)
    d1 = c1 + t * (2 * c2 + 3 * t * c3)
    K = abs((2 * c2 + 6 * t * c3) / (2 * d1 * h)) if d1 != 0 else math.inf
    return a + t * h, K


def _f(lam, shift):
    """``Re λ``, or ``Re λ - NEUTRAL_TOL |λ|`` (positive exactly where :func:`unstable` is)."""
    return lam.real - NEUTRAL_TOL * abs(lam) if shift else lam.real


def _step(it, xtol_rel):
    """One safeguarded Newton (or Illinois) step on the bracket of ``it``."""
    x, f = it["x_now"], it["f"]
    a, b, fa, fb = it["a"], it["b"], it["fa"], it["fb"]
    tol = xtol_rel * max(abs(x), 1e-300)
    if it["x"] is None or a <= x <= b:
        it["x"], it["lam"], it["v"], it["mode"] = x, it["lam_x"], it["v_x"], it["lab_x"]
        it["part"] = it["part_x"]
    if not (a < x < b and np.isfinite(f)):  # moved off the bracket or undefined: bisect
        if b - a <= 2 * tol:
            it["done"] = True
        it["next"] = 0.5 * (a + b)
        return
    if f == 0:
        it["done"] = True
        return
    if (f > 0) == (fa > 0):
        it["a"], it["fa"] = x, f
        if it["side"] == -1:
            it["fb"] = fb / 2  # Illinois
        it["side"] = -1
    else:
        it["b"], it["fb"] = x, f
        if it["side"] == 1:
            it["fa"] = fa / 2
        it["side"] = 1
    a, b, fa, fb = it["a"], it["b"], it["fa"], it["fb"]
    if b - a <= 2 * tol:
        it["done"] = True
        return
    nxt = None
    df = it.get("df")
    if df is not None and df != 0 and np.isfinite(df):
        cand = x - f / df
        margin = 0.01 * (b - a)
        # inside the bracket, away from its ends or a small step from the iterate
        # (which is now one of the ends): the Newton step
        if (a < cand < b and (a + margin < cand < b - margin or abs(cand - x) <= margin)) or (
            abs(cand - x) <= tol
        ):
            nxt = cand
            step, prev = cand - x, it.get("s_prev")
            # error after this step ≈ K step² (T.120; K from the cubic and from the ratio
            # of the last two steps, the larger): accept it without another evaluation
            K = max(it.get("K") or 0.0, abs(step) / prev**2 if prev else 0.0)
            it["s_prev"] = step
            if K > 0 and NEWTON_SAFETY * K * step**2 <= tol and "dlam_x" in it:
                it["x"], it["done"] = cand, True
                it["lam"] = it["lam_x"] + it["dlam_x"] * step
                return
    if nxt is None:
        nxt = a - fa * (b - a) / (fb - fa)
        if not (a < nxt < b):
            nxt = 0.5 * (a + b)
    if abs(nxt - x) <= tol:
        it["done"] = True
        return
    it["next"] = nxt
