"""Theodorsen's frequency-domain flutter solution of the typical section.

This module is the *independent* reference against which the package's state-space tool is
validated (docs/theory.md §9).  It follows Theodorsen, "General theory of aerodynamic instability
and the mechanism of flutter", NACA Report 496 (1935) and Theodorsen & Garrick, "Mechanism of
flutter", NACA Report 685 (1940), in the notation and with the load expressions written out
in docs/theory.md §9, and it shares no code with the state-space model.

Conventions (docs/theory.md §9, "Theodorsen typical section"):

* ``h`` heave, positive **down**; ``α`` pitch about the elastic axis ``a``, nose up; ``β``
  flap rotation about the hinge ``c``, trailing edge down (``a``, ``c`` in half chords aft
  of mid-chord).  ``P`` is the aerodynamic force positive down, ``M_α``, ``M_β`` the pitch and
  hinge moments.
* Harmonic motion ``exp(iωt)``: ``ḣ = iωh``, ``ḧ = -ω²h`` and so on, ``k = ωb/U``.
* Nondimensional structure: ``x_α = S_α/(mb)``, ``x_β = S_β/(mb)``, ``r_α² = I_α/(mb²)``,
  ``r_β² = I_β/(mb²)``, mass ratio ``μ = m/(πρb²) = 1/κ``, frequency ratios ``ω_h/ω_α``,
  ``ω_β/ω_α``, structural damping ``g`` (stiffness ``K(1 + ig)``, as Theodorsen & Garrick).

The harmonic equations of motion, divided by ``πρb³ω²`` (force) and ``πρb⁴ω²`` (moments),
with ``q = (h/b, α, β)`` and ``X = (ω_α/ω)²``, read::

    [ X (1 + ig) Ω - M - A(k) ] q = 0                                         (1)

``M = μ [[1, x_α, x_β], [x_α, r_α², r_β² + (c-a) x_β], [x_β, r_β² + (c-a) x_β, r_β²]]``
(docs/theory.md §9's structural equations), ``Ω = μ diag((ω_h/ω_α)², r_α², r_β² (ω_β/ω_α)²)``
and ``A(k)`` the nondimensional aerodynamic matrix built from docs/theory.md §9's ``P``, ``M_α``,
``M_β`` (see :func:`aerodynamic_matrix`).  The flutter determinant ``D(X) = det[...]`` of (1)
is a polynomial in ``X`` of degree 2 (two DOF) or 3 (three DOF).  Theodorsen & Garrick's
method: at each ``1/k`` the real and the imaginary part of ``D`` are real polynomials in
``X``; flutter is where they share a real positive root ``X_f``; then
``U/(bω_α) = (1/k)/√X_f`` and ``ω/ω_α = 1/√X_f``.

The implementation, by role: :mod:`.functions` (``C(k)``, Jones' approximation, the
T-functions), :mod:`.section` (the typical section, ``A(k)``, the determinant and its
coefficients, the static limits), :mod:`.determinant` (Theodorsen & Garrick's method) and
:mod:`.vg` (the k-method).
"""

from __future__ import annotations

from .determinant import FlutterPoint, TheodorsenFlutterResult, flutter
from .functions import (
    JONES_A,  # noqa: F401  (the module's constants, as before the split)
    JONES_B,  # noqa: F401
    T_functions,
    TFunctions,
    jones_function,
    theodorsen_function,
)
from .section import (
    TypicalSection,
    aerodynamic_matrix,
    determinant_coefficients,
    divergence_speed,
    flutter_determinant,
    reversal_speed,
)
from .vg import VgResult, vg_method

__all__ = [
    "theodorsen_function",
    "jones_function",
    "TFunctions",
    "T_functions",
    "TypicalSection",
    "aerodynamic_matrix",
    "flutter_determinant",
    "determinant_coefficients",
    "FlutterPoint",
    "TheodorsenFlutterResult",
    "flutter",
    "VgResult",
    "vg_method",
    "divergence_speed",
    "reversal_speed",
]
