"""The continued problem, the engine's constants and argument checks (docs/theory.md §5)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import plain

#: Where the largest ``|λ|`` of ``E⁻¹A`` exceeds this many times the median (``E`` close to
#: singular, an eigenvalue on its way through infinity) the eigenpairs are taken from the
#: inverse form ``A⁻¹E`` instead: the small eigenvalues of ``E⁻¹A`` lose digits there like
#: ``eps |λ_max|^(3/2)`` (docs/theory.md §5.5).
FAR_OUT_RATIO = 1e4

#: Default number of values of the starting grid (stability, sweeps and loci alike).
DEFAULT_N = 100
#: Default relative tolerance of every crossing (``|Δp| ≤ xtol_rel |p|``).
XTOL_REL = 1e-10
#: Real parts within this fraction of ``|λ|`` count as neutral, not unstable: an exactly
#: undamped, decoupled mode must not flip between "stable" and "unstable" on rounding.
NEUTRAL_TOL = 1e-12
#: Least MAC of a matched eigenvector pair in a continuable cell.
MAC_MIN = 0.5
#: Largest chordal step of a matched eigenvalue in a continuable cell.
CHORD_MAX = 0.1
#: A branch must stay this many chordal steps away from the stability boundary.
NEAR_FACTOR = 2.0
#: Rounds of subdivision, new values in all, and Newton/regula falsi iterations: bounds.
MAX_ROUNDS, MAX_NEW_POINTS, MAX_ITERATIONS = 80, 20_000, 60
#: A branch that changes sign in a cell is in doubt when its tangents depart from the
#: chord by more than this many chords (it may change sign three times inside).
FLIP_BEND = 2.0
#: More sign changes than this within 1e-6 relative of each other are warned about.
CLUSTER_MAX = 8
#: A Newton step is accepted without evaluating its result when this many times the
#: predicted error ``K s²`` is within the tolerance.
NEWTON_SAFETY = 4.0
#: Most sub-cells a doubtful cell is divided into in one round.
MAX_SPLIT = 8
#: Parameter values per batched LAPACK call.
CHUNK = 2048


# ============================================================================ checks
def check_xtol_rel(xtol_rel) -> float:
    """``xtol_rel`` as a float in ``(0, 1)``; a TypeError or ValueError naming it.

    Parameters
    ----------
    xtol_rel : float
        Relative tolerance of the crossings.
    """
    if isinstance(xtol_rel, bool) or not isinstance(xtol_rel, (int, float, np.floating)):
        raise TypeError(f"xtol_rel must be a float, got {type(xtol_rel).__name__}")
    x = float(xtol_rel)
    if not (math.isfinite(x) and 0.0 < x < 1.0):
        raise ValueError(
            f"xtol_rel={plain(xtol_rel)} must be a relative tolerance in (0, 1), e.g. 1e-10"
        )
    return max(x, 4 * np.finfo(float).eps)


def check_grid_size(n) -> int:
    """``n`` as an int ``>= 3``; a TypeError or ValueError naming it.

    Parameters
    ----------
    n : int
        Number of values of a starting grid.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer, float, np.floating)):
        raise TypeError(f"n must be an integer, got {type(n).__name__}")
    if not (math.isfinite(float(n)) and int(n) == n and n >= 3):
        raise ValueError(f"n={plain(n)} must be an integer >= 3 (number of grid values)")
    return int(n)


# ============================================================================ problem
@dataclass(frozen=True)
class Problem:
    """A parameter-dependent pencil ``(A(p) - λ E(p)) φ = 0`` to continue over ``p``.

    Parameters
    ----------
    matrices : callable
        ``matrices(p) -> (E, A)`` for an array ``p`` of shape ``(k,)``; arrays of shape
        ``(k, n, n)`` (extra returned arrays are ignored).
    weights : callable
        ``weights(p) -> (k, m)``: weights of the state rows ``keep`` for the MAC and the
        labels (docs/theory.md §5: states in m, rad and flap units are made comparable).
    keep : sequence of int
        The state rows (of the physical state vector) used for the MAC and the labels.
    groups : sequence of str
        Group name of each row of ``keep`` (the mode labels: heave, pitch, ...).
    derivative : callable, optional
        ``derivative(p) -> (dE/dp, dA/dp)``; without it the crossings are located by
        regula falsi alone.
    operator : callable, optional
        ``operator(p, derivative) -> (M, dM)``: ``M = E⁻¹A`` and, if ``derivative``,
        ``dM/dp`` (else None), raising ``numpy.linalg.LinAlgError`` where ``E`` is
        singular; a fast path (default: from ``matrices`` and ``derivative``).
    transform : ndarray, optional
        ``x = transform @ φ``: the physical state of an eigenvector (default identity).
    parameter, unit : str
        Name and unit of ``p`` (``'U'``, ``'m/s'``; ``'k'``, ``''``).
    label : str
    state_names : sequence of str
        Names of the physical states (for the critical eigenvectors).
    inverse_form : bool
        Whether ``E`` may be close to singular, so that the eigenpairs are taken from
        ``A⁻¹E`` where an eigenvalue is far out (:data:`FAR_OUT_RATIO`); False for a
        constant, well-conditioned ``E``, where a far-out eigenvalue is a stiff mode (a
        fast actuator) and ``E⁻¹A`` keeps every digit that matters.
    """

    matrices: object
    weights: object
    keep: tuple
    groups: tuple
    derivative: object = None
    operator: object = None
    transform: np.ndarray | None = None
    parameter: str = "U"
    unit: str = "m/s"
    label: str = ""
    state_names: tuple = ()
    inverse_form: bool = True

    def __post_init__(self):
        if not callable(self.matrices) or not callable(self.weights):
            raise TypeError("matrices and weights must be callables of the parameter values")
        if self.derivative is not None and not callable(self.derivative):
            raise TypeError("derivative must be a callable or None")
        if self.operator is not None and not callable(self.operator):
            raise TypeError("operator must be a callable or None")
        object.__setattr__(self, "keep", tuple(int(i) for i in self.keep))
        object.__setattr__(self, "groups", tuple(str(g) for g in self.groups))
        if len(self.keep) != len(self.groups) or not self.keep:
            raise ValueError(
                f"keep ({len(self.keep)} rows) and groups ({len(self.groups)}) must have "
                "the same, non-zero length"
            )


# ============================================================================ helpers
def unstable(lam):
    """``Re λ > NEUTRAL_TOL |λ|``, elementwise.

    Parameters
    ----------
    lam : array_like of complex
    """
    lam = np.asarray(lam)
    return lam.real > NEUTRAL_TOL * np.abs(lam)


def unstable_count(lam):
    """Eigenvalues with ``Re λ > 0`` per row (a complex pair counts twice, so that a pair
    splitting into two real eigenvalues does not change it).

    Parameters
    ----------
    lam : array_like of complex, shape (k, n) or (n,)
    """
    return np.sum(unstable(np.atleast_2d(lam)), axis=-1)


def _chord(a, b):
    return np.abs(a - b) / np.sqrt((1 + np.abs(a) ** 2) * (1 + np.abs(b) ** 2))
