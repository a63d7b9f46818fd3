"""The wind inputs of the gust analyses: turbulence spectra and the extreme operating gust.

* **Turbulence**: frozen turbulence ``w_g(t) = w(U0 t)`` with a one-sided spectrum
  ``Φ(ω)`` (``σ_w² = ∫₀^∞ Φ dω``), from unit-intensity white noise ``n``
  (``E[n(t) n(t+τ)] = δ(τ)``) through a rational shaping filter ``H`` with
  ``Φ_H = |H(iω)|²/π``.  With ``x = L ω/U0`` and ``T = L/U0``:

  - *Dryden* (MIL-F-8785C vertical): ``Φ = σ² (L/πU0)(1 + 3x²)/(1 + x²)²``,
    ``H = σ √T (1 + √3 T s)/(1 + T s)²`` — exact.
  - *von Kármán* vertical: ``Φ = σ² (L/πU0)(1 + (8/3)(1.339x)²)/(1 + (1.339x)²)^{11/6}``;
    irrational, approximated by the standard third-order filter (as in MATLAB's
    Aerospace Blockset "Von Kármán Wind Turbulence Model (Continuous)")
    ``H = σ √T (1 + 2.7478 Ts + 0.3398 (Ts)²)/(1 + 2.9958 Ts + 1.9754 (Ts)² + 0.1539 (Ts)³)``.
    Its spectrum is within 0.9 % of the exact one for ``x < 1``, 1.5 % for ``x < 3``,
    4.5 % for ``x < 10`` (worst near ``x = 5.6``), -10 % at ``x = 30`` and -36 % at
    ``x = 100`` (it falls as ``x⁻²``, not ``x^{-5/3}``); its variance is 0.962 σ²
    (σ 1.9 % low).  :meth:`TurbulenceSpectrum.accuracy` computes these;
    :func:`~aeroservo.analysis.gust.load_std` with ``method='spectral'`` integrates the
    exact spectrum instead.

  - *Kaimal* (IEC 61400-1 ed. 3, Annex C): the one-sided time spectrum at a fixed point in a
    mean wind ``V_hub``, ``S(f) = 4σ² (L/V_hub)/(1 + 6 f L/V_hub)^{5/3}`` per Hz, i.e.
    ``Φ(ω) = σ² (2L/πV)/(1 + 3x/π)^{5/3}`` with ``x = Lω/V``, ``V = V_hub`` (or ``U0``
    when ``V_hub`` is not given).  :meth:`TurbulenceSpectrum.iec_kaimal` gives σ and the
    integral scale ``L_k`` of the longitudinal (``L_u = 8.1 Λ₁``, ``σ_u = σ₁``), lateral
    (``2.7 Λ₁``, ``0.8 σ₁``) and vertical (``0.66 Λ₁``, ``0.5 σ₁``) components for the
    normal turbulence model ``σ₁ = I_ref (0.75 V_hub + 5.6)``, ``Λ₁ = 0.7 z_hub`` (42 m
    above 60 m).  Its filter ``H = σ √(2T) N(Ts)/D(Ts)``, ``T = L/V``,
    ``N = 1 + 2.639 s + 0.3413 s² + 0.002336 s³``,
    ``D = 1 + 4.577 s + 2.705 s² + 0.1795 s³ + 0.000743 s⁴``, is a least-squares fit of the
    log spectrum (exact at ``x = 0``) within 7.1 % for ``x < 100``, 10.5 % for ``x < 1000``,
    variance 1.0007 σ²;
    ``method='spectral'`` integrates the exact spectrum.  Which wind component is the
    section's ``w_g`` is the user's choice (for a blade section, whose ``U0`` is mostly the
    in-plane speed, a change of the wind normal to the rotor plane is a vertical gust).
* **Extreme operating gust** (IEC 61400-1 ed. 3, 6.3.2.2, response by
  :func:`~aeroservo.analysis.gust.eog_response`):
  ``V(t) = V_hub - 0.37 V_gust sin(3πt/T)(1 - cos(2πt/T))`` for ``0 <= t <= T = 10.5 s``,
  ``V_gust = min(1.35 (V_e1 - V_hub), 3.3 σ₁/(1 + 0.1 D/Λ₁))``, ``V_e1 = 0.8 · 1.4 V_ref``,
  fed to the closed loop as ``w_g(t) = factor · (V(t) - V_hub)``.

Both names are also importable from :mod:`aeroservo.analysis.gust`, which computes the
responses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np

__all__ = ["TurbulenceSpectrum", "extreme_operating_gust"]

_VK_A = 1.339
_VK_NUM = (1.0, 2.7478, 0.3398)
_VK_DEN = (1.0, 2.9958, 1.9754, 0.1539)
_KAIMAL_NUM = (1.0, 2.639, 0.3413, 0.002336)
_KAIMAL_DEN = (1.0, 4.577, 2.705, 0.1795, 0.000743)
_KINDS = ("von_karman", "dryden", "kaimal")


@dataclass(frozen=True)
class TurbulenceSpectrum:
    """Vertical turbulence spectrum (module notes) with its shaping filter.

    Parameters
    ----------
    sigma : float
        Turbulence intensity σ_w [m/s], > 0.
    L : float
        Length scale [m], > 0.
    kind : str
        ``'von_karman'`` (default; rational filter approximate), ``'dryden'`` (exact) or
        ``'kaimal'`` (IEC 61400-1; rational filter approximate).
    V_hub : float, optional
        Mean wind speed [m/s] that sets the time scale of a ``'kaimal'`` spectrum (a time
        spectrum at a fixed point); default the flow speed ``U0`` (frozen turbulence).
    """

    sigma: float = 1.0
    L: float = 30.0
    kind: str = "von_karman"
    V_hub: float | None = None

    def __post_init__(self):
        for n in ("sigma", "L"):
            v = getattr(self, n)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{n}={v!r} must be a finite number > 0")
        if self.kind not in _KINDS:
            raise ValueError(f"kind={self.kind!r} unknown; choose one of {', '.join(_KINDS)}")
        if self.V_hub is not None:
            v = self.V_hub
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"V_hub={v!r} must be a finite number > 0 (m/s) or None")

    @classmethod
    def iec_kaimal(cls, V_hub, component="u", I_ref=0.16, z_hub=90.0) -> TurbulenceSpectrum:
        """The IEC 61400-1 Kaimal spectrum of one wind component, normal turbulence model.

        Parameters
        ----------
        V_hub : float
            Hub-height mean wind speed [m/s].
        component : str
            ``'u'`` (longitudinal), ``'v'`` (lateral) or ``'w'`` (vertical).
        I_ref : float
            Reference turbulence intensity (class A 0.16, B 0.14, C 0.12).
        z_hub : float
            Hub height [m] (sets ``Λ₁``).
        """
        for n, v in (("V_hub", V_hub), ("I_ref", I_ref), ("z_hub", z_hub)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{n}={v!r} must be a finite number > 0")
        sigma1 = I_ref * (0.75 * V_hub + 5.6)
        lam1 = 0.7 * z_hub if z_hub <= 60 else 42.0
        table = {"u": (1.0, 8.1), "v": (0.8, 2.7), "w": (0.5, 0.66)}
        if component not in table:
            raise ValueError(f"component={component!r} unknown; choose 'u', 'v' or 'w'")
        fs, fl = table[component]
        return cls(fs * sigma1, fl * lam1, "kaimal", V_hub=float(V_hub))

    def _V(self, U):
        return float(self.V_hub) if (self.kind == "kaimal" and self.V_hub) else U

    def _check_U(self, U):
        if not (math.isfinite(U) and U > 0):
            raise ValueError(f"flow speed U={U!r} must be finite and > 0 m/s")
        return float(U)

    def psd(self, omega, U):
        """Exact one-sided spectrum ``Φ(ω)`` [(m/s)²/(rad/s)] at flow speed ``U``.

        The von Kármán, Dryden or Kaimal formula of the module notes.

        Parameters
        ----------
        omega : array_like
            Angular frequencies ω [rad/s].
        U : float
            Flow speed U0 [m/s], > 0 (replaced by ``V_hub`` for a Kaimal spectrum that has
            one).

        Returns
        -------
        numpy.ndarray
            ``Φ(ω)`` [(m/s)²/(rad/s)].
        """
        U = self._V(self._check_U(U))
        x = self.L * np.asarray(omega, dtype=float) / U
        c = self.sigma**2 * self.L / (math.pi * U)
        if self.kind == "kaimal":
            return 2 * c / (1 + 3 * x / math.pi) ** (5 / 3)
        if self.kind == "dryden":
            return c * (1 + 3 * x**2) / (1 + x**2) ** 2
        ax2 = (_VK_A * x) ** 2
        return c * (1 + 8 / 3 * ax2) / (1 + ax2) ** (11 / 6)

    def filter(self, U) -> ct.StateSpace:
        """Shaping filter from white noise ``noise`` (unit intensity) to ``w_g`` [m/s].

        The rational filter ``H`` of the module notes, ``Φ_H = |H(iω)|²/π``.

        Parameters
        ----------
        U : float
            Flow speed U0 [m/s], > 0 (sets ``T = L/U0``; ``V_hub`` instead for a Kaimal
            spectrum that has one).

        Returns
        -------
        control.StateSpace
            Input ``noise``, output ``w_g``.
        """
        U = self._V(self._check_U(U))
        T = self.L / U
        k = self.sigma * math.sqrt(T)
        if self.kind == "dryden":
            num = [k * math.sqrt(3) * T, k]
            den = [T**2, 2 * T, 1.0]
        elif self.kind == "kaimal":
            k *= math.sqrt(2.0)
            num = [k * c * T**i for i, c in enumerate(_KAIMAL_NUM)][::-1]
            den = [c * T**i for i, c in enumerate(_KAIMAL_DEN)][::-1]
        else:
            num = [k * c * T**i for i, c in enumerate(_VK_NUM)][::-1]
            den = [c * T**i for i, c in enumerate(_VK_DEN)][::-1]
        sys = ct.ss(ct.tf(num, den))
        return ct.ss(
            sys.A,
            sys.B,
            sys.C,
            sys.D,
            inputs=["noise"],
            outputs=["w_g"],
            name=f"{self.kind}_filter",
        )

    def filter_psd(self, omega, U):
        """The filter's spectrum ``|H(iω)|²/π``.

        Parameters
        ----------
        omega : array_like
            Angular frequencies ω [rad/s].
        U : float
            Flow speed U0 [m/s], > 0.

        Returns
        -------
        numpy.ndarray
            ``Φ_H(ω)`` [(m/s)²/(rad/s)].
        """
        H = self.filter(U)(1j * np.asarray(omega, dtype=float))
        return np.abs(np.asarray(H).reshape(np.shape(omega))) ** 2 / math.pi

    def accuracy(self, U=1.0, x=(1e-3, 1e3)) -> dict:
        """Accuracy of the filter against the exact spectrum.

        Returns ``{'x': x grid (= Lω/U), 'rel_error': Φ_H/Φ - 1, 'max_rel_error',
        'variance_ratio': σ_H²/σ²}`` (the filter's variance from its Lyapunov equation).

        Parameters
        ----------
        U : float, optional
            Flow speed U0 [m/s], > 0; the frequencies are ``ω = x U0 / L``.
        x : tuple of float, optional
            Range of the nondimensional frequency ``x = Lω/U0`` (601 log-spaced points).
        """
        xs = np.logspace(math.log10(x[0]), math.log10(x[1]), 601)
        om = xs * U / self.L
        err = self.filter_psd(om, U) / self.psd(om, U) - 1.0
        F = self.filter(U)
        P = ct.lyap(F.A, F.B @ F.B.T)
        var = float((F.C @ P @ F.C.T)[0, 0])
        return {
            "x": xs,
            "rel_error": err,
            "max_rel_error": float(np.max(np.abs(err))),
            "variance_ratio": var / self.sigma**2,
        }


def extreme_operating_gust(V_hub, D, t=None, I_ref=0.16, z_hub=90.0, V_ref=50.0, T=10.5):
    """The IEC 61400-1 extreme operating gust (module notes): ``(t, V(t) - V_hub)``.

    Parameters
    ----------
    V_hub : float
        Hub-height wind speed [m/s].
    D : float
        Rotor diameter [m].
    t : array_like, optional
        Times [s]; default 0 ... T in 2001 points.  Outside ``[0, T]`` the gust is 0.
    I_ref, z_hub, V_ref : float
        Turbulence class, hub height [m] and reference wind speed [m/s] (class I: 50).
    T : float
        Gust duration [s] (10.5 s in the standard).

    Returns
    -------
    t, dV : ndarray
        The wind speed change [m/s] (negative dip, then the rise, then the dip again).
    """
    for n, v in (("V_hub", V_hub), ("D", D), ("I_ref", I_ref), ("z_hub", z_hub)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{n}={v!r} must be a finite number > 0")
    sigma1 = I_ref * (0.75 * V_hub + 5.6)
    lam1 = 0.7 * z_hub if z_hub <= 60 else 42.0
    V_e1 = 0.8 * 1.4 * V_ref
    V_gust = min(1.35 * (V_e1 - V_hub), 3.3 * sigma1 / (1 + 0.1 * D / lam1))
    t = np.linspace(0.0, T, 2001) if t is None else np.asarray(t, dtype=float)
    on = (t >= 0) & (t <= T)
    dV = np.where(
        on, -0.37 * V_gust * np.sin(3 * np.pi * t / T) * (1 - np.cos(2 * np.pi * t / T)), 0.0
    )
    return t, dV
