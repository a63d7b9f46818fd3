"""Flap deflection mode shapes.

A mode shape is the camberline displacement of the deformable trailing edge per unit
flap coordinate ``β`` (docs/theory.md §1)::

    z(ε, t) = y - b (ε - ε_ea) α + β u(ε)

Here every shape is stored **nondimensionally** as ``ū(ε) = u(ε) / b`` (metres of
displacement per unit ``β``, divided by the half chord ``b``), so that one shape serves any
chord.  Its chordwise slope is then directly the paper's ``u_x``::

    u_x = du/dx = (1/b) du/dε = dū/dε

``ū`` is zero ahead of the hinge point ``ε_hp`` and negative aft of it for a trailing edge
down (positive) flap.  The scaling of ``β`` is the shape's business and is stated by its
``unit`` attribute: ``'rad'`` for Theodorsen's rigid hinged flap, ``'deg'`` where ``β = 1``
puts the hinge-to-trailing-edge line at 1° to the chord (the paper's convention).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import chebyshev as _cheb
from numpy.polynomial import polynomial as _poly

from .._checks import check_finite, check_in_open_interval, check_real, check_scalar
from ..errors import plain

__all__ = [
    "ModeShape",
    "PolynomialShape",
    "hinged_flap",
    "cubic_flap",
    "FunctionShape",
    "SampledShape",
]


class ModeShape:
    """Base class of flap mode shapes ``ū(ε) = u(ε)/b`` (per unit ``β``).

    Subclasses set ``eps_hp`` (hinge point), ``unit`` and ``kinked`` (``True`` when the
    slope ``u_x`` jumps at the hinge, as for a rigid hinged flap), and implement
    :meth:`_u_flap` and :meth:`_du_flap` for ``ε`` on the flap ``[ε_hp, 1]``.
    """

    eps_hp: float
    unit: str
    kinked: bool

    def u(self, eps):
        """``ū(ε) = u/b``: camberline displacement per unit ``β`` over half chord.

        Parameters
        ----------
        eps : array_like
            Chordwise points ``ε`` (half chords from mid-chord).

        Returns
        -------
        numpy.ndarray
            ``ū(ε)`` [1/(unit of β)]; zero ahead of the hinge.
        """
        return self._on_flap(eps, self._u_flap)

    def du(self, eps):
        """``u_x = dū/dε``: slope of the deflected camberline per unit ``β``, docs/theory.md
        (T.2).

        Parameters
        ----------
        eps : array_like
            Chordwise points ``ε`` (half chords from mid-chord).

        Returns
        -------
        numpy.ndarray
            ``dū/dε`` [1/(unit of β)]; zero ahead of the hinge.
        """
        return self._on_flap(eps, self._du_flap)

    def _on_flap(self, eps, func):
        """``func`` aft of the hinge, zero ahead of it."""
        eps = np.asarray(eps, dtype=float)
        on = eps > self.eps_hp
        out = np.zeros_like(eps)
        out[on] = func(eps[on])
        return out

    def polynomial(self):
        """Coefficients ``c_k`` of ``ū = Σ c_k (ε - ε_hp)^k`` on the flap, or ``None``."""
        return None

    @property
    def u_te(self) -> float:
        """``ū(1)``, the trailing-edge displacement per unit ``β`` over ``b``."""
        return float(self._u_flap(np.array([1.0]))[0])

    def _u_flap(self, eps):  # pragma: no cover - abstract
        raise NotImplementedError

    def _du_flap(self, eps):  # pragma: no cover - abstract
        raise NotImplementedError


@dataclass(frozen=True)
class PolynomialShape(ModeShape):
    """``ū(ε) = Σ_k c_k (ε - ε_hp)^k`` for ``ε > ε_hp``, zero ahead of the hinge.

    Parameters
    ----------
    eps_hp : float
        Hinge point (start of the deformable part), ``-1 < ε_hp < 1``.
    coeffs : sequence of float
        ``c_0, c_1, ...``.  ``c_0`` must be zero (the camberline is continuous at the hinge).
    unit : str
        What ``β = 1`` means (``'rad'``, ``'deg'``, or any label): only a label, shown in
        tables.  It changes no number: the coefficients already are ``ū`` per unit ``β``
        (:func:`hinged_flap` scales them by π/180 for ``'deg'``).
    """

    eps_hp: float
    coeffs: tuple
    unit: str = "rad"
    kinked: bool = field(init=False)

    def __post_init__(self):
        check_scalar("eps_hp", self.eps_hp)
        check_in_open_interval("eps_hp", self.eps_hp, -1.0, 1.0, "the chord (-1, 1)")
        _check_unit(self.unit)
        c = np.atleast_1d(check_real("coeffs", self.coeffs))
        if c.ndim != 1 or c.size < 2:
            raise ValueError(
                f"coeffs must be a 1-D sequence of at least 2 numbers, got {plain(self.coeffs)}"
            )
        check_finite("coeffs", c)
        if c[0] != 0.0:
            raise ValueError(
                f"coeffs[0] must be 0 (the flap is continuous at the hinge), got {plain(c[0])}"
            )
        if not np.any(c[1:]):
            raise ValueError("coeffs must not all be zero (the flap would not move)")
        object.__setattr__(self, "coeffs", tuple(float(x) for x in c))
        object.__setattr__(self, "kinked", bool(c[1] != 0.0))

    def polynomial(self):
        return np.array(self.coeffs)

    def _u_flap(self, eps):
        return _poly.polyval(eps - self.eps_hp, self.coeffs)

    def _du_flap(self, eps):
        return _poly.polyval(eps - self.eps_hp, _poly.polyder(self.coeffs))


def _check_unit(unit):
    if not isinstance(unit, str):
        raise TypeError(f"unit must be a str (what beta = 1 means), got {unit!r}")


def hinged_flap(eps_hp: float, unit: str = "rad") -> PolynomialShape:
    """Theodorsen's rigid hinged flap: ``u = -b (ε - c)`` per radian (``c = ε_hp``).

    With ``unit='deg'`` the shape is per degree, ``u = -b (ε - c) π/180`` (linearized
    rotation), so ``β`` is the flap angle in degrees.

    Parameters
    ----------
    eps_hp : float
        Hinge point ``c`` (half chords from mid-chord).
    unit : {'rad', 'deg'}, optional
        Unit of ``β``, the flap angle.

    Returns
    -------
    PolynomialShape
    """
    if unit not in ("rad", "deg"):
        raise ValueError(f"unit must be 'rad' or 'deg', got {unit!r}")
    scale = 1.0 if unit == "rad" else math.pi / 180.0
    return PolynomialShape(eps_hp, (0.0, -scale), unit=unit)


def cubic_flap(eps_hp: float = 0.8, angle_deg: float = 1.0) -> PolynomialShape:
    """The reference section's cubic deformable trailing edge (docs/theory.md §6).

    ``u(ε) = -b (1 - ε_hp) tan(angle) ((ε - ε_hp)/(1 - ε_hp))³`` for ``ε > ε_hp``: ``β = 1``
    puts the line from hinge to trailing edge at ``angle_deg`` degrees to the chord;
    docs/theory.md (T.59).

    Parameters
    ----------
    eps_hp : float, optional
        Hinge point ``ε_hp`` (half chords from mid-chord), inside the chord.
    angle_deg : float, optional
        Hinge-to-trailing-edge angle per unit ``β`` [deg]; the unit of ``β`` is
        ``'deg'`` for 1, else ``'<angle_deg> deg'``.

    Returns
    -------
    PolynomialShape
    """

    check_scalar("eps_hp", eps_hp)
    check_in_open_interval("eps_hp", eps_hp, -1.0, 1.0, "the chord (-1, 1)")
    check_scalar("angle_deg", angle_deg)
    check_in_open_interval("angle_deg", angle_deg, -90.0, 90.0, "a tilt of the flap line")
    if angle_deg == 0:
        raise ValueError("angle_deg=0 gives a flap that does not move; need 0 < |angle_deg| < 90")
    c3 = -math.tan(math.radians(angle_deg)) / (1.0 - eps_hp) ** 2
    unit = "deg" if angle_deg == 1.0 else f"{angle_deg:g} deg"
    return PolynomialShape(eps_hp, (0.0, 0.0, 0.0, c3), unit=unit)


def _chebyshev_fit(func, a, b, tol=1e-14, max_degree=512):
    """Chebyshev interpolant of ``func`` on ``[a, b]``, degree doubled until converged."""
    degree = 16
    while True:
        t = np.cos(np.pi * (np.arange(degree + 1) + 0.5) / (degree + 1))
        x = 0.5 * (a + b) + 0.5 * (b - a) * t
        try:
            fx = np.asarray(func(x), dtype=float)
        except (TypeError, ValueError):
            raise TypeError(
                f"func (the mode shape) must return real numbers on the flap [{a}, {b}]"
            ) from None
        if fx.shape != x.shape or not np.all(np.isfinite(fx)):
            raise ValueError(
                "func (the mode shape) must return finite values of the same shape as "
                f"its argument on the flap [{a}, {b}]"
            )
        c = _cheb.chebfit(t, fx, degree)
        scale = max(np.max(np.abs(c)), 1e-300)
        if np.max(np.abs(c[-4:])) <= tol * scale or degree >= max_degree:
            return c, degree >= max_degree
        degree *= 2


@dataclass(frozen=True)
class FunctionShape(ModeShape):
    """A user-supplied shape ``ū(ε) = u/b`` (callable, vectorized over ``ε``).

    The function is interpolated on the flap ``[ε_hp, 1]`` by Chebyshev polynomials to
    machine precision (degree doubled until the tail coefficients fall below 1e-14); the
    slope comes from the derivative of the interpolant, or from ``du`` when given.
    The shape must vanish at the hinge.
    """

    eps_hp: float
    func: Callable
    dfunc: Callable | None = None
    unit: str = "user"
    kinked: bool = field(init=False)
    _coef: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        check_scalar("eps_hp", self.eps_hp)
        check_in_open_interval("eps_hp", self.eps_hp, -1.0, 1.0, "the chord (-1, 1)")
        _check_unit(self.unit)
        if not callable(self.func):
            raise TypeError(f"func must be callable, got {self.func!r}")
        if self.dfunc is not None and not callable(self.dfunc):
            raise TypeError(f"dfunc must be callable or None, got {self.dfunc!r}")
        coef, capped = _chebyshev_fit(self.func, self.eps_hp, 1.0)
        if not np.any(coef):
            raise ValueError("func is zero everywhere on the flap (the flap would not move)")
        if capped:
            raise ValueError(
                "func is not smooth enough on the flap to be represented by a Chebyshev "
                "series of degree 512; supply a SampledShape instead"
            )
        u0 = float(np.asarray(self.func(np.array([self.eps_hp])), dtype=float)[0])
        if abs(u0) > 1e-12 * max(1.0, np.max(np.abs(coef))):
            raise ValueError(f"func must vanish at the hinge eps_hp={self.eps_hp}, got {plain(u0)}")
        object.__setattr__(self, "_coef", coef)
        slope0 = float(self._du_flap(np.array([self.eps_hp]))[0])
        object.__setattr__(self, "kinked", bool(abs(slope0) > 1e-10))

    def _t(self, eps):
        return (2.0 * eps - (self.eps_hp + 1.0)) / (1.0 - self.eps_hp)

    def _u_flap(self, eps):
        return _cheb.chebval(self._t(eps), self._coef)

    def _du_flap(self, eps):
        if self.dfunc is not None:
            return np.asarray(self.dfunc(eps), dtype=float)
        return _cheb.chebval(self._t(eps), _cheb.chebder(self._coef)) * 2.0 / (1.0 - self.eps_hp)


@dataclass(frozen=True)
class SampledShape(ModeShape):
    """A shape given at sample points ``eps`` (with the hinge as the first point).

    Interpolated by a cubic spline with ``ū(ε_hp) = 0``; ``ε`` must increase from the
    hinge to the trailing edge ``ε = 1``.  Accuracy is that of the samples (a spline is
    not spectral).
    """

    eps: tuple
    values: tuple
    unit: str = "user"
    eps_hp: float = field(init=False)
    kinked: bool = field(init=False)
    _spline: object = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        from scipy.interpolate import CubicSpline

        _check_unit(self.unit)
        e = check_real("eps", self.eps)
        v = check_real("values", self.values)
        if e.ndim != 1 or e.shape != v.shape or e.size < 4:
            raise ValueError("eps and values must be 1-D of equal length, at least 4 samples")
        check_finite("eps", e)
        check_finite("values", v)
        if np.any(np.diff(e) <= 0):
            raise ValueError("eps must increase strictly from the hinge to the trailing edge")
        if e[-1] != 1.0:
            raise ValueError(
                f"the last sample must be at the trailing edge eps=1, got {plain(e[-1])}"
            )
        check_in_open_interval("eps[0] (the hinge)", e[0], -1.0, 1.0, "the chord (-1, 1)")
        if v[0] != 0.0:
            raise ValueError(
                f"values[0] must be 0 (the flap is continuous at the hinge), got {plain(v[0])}"
            )
        if not np.any(v[1:]):
            raise ValueError("values are all zero (the flap would not move)")
        spline = CubicSpline(e, v)
        object.__setattr__(self, "eps", tuple(e))
        object.__setattr__(self, "values", tuple(v))
        object.__setattr__(self, "eps_hp", float(e[0]))
        object.__setattr__(self, "_spline", spline)
        object.__setattr__(self, "kinked", bool(abs(float(spline(e[0], 1))) > 1e-12))

    def _u_flap(self, eps):
        return self._spline(eps)

    def _du_flap(self, eps):
        return self._spline(eps, 1)


@dataclass(frozen=True)
class CombinedShape(ModeShape):
    """A linear combination ``ū = Σ_k c_k ū_k(ε)`` of other shapes (docs/theory.md §3).

    Its shape integrals are the same combination of the parts' integrals (they are linear,
    the ``P`` integrals bilinear), so a combination of exactly integrated parts is exact.
    One segment of a split flap is such a combination: the slope of ``u`` on ``[ε_hp, d]``
    only is ``u(min(ε, d)) = u(ε) - (u(ε) - u(d)) H(ε - d)``.

    Parameters
    ----------
    terms : tuple of (float, ModeShape)
        Coefficients and shapes; the hinge is the foremost part's.
    unit : str
    """

    terms: tuple
    unit: str = "user"
    eps_hp: float = field(init=False)
    kinked: bool = field(init=False)

    def __post_init__(self):
        try:
            terms = tuple((float(c), s) for c, s in self.terms)
        except (TypeError, ValueError):
            raise TypeError(
                f"terms must be a sequence of (coefficient, ModeShape) pairs, got {self.terms!r}"
            ) from None
        if not terms:
            raise ValueError("terms must hold at least one (coefficient, ModeShape) pair")
        for c, s in terms:
            if not isinstance(s, ModeShape):
                raise TypeError(f"terms: {s!r} is not a ModeShape")
            check_finite("terms coefficient", c)
        hp = min(s.eps_hp for _, s in terms)
        object.__setattr__(self, "terms", terms)
        object.__setattr__(self, "eps_hp", float(hp))
        object.__setattr__(
            self, "kinked", any(s.kinked and c != 0.0 for c, s in terms if s.eps_hp == hp)
        )

    @property
    def breaks(self) -> tuple:
        """The hinges of the parts (where the slope of a part may jump)."""
        return tuple(sorted({s.eps_hp for _, s in self.terms}))

    def _u_flap(self, eps):
        return sum(c * s.u(eps) for c, s in self.terms)

    def _du_flap(self, eps):
        return sum(c * s.du(eps) for c, s in self.terms)


__all__ += ["CombinedShape"]
