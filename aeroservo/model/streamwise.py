"""Rigid airfoil section with a streamwise degree of freedom (docs/theory.md §7).

The paper's preliminary model: a rigid section (no flap) with streamwise ``x``, heave ``y``
and pitch ``α`` springs and dampers, in the attached-flow part of the Beddoes-Leishman-type
state-space aerodynamics of Hansen, Gaunaa & Madsen (Risø-R-1354, 2004; *HGM* below).  The
streamwise motion changes the magnitude and direction of the relative inflow, so the loads
are nonlinear in the motion; the model is a python-control nonlinear I/O system
(:meth:`StreamwiseModel.system`), whose static equilibrium at each ``U0`` is found, about
which it is linearized (exact complex-step Jacobian), and whose linearization feeds the
stability sweep of :func:`aeroservo.analysis.stability.stability` unchanged (the model object is
duck-typed for it).

Equations (per unit span, SI; ``ε`` positions in half chords ``b`` from mid-chord)
------------------------------------------------------------------------------------
Relative inflow at 3/4 chord (small-rotation kinematics, as the structure is linear), with
gusts ``u_g`` (streamwise) and ``w_g`` (vertical)::

    V_x = U0 + u_g - ẋ,      V_y = w_g - ẏ + b (1/2 - ε_ea) α̇
    U   = √(V_x² + V_y²),    φ = arctan(V_y / V_x),      α_3/4 = α + φ

Wake lag (HGM eqs. for ``x_1, x_2`` *with* their ``U̇`` term, written for the downwash
states ``z_i = U x_i`` [m/s]; then ``ż_i = U̇ x_i + U ẋ_i`` removes ``U̇`` exactly and the
equations are those of :mod:`aeroservo.model.descriptor` with ``w_3/4 = U α_3/4``)::

    ż_i = (U/b) b_i (A_i U α_3/4 - z_i),      α_E = (1 - Σ A_i) α_3/4 + Σ z_i / U

Profile coefficients (:class:`Profile`)::

    C_L = C_Lα (α_E - α_0) + π (b/U) α̇                       (HGM C_L^p, attached)
    C_D = C_D0 + (α_3/4 - α_E) C_L          (HGM's induced-drag tilt; ``induced_drag``)
    C_M = C_M0 - (π/2)(b/U) α̇               (about the quarter chord)

Forces: circulatory lift ``L_c = ρU²b C_Lα(α_E - α_0)`` and drag ``D = ρU²b C_D`` act at the
quarter chord, the pitch-rate lift ``L_r = πρU b² α̇`` at the 3/4 chord (which is HGM's
``-(π/2)(b/U)α̇`` moment about the quarter chord), lift normal and drag parallel to the
relative inflow ``(cos φ, sin φ)``; ``M_0 = 2ρU²b² C_M0``.  Apparent mass as in the 2-DOF
model (docs/theory.md §3, normal to the undeflected chord; a thin plate has none streamwise)::

    F_x = -(L_c + L_r) sin φ + D cos φ
    F_y = (L_c + L_r) cos φ + D sin φ - πρb² (ÿ + b ε_ea α̈)
    M   = M_0 + b(ε_ea + 1/2)(L_c cos φ + D sin φ) + b(ε_ea - 1/2) L_r cos φ
          - πρb³ ε_ea (ÿ + b ε_ea α̈) - (π/8)ρb⁴ α̈                 (about the elastic axis)

Structure (docs/theory.md §2 plus the streamwise spring; the streamwise inertia is ``m_tot``)::

    m ẍ + c_x ẋ + k_x x = F_x,          k_x = m ω_x²,  c_x = 2 ζ_x ω_x m
    m ÿ - S_α α̈ + c_y ẏ + k_y y = F_y
    -S_α ÿ + I_ea α̈ + c_α α̇ + k_α α = M

States ``[ẋ, ẏ, α̇, x, y, α, z_1..z_n]``.  For ``C_Lα = 2π``, zero ``α_0, C_M0, C_D0`` and
small motion, ``F_y`` and ``M`` are exactly the 2-DOF loads of :mod:`aeroservo.model.aerodynamics`
and ``F_x`` vanishes to first order, so the ``y, α, z`` block of the linearization is
:class:`aeroservo.model.descriptor.Model`'s and the streamwise mode is the bare spring-damper.

Static equilibrium (velocities zero, so ``φ = 0``, ``U = U0``, ``α_E = α_3/4 = α``) is linear
in ``α``::

    α_eq = (2ρU0²b² C_M0 - ρU0²b² (ε_ea + 1/2) C_Lα α_0) / (k_α - ρU0²b² (ε_ea + 1/2) C_Lα)
    y_eq = ρU0²b C_Lα (α_eq - α_0) / k_y,      x_eq = ρU0²b C_D0 / k_x,   z_i = A_i U0 α_eq

(static divergence where the denominator vanishes, ``ρU_D² = k_α/(b²(ε_ea + 1/2)C_Lα)``).

Modelling choices
-----------------
* Kinematics and lever arms to first order in the rotation (the structure is linear, as in
  docs/theory.md §2); the nonlinearity is the inflow's magnitude and direction, the lift/drag
  rotation and the ``U²``, ``U α_3/4`` products.  Attached flow only (no stall), so nothing
  bounds a flutter oscillation in time marching.
* When the streamwise mode decouples: the first-order effect of ``ẋ`` is ``δU = -ẋ``,
  which multiplies the mean lift, drag and moment, and heave/pitch rates tilt the inflow
  by ``δφ``, giving ``δF_x = -L₀ δφ + δD``.  With zero mean lift and moment (a symmetric
  profile at its undeflected equilibrium) the ``x`` rows and columns of the linearization
  are uncoupled for any drag, which only damps the mode,
  ``m λ² + (c_x + 2ρU0 b C_D0) λ + k_x = 0``.  A mean lift couples it both ways.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import control as ct
import numpy as np

from .._checks import (
    as_speeds,
    check_finite,
    check_nonnegative,
    check_positive,
    check_speed,
)
from ..errors import plain
from .aerodynamics import RISO_B1_18, IndicialSet
from .interface import ModelBase
from .section import Section

__all__ = [
    "Profile",
    "FLAT_PLATE_PROFILE",
    "StreamwiseModel",
    "Equilibrium",
    "STATE_GROUPS",
]

_DOF = ("x", "y", "alpha")
#: Mode labels of the three DOFs (``aeroservo.plotting.MODE_COLOURS`` knows them).
STATE_GROUPS = ("streamwise", "heave", "pitch")
INPUTS = ("u_g", "w_g")
OUTPUTS = (
    "x",
    "y",
    "alpha",
    "F_x",
    "F_y",
    "M",
    "L",
    "D",
    "alpha_34",
    "alpha_E",
    "U_rel",
    "C_L",
    "C_D",
)
_H = 1e-30  # complex-step size


@dataclass(frozen=True)
class Profile:
    """Static profile data of the attached-flow aerodynamics (HGM, docs/theory.md §7).

    Parameters
    ----------
    C_La : float
        Lift slope ``C_Lα`` [1/rad] (``2π``: thin airfoil; the flap model's value).
    alpha_0 : float
        Zero-lift angle ``α_0`` [rad] (negative for a positively cambered profile).
    C_D0 : float
        Drag coefficient, ``>= 0``.
    C_M0 : float
        Moment coefficient about the quarter chord (nose up positive; negative for positive
        camber).
    induced_drag : bool
        Add HGM's lag-induced drag ``(α_3/4 - α_E) C_L`` (the lift normal to the effective
        rather than the geometric inflow).  Second order about a zero-lift state; about a
        lifting state it couples the streamwise and the heave/pitch motion.
    name : str
    """

    C_La: float = 2 * math.pi
    alpha_0: float = 0.0
    C_D0: float = 0.0
    C_M0: float = 0.0
    induced_drag: bool = True
    name: str = ""

    def __post_init__(self):
        check_positive("C_La", self.C_La)
        check_finite("alpha_0", self.alpha_0)
        if not abs(self.alpha_0) < 0.5:
            raise ValueError(
                f"alpha_0={plain(self.alpha_0)} rad: attached flow needs |alpha_0| < 0.5 "
                "rad (give it in radians)"
            )
        check_nonnegative("C_D0", self.C_D0)
        check_finite("C_M0", self.C_M0)
        for name in ("C_La", "alpha_0", "C_D0", "C_M0"):
            object.__setattr__(self, name, float(getattr(self, name)))
        object.__setattr__(self, "induced_drag", bool(self.induced_drag))

    @property
    def label(self) -> str:
        if self.name:
            return self.name
        return f"α0={math.degrees(self.alpha_0):.3g}°, C_D0={self.C_D0:.3g}, C_M0={self.C_M0:.3g}"

    @property
    def symmetric(self) -> bool:
        """Zero camber (``α_0 = C_M0 = 0``)."""
        return self.alpha_0 == 0.0 and self.C_M0 == 0.0


#: Flat plate: ``C_Lα = 2π``, no camber, no drag.
FLAT_PLATE_PROFILE = Profile(name="flat plate")


@dataclass(frozen=True)
class Equilibrium:
    """Static equilibrium at ``U0`` [m/s]: the state vector and the mean loads."""

    U0: float
    states: np.ndarray
    x: float
    y: float
    alpha: float
    lift: float
    drag: float
    moment: float


@dataclass(frozen=True)
class StreamwiseModel(ModelBase):
    """Rigid section with streamwise, heave and pitch DOFs in HGM attached flow (docs/theory.md §7).

    Parameters
    ----------
    section : Section
        Mass, inertia, heave/pitch springs and dampers, air density (no flap).
    omega_x : float
        Uncoupled streamwise natural frequency [rad/s], ``k_x = m ω_x²``.
    zeta_x : float
        Streamwise damping ratio, ``c_x = 2 ζ_x ω_x m``.
    profile : Profile
    indicial : IndicialSet
        Wake lag terms (``QUASI_STEADY`` for none).
    name : str
        Label of tables and plots.

    Notes
    -----
    An :class:`~aeroservo.model.interface.AeroelasticModel`: :meth:`descriptor` is the
    linearization about the static equilibrium at each speed (``E = I``), :meth:`system`
    its ``control.StateSpace``; :meth:`nonlinear_system` is the nonlinear model.
    """

    section: Section
    omega_x: float
    zeta_x: float = 0.0
    profile: Profile = FLAT_PLATE_PROFILE
    indicial: IndicialSet = RISO_B1_18
    name: str = ""
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        if not isinstance(self.section, Section):
            raise ValueError(f"section must be a Section, got {type(self.section).__name__}")
        check_positive("omega_x", self.omega_x)
        check_nonnegative("zeta_x", self.zeta_x)
        if not isinstance(self.profile, Profile):
            raise ValueError(f"profile must be a Profile, got {self.profile!r}")
        if not isinstance(self.indicial, IndicialSet):
            raise ValueError(f"indicial must be an IndicialSet, got {self.indicial!r}")
        object.__setattr__(self, "omega_x", float(self.omega_x))
        object.__setattr__(self, "zeta_x", float(self.zeta_x))

    def replace(self, **changes) -> StreamwiseModel:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    # ------------------------------------------------------------------ names
    @property
    def nz(self) -> int:
        return self.indicial.n

    @property
    def n_states(self) -> int:
        return 6 + self.nz

    @property
    def dof_names(self) -> tuple:
        return _DOF

    @property
    def state_names(self) -> list:
        return [f"{d}_dot" for d in _DOF] + list(_DOF) + [f"z{i + 1}" for i in range(self.nz)]

    @property
    def state_groups(self) -> list:
        g = list(STATE_GROUPS)
        return g + g + ["wake"] * self.nz

    @property
    def label(self) -> str:
        if self.name:
            return self.name
        return f"x-y-α section, {self.profile.label}"

    @property
    def k_x(self) -> float:
        return self.section.m * self.omega_x**2

    @property
    def c_x(self) -> float:
        return 2.0 * self.zeta_x * self.omega_x * self.section.m

    # ------------------------------------------------------------------ matrices
    def _mass(self):
        """Structural plus apparent mass ``[x, y, α]`` (constant), and its inverse."""
        if "mass" not in self._cache:
            s = self.section
            rho, b, e = s.rho, s.b, s.eps_ea
            pi = math.pi
            M = np.zeros((3, 3))
            M[0, 0] = s.m
            M[1:, 1:] = [[s.m, -s.S_alpha], [-s.S_alpha, s.I_ea]]
            M[1:, 1:] += [
                [pi * rho * b**2, pi * rho * b**3 * e],
                [pi * rho * b**3 * e, pi * rho * b**4 * (e * e + 1 / 8)],
            ]
            self._cache["mass"] = (M, np.linalg.inv(M))
        return self._cache["mass"]

    # ------------------------------------------------------------------ nonlinear equations
    def _terms(self, X, u, U0):
        """State derivative and outputs as lists of components (scalars or arrays).

        Written with numpy ufuncs only, so the same code serves the scalar callbacks of
        the python-control system (fast, no array assembly) and the batched, complex-step
        Jacobians (complex arrays of any shape).
        """
        s, p, ind = self.section, self.profile, self.indicial
        rho, b, e = s.rho, s.b, s.eps_ea
        pi = math.pi
        xd, yd, ad, x, y, a = X[0], X[1], X[2], X[3], X[4], X[5]
        z = [X[6 + i] for i in range(self.nz)]
        ug, wg = u[0], u[1]
        Vx = U0 + ug - xd
        Vy = wg - yd + b * (0.5 - e) * ad
        U = np.sqrt(Vx * Vx + Vy * Vy)
        phi = np.arctan(Vy / Vx)
        a34 = a + phi
        w34 = U * a34
        weff = (1.0 - sum(ind.A)) * w34
        for zi in z:
            weff = weff + zi
        aE = weff / U
        CLc = p.C_La * (aE - p.alpha_0)
        CL = CLc + pi * b * ad / U
        CD = p.C_D0 + (a34 - aE) * CL if p.induced_drag else p.C_D0 + 0.0 * U
        q = rho * U * U * b
        Lc, Lr, D = q * CLc, pi * rho * U * b * b * ad, q * CD
        c, sn = np.cos(phi), np.sin(phi)
        Fx = -(Lc + Lr) * sn + D * c
        Fy_qc = Lc * c + D * sn
        Fy_r = Lr * c
        Fy = Fy_qc + Fy_r
        M = 2.0 * q * b * p.C_M0 + b * (e + 0.5) * Fy_qc + b * (e - 0.5) * Fy_r
        # Structure: (M_s + M_a) q̈ = F - C q̇ - K q (apparent mass on the left).
        Minv = self._mass()[1]
        r0 = Fx - self.c_x * xd - self.k_x * x
        r1 = Fy - s.c_y * yd - s.k_y * y
        r2 = M - s.c_alpha * ad - s.k_alpha * a
        xdd = Minv[0, 0] * r0
        ydd = Minv[1, 1] * r1 + Minv[1, 2] * r2
        add = Minv[2, 1] * r1 + Minv[2, 2] * r2
        dz = [(U / b) * bi * (Ai * w34 - zi) for Ai, bi, zi in zip(ind.A, ind.b, z)]
        dX = [xdd, ydd, add, xd, yd, ad] + dz
        # Loads including the apparent mass (what acts on the section).
        acc = ydd + b * e * add
        Fy_tot = Fy - pi * rho * b**2 * acc
        M_tot = M - pi * rho * b**3 * e * acc - pi / 8 * rho * b**4 * add
        Y = [x, y, a, Fx, Fy_tot, M_tot, Lc + Lr, D, a34, aE, U, CL, CD]
        return dX, Y

    def _evaluate(self, X, u, U0):
        """``(dX, Y)`` stacked as arrays of shape ``(n, ...)`` / ``(p, ...)``."""
        dX, Y = self._terms(X, u, U0)
        return np.stack(np.broadcast_arrays(*dX)), np.stack(np.broadcast_arrays(*Y))

    def nonlinear_system(self, U0=50.0, name=None) -> ct.NonlinearIOSystem:
        """The model as a python-control nonlinear I/O system (``ct.nlsys``).

        The equations of docs/theory.md (T.61)-(T.72).

        Parameters
        ----------
        U0 : float
            Default flow speed [m/s]; a parameter ``params={'U0': ...}`` of every
            python-control call overrides it.
        name : str, optional
            System name (default ``'streamwise_section'``).

        Returns
        -------
        control.NonlinearIOSystem
            States :attr:`state_names`, inputs ``u_g, w_g`` [m/s] (streamwise and vertical
            gust), outputs ``x, y, alpha, F_x, F_y, M, L, D, alpha_34, alpha_E, U_rel, C_L,
            C_D`` (loads with the apparent mass; ``L``, ``D`` normal and parallel to the
            relative inflow, ``M`` about the elastic axis).
        """
        check_positive("U0", U0)

        def updfcn(t, x, u, params):
            return np.array(self._terms(x, u, float(params.get("U0", U0)))[0], dtype=float)

        def outfcn(t, x, u, params):
            return np.array(self._terms(x, u, float(params.get("U0", U0)))[1], dtype=float)

        return ct.nlsys(
            updfcn,
            outfcn,
            states=self.state_names,
            inputs=list(INPUTS),
            outputs=list(OUTPUTS),
            params={"U0": float(U0)},
            name=name or "streamwise_section",
        )

    # ------------------------------------------------------------------ equilibrium
    def divergence_speed(self) -> float | None:
        """Static divergence speed [m/s], ``ρU_D² = k_α / (b² (ε_ea + 1/2) C_Lα)``.

        ``None`` for ``ε_ea <= -1/2``.  Equals docs/theory.md §5's closed form for ``C_Lα = 2π``.
        """
        s = self.section
        g = s.b**2 * (s.eps_ea + 0.5) * self.profile.C_La
        if g <= 0:
            return None
        return math.sqrt(s.k_alpha / (s.rho * g))

    def equilibrium_states(self, U):
        """Closed-form static equilibrium states (module docstring), shape ``(k, n)``.

        docs/theory.md (T.73)-(T.74): velocities zero, ``x_eq``, ``y_eq`` [m], ``α_eq``
        [rad] and ``z_i = A_i U0 α_eq`` [m/s].

        Parameters
        ----------
        U : float or array_like
            Flow speeds ``U0`` [m/s], ``k`` of them (> 0, not at the divergence speed).

        Returns
        -------
        ndarray, shape (k, n)
            States ``[ẋ, ẏ, α̇, x, y, α, z_1..z_n]`` at each speed.

        Raises
        ------
        ValueError
            At the static divergence speed, or without heave stiffness (``omega_y = 0``).
        """
        return self._equilibrium_states(as_speeds(U))

    def _equilibrium_states(self, U):
        """:meth:`equilibrium_states` at checked speeds ``U``."""
        s, p = self.section, self.profile
        q = s.rho * U**2 * s.b
        g = q * s.b * (s.eps_ea + 0.5) * p.C_La
        den = s.k_alpha - g
        if np.any(np.abs(den) <= 1e-12 * s.k_alpha):
            raise ValueError(
                f"U0 at the static divergence speed {plain(self.divergence_speed())} "
                "m/s has no static equilibrium"
            )
        alpha = (2 * q * s.b * p.C_M0 - g * p.alpha_0) / den
        X = np.zeros((U.size, self.n_states))
        X[:, 3] = q * p.C_D0 / self.k_x
        if s.k_y <= 0:
            raise ValueError(
                "omega_y=0: a section without heave stiffness has no static "
                "equilibrium under a mean lift"
            )
        X[:, 4] = q * p.C_La * (alpha - p.alpha_0) / s.k_y
        X[:, 5] = alpha
        X[:, 6:] = np.asarray(self.indicial.A)[None, :] * (U * alpha)[:, None]
        return X

    def equilibrium(self, U0, method="closed_form") -> Equilibrium:
        """Static equilibrium at ``U0`` [m/s].

        Parameters
        ----------
        U0 : float
            Flow speed [m/s] (> 0).
        method : {'closed_form', 'find_eqpt'}
            The closed form of the module docstring, or python-control's
            ``ct.find_eqpt`` on the nonlinear system (started from the undeflected state).

        Returns
        -------
        Equilibrium
            States, displacements ``x``, ``y`` [m], ``alpha`` [rad], and the mean lift,
            drag [N/m] and moment about the elastic axis [N m/m].
        """
        check_positive("U0", U0)
        if method == "closed_form":
            X = self.equilibrium_states([U0])[0]
        elif method == "find_eqpt":
            sys = self.nonlinear_system(U0)
            X, _ = ct.find_eqpt(sys, np.zeros(self.n_states), np.zeros(2), params={"U0": U0})
            if X is None:
                raise RuntimeError(f"find_eqpt found no equilibrium at U0={U0} m/s")
            X = np.asarray(X, dtype=float)
        else:
            raise ValueError(f"method={method!r}: choose 'closed_form' or 'find_eqpt'")
        _, Y = self._evaluate(X, np.zeros(2), U0)
        return Equilibrium(float(U0), X, X[3], X[4], X[5], float(Y[6]), float(Y[7]), float(Y[5]))

    # ------------------------------------------------------------------ linearization
    def jacobians(self, U, X_eq=None):
        """Exact (complex-step) Jacobians at the equilibria of speeds ``U``.

        Returns ``A (k,n,n), B (k,n,2), C (k,p,n), D (k,p,2)`` of the linearization
        ``δẊ = A δX + B δu``, ``δY = C δX + D δu`` (``p`` = number of outputs).  The
        complex step ``f(x + ih e_j)`` gives ``∂f/∂x_j = Im f / h`` to rounding.

        Parameters
        ----------
        U : float or array_like
            Flow speeds ``U0`` [m/s], ``k`` of them (> 0).
        X_eq : array_like, shape (k, n), optional
            States to linearize about; default the static equilibria
            (:meth:`equilibrium_states`).

        Returns
        -------
        A, B, C, D : ndarray
            Shapes ``(k, n, n)``, ``(k, n, 2)``, ``(k, p, n)``, ``(k, p, 2)``; inputs
            ``[u_g, w_g]`` [m/s].
        """
        U = as_speeds(U)
        X0 = self._equilibrium_states(U) if X_eq is None else np.atleast_2d(X_eq)
        n, k = self.n_states, U.size
        m = len(INPUTS)
        # Perturbations: columns 0..n-1 states, n..n+m-1 inputs; shape (n or m, n+m, k).
        P = np.eye(n + m) * (1j * _H)
        Xp = X0.T[:, None, :] + P[:n, :, None]
        up = np.zeros((m, 1, k)) + P[n:, :, None]
        dX, Y = self._evaluate(Xp, up, U[None, :])
        dX = np.moveaxis(dX.imag / _H, -1, 0)  # (k, n, n+m)
        Y = np.moveaxis(Y.imag / _H, -1, 0)
        return dX[:, :, :n], dX[:, :, n:], Y[:, :, :n], Y[:, :, n:]

    def linearize(self, U0, name=None) -> ct.StateSpace:
        """The linearization about the static equilibrium at ``U0`` as a ``ct.StateSpace``.

        Signals named as in :meth:`nonlinear_system` (deviations from the equilibrium).

        Parameters
        ----------
        U0 : float
            Flow speed [m/s] (> 0).
        name : str, optional
            System name (default ``'streamwise_lin_<U0>'``).

        Returns
        -------
        control.StateSpace
        """
        A, B, C, D = (M[0] for M in self.jacobians([U0]))
        return ct.ss(
            A,
            B,
            C,
            D,
            states=self.state_names,
            inputs=list(INPUTS),
            outputs=list(OUTPUTS),
            name=name or f"streamwise_lin_{U0:g}",
        )

    # ------------------------------------------------------------------ the model contract
    @property
    def input_names(self) -> tuple:
        """``('u_g', 'w_g')``: streamwise and vertical gust [m/s]."""
        return INPUTS

    @property
    def output_names(self) -> tuple:
        """The outputs of :meth:`nonlinear_system` (deviations in the linearization)."""
        return OUTPUTS

    def output_matrices(self, U):
        """``(C, D)`` of the linearization at speeds ``U`` (:meth:`jacobians`).

        Parameters
        ----------
        U : float or array_like
            Flow speeds ``U0`` [m/s].

        Returns
        -------
        C : ndarray, shape (k, p, n)
        D : ndarray, shape (k, p, 2)
        """
        return self.jacobians(U)[2:]

    def system(self, U):
        """The linearization at ``U`` as a named ``control.StateSpace`` (:meth:`linearize`).

        Parameters
        ----------
        U : float
            Flow speed U0 [m/s].

        Returns
        -------
        control.StateSpace
        """
        return self.linearize(check_speed(U))

    def descriptor(self, U):
        """``E ẋ = A x + B u`` of the linearization at many speeds (``E = I``).

        The form of docs/theory.md (T.51), for :func:`aeroservo.analysis.stability.stability`.

        Parameters
        ----------
        U : float or array_like
            Flow speeds ``U0`` [m/s], ``k`` of them (> 0).

        Returns
        -------
        E, A : ndarray, shape (k, n, n)
        B : ndarray, shape (k, n, 2)
            Inputs ``[u_g, w_g]``.
        """
        A, B, _, _ = self.jacobians(U)
        E = np.broadcast_to(np.eye(self.n_states), A.shape).copy()
        return E, A, B

    def state_scale(self, U):
        """MAC weights ``(k, n)``: ``x``, ``y`` over ``b``, ``α`` in rad, ``z_i`` over ``U0``.

        The state weighting of docs/theory.md §5.4 before the MAC (T.55); velocities get the
        weights of their displacements.

        Parameters
        ----------
        U : float or array_like
            Flow speeds ``U0`` [m/s], ``k`` of them (> 0).

        Returns
        -------
        ndarray, shape (k, n)
            ``1/b`` [1/m] for ``x``, ``y``; 1 for ``α``; ``1/U0`` [s/m] for ``z_i``.
        """
        U = as_speeds(U)
        w = np.array([1.0 / self.section.b] * 2 + [1.0])
        s = np.tile(np.concatenate([w, w, np.zeros(self.nz)]), (U.size, 1))
        s[:, 6:] = 1.0 / U[:, None]
        return s

    def rigid_model(self):
        """The 2-DOF flap-free :class:`aeroservo.model.descriptor.Model` of the same section."""
        from .descriptor import Model

        return Model(self.section, None, indicial=self.indicial)
