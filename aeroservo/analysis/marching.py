"""Time marching of the closed loop: growth rate and frequency against the eigenvalues.

The model's own closed loop (``model.closed_loop(U)``, docs/contract.md: an explicit
``StateSpace``) is integrated with python-control's time responses from a small initial
disturbance, a few percent below and above a stability limit computed by
:func:`aeroservo.analysis.stability.stability` (the continuation of the eigenvalues of the
model's pencil, a different code path).  The late part of the response is
dominated by the critical mode ``x(t) ≈ Re(v e^{λt})``, ``λ = σ + iω``: it decays below the
limit and grows above it.  Two estimates of ``σ`` and ``ω`` are taken from the sampled
time series alone, without the eigenvalues:

* **matrix pencil** (Hua & Sarkar, IEEE Trans. ASSP 38, 1990): the samples
  ``y_j = Σ_i c_i z_i^j`` of a sum of damped exponentials span a Hankel matrix of rank
  ``M``; the ``z_i`` are the eigenvalues of ``V₁⁺ V₂`` (``V`` the leading right singular
  vectors, ``V₁``/``V₂`` without the last/first row), ``λ_i = ln z_i / Δt``, amplitudes by
  least squares.  The *measured* critical mode is the oscillatory component with the
  largest amplitude at the end of the window;
* **zero crossings and peak envelope**: ``ω = π / (mean half period)`` from a linear fit of
  the zero-crossing times, ``σ`` from a linear fit of ``ln |peak|`` against time, after
  the non-oscillatory components found by the pencil are subtracted.

python-control integrates a linear system exactly (matrix exponential over each step,
input held), so the step ``Δt`` only has to sample the fastest oscillation (Nyquist); the
default keeps ``|Im λ|_max Δt ≤ π/4``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np

from .._checks import check_in_open_interval, check_int, check_positive, check_scalar, check_speed
from .stability import eigenvalues

__all__ = [
    "matrix_pencil",
    "envelope_estimate",
    "MarchingResult",
    "march",
    "critical_eigenvalue",
    "StepResponses",
    "step_responses",
]


# --------------------------------------------------------------------------------------------
# Estimators from a sampled signal
# --------------------------------------------------------------------------------------------


def matrix_pencil(y, dt, order=8, tol=1e-10):
    """Damped exponentials in a uniformly sampled signal (matrix pencil method).

    ``y_j ≈ Σ_i c_i exp(λ_i j Δt)``.

    Parameters
    ----------
    y : array_like, shape (N,)
        Samples (real).
    dt : float
        Sample spacing [s].
    order : int
        Largest model order ``M``; singular values below ``tol`` times the largest are
        dropped (smaller ``M``).
    tol : float
        Relative singular-value threshold (nondimensional).

    Returns
    -------
    lam : ndarray of complex, shape (M,)
        ``λ_i`` [1/s].
    amp : ndarray of complex, shape (M,)
        ``c_i`` (amplitude at the first sample).
    """
    y = np.asarray(y, dtype=float)
    if y.ndim != 1 or y.size < 8:
        raise ValueError(f"y must be a 1-D signal of at least 8 samples, got shape {y.shape}")
    if not dt > 0:
        raise ValueError(f"dt must be > 0, got {dt!r}")
    scale = np.max(np.abs(y))
    if scale == 0:
        raise ValueError("the signal is identically zero: nothing to fit")
    ys = y / scale
    N = ys.size
    L = min(N // 2, 10 * order)  # pencil parameter: >= M; more only averages noise
    H = np.ascontiguousarray(np.lib.stride_tricks.sliding_window_view(ys, L + 1))
    R = np.linalg.qr(H, mode="r")  # H = QR: same right singular vectors
    _, s, Vh = np.linalg.svd(R)
    M = int(min(order, np.sum(s > tol * s[0])))
    V = Vh[:M].conj().T
    z = np.linalg.eigvals(np.linalg.pinv(V[:-1]) @ V[1:])
    lam = np.log(z.astype(complex)) / dt
    Z = z[None, :] ** np.arange(N)[:, None]
    amp = np.linalg.lstsq(Z, ys.astype(complex), rcond=None)[0] * scale
    return lam, amp


def _crossings(t, y):
    s = np.sign(y)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


def envelope_estimate(t, y):
    """``σ`` and ``ω`` of a (nearly) single damped oscillation from its zero crossings and peaks.

    ``ω = π / T½`` with ``T½`` the slope of a line fitted to the zero-crossing times against
    their index; ``σ`` the slope of ``ln |y|`` at the extrema (parabolic refinement of each
    sampled extremum) against time.

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniformly spaced sample times [s].
    y : array_like, shape (N,)
        Samples of the signal (any unit), oscillating about zero.

    Returns
    -------
    sigma, omega : float
        [1/s], [rad/s]; NaN if fewer than four zero crossings.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    tz = _crossings(t, y)
    if tz.size < 4:
        return math.nan, math.nan
    half = np.polyfit(np.arange(tz.size), tz, 1)[0]
    omega = math.pi / half
    a = np.abs(y)
    i = np.nonzero((a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:]))[0] + 1
    tp, lp = [], []
    for j in i:
        ym, y0, yp = a[j - 1], a[j], a[j + 1]
        den = ym - 2 * y0 + yp
        d = 0.5 * (ym - yp) / den if den != 0 else 0.0
        tp.append(t[j] + d * (t[1] - t[0]))
        lp.append(math.log(y0 - 0.25 * (ym - yp) * d))
    if len(tp) < 3:
        return math.nan, omega
    sigma = np.polyfit(tp, lp, 1)[0]
    return float(sigma), float(omega)


# --------------------------------------------------------------------------------------------
# One run
# --------------------------------------------------------------------------------------------


def critical_eigenvalue(model, U, near):
    """The eigenvalue of the model's pencil at ``U`` nearest ``near`` (upper half plane).

    An eigenvalue of ``(A - λE) v = 0``, docs/theory.md (T.52).

    Parameters
    ----------
    model : Model
    U : float
        Flow speed [m/s].
    near : complex
        Guess ``σ + iω`` [1/s], e.g. ``Crossing.eigenvalue`` at a stability limit.

    Returns
    -------
    complex
        ``λ = σ + iω`` [1/s] with ``ω >= 0`` [rad/s].
    """
    lam = eigenvalues(model, U)[0]
    lam = lam[lam.imag >= 0]
    return complex(lam[np.argmin(np.abs(lam - near))])


@dataclass(frozen=True, eq=False)
class MarchingResult:
    """A time-marching run and what its late part says about the critical mode.

    Attributes
    ----------
    label : str
        Configuration.
    U, U_limit : float
        Flow speed of the run and the stability limit it is near [m/s].
    t, y : ndarray
        Time [s] and the signal (``signal``) of the run.
    signal : str
        Output of the closed loop that was fitted.
    window : (float, float)
        Time window of the fit [s].
    eigenvalue : complex
        Critical eigenvalue ``σ + iω`` of the descriptor pencil at ``U`` (the prediction).
    measured : complex
        ``σ + iω`` measured by the matrix pencil from the time series.
    envelope : complex
        ``σ + iω`` from zero crossings and the peak envelope.
    """

    label: str
    U: float
    U_limit: float
    t: np.ndarray
    y: np.ndarray
    signal: str
    window: tuple
    eigenvalue: complex
    measured: complex
    envelope: complex

    @property
    def sigma_error(self) -> float:
        """``|σ_measured - σ| / |σ|`` (matrix pencil)."""
        return abs(self.measured.real - self.eigenvalue.real) / abs(self.eigenvalue.real)

    @property
    def omega_error(self) -> float:
        return abs(self.measured.imag - self.eigenvalue.imag) / abs(self.eigenvalue.imag)

    @property
    def envelope_errors(self) -> tuple:
        """Relative ``(σ, ω)`` errors of the zero-crossing/envelope estimate."""
        return (
            abs(self.envelope.real - self.eigenvalue.real) / abs(self.eigenvalue.real),
            abs(self.envelope.imag - self.eigenvalue.imag) / abs(self.eigenvalue.imag),
        )

    @property
    def growing(self) -> bool:
        """Whether the measured critical mode grows."""
        return self.measured.real > 0

    def plot(self, ax=None):
        """``|signal(t)|`` on a log scale with the predicted envelope ``e^{σt}``.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure if None.

        Returns
        -------
        sequence of matplotlib.axes.Axes
            One axes.
        """
        from ..plotting.validation import plot_marching

        return plot_marching([self], axes=None if ax is None else [ax])


def march(
    model,
    U,
    *,
    U_limit=None,
    near=None,
    T=None,
    dt=None,
    x0=None,
    signal="alpha",
    fit_from=0.5,
    order=8,
) -> MarchingResult:
    """Integrate the closed loop at ``U`` from a small disturbance and measure ``σ``, ``ω``.

    Parameters
    ----------
    model : Model
    U : float
        Flow speed [m/s].
    U_limit : float, optional
        The stability limit the run is near (for labels).
    near : complex, optional
        The eigenvalue at the limit (``Crossing.eigenvalue``); the predicted critical
        eigenvalue at ``U`` is the pencil's eigenvalue nearest to it.  Default: the
        eigenvalue with the largest real part among the oscillatory ones.
    T : float, optional
        Duration [s]; default 10 / |σ| of the critical mode, at least 40 of its periods
        (the other modes decay, the critical one dominates the late part).
    dt : float, optional
        Sample step [s]; default ``π / (4 |Im λ|_max)`` over every eigenvalue of the closed
        loop, and at most 1/40 of the critical period.
    x0 : array_like or str, optional
        Initial state; default ``'pitch'``: ``α(0) = 1e-3`` rad, everything else at rest (a
        simple displacement that excites every mode; a model without pitch: its first
        displacement).  ``'mode'`` starts on the real part of
        the critical eigenvector of the closed-loop matrix.
    signal : str
        Closed-loop output to fit (default ``'alpha'``).
    fit_from : float
        Fraction of the run after which the signal is fitted (0.5: the second half).
    order : int
        Model order of the matrix pencil.

    Returns
    -------
    MarchingResult
        The time series, the predicted and the measured ``σ + iω`` [1/s].
    """
    U = check_speed(U)
    if T is not None:
        T = check_positive("T", check_scalar("T", T))
    if dt is not None:
        dt = check_positive("dt", check_scalar("dt", dt))
    fit_from = check_scalar("fit_from", fit_from)
    check_in_open_interval("fit_from", fit_from, 0.0, 1.0, "the run (0, 1)")
    order = check_int("order", order, minimum=2)
    if not isinstance(signal, str):
        raise TypeError(f"signal must be the name of a closed-loop output, got {signal!r}")
    sys = model.closed_loop(U)
    lam_all = np.linalg.eigvals(sys.A)
    if near is None:
        osc = lam_all[lam_all.imag > 1e-9 * np.abs(lam_all)]
        near = osc[np.argmax(osc.real)]
    lam_c = critical_eigenvalue(model, U, near)
    T, dt, t = _run_length(lam_all, lam_c, T, dt, fit_from)
    x = _initial_state(model, sys, x0, lam_c)
    if signal not in sys.output_labels:
        raise ValueError(f"signal={signal!r} is not an output; choose one of {sys.output_labels}")
    resp = ct.initial_response(sys, t, x, output=list(sys.output_labels).index(signal))
    y = np.asarray(resp.outputs).reshape(-1)
    tw, measured, s_env, w_env = _fit_response(model, U, t, y, dt, signal, fit_from, order)
    return MarchingResult(
        model.label,
        float(U),
        float(U_limit if U_limit is not None else U),
        t,
        y,
        signal,
        (float(tw[0]), float(tw[-1])),
        lam_c,
        measured,
        complex(s_env, w_env),
    )


def _run_length(lam_all, lam_c, T, dt, fit_from):
    """The duration, step and sample times of :func:`march` (its defaults where ``None``)."""
    if T is None:
        T = max(10.0 / max(abs(lam_c.real), 1e-6), 40 * 2 * math.pi / lam_c.imag)
        T = min(T, 400 * 2 * math.pi / lam_c.imag)
    if dt is None:
        dt = min(math.pi / (4 * np.max(np.abs(lam_all.imag))), 2 * math.pi / lam_c.imag / 40)
    if T / dt > 5e6:
        raise ValueError(f"T={T:g} s with dt={dt:g} s is {T / dt:.3g} steps, more than 5e6")
    t = np.arange(0.0, T + 0.5 * dt, dt)
    if (1.0 - fit_from) * t.size < 16:
        raise ValueError(
            f"T={T:g} s, dt={dt:g} s and fit_from={fit_from:g} leave fewer than 16 samples "
            "to fit: lengthen T or shorten dt"
        )
    return T, dt, t


def _initial_state(model, sys, x0, lam_c):
    """The initial state of :func:`march` from its ``x0`` (``'pitch'``, ``'mode'`` or an array)."""
    names = list(sys.state_labels)
    # the pitch displacement, or a model's first displacement state if it has no pitch
    nq = len(model.dof_names)
    i_d = names.index("alpha") if "alpha" in model.dof_names else nq
    if x0 is None or (isinstance(x0, str) and x0 == "pitch"):
        x = np.zeros(sys.nstates)
        x[i_d] = 1e-3
    elif isinstance(x0, str) and x0 == "mode":
        w, v = np.linalg.eig(sys.A)
        j = np.argmin(np.abs(w - lam_c))
        vec = v[:, j] / v[i_d, j]
        x = 1e-3 * vec.real
    elif isinstance(x0, str):
        raise ValueError(f"x0={x0!r}: give 'pitch', 'mode' or an array of {sys.nstates} states")
    else:
        x = np.asarray(x0, dtype=float)
        if x.shape != (sys.nstates,):
            raise ValueError(f"x0 must have {sys.nstates} entries ({names}), got {x.shape}")
    return x


def _fit_response(model, U, t, y, dt, signal, fit_from, order):
    """Fit the late part of the response: ``(fitted times, pencil σ + iω, envelope σ, ω)``."""
    i0 = int(fit_from * t.size)
    tw, yw = t[i0:], y[i0:]
    stride = max(1, tw.size // 1500)  # the pencil needs ~1000 samples, not 10⁵
    lam, amp = matrix_pencil(yw[::stride], dt * stride, order=order)
    end = np.abs(amp) * np.exp(lam.real * (tw[-1] - tw[0]))
    osc = lam.imag > 1e-6 * np.abs(lam)
    if not np.any(osc):
        raise ValueError(
            f"{model.label} at U={U}: no oscillation found in signal={signal!r} "
            f"(order={order}); fit another signal or raise the order"
        )
    measured = complex(lam[osc][np.argmax(end[osc])])
    # Second opinion: subtract the non-oscillatory components, zero crossings + envelope.
    real = np.abs(lam.imag) <= 1e-6 * np.abs(lam)
    trend = np.real(np.exp(np.outer(tw - tw[0], lam[real])) @ amp[real]) if real.any() else 0.0
    s_env, w_env = envelope_estimate(tw, yw - trend)
    return tw, measured, s_env, w_env


# --------------------------------------------------------------------------------------------
# The study
# --------------------------------------------------------------------------------------------

# --------------------------------------------------------------------------------------------
# Step responses
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class StepResponses:
    """Unit step responses of the closed loop to the flap command and to a gust.

    Attributes
    ----------
    label : str
    U : float
    responses : dict
        ``{'beta_off': TimeResponseData, 'w_g': TimeResponseData}`` from
        ``control.step_response`` (unit step of ``β_off`` in flap units, of ``w_g`` in m/s).
    outputs : tuple of str
    """

    label: str
    U: float
    responses: dict
    outputs: tuple

    def final(self, inp, out):
        """Last value of output ``out`` for the step of ``inp``.

        Parameters
        ----------
        inp : str
            ``'beta_off'`` (unit step of the flap command offset, [β]) or ``'w_g'`` (unit
            gust step, 1 m/s).
        out : str
            One of :attr:`outputs`.

        Returns
        -------
        float
            In the output's unit (m, rad, [β], N/m, ...) per unit step.
        """
        r = self.responses[inp]
        y = np.asarray(r.outputs)
        return float(y.reshape(len(r.output_labels), -1)[list(r.output_labels).index(out), -1])

    def plot(self, axes=None):
        """One column per input, one row per output, against time [s].

        Parameters
        ----------
        axes : 2-D array of matplotlib.axes.Axes, optional
            Shape ``(len(outputs), 2)``; a new figure if None.

        Returns
        -------
        2-D array of matplotlib.axes.Axes
        """
        from ..plotting.validation import plot_step_responses

        return plot_step_responses(self, axes=axes)


def step_responses(model, U, T=1.0, outputs=("y", "alpha", "beta", "L"), dt=None):
    """Step responses of the closed loop at ``U`` to ``β_off`` and ``w_g`` (``ct.step_response``).

    A user's first look at the closed loop: how the section answers a flap command and a
    gust.  The static value of a stable loop is ``-C A⁻¹ B + D``.

    Parameters
    ----------
    model : Model
    U : float
        Flow speed [m/s].
    T : float
        Duration [s].
    outputs : sequence of str
        Closed-loop outputs to record (the model's ``output_names``).
    dt : float, optional
        Sample step [s]; default ``π / (8 |Im λ|_max)``, at most ``π/8`` s.

    Returns
    -------
    StepResponses
    """
    sys = model.closed_loop(U)
    if dt is None:
        dt = math.pi / (8 * max(np.max(np.abs(np.linalg.eigvals(sys.A).imag)), 1.0))
    t = np.arange(0.0, T + 0.5 * dt, dt)
    bad = [o for o in outputs if o not in sys.output_labels]
    if bad:
        raise ValueError(f"outputs {bad} unknown; choose from {sys.output_labels}")
    res = {}
    out_idx = [list(sys.output_labels).index(o) for o in outputs]
    sub = ct.ss(
        sys.A,
        sys.B,
        sys.C[out_idx],
        sys.D[out_idx],
        inputs=sys.input_labels,
        outputs=list(outputs),
        states=sys.state_labels,
    )
    for i, inp in enumerate(sys.input_labels):
        res[inp] = ct.step_response(sub, t, input=i)
    return StepResponses(model.label, float(U), res, tuple(outputs))
