"""A rotating blade as a model of the package's contract, swept over the rotor speed Ω.

The blade's beam (:mod:`aeroservo.model.beam`) is reduced to its lowest non-rotating modes
``Φ`` (computed once); at rotor speed Ω the modal equations are (docs/rotor.md eq. (R8))::

    q̈ + C q̇ + (diag(ω₀²) + Ω² Φᵀ K2 Φ) q = Φᵀ f,     C = diag(2 ζ ω₀)

exact in Ω (a polynomial of degree 2, like the section's Laurent polynomial in U0). The
modal damping ratio ζ is the structural damping (for example 0.477465 % of the NREL 5-MW
blade). The aerodynamic strips at ``W = Ω r`` are not part of this model yet
(docs/rotor.md §4): this is the blade in vacuum, the structural Campbell diagram.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._checks import check_int, check_nonnegative, check_real, check_scalar
from ..errors import plain
from .beam import BeamTable, beam_modes, ordinal
from .interface import ModelBase
from .wing import WingModel

__all__ = ["RotorModel", "BladeData", "RotorAeroModel", "rotor_aero_model"]


def _as_rotor_speeds(Omega):
    """Rotor speeds as a 1-D float array; raise unless finite and >= 0 rad/s."""
    Om = np.atleast_1d(np.asarray(check_real("rotor speeds Omega", Omega), dtype=float))
    if Om.ndim != 1 or not np.all(np.isfinite(Om)) or np.any(Om < 0):
        raise ValueError(f"rotor speeds Omega must be finite and >= 0 rad/s, got {plain(Omega)}")
    return Om


@dataclass(frozen=True)
class RotorModel(ModelBase):
    """An isolated blade on a rigid hub, rotating at Ω, in modal coordinates (docs/rotor.md §4).

    Parameters
    ----------
    table : BeamTable
        The blade's spanwise properties (``hub_radius`` sets the radius of the root).
    n_modes : int
        Non-rotating modes kept in the reduction (>= 1).
    n_elements : int
        Finite elements of the beam.
    pitch : float
        Blade pitch [rad].
    edgewise : bool or None
        Edge bending included; ``None``: when the table has ``EI_edge``.
    damping : float, array_like or dict
        Modal structural damping ratio [-] of every kept mode, of each, or per kind
        (``{'flap': ..., 'edge': ..., 'torsion': ...}``; a kind not given: 0).
    rated_speed : float or None
        Rated rotor speed [rad/s], for the ratios of a Campbell diagram.
    name : str
    """

    table: BeamTable
    n_modes: int = 6
    n_elements: int = 40
    pitch: float = 0.0
    edgewise: bool | None = None
    damping: float | np.ndarray | dict = 0.0
    rated_speed: float | None = None
    name: str = ""

    parameter = "Omega"
    parameter_unit = "rad/s"

    def __post_init__(self):
        if not isinstance(self.table, BeamTable):
            raise TypeError(f"table must be a BeamTable, got {type(self.table).__name__}")
        object.__setattr__(self, "n_modes", check_int("n_modes", self.n_modes, minimum=1))
        object.__setattr__(self, "n_elements", check_int("n_elements", self.n_elements, minimum=1))
        object.__setattr__(self, "pitch", float(check_scalar("pitch", self.pitch)))
        if self.edgewise is None:
            object.__setattr__(self, "edgewise", self.table.EI_edge is not None)
        if not isinstance(self.edgewise, (bool, np.bool_)):
            raise TypeError(f"edgewise must be True, False or None, got {self.edgewise!r}")
        if isinstance(self.damping, dict):
            bad = set(self.damping) - {"flap", "edge", "torsion"}
            if bad:
                raise ValueError(
                    f"damping keys must be 'flap', 'edge', 'torsion', got {sorted(bad)}"
                )
            for k, v in self.damping.items():
                check_nonnegative(f"damping[{k!r}]", check_scalar(f"damping[{k!r}]", v))
        else:
            z = np.asarray(check_real("damping", self.damping), dtype=float)
            if z.ndim > 1 or (z.ndim == 1 and z.size != self.n_modes):
                raise ValueError(
                    f"damping must be one ratio or {self.n_modes} (one per mode), got {plain(self.damping)}"
                )
            check_nonnegative("damping", z)
            object.__setattr__(self, "damping", np.broadcast_to(z, (self.n_modes,)).copy())
        if self.rated_speed is not None:
            v = float(check_scalar("rated_speed", self.rated_speed))
            if not (math.isfinite(v) and v > 0):
                raise ValueError(
                    f"rated_speed must be finite and > 0 rad/s, got {plain(self.rated_speed)}"
                )
            object.__setattr__(self, "rated_speed", v)

    # ------------------------------------------------------------------ modes
    @cached_property
    def modes(self):
        """The non-rotating :class:`~aeroservo.model.beam.BeamModes` of the reduction."""
        return beam_modes(
            self.table,
            n_elements=self.n_elements,
            n_modes=self.n_modes,
            pitch=self.pitch,
            edgewise=bool(self.edgewise),
        )

    @cached_property
    def _reduced(self):
        V, mats = self.modes.vectors, self.modes.matrices
        K2 = V.T @ mats.K2 @ V
        G = V.T @ mats.G @ V
        tip = np.zeros(mats.M.shape[0])
        tip[mats.field_rows("w")[-1]] = 1.0
        return 0.5 * (K2 + K2.T), G, V.T @ tip

    def modal_matrices(self, Omega):
        """``(M, C, K)`` of the modal coordinates at rotor speeds Ω (docs/rotor.md (R8)).

        Parameters
        ----------
        Omega : float or array_like
            Rotor speeds [rad/s] (>= 0).

        Returns
        -------
        M, C, K : ndarray, shape (k, n_modes, n_modes)
        """
        Om = _as_rotor_speeds(Omega)
        n = self.n_modes
        w0 = self.modes.frequencies
        K2, G, _ = self._reduced
        M = np.broadcast_to(np.eye(n), (Om.size, n, n)).copy()
        C = np.diag(2 * self.damping_ratios * np.abs(w0))[None] + Om[:, None, None] * G[None]
        K = np.diag(w0**2)[None] + Om[:, None, None] ** 2 * K2[None]
        return M, C, K

    @property
    def damping_ratios(self) -> np.ndarray:
        """The structural damping ratio of each kept mode [-] (a dict maps by kind)."""
        if isinstance(self.damping, dict):
            kinds = [n.split()[1] for n in self.modes.names]
            return np.array([float(self.damping.get(k, 0.0)) for k in kinds])
        return self.damping

    # ------------------------------------------------------------------ contract
    @property
    def label(self) -> str:
        """The model's name (default ``'blade, N modes'``)."""
        return self.name or f"blade, {self.n_modes} modes"

    @property
    def dof_names(self) -> tuple:
        """The kept modes' names (``'1st flap'``, ...)."""
        return tuple(self.modes.names)

    @property
    def state_names(self) -> list:
        """Modal velocities then modal displacements."""
        return [f"d/dt {n}" for n in self.dof_names] + list(self.dof_names)

    @property
    def state_groups(self) -> list:
        """``'flap 1'``, ``'edge 1'``, ``'torsion 1'``, ... per state."""
        g = []
        for n in self.dof_names:
            order, kind = n.split()
            g.append(f"{kind} {''.join(c for c in order if c.isdigit())}")
        return g + g

    @property
    def input_names(self) -> tuple:
        """One input: a flapwise force at the tip [N]."""
        return ("F_tip",)

    def descriptor(self, U):
        """``E ẋ = A x + B u`` at rotor speeds Ω = ``U`` (docs/rotor.md (R8)).

        Parameters
        ----------
        U : float or array_like, shape (k,)
            Rotor speeds Ω [rad/s] (>= 0: the still blade is allowed).

        Returns
        -------
        E, A : ndarray, shape (k, 2n, 2n)
        B : ndarray, shape (k, 2n, 1)
        """
        M, C, K = self.modal_matrices(U)
        k, n = M.shape[:2]
        E = np.broadcast_to(np.eye(2 * n), (k, 2 * n, 2 * n)).copy()
        E[:, :n, :n] = M
        A = np.zeros((k, 2 * n, 2 * n))
        A[:, :n, :n] = -C
        A[:, :n, n:] = -K
        A[:, n:, :n] = np.eye(n)
        B = np.zeros((k, 2 * n, 1))
        B[:, :n, 0] = self._reduced[2]
        return E, A, B

    def state_scale(self, U):
        """Velocities weighted by ``1/ω₀``, displacements by 1 (mode tracking).

        Parameters
        ----------
        U : float or array_like, shape (k,)
            Rotor speeds Ω [rad/s].

        Returns
        -------
        ndarray, shape (k, 2n)
        """
        Om = _as_rotor_speeds(U)
        w0 = np.abs(self.modes.frequencies)
        row = np.concatenate([1.0 / w0, np.ones_like(w0)])
        return np.broadcast_to(row, (Om.size, row.size)).copy()

    def replace(self, **changes) -> RotorModel:
        """A new model with ``changes`` applied (validated again).

        Parameters
        ----------
        **changes
            Fields of the dataclass.
        """
        return dataclasses.replace(self, **changes)

    @property
    def tip_radius(self) -> float:
        """Distance of the tip from the rotation axis [m]."""
        return float(self.table.radius[-1])


@dataclass(frozen=True)
class BladeData:
    """A blade read from public data: its table, operating data and the assumptions made.

    Parameters
    ----------
    table : BeamTable
    rated_speed : float or None
        Rated rotor speed [rad/s].
    damping : dict
        Structural damping ratio [-] per kind of mode (``'flap'``, ``'edge'``, ``'torsion'``).
    notes : tuple of str
        Every assumption the reader made and every coupling it dropped (docs/rotor.md §6).
    source : str
        Where the data came from.
    name : str
    """

    table: BeamTable
    rated_speed: float | None = None
    damping: dict = dataclasses.field(default_factory=dict)
    notes: tuple = ()
    source: str = ""
    name: str = ""

    def model(self, **kw) -> RotorModel:
        """A :class:`RotorModel` of this blade.

        Parameters
        ----------
        **kw
            Other fields of :class:`RotorModel` (``n_modes``, ``pitch``, ...).
        """
        kw.setdefault("rated_speed", self.rated_speed)
        kw.setdefault("damping", dict(self.damping))
        kw.setdefault("name", self.name)
        return RotorModel(self.table, **kw)


class _AtRadius:
    """A strip's section model whose signal rows are taken at the local speed ``Ω x``: the
    wing's rows at "speed" Ω become the rotor strip's at ``W = Ω x`` (docs/rotor.md (R9))."""

    def __init__(self, model, radius):
        self._model, self._radius = model, float(radius)

    def rows(self, U):
        return self._model.rows(np.asarray(U, dtype=float) * self._radius)

    def __getattr__(self, name):
        return getattr(self._model, name)


@dataclass(frozen=True)
class RotorAeroModel(WingModel):
    """A rotating blade in still air: the wing's strips at ``W = Ω x`` on the beam's modes,
    with the centrifugal stiffness, ``E(Ω) ẋ = A(Ω) x + B(Ω) u`` (docs/rotor.md §4).

    Built by :func:`rotor_aero_model`; the fields are :class:`~aeroservo.model.wing.WingModel`'s
    and ``hub_radius`` [m], ``centrifugal`` (``Φᵀ K2 Φ``, per Ω², of the modes) and
    ``rated_speed`` [rad/s].
    """

    hub_radius: float = 0.0
    centrifugal: np.ndarray | None = None
    rated_speed: float | None = None

    parameter = "Omega"
    parameter_unit = "rad/s"

    @property
    def label(self) -> str:
        """The model's name (default ``'blade in still air'``)."""
        return self.name or "blade in still air"

    @property
    def tip_radius(self) -> float:
        """Distance of the tip from the rotation axis [m]."""
        return self.hub_radius + self.table.length

    @property
    def dof_names(self) -> tuple:
        """The modes named as the beam's (``'1st flap'``, ``'1st torsion'``, ...), then the
        flap coordinates."""
        kinds = {"bending": "flap", "torsion": "torsion", "edge": "edge"}
        out = []
        for name in self.modes.names:
            kind, _, n = name.partition(" ")
            out.append(
                f"{ordinal(int(n))} {kinds[kind]}" if kind in kinds and n.isdigit() else name
            )
        return tuple(out) + tuple(super().dof_names[self.nm :])

    def radius(self, r):
        """Distance from the rotation axis [m] of span stations ``r`` [m] (root at 0).

        Parameters
        ----------
        r : array_like
        """
        return self.hub_radius + np.asarray(r, dtype=float)

    @cached_property
    def _strip_models(self):
        base = super()._strip_models
        return tuple(_AtRadius(m, self.radius(x)) for m, x in zip(base, self.strips.r))

    @cached_property
    def _wake_half_chords(self):
        # a wake's rate W/b = Ω x/b: the half chord seen at "speed" Ω is b/x
        b = [sm.section.b / sm._radius for sm in self._strip_models]
        extra = [
            self.section_at(self.controllers[i].r).b / self.radius(self.controllers[i].r)
            for i in self._wake_sensors
        ]
        return b + extra

    def _sensor_row(self, i, U):
        return super()._sensor_row(
            i, np.asarray(U, dtype=float) * self.radius(self.controllers[i].r)
        )

    @cached_property
    def _U_ref(self):
        return super()._U_ref / self.tip_radius

    def descriptor(self, U):
        """``E ẋ = A x + B u`` at rotor speeds Ω = ``U`` [rad/s] (docs/rotor.md (R9)).

        Parameters
        ----------
        U : array_like, shape (k,)
            Rotor speeds Ω [rad/s], > 0.

        Returns
        -------
        E, A, B : ndarray
        """
        Om = _as_rotor_speeds(U)
        if np.any(Om <= 0):
            raise ValueError(
                f"rotor speeds Omega must be > 0 rad/s with aerodynamics, got {plain(U)}"
            )
        E, A, B = super().descriptor(Om)
        if self.centrifugal is not None:
            nm, nq = self.nm, self.nq
            A[:, :nm, nq : nq + nm] -= Om[:, None, None] ** 2 * self.centrifugal[None]
        return E, A, B

    def divergence_speed(self):
        """Not computed for a rotor (None): the Campbell diagram's onsets give it."""
        return None

    def _strip_loads(self, sm, U, s, lift):
        if isinstance(sm, _AtRadius):
            U = U * sm._radius
        return super()._strip_loads(sm, U, s, lift)

    def _sensor_vector(self, c, U, s, lift):
        return super()._sensor_vector(c, U * float(self.radius(c.r)), s, lift)

    def frequency_matrix(self, U, s, lift=None):
        """The dynamic matrix ``D(s; Ω)``: the wing's (docs/wing.md (W.13)) with each strip
        at its own speed ``Ω x`` and the centrifugal stiffness ``Ω² Φᵀ K2 Φ`` (docs/rotor.md
        (R10)); flutter where ``det D(iω; Ω) = 0``.

        Parameters
        ----------
        U : float
            Rotor speed Ω [rad/s], > 0.
        s : complex
            Laplace variable [1/s].
        lift : None or IndicialSet
            ``None``: exact Theodorsen ``C(k)`` at each strip's ``k = ω b/(Ω x)``.
        """
        D = super().frequency_matrix(U, s, lift)
        if self.centrifugal is not None:
            D[: self.nm, : self.nm] += float(U) ** 2 * self.centrifugal
        return D


def rotor_aero_model(
    table, n_modes=6, n_elements=40, pitch=0.0, edgewise=None, damping=0.0, rated_speed=None, **kw
):
    """A rotating blade in still air with the wing's strip aerodynamics (docs/rotor.md §4).

    The beam's non-rotating modes (flap ``w`` and twist ``θ`` carry the strips' loads, the
    edgewise motion none: no drag in still air), their centrifugal stiffness ``Φᵀ K2 Φ`` and
    structural damping, and strips at the local speed ``W = Ω x``, no induction.

    Parameters
    ----------
    table : BeamTable
    n_modes, n_elements : int
    pitch : float
        Blade pitch [rad].
    edgewise : bool or None
        Edge bending in the modes (default: when the table has ``EI_edge``).
    damping : float, array_like or dict
        Structural damping ratios as :class:`RotorModel`'s.
    rated_speed : float, optional
        Rated speed [rad/s].
    **kw
        The other fields of :class:`~aeroservo.model.wing.WingModel` (``rho``, ``indicial``,
        ``flaps``, ``controllers``, ``n_strips``, ...).

    Returns
    -------
    RotorAeroModel
    """
    from .strips import ModalBasis

    rm = RotorModel(
        table, n_modes=n_modes, n_elements=n_elements, pitch=pitch, edgewise=edgewise,
        damping=damping, rated_speed=rated_speed,
    )  # fmt: skip
    bm = rm.modes
    basis = ModalBasis.from_beam_modes(bm)
    C = np.diag(2 * rm.damping_ratios * np.abs(bm.frequencies))
    basis = dataclasses.replace(basis, damping=C)
    return RotorAeroModel(
        table,
        basis,
        hub_radius=table.hub_radius,
        centrifugal=rm._reduced[0],
        rated_speed=rm.rated_speed,
        **kw,
    )
