"""The results of the shape integrals and the checks of their arguments (docs/theory.md §3).

:class:`ShapeIntegrals` and :class:`SensorIntegrals` are what both evaluations return, the
exact one of :mod:`aeroservo.model.integrals` and the ``N``-point one of
:mod:`aeroservo.model.discrete_integrals`; both import them from here.
"""

from __future__ import annotations

from dataclasses import dataclass

from .._checks import check_in_open_interval
from ..errors import SingularSensorError, plain
from .shapes import ModeShape

__all__ = ["ShapeIntegrals", "SensorIntegrals", "HINGE_EXCLUSION"]

#: Sensors closer than this to the hinge of a kinked shape are rejected (df_dydx is infinite).
HINGE_EXCLUSION = 1e-9


# --------------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ShapeIntegrals:
    """The shape integrals of docs/theory.md §3 (paper eqs. P.12-P.15), per unit flap coordinate.

    Attributes
    ----------
    H_y : float
        ``2 b ∫ ū √((1+ε)/(1-ε)) dε`` [m] (the paper's ``H_y = 2∫u √((1+ε)/(1-ε)) dε``).
    H_dydx : float
        ``2 ∫ u_x √((1+ε)/(1-ε)) dε``.
    F_dydx, F_y : float
        ``-2π ∫ u_x √(1-ε²) dε`` and ``-2π ∫ ū √(1-ε²) dε`` (the paper's ``F_{y,LE} = b F_y``).
    G_dydx, G_y : float
        ``-π ∫ u_x ε √(1-ε²) dε`` and ``-π ∫ ū ε √(1-ε²) dε`` (the paper's ``G_{y,LE} = b G_y``).
    P_yy, P_xx : float
        ``∫ ū f_y dε`` and ``∫ u_x f_dydx dε`` with ``f_g(ε) = ∫ g(ξ) Λ(ε, ξ) dξ``.

    Notes
    -----
    For a rigid hinged flap ``u = -b (ε - c)`` these are Theodorsen's (NACA 496):
    ``H_y = -b T11``, ``H_dydx = -2 T10``, ``F_y = -π T1``, ``F_dydx = -π T4``,
    ``G_y = -π (T7 + c T1)``, ``G_dydx = (π/3)(1-c²)^{3/2}``, ``P_xx = T5``, ``P_yy = T3``.
    """

    H_y: float
    H_dydx: float
    F_dydx: float
    F_y: float
    G_dydx: float
    G_y: float
    P_yy: float
    P_xx: float


@dataclass(frozen=True)
class SensorIntegrals:
    """Sensor integrals at a chordwise pressure tap ``ε_p`` (docs/theory.md §3, in ``Δp`` of P.16).

    Attributes
    ----------
    eps_p : float
        Sensor position, ``-1 < ε_p < 1``.
    f_y, f_dydx : float
        ``∫ ū(ξ) Λ(ε_p, ξ) dξ`` and ``∫ u_x(ξ) Λ(ε_p, ξ) dξ`` (paper: ``f_{y,εp} = b f_y``).
    df_y, df_dydx : float
        ``∂f_y/∂ε`` and ``∂f_dydx/∂ε`` at ``ε_p``,
        ``(2/√(1-ε_p²)) PV ∫ g(ξ) √(1-ξ²)/(ε_p - ξ) dξ`` for ``g = ū`` and ``g = u_x``.
    """

    eps_p: float
    f_y: float
    f_dydx: float
    df_y: float
    df_dydx: float


# --------------------------------------------------------------------------------------------
# Argument checks
# --------------------------------------------------------------------------------------------


def check_shape(shape):
    """Refuse a ``shape`` that is not a :class:`~aeroservo.model.shapes.ModeShape`."""
    if not isinstance(shape, ModeShape):
        raise TypeError(
            f"shape must be an aeroservo.model.shapes.ModeShape, got {type(shape).__name__}"
        )


def check_eps_p(shape, eps_p):
    """``eps_p`` as a float inside the chord and away from a kinked shape's hinge."""
    check_in_open_interval(
        "eps_p",
        eps_p,
        -1.0,
        1.0,
        "the open chord (1/sqrt(1-eps_p^2) in the sensor integrals is singular at the "
        "leading and trailing edges)",
    )
    eps_p = float(eps_p)
    if shape.kinked and abs(eps_p - shape.eps_hp) <= HINGE_EXCLUSION:
        raise SingularSensorError(
            f"eps_p={plain(eps_p)} is at the hinge eps_hp={plain(shape.eps_hp)} of a kinked mode shape "
            f"(its slope u_x jumps there), where df_dydx = d f_dydx/d eps is logarithmically "
            f"infinite; place the sensor more than {HINGE_EXCLUSION:g} away from the hinge"
        )
    return eps_p
