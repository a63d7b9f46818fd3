"""Where to put a pressure sensor: the constant-pressure point (docs/theory.md §4.3, §6).

In steady flow the pressure jump per unit ``α`` and per unit ``β`` are (T.38)

    Δp_α / (ρU0²) = 2 √((1-ε)/(1+ε)),
    Δp_β / (ρU0²) = (1/π) [∂f_dydx/∂ε (ε) - H_dydx / √(1-ε²)],

and the lift per unit ``α`` and ``β`` is (T.36) ``ρU0² b 2π`` and ``-ρU0² b H_dydx``.  The
constant-pressure point is where ``Δp/L`` is the same for both, so a sensor there reads
the lift whatever the mix of ``α`` and ``β`` (T.58)::

    -H_dydx √((1-ε)/(1+ε)) = ∂f_dydx/∂ε (ε) - H_dydx / √(1-ε²)

For the reference cubic flap it is ``ε = -0.0294`` (the paper's ``ε_cnst``).  Neither side
depends on the half chord, so the point is a property of the mode shape alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._io import ResultMixin
from ..errors import plain
from .integrals import sensor_integrals, shape_integrals
from .section import Flap
from .shapes import ModeShape

__all__ = ["ConstantPressurePoint", "constant_pressure_point", "static_pressure"]

_EDGE = 1e-3  # closest approach to the leading and trailing edges of the scan
_HINGE = 1e-6  # gap left around the hinge of a kinked shape


def _shape_of(flap):
    if isinstance(flap, Flap):
        return flap.shape
    if isinstance(flap, ModeShape):
        return flap
    raise TypeError(f"flap must be a Flap or a ModeShape, got {type(flap).__name__}")


def static_pressure(flap, eps):
    """Steady ``Δp/(ρU0²)`` per unit ``α`` and per unit ``β`` at the points ``eps`` (T.38).

    Parameters
    ----------
    flap : Flap or ModeShape
    eps : array_like
        Chordwise points inside ``(-1, 1)``, off the hinge of a kinked shape.

    Returns
    -------
    dp_alpha, dp_beta : ndarray
    """
    shape = _shape_of(flap)
    eps = np.atleast_1d(np.asarray(eps, dtype=float))
    H = shape_integrals(shape, 1.0).H_dydx
    dp_a = 2.0 * np.sqrt((1.0 - eps) / (1.0 + eps))
    dp_b = (
        np.array(
            [sensor_integrals(shape, float(e)).df_dydx - H / math.sqrt(1.0 - e * e) for e in eps]
        )
        / math.pi
    )
    return dp_a, dp_b


@dataclass(frozen=True)
class ConstantPressurePoint(ResultMixin):
    """Result of :func:`constant_pressure_point`.

    Attributes
    ----------
    eps : float
        The constant-pressure point ahead of the hinge (the one nearest the hinge if there
        are several), or ``None`` if there is none there.
    roots : tuple of float
        Every point of the chord where (T.58) holds, in increasing ``ε``.
    eps_hp : float
        The hinge.
    H_dydx : float
        ``H_dydx`` of the shape (lift per unit ``β`` is ``-ρU0² b H_dydx``).
    grid, dp_alpha, dp_beta : ndarray
        Chordwise points and the steady ``Δp/(ρU0²)`` per unit ``α`` and ``β`` there (for
        the figure).
    unit : str
        What ``β = 1`` means for the shape.
    """

    eps: float | None
    roots: tuple
    eps_hp: float
    H_dydx: float
    grid: np.ndarray
    dp_alpha: np.ndarray
    dp_beta: np.ndarray
    unit: str = "rad"

    @property
    def lift_alpha(self) -> float:
        """``L/(ρU0² b)`` per unit ``α``: ``2π`` (T.36)."""
        return 2.0 * math.pi

    @property
    def lift_beta(self) -> float:
        """``L/(ρU0² b)`` per unit ``β``: ``-H_dydx`` (T.36)."""
        return -self.H_dydx

    def _table_rows(self):
        return [{"eps": r, "ahead_of_hinge": r < self.eps_hp} for r in self.roots]

    def plot(self, axes=None):
        """Steady pressure per unit ``α`` and ``β``, raw and over the lift, point marked.

        Parameters
        ----------
        axes : pair of matplotlib axes, optional

        Returns
        -------
        axes : ndarray of two matplotlib axes
        """
        from ..plotting.sensors import plot_constant_pressure

        return plot_constant_pressure(self, axes=axes)


def constant_pressure_point(flap, section=None, *, n=161) -> ConstantPressurePoint:
    """The chordwise point where the static ``Δp/L`` does not depend on ``α`` vs ``β`` (T.58).

    Parameters
    ----------
    flap : Flap or ModeShape
    section : Section, optional
        Not needed (the point depends on the shape alone); accepted so that a call can pass
        the model's section.
    n : int
        Points of the scan for sign changes (each one is then refined by Brent's method).

    Returns
    -------
    ConstantPressurePoint
    """
    from scipy.optimize import brentq

    shape = _shape_of(flap)
    if int(n) != n or n < 11:
        raise ValueError(f"n={plain(n)} must be an integer >= 11 (points of the scan)")
    H = shape_integrals(shape, 1.0).H_dydx

    def g(e):
        s = sensor_integrals(shape, e)
        return s.df_dydx - H / math.sqrt(1 - e * e) + H * math.sqrt((1 - e) / (1 + e))

    grid = np.linspace(-1 + _EDGE, 1 - _EDGE, int(n))
    if shape.kinked:
        grid = grid[np.abs(grid - shape.eps_hp) > 10 * _HINGE]
        grid = np.sort(np.r_[grid, shape.eps_hp - _HINGE, shape.eps_hp + _HINGE])
    vals = np.array([g(float(e)) for e in grid])
    roots = []
    for i in range(grid.size - 1):
        a, b = float(grid[i]), float(grid[i + 1])
        if shape.kinked and a < shape.eps_hp < b:
            continue  # the log singularity of a kinked hinge is a pole, not a root
        if vals[i] == 0.0:
            roots.append(a)
        elif vals[i] * vals[i + 1] < 0:
            roots.append(brentq(g, a, b, xtol=1e-14, rtol=1e-14))
    ahead = [r for r in roots if r < shape.eps_hp]
    eps = max(ahead) if ahead else None
    dp_a, dp_b = static_pressure(shape, grid)
    return ConstantPressurePoint(
        eps=eps,
        roots=tuple(float(r) for r in roots),
        eps_hp=float(shape.eps_hp),
        H_dydx=float(H),
        grid=grid,
        dp_alpha=dp_a,
        dp_beta=dp_b,
        unit=str(shape.unit),
    )
