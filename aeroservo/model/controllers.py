"""Flap controllers and the actuator lag (docs/theory.md §4, paper P.17-P.21).

Each controller is a static gain from a sensor signal to the desired deflection ``β_set``
(running means and integral terms are constant in stability analysis and dropped).  ``β``
is in the unit of the flap mode shape's scaling (for the reference section: degrees of
hinge-to-trailing-edge angle), so the heave gains are in (β units)/m and (β units) s/m; the
other two algorithms are normalised and need no unit.

* :class:`HeavePD`: ``β_set = A_y y + B_y ẏ``.
* :class:`AngleOfAttack`: ``β_set = A_α (2π/H_dydx) α_ctrl`` with
  ``α_ctrl = α - ẏ/U0 + (b/U0)(ε_ctrl - ε_ea) α̇ + w_g/U0``.
* :class:`PressureDifference`: ``β_set = K_ΔP Δp(ε_p)`` with
  ``K_ΔP = -A_ΔP π / [ρU0² (∂f_dydx/∂ε(ε_p) - H_dydx/√(1-ε_p²))]``.
* each drives one flap mode (``flap=j``) or several with a weight vector
  (``flap=(w_1, .., w_n)``: ``β_set,j = w_j β_set``, the normalisation then uses
  ``Σ_j w_j H_dydx,j`` or ``Σ_j w_j (steady Δp per β_j)``);
* the actuator: ``β̇_ctrl = (ln 0.5 / t½)(β_ctrl - β_cmd)``, ``β_cmd = β_set + β_off``;
  for ``t½ = 0``, ``β_ctrl = β_cmd`` exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .._checks import check_finite, check_in_open_interval, check_nonnegative
from ..errors import plain

__all__ = ["Controller", "HeavePD", "AngleOfAttack", "PressureDifference", "lag_rate"]


def lag_rate(t_half: float) -> float:
    """Actuator pole ``ln 0.5 / t½`` [1/s] (negative); ``t½`` must be > 0.

    The rate of the first-order lag, docs/theory.md (T.47) (P.21).

    Parameters
    ----------
    t_half : float
        Half time ``t½`` of the actuator lag [s], > 0.

    Returns
    -------
    float
        The pole ``ln 0.5 / t½`` [1/s].
    """
    check_nonnegative("t_half", t_half)
    if t_half == 0:
        raise ValueError("t_half=0 has no lag pole: the actuator is a unit gain")
    return math.log(0.5) / t_half


def _check_flap(ctrl):
    """``flap`` is a mode index (int >= 0) or a tuple of finite weights."""
    f = ctrl.flap
    if isinstance(f, bool) or not isinstance(f, (int, np.integer, tuple, list, np.ndarray)):
        raise TypeError(f"flap={plain(f)} must be a mode index (int) or a tuple of weights")
    if isinstance(f, (int, np.integer)):
        if f < 0:
            raise ValueError(f"flap={f} must be a mode index >= 0")
        return
    w = np.asarray(f, dtype=float)
    if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)) or not np.any(w):
        raise ValueError(f"flap={plain(f)} must be a non-empty tuple of finite weights, not all 0")
    object.__setattr__(ctrl, "flap", tuple(float(x) for x in w))


class Controller:
    """Base class: ``β_set = Σ_s gain_s(U0) · signal_s``.

    Subclasses define :meth:`gains`, a mapping from signal names (``'y'``, ``'y_dot'``,
    ``'alpha_ctrl'``, ``'dp'``) to gains as arrays over the speeds ``U`` (shape
    ``U.shape``), and :meth:`scaled`, the same controller with every gain times ``k``.
    """

    label = "controller"

    def gains(self, model, U) -> dict:  # pragma: no cover - abstract
        """The gains per sensor signal at speeds ``U``.

        Parameters
        ----------
        model : Model
            The section model with a flap (normalises the gains).
        U : array_like
            Flow speeds U0 [m/s].

        Returns
        -------
        dict
            Signal name -> gain array of shape ``U.shape`` [β per sensor unit].
        """
        raise NotImplementedError

    #: The sensor signals the controller reads.
    signals: tuple = ()

    #: The names of the gain fields that :meth:`scaled` multiplies.
    GAIN_FIELDS: tuple = ()

    def weights(self, nf: int) -> np.ndarray:
        """The flap weights ``w`` (``β_set,j = w_j β_set``) for a model with ``nf`` modes.

        Parameters
        ----------
        nf : int
            Number of flap modes of the model.

        Returns
        -------
        numpy.ndarray, shape (max(nf, 1),)
            The weights (nondimensional).
        """
        f = getattr(self, "flap", 0)
        if isinstance(f, (int, np.integer)) and not isinstance(f, bool):
            if not 0 <= f < max(nf, 1):
                raise ValueError(f"flap={f} must index one of the model's {nf} flap modes")
            w = np.zeros(max(nf, 1))
            w[int(f)] = 1.0
            return w
        w = np.asarray(f, dtype=float)
        if w.shape != (nf,):
            raise ValueError(f"flap={plain(f)} must be a mode index or {nf} weights, one per mode")
        return w

    def scaled(self, k: float) -> Controller:
        """The same controller with every gain (:attr:`GAIN_FIELDS`) times ``k``.

        Parameters
        ----------
        k : float
            Gain factor (nondimensional).

        Returns
        -------
        Controller
            A copy with the gains scaled.
        """
        return replace(self, **{f: getattr(self, f) * k for f in self.GAIN_FIELDS})

    def gain_fields(self) -> dict:
        """``{field: value}`` of the gains (:attr:`GAIN_FIELDS`)."""
        return {f: getattr(self, f) for f in self.GAIN_FIELDS}


@dataclass(frozen=True)
class HeavePD(Controller):
    """Heave PD controller ``β_set = A_y y + B_y ẏ`` (paper P.17); gains in β-units/m."""

    A_y: float
    B_y: float
    flap: int | tuple = 0
    label = "heave"
    GAIN_FIELDS = ("A_y", "B_y")

    def __post_init__(self):
        check_finite("A_y", self.A_y)
        check_finite("B_y", self.B_y)
        _check_flap(self)

    signals = ("y", "y_dot")

    def gains(self, model, U):
        """The gains ``A_y`` [β/m] on ``y`` and ``B_y`` [β s/m] on ``y_dot``, docs/theory.md
        (T.41).

        Parameters
        ----------
        model : Model
            The section model (unused: the gains are not normalised).
        U : array_like
            Flow speeds U0 [m/s].

        Returns
        -------
        dict
            ``{'y': A_y, 'y_dot': B_y}`` as arrays of shape ``U.shape``.
        """
        U = np.asarray(U, dtype=float)
        return {"y": np.full(U.shape, float(self.A_y)), "y_dot": np.full(U.shape, float(self.B_y))}


@dataclass(frozen=True)
class AngleOfAttack(Controller):
    """Angle-of-attack controller ``β_set = A_α (2π/H_dydx) α_ctrl`` (paper P.18-P.19).

    ``ε_ctrl`` is where the inflow angle is measured, in half chords from mid-chord; it may
    lie off the chord (``-2`` is one half chord ahead of the leading edge).
    """

    A_alpha: float
    eps_ctrl: float
    flap: int | tuple = 0
    label = "aoa"
    GAIN_FIELDS = ("A_alpha",)

    def __post_init__(self):
        check_finite("A_alpha", self.A_alpha)
        check_finite("eps_ctrl", self.eps_ctrl)
        _check_flap(self)

    signals = ("alpha_ctrl",)

    def gains(self, model, U):
        """The gain ``A_α 2π / H_dydx`` [β/rad] on ``alpha_ctrl``, docs/theory.md (T.43)
        (P.19); ``H_dydx`` weighted over the flap modes by :meth:`weights`.

        Parameters
        ----------
        model : Model
            The section model with a flap (supplies ``H_dydx``).
        U : array_like
            Flow speeds U0 [m/s].

        Returns
        -------
        dict
            ``{'alpha_ctrl': gain}``, an array of shape ``U.shape``.
        """
        U = np.asarray(U, dtype=float)
        H = np.dot(self.weights(model.nf), np.atleast_1d(model.integrals.H_dydx))
        return {"alpha_ctrl": np.full(U.shape, self.A_alpha * 2 * math.pi / H)}


@dataclass(frozen=True)
class PressureDifference(Controller):
    """Pressure-difference controller ``β_set = K_ΔP Δp(ε_p)`` (paper P.20).

    With ``A_ΔP = 1`` a flap at ``β_set`` would cancel the measured steady ``Δp`` (open
    loop).  ``ε_p`` must lie inside the chord, off a kink of the mode shape.
    """

    A_dp: float
    eps_p: float
    flap: int | tuple = 0
    label = "dp"
    GAIN_FIELDS = ("A_dp",)

    def __post_init__(self):
        check_finite("A_dp", self.A_dp)
        check_in_open_interval("eps_p", self.eps_p, -1.0, 1.0, "the chord (-1, 1)")
        _check_flap(self)

    signals = ("dp",)

    def gains(self, model, U):
        """The gain ``K_ΔP`` [β/Pa] on ``dp``, docs/theory.md (T.45) (P.20), the steady
        ``Δp`` per unit β weighted over the flap modes by :meth:`weights`.

        Parameters
        ----------
        model : Model
            The section model with a flap (supplies ρ and the pressure coefficients).
        U : array_like
            Flow speeds U0 [m/s], nonzero.

        Returns
        -------
        dict
            ``{'dp': K_ΔP}``, an array of shape ``U.shape`` (∝ 1/U0²).
        """
        U = np.asarray(U, dtype=float)
        pc = model.pressure_at(self.eps_p)

        steady = np.dot(self.weights(model.nf), np.atleast_1d(pc.steady_per_beta))
        sec = model.section
        return {"dp": -self.A_dp * math.pi / (sec.rho * U**2 * steady)}
