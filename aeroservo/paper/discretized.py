"""The paper's N-point chord discretization of the shape integrals, for one or several flap
modes (docs/theory.md §9.4, §12).

:class:`DiscretizedModel` is a :class:`~aeroservo.model.descriptor.Model` whose shape
integrals (and pressure sensor integrals) are the N-point sums of
:func:`aeroservo.model.integrals.discretized_integrals` and
:func:`~aeroservo.model.integrals.discretized_sensor_integrals` instead of the exact
quadrature.  With several modes the cross terms of (T.112)-(T.113) are the same sums:

* ``P_yy[i, j]``, ``P_xx[i, j]`` by polarization of the one-shape sums (the N-point ``P``
  is the bilinear form ``gᵀ K g`` of the panel kernel ``K``, so
  ``P(u_i, u_j) = (P(u_i + u_j) - P(u_i) - P(u_j)) / 2`` exactly, with the sum of the two
  shapes a :class:`~aeroservo.model.shapes.CombinedShape`);
* ``Q[i, j] = Σ_a Δ [ū_i(ε_a) f_dydx,j(ε_a) - u_x,i(ε_a) f_y,j(ε_a)]`` over the panel
  centres ``ε_a`` on mode ``i``'s flap, ``f_g,j`` the N-point sensor integrals at the
  centres (whose self-panel is the same log model as the kernel's diagonal, so this is
  ``ū_iᵀ K u_x,j - u_x,iᵀ K ū_j``, antisymmetric).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..model.aerodynamics import pressure_coefficients
from ..model.descriptor import Model
from ..model.integrals import (
    ModeIntegrals,
    SensorIntegrals,
    discretized_integrals,
    discretized_sensor_integrals,
)
from ..model.section import Flaps
from ..model.shapes import CombinedShape

__all__ = ["DiscretizedModel", "discretized_mode_integrals", "discretized_mode_sensor_integrals"]

_SINGLE = ("H_y", "H_dydx", "F_dydx", "F_y", "G_dydx", "G_y")


def _centres(n_points):
    """Panel centres ``ε_a`` and width ``Δ = 2/N`` of the N-point chord discretization."""
    delta = 2.0 / int(n_points)
    return -1.0 + delta * (np.arange(int(n_points)) + 0.5), delta


def discretized_mode_integrals(shapes, b, n_points) -> ModeIntegrals:
    """:class:`~aeroservo.model.integrals.ModeIntegrals` of several modes on ``N`` points.

    Parameters
    ----------
    shapes : sequence of ModeShape
    b : float
        Half chord [m], > 0.
    n_points : int
        Number of chord points ``N`` (>= 2).

    Returns
    -------
    ModeIntegrals
        The modes' own N-point integrals, the cross ``P`` by polarization and ``Q`` from
        the sensor sums (module notes).
    """
    shapes = tuple(shapes)
    n = len(shapes)
    own = [discretized_integrals(s, b, n_points) for s in shapes]
    Pyy = np.diag([I.P_yy for I in own])
    Pxx = np.diag([I.P_xx for I in own])
    for i in range(n):
        for j in range(i + 1, n):
            both = discretized_integrals(
                CombinedShape(((1.0, shapes[i]), (1.0, shapes[j]))), b, n_points
            )
            Pyy[i, j] = Pyy[j, i] = 0.5 * (both.P_yy - Pyy[i, i] - Pyy[j, j])
            Pxx[i, j] = Pxx[j, i] = 0.5 * (both.P_xx - Pxx[i, i] - Pxx[j, j])
    e, delta = _centres(n_points)
    Q = np.zeros((n, n))
    for i, si in enumerate(shapes):
        on = e[e > si.eps_hp]
        ub, ux = si.u(on), si.du(on)
        for j, sj in enumerate(shapes):
            if j == i:
                continue
            f = [discretized_sensor_integrals(sj, float(x), n_points) for x in on]
            Q[i, j] = delta * (ub @ [s.f_dydx for s in f] - ux @ [s.f_y for s in f])
    Q = 0.5 * (Q - Q.T)  # antisymmetric to rounding; exactly so here
    vals = {f: np.array([getattr(I, f) for I in own]) for f in _SINGLE}
    return ModeIntegrals(**vals, P_yy=Pyy, P_xx=Pxx, Q=Q)


def discretized_mode_sensor_integrals(shapes, eps_p, n_points) -> SensorIntegrals:
    """N-point :class:`~aeroservo.model.integrals.SensorIntegrals` of several modes at
    ``ε_p`` (fields are arrays, one entry per mode).

    Parameters
    ----------
    shapes : sequence of ModeShape
    eps_p : float
        Pressure sensor point, ``-1 < ε_p < 1``.
    n_points : int
        Number of chord points ``N``.

    Returns
    -------
    SensorIntegrals
    """
    s = [discretized_sensor_integrals(sh, eps_p, n_points) for sh in shapes]
    v = {f: np.array([getattr(x, f) for x in s]) for f in ("f_y", "f_dydx", "df_y", "df_dydx")}
    return SensorIntegrals(float(eps_p), **v)


@dataclass(frozen=True)
class DiscretizedModel(Model):
    """A :class:`~aeroservo.model.descriptor.Model` whose shape integrals are the paper's N-point sums.

    Identical to :class:`Model` except that :attr:`integrals` is
    :func:`aeroservo.model.integrals.discretized_integrals` ``(shape, b, n_points)`` (for
    several modes :func:`discretized_mode_integrals`) and the pressure sensor uses the
    N-point sensor integrals, so ``loads``, ``descriptor``, ``pencil`` and
    :func:`aeroservo.analysis.stability.stability` all see the discretized integrals.

    Parameters
    ----------
    n_points : int
        Number of chord points ``N`` (>= 2; the paper used 50-2000).
    (others as :class:`Model`)
    """

    n_points: int = 500

    def __post_init__(self):
        if not (isinstance(self.n_points, (int, np.integer)) and self.n_points >= 2):
            raise ValueError(f"n_points must be an integer >= 2, got {self.n_points!r}")
        if self.flap is None:
            raise ValueError(
                "DiscretizedModel needs a flap: the rigid airfoil has no shape "
                "integrals to discretize"
            )
        super().__post_init__()

    @cached_property
    def integrals(self):
        """Shape integrals on the ``N``-point chord discretization."""
        if isinstance(self.flap, Flaps):
            return discretized_mode_integrals(self.flap.shapes, self.section.b, int(self.n_points))
        return discretized_integrals(self.flap.shape, self.section.b, int(self.n_points))

    def pressure_at(self, eps_p):
        """Pressure coefficients at ``ε_p`` from the ``N``-point sensor integrals.

        The coefficients of ``Δp(ε_p)``, docs/theory.md (T.35), with ``f_y``, ``f_dydx``
        and their derivatives (T.26) summed on the chord discretization.

        Parameters
        ----------
        eps_p : float
            Sensor position ``ε_p`` (half chords from mid-chord), ``-1 < ε_p < 1``.

        Returns
        -------
        PressureCoefficients
        """
        N = int(self.n_points)
        if isinstance(self.flap, Flaps):
            sensor = discretized_mode_sensor_integrals(self.flap.shapes, eps_p, N)
        else:
            sensor = discretized_sensor_integrals(self.flap.shape, eps_p, N)
        return pressure_coefficients(self.section, self.integrals, sensor)

    @classmethod
    def from_model(cls, model: Model, n_points: int) -> DiscretizedModel:
        """The same configuration as ``model`` with N-point integrals."""
        return cls(
            model.section,
            model.flap,
            model.indicial,
            model.controller,
            model.t_half,
            model.acceleration_terms,
            model.name,
            n_points=n_points,
        )
