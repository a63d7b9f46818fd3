"""Diagnostics behind the figures: flutter mode shapes, gust-load spectra, loop margins.

* :func:`flutter_mode` — the critical eigenvector at a crossing of a
  :class:`~aeroservo.analysis.stability.StabilityResult`: amplitude and phase of heave
  ``y/b``, pitch ``α`` and flap ``β`` (docs/theory.md §1, ``z = y - b(ε - ε_ea)α + βu``).
* :func:`load_psd` — one-sided power spectral density of a gust load with and without
  control, ``Φ_out(ω) = |G(iω)|² Φ_w(ω)`` (docs/theory.md §8).
* :func:`loop_response` — the broken loop's frequency response and python-control's gain
  margin, the ultimate gain that Ziegler-Nichols tuning starts from.

Each returns a result with ``.plot()`` (figures in :mod:`aeroservo.plotting.diagnostics`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._checks import check_speed

__all__ = [
    "FlutterMode",
    "flutter_mode",
    "LoadPSD",
    "load_psd",
    "LoopResponse",
    "loop_response",
]


@dataclass
class FlutterMode:
    """The critical mode at a crossing.

    Attributes
    ----------
    label : str
    U : float
        Speed of the crossing [m/s].
    kind : str
        ``'flutter'``, ``'divergence'`` or ``'singular'``.
    eigenvalue : complex
        The eigenvalue of the model's pencil nearest the crossing's [1/s].
    dofs : tuple of str
        ``('y/b', 'alpha', 'beta')`` (no ``beta`` for a rigid airfoil; ``'beta1', 'beta2',
        ...`` for several flap modes).
    amplitude : ndarray
        ``|q_i w_i|`` relative to the largest, with ``y/b`` [-], ``α`` [rad] and the flap as
        the trailing-edge displacement it causes, ``β ū(1)`` [-] (the weights of the mode
        tracking).
    phase_deg : ndarray
        Phase of each DOF relative to the largest [deg].
    vector : ndarray of complex
        ``(y/b, α, β_1, ...)`` of the eigenvector, scaled so the largest weighted component
        is 1 with zero phase.
    eps_ea : float
        Elastic axis position ``ε_ea``.
    eps : ndarray
        Chord positions ``ε`` of :attr:`shape_u`.
    shape_u : ndarray
        Flap shape ``ū(ε)`` per unit ``β`` (zeros for a rigid airfoil); shape
        ``(n_modes, len(eps))`` for several flap modes.
    """

    label: str
    U: float
    kind: str
    eigenvalue: complex
    dofs: tuple
    amplitude: np.ndarray
    phase_deg: np.ndarray
    vector: np.ndarray
    eps_ea: float
    eps: np.ndarray = field(repr=False)
    shape_u: np.ndarray = field(repr=False)

    @property
    def frequency_hz(self) -> float:
        """``Im λ / 2π`` [Hz]."""
        return float(abs(self.eigenvalue.imag) / (2 * math.pi))

    def displacement(self, phases):
        """Camberline displacement ``z/b`` over the chord at each phase ``ωt`` [rad].

        ``z/b = Re{(y/b - (ε - ε_ea) α + β ū(ε)) e^{iωt}}`` (docs/theory.md §1), shape
        ``(len(phases), len(eps))``.

        Parameters
        ----------
        phases : array_like
            Phases ``ωt`` [rad].
        """
        v = self.vector
        yb, a = v[0], v[1]
        u = np.atleast_2d(self.shape_u)
        z = yb - (self.eps - self.eps_ea) * a + (v[2:] @ u[: len(v) - 2] if len(v) > 2 else 0.0)
        return np.real(z[None, :] * np.exp(1j * np.asarray(phases, float))[:, None])

    def table(self) -> str:
        rows = [f"{self.label}: {self.kind} at {self.U:.2f} m/s, {self.frequency_hz:.2f} Hz"]
        for d, a, p in zip(self.dofs, self.amplitude, self.phase_deg):
            rows.append(f"  {d:<6} amplitude {a:6.3f}  phase {p:+7.1f} deg")
        return "\n".join(rows)

    def plot(self, axes=None):
        """Amplitude/phase bars and the deforming section over one period.

        Parameters
        ----------
        axes : pair of matplotlib axes, optional
        """
        from ..plotting.diagnostics import plot_flutter_mode

        return plot_flutter_mode(self, axes=axes)


def flutter_mode(model, result, crossing=None):
    """The critical eigenvector at a crossing of ``result`` (the first flutter by default).

    Parameters
    ----------
    model : Model
        The model ``result`` was computed from.
    result : StabilityResult
    crossing : Crossing or int, optional
        The crossing (or its index in ``result.crossings``); default the first
        destabilising flutter crossing, else the first crossing.

    Returns
    -------
    FlutterMode
    """
    if crossing is None:
        cands = [c for c in result.crossings if c.kind == "flutter" and c.direction > 0]
        if not cands and not result.crossings:
            raise ValueError(f"{result.label}: no crossing in the sweep")
        crossing = cands[0] if cands else result.crossings[0]
    elif isinstance(crossing, int):
        crossing = result.crossings[crossing]
    U = float(crossing.U)
    E, A, _ = model.descriptor(np.array([U]))
    lam, vec = np.linalg.eig(np.linalg.solve(E[0], A[0]))
    target = crossing.eigenvalue
    if not np.isfinite(target):
        target = 0.0
    if np.iscomplexobj(target) and target.imag < 0:
        target = np.conj(target)
    j = int(np.argmin(np.abs(lam - target)))
    nq = model.nq
    b = model.section.b
    q = vec[nq : 2 * nq, j].astype(complex)
    q[0] = q[0] / b  # heave as y/b
    # Compare like with like: the flap coordinate by the trailing-edge displacement it
    # causes, β ū(1) (ū = u/b), the weight the mode tracking uses (Model.state_scale).
    flaps = model.flaps
    w = np.ones(nq)
    w[2:] = [abs(f.shape.u_te) for f in flaps]
    big = int(np.argmax(np.abs(q * w)))
    v = q / (q[big] * w[big])  # the largest weighted component 1, with zero phase
    betas = ("beta",) if len(flaps) == 1 else tuple(f"beta{j + 1}" for j in range(len(flaps)))
    dofs = ("y/b", "alpha") + betas[: len(flaps)]
    eps = np.linspace(-1.0, 1.0, 201)
    if not flaps:
        u = np.zeros_like(eps)
    elif len(flaps) == 1:
        u = flaps[0].shape.u(eps)
    else:
        u = np.array([f.shape.u(eps) for f in flaps])
    return FlutterMode(
        label=model.label,
        U=U,
        kind=crossing.kind,
        eigenvalue=complex(lam[j]),
        dofs=dofs,
        amplitude=np.abs(v * w),
        phase_deg=np.degrees(np.angle(v)),
        vector=v,
        eps_ea=float(model.section.eps_ea),
        eps=eps,
        shape_u=np.asarray(u, float),
    )


@dataclass
class LoadPSD:
    """One-sided gust-load spectra ``Φ_out(ω)`` of several models at one speed.

    Attributes
    ----------
    U : float
    output : str
    unit : str
        Unit of the load (``N/m`` lift, ``N`` moment and generalized force per unit span).
    frequency_hz : ndarray
    psd : dict
        ``{name: Φ_out}`` per Hz [unit²/Hz].
    labels : dict
    spectrum : TurbulenceSpectrum
    """

    U: float
    output: str
    unit: str
    frequency_hz: np.ndarray
    psd: dict
    labels: dict
    spectrum: object

    def std(self, name) -> float:
        """``σ = (∫ Φ df)^½`` on the grid (trapezoid) [unit].

        Parameters
        ----------
        name : str
            A key of :attr:`psd`.
        """
        f, p = self.frequency_hz, self.psd[name]
        return float(math.sqrt(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(f))))

    def plot(self, ax=None):
        """The spectra, one colour per configuration.

        Parameters
        ----------
        ax : matplotlib axes, optional
        """
        from ..plotting.diagnostics import plot_load_psd

        return plot_load_psd(self, ax=ax)


_UNITS = {"L": "N/m", "M": "N", "GF": "N"}


def load_psd(models, U, spectrum, output="L", f_range=(0.05, 200.0), n=800):
    """Spectra of gust load ``output`` at ``U`` [m/s] for each model, with ``spectrum``.

    ``Φ_out(f) = 2π |G(i2πf)|² Φ_w(2πf)`` [unit²/Hz], ``G`` the closed loop from ``w_g``
    (:func:`aeroservo.analysis.gust.gust_system`), ``Φ_w`` the exact one-sided spectrum.

    Parameters
    ----------
    models : dict
        ``{name: Model}``; every closed loop must be stable at ``U``.
    U : float
    spectrum : TurbulenceSpectrum
    output : {'L', 'M', 'GF'}
    f_range : (float, float)
        Frequency range [Hz] (log grid of ``n`` points).
    n : int
        Number of frequencies.


    Returns
    -------
    LoadPSD
    """
    from .gust import _check_stable, gust_system

    f = np.logspace(math.log10(f_range[0]), math.log10(f_range[1]), int(n))
    om = 2 * math.pi * f
    out = {}
    labels = {}
    for name, m in models.items():
        sys = gust_system(m, U, outputs=(output,))
        _check_stable(sys, m, U)
        G = np.asarray(sys(1j * om)).reshape(-1)
        out[name] = 2 * math.pi * np.abs(G) ** 2 * spectrum.psd(om, U)
        labels[name] = m.label
    return LoadPSD(float(U), output, _UNITS.get(output, ""), f, out, labels, spectrum)


@dataclass
class LoopResponse:
    """Frequency response of the broken loop ``G(s) = -K P(s)`` and its margins.

    Attributes
    ----------
    label : str
    U : float
    frequency_hz : ndarray
    response : ndarray of complex
        ``G(i2πf)``.
    gain_margin : float
        python-control's gain margin (``inf`` if none): the factor on the gains at which
        ``1 + kG`` reaches the imaginary axis, the ultimate gain of Ziegler-Nichols.
    phase_margin : float
        [deg].
    f_gain_margin, f_phase_margin : float
        Phase- and gain-crossover frequencies [Hz] (``nan`` if none).
    """

    label: str
    U: float
    frequency_hz: np.ndarray
    response: np.ndarray
    gain_margin: float
    phase_margin: float
    f_gain_margin: float
    f_phase_margin: float

    def plot(self, axes=None, ultimate_gain=None):
        """Bode and Nyquist plots with the gain margin marked.

        Parameters
        ----------
        axes : three matplotlib axes, optional
        ultimate_gain : UltimateGain, optional
            Marked for comparison.
        """
        from ..plotting.diagnostics import plot_loop_response

        return plot_loop_response(self, axes=axes, ultimate_gain=ultimate_gain)


def loop_response(model, U, f_range=(0.1, 500.0), n=2000, loop=0):
    """Bode data and margins of one of ``model``'s loops broken at ``U`` [m/s].

    Uses the model's ``open_loop(U, loop)`` (the other loops closed, docs/contract.md) and
    python-control's ``margin``.

    Parameters
    ----------
    model : Model
        With a built-in loop (a controller).
    U : float
        Flow speed [m/s].
    f_range : (float, float)
        Frequency range [Hz].
    n : int
        Number of frequencies of the log grid; 81 more are added across the half-power band
        of each lightly damped pole (``ζ < 0.2``) in the range, so resonances are resolved.
    loop : Loop, str or int
        Which of ``model.loops`` (default the first).
    """
    import control as ct

    G = model.open_loop(check_speed(U), loop)
    f = np.logspace(math.log10(f_range[0]), math.log10(f_range[1]), int(n))
    extra = []
    for p in np.asarray(G.poles()):
        fn, zeta = abs(p) / (2 * math.pi), -p.real / max(abs(p), 1e-300)
        if 0 <= zeta < 0.2 and p.imag > 0 and f_range[0] < fn < f_range[1]:
            extra.append(fn * (1 + max(zeta, 1e-4) * np.linspace(-10, 10, 81)))
    if extra:
        f = np.unique(np.clip(np.concatenate([f, *extra]), f_range[0], f_range[1]))
    resp = np.asarray(G(1j * 2 * math.pi * f)).reshape(-1)
    gm, pm, wcg, wcp = ct.margin(G)

    def hz(w):
        return float(w) / (2 * math.pi) if np.isfinite(w) else math.nan

    return LoopResponse(
        model.label,
        float(U),
        f,
        resp,
        float(gm),
        float(pm),
        hz(wcg),
        hz(wcp),
    )
