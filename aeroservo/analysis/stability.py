"""Stability over the flow speed: modes, crossings, stable intervals (docs/theory.md §5).

:func:`stability` continues the eigenvalues of ``(A - λE) φ = 0`` over ``U0`` with the
engine of :mod:`aeroservo.analysis.continuation` (batched LAPACK eigenpairs of the Laurent
pencil, MAC tracking, subdivision of every grid cell that is not continuable, Newton
refinement with the closed-form ``dλ/dU0``) and classifies every stability change:

* **flutter** – a complex mode (``Im λ > 0``) crosses ``Re λ = 0``;
* **divergence** – a real eigenvalue crosses zero;
* **singular** – ``det E`` changes sign and a real eigenvalue passes through infinity
  (the zero-lag pressure controller); the number of unstable modes changes although no
  eigenvalue crosses ``Re λ = 0``.

Each has a direction (``+1`` loses stability with increasing speed, ``-1`` regains it).

The model interface
-------------------
:func:`stability` needs of a model (``aeroservo.model.interface.ModelProtocol``):

* ``descriptor(U) -> (E, A, B)`` for an array of speeds, arrays ``(k, n, n)``;
* ``state_scale(U) -> (k, n)``: weights that make the states comparable;
* ``state_groups``: the group (heave, pitch, flap, wake, ...) of each state;
* ``dof_names``: the structural degrees of freedom (their velocities, the first
  ``len(dof_names)`` states, are left out of the MAC and the labels);
* ``state_names``, ``label``;

and uses, where the model has them, ``pencil`` (a :class:`LaurentPencil`: fast batched
evaluation and the closed-form derivative), ``divergence_speed()`` and
``reversal_speed()`` (closed forms reported with the result).
"""

from __future__ import annotations

import numpy as np

from .._checks import as_speeds, check_speed_range
from .._linalg import equilibrated_cond
from ..errors import UnresolvedCrossingWarning
from ..model.descriptor import Model
from ..model.diagnostics import prefetch_speed_reasons, warn_degeneracies
from .continuation import (
    DEFAULT_N,
    NEUTRAL_TOL,
    XTOL_REL,
    Crossing,
    Problem,
    StabilityResult,
    StableInterval,
    check_grid_size,
    continuation_many,
    eigenvalues_with_rounding,
)

__all__ = [
    "Crossing",
    "StableInterval",
    "StabilityResult",
    "stability",
    "stability_many",
    "speed_problem",
    "eigenvalues",
    "default_speed_range",
    "UnresolvedCrossingWarning",
    "DEFAULT_N",
    "XTOL_REL",
    "NEUTRAL_TOL",
]


def _pencil(model):
    """The model's pencil (:attr:`~aeroservo.model.interface.ModelBase.pencil`)."""
    return model.pencil


def eigenvalues(model, U):
    """Eigenvalues at speeds ``U`` (shape ``(k, n)``), unsorted, of the model's pencil.

    Parameters
    ----------
    model : Model
        Any object with the interface of the module notes.
    U : array_like
        Flow speeds [m/s].
    """
    E, A = _pencil(model)(as_speeds(U))[:2]
    return np.linalg.eigvals(np.linalg.solve(E, A))


def speed_problem(model) -> Problem:
    """The continuation :class:`~aeroservo.analysis.continuation.Problem` over ``U0``.

    Parameters
    ----------
    model : Model
        Any object with the interface of the module notes.
    """
    pencil = _pencil(model)
    nq = len(model.dof_names)
    groups = tuple(model.state_groups)
    n = len(groups)
    scale = model.state_scale

    def weights(U):
        return np.asarray(scale(U))[:, nq:]

    return Problem(
        matrices=pencil,
        weights=weights,
        keep=tuple(range(nq, n)),
        groups=groups[nq:],
        derivative=pencil.derivative,
        operator=pencil.operator,
        parameter=model.parameter,
        unit=model.parameter_unit,
        label=model.label,
        state_names=tuple(model.state_names),
        inverse_form=not _well_conditioned_E(pencil),
    )


#: A constant ``E`` whose condition number, equilibrated by its diagonal, is at most this
#: is well conditioned: a far-out eigenvalue of ``E⁻¹A`` is then a stiff mode, not a
#: singular ``E``, and the inverse form is not needed (docs/theory.md §5.5).
E_COND_WELL = 1e4


def _well_conditioned_E(pencil):
    """Whether the pencil's ``E`` is constant and well conditioned (:data:`E_COND_WELL`)."""
    if not pencil.constant_E:
        return False
    cond = float(equilibrated_cond(pencil(np.ones(1))[0][0]))
    return bool(np.isfinite(cond) and cond <= E_COND_WELL)


#: The sign of ``Re λ`` is decided when ``|Re λ|`` exceeds this many times its rounding
#: (``eps ‖E⁻¹A‖``, or ``eps ‖A⁻¹E‖ |λ|²`` for an eigenvalue of the inverse form).
ROUNDING_MARGIN = 1.0


def _check_resolvable(model, U_min, lowest):
    """Refuse a lowest speed where the sign of ``Re λ`` is below rounding.

    The aerodynamic damping of the structural modes vanishes with ``U0`` while terms like
    the AoA sensor's ``ẏ/U0`` grow, so below some speed every ``Re λ`` of a lightly damped
    mode is smaller than the rounding of the eigenvalues: stability has no numerical
    meaning there.  The rounding is that of the eigenproblem the engine solves at
    ``U_min``: ``eps ‖E⁻¹A‖``, or, for the eigenvalues it takes from the inverse form
    ``N = A⁻¹E`` where ``E`` is close to singular (docs/theory.md §5.5), ``eps ‖N‖ |λ|²``.
    ``lowest``: ``(eigenvalues, their rounding)`` at ``U_min``
    (:func:`~aeroservo.analysis.continuation.eigenvalues_with_rounding`).
    """
    lam, noise = lowest
    noise = ROUNDING_MARGIN * noise
    bad = (np.abs(lam.real) < noise) & (np.abs(lam.real) > NEUTRAL_TOL * np.abs(lam))
    if bad.any():
        j = np.nonzero(bad)[0][np.argmin(np.abs(lam.real[bad]))]
        raise ValueError(
            f"U_min={U_min!r} m/s is too low for {model.label!r}: the real parts of its "
            f"eigenvalues there ({abs(lam[j].real):.3g} 1/s) are below the "
            f"rounding of the eigenproblem ({noise[j]:.3g} 1/s), so their sign has no "
            "meaning; choose a larger U_min"
        )


def _speed_grid(U_range, n, speeds):
    """The starting speeds and their checked range ``(U_min, U_max)``: ``speeds`` itself,
    or ``n`` speeds evenly over ``U_range``."""
    if speeds is None:
        rng = check_speed_range(*U_range)
        return np.linspace(*rng, check_grid_size(n)), rng
    U = np.asarray(speeds, dtype=float)
    if U.ndim != 1 or U.size < 3 or np.any(np.diff(U) <= 0):
        raise ValueError("speeds must be a 1-D increasing array of at least 3 speeds")
    return U, check_speed_range(U[0], U[-1])


def default_speed_range(model):
    """``(0.02, 10) × b ω_α``: from far below to far above the classic flutter speeds
    (``U/(bω_α)`` of order 1-3), e.g. 0.63-314 m/s for the reference section.

    Parameters
    ----------
    model : Model
        With a ``section`` (``b``, ``omega_alpha``).
    """
    ref = model.section.b * model.section.omega_alpha
    return 0.02 * ref, 10.0 * ref


def stability(model, U_range=None, n=DEFAULT_N, *, speeds=None, xtol_rel=XTOL_REL):
    """Stability of ``model`` over flow speeds: eigenvalues, crossings, stable intervals.

    Parameters
    ----------
    model : Model
        Or any object with the interface of the module notes.
    U_range : (float, float), optional
        Lowest and highest speed [m/s], ``0 < U_min < U_max``; default
        :func:`default_speed_range`.
    n : int
        Number of speeds of the starting grid (at least 3).  The grid is only a start:
        cells where the eigenvalues cannot be continued are subdivided
        (:mod:`~aeroservo.analysis.continuation`), so the answer does not depend on ``n``.
    speeds : array_like, optional
        Explicit increasing starting grid instead of ``U_range``/``n``.
    xtol_rel : float
        Relative tolerance of the crossing speeds, in ``(0, 1)``.

    Returns
    -------
    StabilityResult

    Notes
    -----
    docs/theory.md §5: eigenvalues of ``(A - λE) φ = 0`` (paper P.22-P.25); ``Im λ`` is the
    frequency, ``δ = -Re λ/Im λ`` the paper's damping.  The stable intervals are where no
    eigenvalue has ``Re λ > 0``.

    Examples
    --------
    >>> import aeroservo as asv
    >>> res = asv.stability(asv.reference_model("heave"), (1, 300), 150)
    >>> round(res.flutter_speed, 3), res.flutter.mode
    (75.281, 'flap')
    """
    return stability_many([model], U_range, n, speeds=speeds, xtol_rel=xtol_rel, stacklevel=3)[0]


def stability_many(
    models, U_range=None, n=DEFAULT_N, *, speeds=None, xtol_rel=XTOL_REL, stacklevel=2
):
    """:func:`stability` of many models at once (a parameter study), in lockstep.

    Every model gets exactly the result :func:`stability` gives it alone; their
    continuations share the batched LAPACK calls of each round
    (:func:`~aeroservo.analysis.continuation.continuation_many`), which is what makes a
    study of many small models fast.

    Parameters
    ----------
    models : sequence of Model
        Or any objects with the interface of the module notes.
    U_range : (float, float), optional
        Lowest and highest speed [m/s]; default :func:`default_speed_range` of each model.
    n : int
        Number of speeds of the starting grid (at least 3); only a start.
    speeds : array_like, optional
        Explicit increasing starting grid instead of ``U_range``/``n``.
    xtol_rel : float
        Relative tolerance of the crossing speeds, in ``(0, 1)``.
    stacklevel : int
        Of the warnings, as for :func:`warnings.warn` called here (2: the caller).

    Returns
    -------
    list of StabilityResult
        In the order of ``models``.
    """
    models = list(models)
    grids, ranges = [], []
    # one grid for all (checked before any work), else each model's default range
    shared = None if speeds is None and U_range is None else _speed_grid(U_range, n, speeds)
    n = check_grid_size(n) if shared is None else n
    for model in models:
        U, rng = shared or _speed_grid(default_speed_range(model), n, None)
        grids.append(U.copy())
        ranges.append(rng)
    # the checks of all the models in stacked calls, then their warnings and errors in order
    prefetch_speed_reasons(models, ranges)
    problems = [speed_problem(m) for m in models]
    lowest = eigenvalues_with_rounding(problems, [r[0] for r in ranges])
    for model, rng, low in zip(models, ranges, lowest):
        if isinstance(model, Model):  # say where the theory has no meaning (§5)
            warn_degeneracies(model, rng, stacklevel=stacklevel)
        _check_resolvable(model, rng[0], low)
    results = continuation_many(
        problems,
        grids,
        xtol_rel=xtol_rel,
        ranges=ranges,
        stacklevel=stacklevel,
    )
    for model, res in zip(models, results):
        res.divergence_static, res.reversal = model.divergence_speed(), model.reversal_speed()
    return results
