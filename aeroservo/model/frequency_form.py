"""The section's frequency-domain dynamic matrix ``D(s; U0)`` (docs/theory.md §13).

For motion ``q = q̂ e^{st}`` the equations of the section with its built-in controllers and
actuators (docs/theory.md §2-§4) are ``D(s; U0) q̂ = 0`` with

    D(s; U0) = s² M_s + s C_s + K_s - F(s; U0) - Σ_j k_ctrl,j a_j(s) β_set,j(s; U0)

(T.127), the loads ``F = s² N_acc + s U0 N_rate + U0² N_disp + U0 C(k) n_w (s d_w + U0 e_w)ᵀ``
with the wake as the lift deficiency ``w_eff = C(k) w_3/4`` at ``k = s b / (i U0)``, the
actuators ``a_j(s) = λ_j / (λ_j - s)`` (``λ_j = ln 0.5 / t½_j``; ``a_j = 1`` without lag)
and each controller's command ``β_set,j = Σ_c w_c,j Σ_σ g_σ(U0) Y_σ(s; U0)``: its gains
``g_σ`` times the frequency rows ``Y_σ`` of its sensor signals (``y, ẏ``: ``1, s``;
``α_ctrl``: ``α - s y/U0 + s (b/U0)(ε_ctrl - ε_ea) α``; ``Δp``: the pressure coefficients
with ``w_eff = C(k) w_3/4``).

Every term is ``s^a U0^m`` times a constant matrix (``m`` from -2 to 2), times ``1`` or
``C(k)``, times an actuator factor: :class:`FrequencyForm` keeps those matrices, so that
``D`` is evaluated anywhere, and at a fixed reduced frequency ``k`` (``U0 = s b/(i k)``)
it is a matrix polynomial in ``s`` (:meth:`FrequencyForm.polynomial`), whose roots the
frequency-domain flutter solution takes (docs/theory.md §13).  At ``s = 0``
(``C(0) = 1``, ``a_j(0) = 1``) ``D(0; U0)`` is a Laurent polynomial in ``U0``: divergence.
Nothing of the state-space assembly (lag states, descriptor) is used.
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np
from scipy.special import hankel2

from ..errors import plain
from . import signals
from .aerodynamics import IndicialSet
from .controllers import lag_rate

__all__ = ["theodorsen_C", "lift_deficiency", "FrequencyForm", "section_frequency_matrix"]

#: The powers of ``U0`` a built-in controller's gain may have (Laurent fit).
GAIN_POWERS = (-2, -1, 0, 1, 2)


def theodorsen_C(k):
    """Theodorsen's function ``C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k))``, docs/theory.md (T.85).

    ``C(0) = 1`` (the steady limit).

    Parameters
    ----------
    k : array_like
        Reduced frequency ``k = ω b / U0``, >= 0.

    Returns
    -------
    numpy.ndarray of complex
        ``C(k)``.
    """
    k = np.asarray(k)
    zero = k == 0
    kk = np.where(zero, 1.0, k)
    h1, h0 = hankel2(1, kk), hankel2(0, kk)
    return np.where(zero, 1.0 + 0j, h1 / (h1 + 1j * h0))


def lift_deficiency(C):
    """The lift deficiency function of ``C``: Theodorsen's (``None``/``'theodorsen'``), an
    :class:`~aeroservo.model.aerodynamics.IndicialSet`'s rational one, or a callable.

    Parameters
    ----------
    C : None, 'theodorsen', IndicialSet or callable
        The choice; the rational function of a set accepts complex ``k`` (continuation).

    Returns
    -------
    callable
        ``k -> C(k)``, complex.
    """
    if C is None or (isinstance(C, str) and C == "theodorsen"):
        return theodorsen_C
    if isinstance(C, IndicialSet):
        A, bb = np.asarray(C.A, dtype=float), np.asarray(C.b, dtype=float)

        def rational(k):  # 1 - Σ A_i ik/(ik + b_i), docs/theory.md (T.24); complex k too
            ik = 1j * np.asarray(k)[..., None]
            return 1.0 - np.sum(A * ik / (ik + bb), axis=-1)

        return rational
    if callable(C):
        return C
    raise TypeError(f"C={C!r} must be None/'theodorsen', an IndicialSet or a callable C(k)")


def _laurent_gain(ctrl, model, signal):
    """``{m: g_m}`` with ``g(U0) = Σ g_m U0^m`` of one controller gain (exact for the
    built-in controllers; fitted at five speeds ``U_ref 4^j`` and checked at a sixth)."""
    U_ref = model.section.b * model.section.omega_alpha
    nodes = U_ref * 4.0 ** np.arange(-2, 3)
    g = np.asarray(ctrl.gains(model, nodes)[signal], dtype=float)
    V = nodes[:, None] ** np.array(GAIN_POWERS, dtype=float)[None, :]
    coef = np.linalg.solve(V, g)
    probe = 1.37 * U_ref
    got = sum(c * probe**m for m, c in zip(GAIN_POWERS, coef))
    want = float(ctrl.gains(model, np.array([probe]))[signal][0])
    if not abs(got - want) <= 1e-9 * max(abs(want), 1e-300) + 1e-300:
        raise ValueError(
            f"controller {ctrl!r}: its {signal!r} gain is not a Laurent polynomial in U0 of "
            f"powers {GAIN_POWERS}; the frequency form cannot continue it"
        )
    size = np.abs(coef) * U_ref ** np.array(GAIN_POWERS, dtype=float)
    keep = size > 1e-12 * size.max()  # rounding of the fit, not a term
    return {m: c for m, c, ok in zip(GAIN_POWERS, coef, keep) if ok}


class FrequencyForm:
    """``D(s; U0)`` of a section :class:`~aeroservo.model.descriptor.Model` as a sum of
    ``s^a U0^m`` terms (module notes, docs/theory.md (T.127)).

    Parameters
    ----------
    model : Model
        The section with any flap modes, built-in controllers and actuators.
    user : ControlledModel, optional
        A user's controller closed around ``model`` (``K(s) = D_K + C_K (sI - A_K)⁻¹ B_K``).

    Attributes
    ----------
    P0, P1 : dict ``(a, m) -> (nq, nq)``
        Structure and loads without, and with the factor ``C(k)``.
    R0, R1 : list (one per flap mode) of dict ``(a, m) -> (nq,)``
        The command ``β_set,j`` of every controller, without and with ``C(k)``.
    kc : ndarray (nq, nf)
        Actuator forces per unit ``β_ctrl,j``.
    lam : tuple
        Actuator poles ``λ_j`` [1/s] (``None`` for a mode without lag).
    """

    def __init__(self, model, user=None):
        self.user = user  # the user's K(s) closed around the plant ``model``
        if user is not None and user.model is not model:
            raise ValueError(f"user={user!r} is not closed around model={model!r}")
        self.model = model
        sec, lc = model.section, model.loads
        nq, nf = model.nq, model.nf
        self.nq, self.b = nq, sec.b
        Ms, Cs, Ks, kc = model.structure
        self.kc = np.asarray(kc, dtype=float).reshape(nq, -1)[:, :nf]
        P0 = defaultdict(lambda: np.zeros((nq, nq)))
        P1 = defaultdict(lambda: np.zeros((nq, nq), dtype=complex))
        P0[(2, 0)] += Ms - lc.N_acc
        P0[(1, 0)] += Cs
        P0[(0, 0)] += Ks
        P0[(1, 1)] -= lc.N_rate
        P0[(0, 2)] -= lc.N_disp
        P1[(1, 1)] -= np.outer(lc.n_w, lc.d_w)
        P1[(0, 2)] -= np.outer(lc.n_w, lc.e_w)
        self.P0, self.P1 = dict(P0), dict(P1)
        self.R0 = [defaultdict(lambda: np.zeros(nq)) for _ in range(nf)]
        self.R1 = [defaultdict(lambda: np.zeros(nq)) for _ in range(nf)]
        for c in model.controllers:
            w = c.weights(nf)
            for sig in c.signals:
                eps = (getattr(c, "eps_ctrl", None), getattr(c, "eps_p", None))
                y0, y1 = self._signal_row(c, sig, *eps)
                for mg, g in _laurent_gain(c, model, sig).items():
                    for j in np.flatnonzero(w):
                        for (a, m), r in y0.items():
                            self.R0[j][(a, m + mg)] += w[j] * g * r
                        for (a, m), r in y1.items():
                            self.R1[j][(a, m + mg)] += w[j] * g * r
        self.R0 = [dict(r) for r in self.R0]
        self.R1 = [dict(r) for r in self.R1]
        self.lam = tuple(lag_rate(t) if t > 0 else None for t in model.t_halves)
        self.Y = []
        if self.user is not None:
            (pc, *_), (pp, *_) = signals.sensor_points(model, self.user.eps_ctrl, self.user.eps_p)
            self.Y = [self._signal_row("the user controller", g, pc, pp) for g in self.user.signals]

    @property
    def section(self):
        """The section (of the plant, for a ControlledModel)."""
        return self.model.section

    def _signal_row(self, ctrl, sig, eps_ctrl, eps_p):
        """Frequency rows ``(Y without C, Y with C)`` of a sensor signal, dicts
        ``(a, m) -> (nq,)`` (module notes)."""
        nq, model = self.nq, self.model
        e = np.eye(nq)
        names = list(model.dof_names)
        for a, suffix in ((0, ""), (1, "_dot"), (2, "_ddot")):
            for i, d in enumerate(names):
                if sig == d + suffix:
                    return {(a, 0): e[i]}, {}
        sec = model.section
        if sig == "alpha_ctrl":
            return {(0, 0): e[1], (1, -1): -e[0] + sec.b * (eps_ctrl - sec.eps_ea) * e[1]}, {}
        if sig == "dp":
            pc, lc = model.pressure_at(eps_p), model.loads
            y0 = {
                (2, 0): np.asarray(pc.p_acc, dtype=float),
                (1, 1): np.asarray(pc.p_rate, dtype=float) + pc.p_w34 * lc.d_w,
                (0, 2): np.asarray(pc.p_disp, dtype=float) + pc.p_w34 * lc.e_w,
            }
            y1 = {(1, 1): pc.p_weff * lc.d_w, (0, 2): pc.p_weff * lc.e_w}
            return y0, y1
        raise ValueError(
            f"{ctrl!r} reads {sig!r}: the frequency form knows the displacements, "
            f"velocities, accelerations, 'alpha_ctrl' and 'dp'"
        )

    # ------------------------------------------------------------------ evaluation
    def matrix(self, U, s, C=None) -> np.ndarray:
        """``D(s; U0)`` (T.127), ``C(k)`` at ``k = s b / (i U0)`` (``C(0) = 1``).

        Parameters
        ----------
        U : complex
            Flow speed [m/s] (real > 0 physically; complex for the continuation at fixed k).
        s : complex
            Laplace variable [1/s] (``s = iω`` for harmonic motion).
        C : None, 'theodorsen', IndicialSet or callable
            Lift deficiency (default Theodorsen's exact function).

        Returns
        -------
        ndarray, complex, shape (nq, nq)
        """
        k = 0.0 if s == 0 else s * self.b / (1j * U)
        if isinstance(k, complex) and abs(k.imag) <= 1e-14 * abs(k):
            k = k.real
        Ck = complex(np.asarray(lift_deficiency(C)(k))) if k != 0 else 1.0

        def value(terms, scale=1.0):
            return sum(scale * s**a * U**m * M for (a, m), M in terms.items())

        D = value(self.P0) + value(self.P1, Ck)
        rows = [value(self.R0[j]) + value(self.R1[j], Ck) for j in range(self.kc.shape[1])]
        if self.user is not None:  # β_set = K(s) y, the user's controller at U0
            K = self.user.controller_at(U.real if isinstance(U, complex) else U)
            Ks = np.asarray(K.D, dtype=complex)
            if K.nstates:
                Ks = Ks + K.C @ np.linalg.solve(s * np.eye(K.nstates) - K.A, K.B)
            Y = [value(y0) + value(y1, Ck) for y0, y1 in self.Y]
            for r, j in enumerate(self.user.commands):
                rows[j] = rows[j] + sum(Ks[r, i] * y for i, y in enumerate(Y))
        for j, row in enumerate(rows):
            aj = 1.0 if self.lam[j] is None else self.lam[j] / (self.lam[j] - s)
            D = D - aj * np.outer(self.kc[:, j], row)
        return np.asarray(D, dtype=complex) + np.zeros((self.nq, self.nq))

    def polynomial(self, k, C=None) -> list:
        """``D(s; U0 = s b/(i k))`` at a fixed reduced frequency ``k > 0``, times
        ``Π_lag (λ_j - s)`` (and ``det(sI - A_K)`` of a user controller), as
        ``(e, [N_0, N_1, ..])``: the coefficient matrices of a matrix polynomial in ``s``
        from the power ``e`` up, docs/theory.md (T.128).

        Its roots are those of ``det D``, the actuator poles ``λ_j`` (real, never neutral)
        and the user controller's poles; on ``s = iω`` with ``U0 = ωb/k`` real they are the
        neutral points.

        Parameters
        ----------
        k : float
            Reduced frequency ``ωb/U0`` (> 0).
        C : None, 'theodorsen', IndicialSet or callable
            Lift deficiency (default Theodorsen's exact function), evaluated at ``k``.

        Returns
        -------
        tuple
            ``(e, [N_0, N_1, ..])``, complex ``(nq, nq)`` matrices.
        """
        c = self.b / (1j * float(k))
        Ck = complex(np.asarray(lift_deficiency(C)(float(k))))

        def poly(terms, scale=1.0):
            out = defaultdict(complex)
            for (a, m), M in terms.items():
                out[a + m] = out[a + m] + scale * c**m * M
            return out

        def both(t0, t1):
            out = poly(t0)
            for n, M in poly(t1, Ck).items():
                out[n] = out[n] + M
            return out

        det, NK = ([1.0], None) if self.user is None else _user_polynomials(self.user)
        rows = [
            (_times(_as_list(both(self.R0[j], self.R1[j]), None), det), j)
            for j in range(self.kc.shape[1])
        ]
        if self.user is not None:
            Y = [_as_list(both(y0, y1), None) for y0, y1 in self.Y]
            for r, j in enumerate(self.user.commands):
                rows += [(_times(y, NK[r][i]), j) for i, y in enumerate(Y)]
        lags = [lam for lam in self.lam if lam is not None]
        out = _times(_as_list(both(self.P0, self.P1), self.nq), det)
        for r in lags:  # the structure and loads times every lag's (λ - s)
            out = _times_linear(out, r)
        for row, j in rows:
            out = _add(out, self._actuated(row, j, lags))
        return out

    def _actuated(self, row, j, lags):
        """``-k_ctrl,j ⊗ row`` times ``a_j(s) Π_lag (λ_i - s)``, a polynomial."""
        lo, c = row
        M = (lo, [-np.outer(self.kc[:, j], r) for r in c])
        if self.lam[j] is None:
            roots = lags
        else:
            roots = [lam for i, lam in enumerate(self.lam) if lam is not None and i != j]
            M = (M[0], [self.lam[j] * X for X in M[1]])
        for r in roots:
            M = _times_linear(M, r)
        return M


def _user_polynomials(cm):
    """``det(sI - A_K)`` and ``N_K(s) = det(sI - A_K) K(s)`` (entry ``[r][i]``) of a
    :class:`~aeroservo.model.plant.ControlledModel`'s controller, coefficient lists lowest
    power first (Faddeev-LeVerrier: ``adj(sI - A) = Σ_m s^{n-1-m} B_m``)."""
    U_ref = cm.model.section.b * cm.model.section.omega_alpha
    K, K2 = cm.controller_at(U_ref), cm.controller_at(2.0 * U_ref)
    if any(not np.array_equal(getattr(K, a), getattr(K2, a)) for a in "ABCD"):
        raise ValueError(
            "a speed-scheduled controller has no fixed-k frequency form (its U0 dependence "
            "is arbitrary); evaluate section_frequency_matrix at real U0 instead"
        )
    A, B, C, D = (np.asarray(getattr(K, a), dtype=float) for a in "ABCD")
    n = A.shape[0]
    c, Bm, adj = [1.0], np.eye(n), []
    for i in range(1, n + 1):
        adj.append(Bm)
        ci = -np.trace(A @ Bm) / i
        c.append(ci)
        Bm = A @ Bm + ci * np.eye(n)
    det = c[::-1]  # s^n + c_1 s^{n-1} + ... + c_n, lowest power first
    NK = []
    for r in range(D.shape[0]):
        NK.append([])
        for i in range(D.shape[1]):
            coef = [D[r, i] * x for x in det]
            for m, Bm in enumerate(adj):
                coef[n - 1 - m] += float(C[r] @ Bm @ B[:, i])
            NK[r].append(coef)
    return det, NK


def _as_list(terms, nq):
    """``{power: array}`` as ``(lowest power, [arrays from that power up])`` (``nq``: the
    size of a zero matrix for no terms, ``None`` for a zero row)."""
    if not terms:
        return (0, [np.zeros((nq, nq) if nq else 1, dtype=complex)])
    lo, hi = min(terms), max(terms)
    zero = np.zeros_like(np.asarray(next(iter(terms.values())), dtype=complex))
    return (lo, [np.asarray(terms.get(n, zero), dtype=complex) + zero for n in range(lo, hi + 1)])


def _times(p, q):
    """``p(s) q(s)``, ``q`` a list of scalar coefficients (lowest power first)."""
    lo, c = p
    out = [np.zeros_like(c[0]) for _ in range(len(c) + len(q) - 1)]
    for i, M in enumerate(c):
        for j, x in enumerate(q):
            out[i + j] = out[i + j] + x * M
    return (lo, out)


def _times_linear(p, lam):
    """``p(s) (λ - s)``."""
    lo, c = p
    out = [lam * M for M in c] + [np.zeros_like(c[0])]
    for i, M in enumerate(c):
        out[i + 1] = out[i + 1] - M
    return (lo, out)


def _add(p, q):
    if not p:
        return q
    (lp, cp), (lq, cq) = p, q
    lo = min(lp, lq)
    hi = max(lp + len(cp), lq + len(cq))
    out = [np.zeros_like(cp[0]) for _ in range(hi - lo)]
    for l0, cs in ((lp, cp), (lq, cq)):
        for i, M in enumerate(cs):
            out[l0 - lo + i] = out[l0 - lo + i] + M
    return (lo, out)


def section_frequency_matrix(model, U, s, C=None, user=None) -> np.ndarray:
    """The frequency-domain dynamic matrix ``D(s; U0)`` of a section model, docs/theory.md (T.127).

    Structure, the loads with the lift deficiency ``C(k)`` at ``k = s b/(i U0)``, the
    actuators and every built-in controller's gains times its sensors' frequency rows.
    ``det D(iω; U0) = 0`` at a neutral point, ``det D(0; U0) = 0`` at divergence.

    Parameters
    ----------
    model : Model
        The section model (any flap modes, built-in controllers, actuator lags).
    U : float
        Flow speed [m/s], finite and > 0.
    s : complex
        Laplace variable [1/s]; ``iω`` for harmonic motion at ``ω`` [rad/s].
    C : None, 'theodorsen', IndicialSet or callable
        Lift deficiency; default Theodorsen's exact function.
    user : ControlledModel, optional
        A user's ``control.StateSpace`` closed around ``model`` (its ``K(s)`` at ``s``).

    Returns
    -------
    ndarray, complex, shape (nq, nq)
        Rows: the structural equations of ``y, α, β_j``; columns ``q̂``.
    """
    if isinstance(U, bool) or not isinstance(U, (int, float, np.floating, np.integer)):
        raise TypeError(f"U={plain(U)} must be a real number (flow speed, m/s)")
    if not (math.isfinite(U) and U > 0):
        raise ValueError(f"U={plain(U)} must be finite and > 0 (flow speed, m/s)")
    s = complex(s)
    if not (math.isfinite(s.real) and math.isfinite(s.imag)):
        raise ValueError(f"s={plain(s)} must be finite")
    return FrequencyForm(model, user).matrix(float(U), s, C)
