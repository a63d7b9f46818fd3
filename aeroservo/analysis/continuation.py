"""Eigenvalue continuation over one scalar parameter (docs/theory.md §5).

One engine for every stability question of the package: the flow speed ``U0`` of
:func:`aeroservo.analysis.stability.stability` and the gain multiplier ``k`` of the root
locus in :mod:`aeroservo.analysis.loci` are two :class:`Problem` instances of it.

A problem gives the pencil ``(E(p), A(p))`` at a batch of parameter values (and, if it
can, ``dE/dp, dA/dp`` and a fast ``E⁻¹A``), state weights and groups.  :func:`continuation`

1. evaluates the eigenpairs of ``E⁻¹A`` on the starting grid in batched LAPACK calls
   (chunks of :data:`CHUNK` values, so memory stays bounded for any grid size), with the
   slopes ``dλ/dp`` of all of them from one real inverse of the eigenvector basis
   (docs/theory.md T.119);
2. follows every eigenvalue from value to value by the modal assurance criterion on the
   weighted eigenvectors (one batched ``matmul``; a cheapest-first pairing only where the
   row-wise best match is not a permutation);
3. checks that every grid cell is *continuable* (below) and subdivides the cells that are
   not, evaluating only the new values, until they are or their width reaches the
   tolerance; a bound hit (:data:`MAX_ROUNDS`, :data:`MAX_NEW_POINTS`) is an
   :class:`~aeroservo.errors.UnresolvedCrossingWarning`, never a hang;
4. locates every change of sign of ``Re λ`` of a branch by Newton's method with the
   closed-form ``dλ/dp = u^H E⁻¹ (A' - λ E') v`` (left and right eigenvectors), from the
   root of the bracket's Hermite cubic, safeguarded by the bracket (Illinois regula falsi
   when Newton leaves it), a step accepted when its predicted error is within the
   tolerance (T.120), all crossings together in one batched evaluation per iteration;
5. classifies them: *flutter* (``Im λ > 0``), *divergence* (a real eigenvalue through
   zero), *singular* (a real eigenvalue through infinity where ``det E`` changes sign;
   located on ``det E`` itself), and returns the stable intervals.

Each continuation is a generator of requests (eigenpairs at some values, tests of some
cells) served by a driver; :func:`continuation_many` drives many problems in lockstep, so
that the requests of one round of all of them share their LAPACK calls.

Continuable cells
-----------------
The eigenvalues of a pencil live on the Riemann sphere (an eigenvalue passes through
infinity where ``E`` is singular), so closeness is measured in the chordal metric
``χ(a, b) = |a - b| / √((1 + |a|²)(1 + |b|²))`` of ``z = λ/s``, ``s`` the median ``|λ|``
at the cell's two ends.  The boundary of stability, ``Re λ = 0`` together with ``∞``, is
a great circle of the sphere; the chordal distance of ``z`` from its plane is
``h(z) = |Re z|/(1 + |z|²)``.  A cell ``[p_a, p_b]`` is continuable when

* every matched pair moved by ``χ ≤`` :data:`CHORD_MAX`;
* where a branch is near the boundary or crosses it, the matching is a permutation and
  every matched pair has ``MAC ≥`` :data:`MAC_MIN` (elsewhere an ambiguous match cannot
  hide a stability change: the eigenvalues as a set vary continuously);
* every branch that does not change the sign of its real part stays away from the
  boundary: ``min(h(z_a), h(z_b)) ≥`` :data:`NEAR_FACTOR` ``· χ(z_a, z_b)`` (a branch
  that moves by more than its distance from the axis could cross it and come back
  inside the cell; branches neutral at both ends, ``|Re λ| ≤`` :data:`NEUTRAL_TOL`
  ``|λ|``, are exempt);
* every branch that does change sign has end tangents (the Hermite data) within
  :data:`FLIP_BEND` chords of its chord: a path bent away from it (through an exceptional
  point) may change sign three times inside.

So a narrow stable band or a pair of crossings inside one grid cell is found whatever the
starting grid; the answers do not depend on ``n`` or on the range beyond the tolerance.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .._assign import greedy_assignment
from .._io import ResultMixin
from .._linalg import solve_pencil
from ..errors import UnresolvedCrossingWarning

__all__ = [
    "Problem",
    "Crossing",
    "StableInterval",
    "StabilityResult",
    "continuation",
    "continuation_many",
    "eigenvalues_with_rounding",
    "check_xtol_rel",
    "first_crossing",
    "upper_limit",
    "lower_limit",
    "check_grid_size",
    "unstable",
    "unstable_count",
    "DEFAULT_N",
    "XTOL_REL",
    "NEUTRAL_TOL",
    "MAC_MIN",
    "CHORD_MAX",
    "NEAR_FACTOR",
    "MAX_ROUNDS",
    "MAX_NEW_POINTS",
    "MAX_ITERATIONS",
    "MAX_SPLIT",
    "NEWTON_SAFETY",
    "CHUNK",
    "FAR_OUT_RATIO",
    "CLUSTER_MAX",
    "FLIP_BEND",
]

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
            f"xtol_rel={xtol_rel!r} must be a relative tolerance in (0, 1), e.g. 1e-10"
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
        raise ValueError(f"n={n!r} must be an integer >= 3 (number of grid values)")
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


# ============================================================================ results
@dataclass(frozen=True)
class Crossing(ResultMixin):
    """A change of stability at parameter value ``value`` (``U`` [m/s] or the gain ``k``).

    Attributes
    ----------
    value : float
        Parameter value of the crossing (also :attr:`U` and :attr:`k`).
    kind : str
        ``'flutter'``, ``'divergence'`` or ``'singular'`` (eigenvalue through infinity).
    direction : int
        ``+1`` when the mode becomes unstable as the parameter increases, ``-1`` when it
        becomes stable again.
    frequency : float
        ``Im λ`` at the crossing [rad/s] (0 for divergence and singular).
    mode : str
        Dominant group of the mode: heave, pitch, flap, wake or actuator.
    eigenvalue : complex
        The eigenvalue at the crossing (``inf`` for singular).
    branch : int
        Index of the tracked branch in :attr:`StabilityResult.eigenvalues`.
    resolved : bool
        Whether the tolerance was met (see :class:`UnresolvedCrossingWarning`).
    eigenvector : ndarray or None
        The critical eigenvector (full physical state, complex, unit norm, largest
        weighted component real), e.g. for the flutter mode shape.
    parameter, unit : str
        Name and unit of the parameter.
    """

    value: float
    kind: str
    direction: int
    frequency: float
    mode: str
    eigenvalue: complex
    branch: int
    resolved: bool = True
    eigenvector: np.ndarray | None = field(default=None, compare=False, repr=False)
    parameter: str = "U"
    unit: str = "m/s"

    @property
    def U(self) -> float:
        """The parameter value (the speed of a speed sweep) [m/s]."""
        return self.value

    @property
    def k(self) -> float:
        """The parameter value (the gain multiplier of a root locus)."""
        return self.value

    @property
    def frequency_hz(self) -> float:
        return self.frequency / (2 * np.pi)

    @property
    def period(self) -> float:
        """``2π/ω`` [s] (``inf`` for a non-oscillatory crossing)."""
        return 2 * np.pi / self.frequency if self.frequency > 0 else np.inf

    def describe(self) -> str:
        f = f" at {self.frequency_hz:.3f} Hz" if self.kind == "flutter" else ""
        if self.parameter == "U":
            verb = "onset" if self.direction > 0 else "end"
            return f"{self.kind} {verb} at {self.U:.4f} m/s{f} ({self.mode} mode)"
        verb = "lost" if self.direction > 0 else "regained"
        unit = f" {self.unit}" if self.unit else ""
        return (
            f"stability {verb} at {self.parameter} = {self.value:.6g}{unit} "
            f"({self.kind}{f}, {self.mode} mode)"
        )


@dataclass(frozen=True)
class StableInterval(ResultMixin):
    """An interval ``[lo, hi]`` of the parameter in which every ``Re λ < 0``.

    ``lower`` and ``upper`` are the crossings at its ends, ``None`` where the interval
    reaches the end of the range (it may extend beyond it).
    """

    lo: float
    hi: float
    lower: Crossing | None
    upper: Crossing | None

    def __str__(self) -> str:
        lo = f"{self.lo:.3f}" if self.lower else f"<={self.lo:.3f}"
        hi = f"{self.hi:.3f}" if self.upper else f">={self.hi:.3f}"
        return f"[{lo}, {hi}]"


@dataclass
class StabilityResult(ResultMixin):
    """Outcome of :func:`continuation` (and so of ``stability`` and the gain locus).

    Attributes
    ----------
    label : str
    values : ndarray, shape (k,)
        Parameter values evaluated (starting grid and subdivisions); also :attr:`U`.
    eigenvalues : ndarray, shape (k, n)
        Eigenvalue branches ``λ_j(p)`` [1/s], each followed by MAC.
    modes : ndarray of str, shape (k, n)
        Dominant group of each eigenvalue.
    crossings : list of Crossing
        Every stability change of every branch, sorted by value.
    stable_intervals : list of StableInterval
    unstable_at_start : list of (kind, mode, eigenvalue)
        Modes already unstable at the lowest value, with their type.
    divergence_static, reversal : float or None
        Static divergence (rigid section) and control reversal speeds from the closed
        forms of docs/theory.md §5 [m/s] (speed sweeps of models that have them).
    U_range : (float, float)
        The range asked for.
    parameter, unit : str
    state_names : tuple of str
        Names of the rows of the crossings' eigenvectors.
    evaluations : int
        Parameter values at which eigenpairs were computed (grid, subdivision, Newton).

    Notes
    -----
    Queries for a crossing (:meth:`first`, :attr:`flutter`, :attr:`divergence`) return
    ``None`` when there is none; queries for a limit value (:attr:`upper_limit`,
    :attr:`lower_limit`) return ``nan`` when there is none, so that they fill arrays.
    """

    label: str
    values: np.ndarray
    eigenvalues: np.ndarray
    modes: np.ndarray
    crossings: list
    stable_intervals: list
    unstable_at_start: list
    divergence_static: float | None = None
    reversal: float | None = None
    U_range: tuple = (None, None)
    parameter: str = "U"
    unit: str = "m/s"
    state_names: tuple = ()
    evaluations: int = 0

    # ----------------------------------------------------------------- derived data
    @property
    def U(self) -> np.ndarray:
        """The parameter values (speeds of a speed sweep)."""
        return self.values

    @property
    def frequency(self) -> np.ndarray:
        """``Im λ`` [rad/s] of every branch."""
        return self.eigenvalues.imag

    @property
    def delta(self) -> np.ndarray:
        """The paper's damping measure ``δ = -Re λ / Im λ`` (``inf`` for real λ)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return -self.eigenvalues.real / self.eigenvalues.imag

    @property
    def zeta(self) -> np.ndarray:
        """Damping ratio ``ζ = -Re λ / |λ|``."""
        return -self.eigenvalues.real / np.abs(self.eigenvalues)

    # ----------------------------------------------------------------- queries
    def first(self, kind, direction=1) -> Crossing | None:
        """The lowest crossing of ``kind`` with ``direction``, or ``None``.

        Parameters
        ----------
        kind : str
            ``'flutter'``, ``'divergence'`` or ``'singular'``.
        direction : int
            ``+1`` (stability lost) or ``-1`` (regained).
        """
        return first_crossing(self.crossings, kind, direction)

    @property
    def flutter(self) -> Crossing | None:
        """The lowest flutter onset, or ``None``."""
        return self.first("flutter")

    @property
    def divergence(self) -> Crossing | None:
        """The lowest divergence onset (also inside an unstable region), or ``None``."""
        return self.first("divergence")

    @property
    def flutter_speed(self) -> float | None:
        c = self.flutter
        return None if c is None else c.value

    @property
    def divergence_speed(self) -> float | None:
        c = self.divergence
        return None if c is None else c.value

    @property
    def stable_at_start(self) -> bool:
        return not self.unstable_at_start

    @property
    def upper_limit(self) -> float:
        """Upper end of the lowest stable interval: the stability limit.

        ``nan`` if never stable in the range, or stable up to its end.
        """
        return upper_limit(self.stable_intervals)

    @property
    def lower_limit(self) -> float:
        """Lower end of the lowest stable interval when unstable below it, else ``nan``."""
        return lower_limit(self.stable_intervals)

    @property
    def critical_speed(self) -> float | None:
        """Upper end of the stable interval that starts at the lowest value.

        ``None`` if unstable at the lowest value, or stable over the whole range.
        """
        if not self.stable_intervals or self.unstable_at_start:
            return None
        first = self.stable_intervals[0]
        return None if first.upper is None else first.hi

    def branch_intervals(self, branch) -> list:
        """``[(lo, hi), ...]``: where branch ``branch`` alone has ``Re λ > 0``.

        Parameters
        ----------
        branch : int
            Column of :attr:`eigenvalues`.
        """
        lo = self.values[0] if unstable(self.eigenvalues[0, branch]) else None
        out = []
        for c in self.crossings:
            if c.branch != branch or c.kind == "singular":
                continue
            if c.direction > 0 and lo is None:
                lo = c.value
            elif c.direction < 0 and lo is not None:
                out.append((float(lo), float(c.value)))
                lo = None
        if lo is not None:
            out.append((float(lo), float(self.values[-1])))
        return out

    # ----------------------------------------------------------------- output
    def to_dict(self) -> dict:
        d = super().to_dict()
        d["modes"] = [[str(m) for m in row] for row in np.asarray(self.modes).tolist()]
        return d

    def summary(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        lo, hi = self.U_range
        lines = [
            f"{self.label}: {self.parameter}{'0' * (self.parameter == 'U')} = {lo:g} .. {hi:g}{unit}"
        ]
        if self.unstable_at_start:
            lines.append(
                "  unstable at the lowest value: "
                + ", ".join(
                    f"{k} ({m} mode, λ = {lam:.3g})" for k, m, lam in self.unstable_at_start
                )
            )
        ivs = ", ".join(str(i) for i in self.stable_intervals) or "none"
        lines.append(f"  stable intervals [{self.unit or '-'}]: {ivs}")
        for c in self.crossings:
            lines.append("  " + c.describe() + ("" if c.resolved else "  (UNRESOLVED)"))
        if self.divergence_static is not None:
            lines.append(f"  static divergence (rigid section) {self.divergence_static:.4f} m/s")
        if self.reversal is not None:
            lines.append(f"  control reversal {self.reversal:.4f} m/s")
        return "\n".join(lines)

    __str__ = summary

    def plot(self, axes=None, hide_wake=True):
        """Frequency and damping of every mode against the parameter, boundaries marked.

        Parameters
        ----------
        axes : pair of matplotlib axes, optional
        hide_wake : bool
            Leave out branches that are real and wake-dominated at every value.

        Returns
        -------
        axes : ndarray of two matplotlib axes
        """
        from ..plotting import plot_stability

        return plot_stability(self, axes=axes, hide_wake=hide_wake)


# ============================================================================ queries
def first_crossing(crossings, kind, direction=1) -> Crossing | None:
    """The lowest crossing of ``kind`` with ``direction`` in ``crossings``, or ``None``.

    Parameters
    ----------
    crossings : sequence of Crossing
        Sorted by value.
    kind : str
        ``'flutter'``, ``'divergence'`` or ``'singular'``.
    direction : int
        ``+1`` (stability lost) or ``-1`` (regained).
    """
    for c in crossings:
        if c.kind == kind and c.direction == direction:
            return c
    return None


def upper_limit(intervals) -> float:
    """Upper end of the lowest stable interval if a crossing ends it, else ``nan``.

    Parameters
    ----------
    intervals : sequence of StableInterval
    """
    if not intervals:
        return math.nan
    iv = intervals[0]
    return iv.hi if iv.upper is not None else math.nan


def lower_limit(intervals) -> float:
    """Lower end of the lowest stable interval if a crossing starts it, else ``nan``.

    Parameters
    ----------
    intervals : sequence of StableInterval
    """
    if not intervals:
        return math.nan
    iv = intervals[0]
    return iv.lo if iv.lower is not None else math.nan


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


def _operator(problem, q, derivatives):
    """``M = E⁻¹A`` (and ``dM/dp``) at values ``q``: the problem's fast path, or solves."""
    if problem.operator is not None:
        return problem.operator(q, derivatives)
    E, A = problem.matrices(q)[:2]
    if not derivatives:
        return solve_pencil(E, A)
    dE, dA = problem.derivative(q)[:2]
    return solve_pencil(E, A, dE, dA)


def _operator_safely(problem, q, derivatives):
    """:func:`_operator`, moving a value where ``det E = 0`` exactly off it by 1e-9
    relative; returns ``(q, M, dM)`` with the values used."""
    try:
        return (q, *_operator(problem, q, derivatives))
    except np.linalg.LinAlgError:
        E = problem.matrices(q)[0]
        q = np.where(np.abs(np.linalg.det(E)) == 0, q * (1 + 1e-9) + 1e-300, q)
        return (q, *_operator(problem, q, derivatives))


class _Eval:
    """A request of a continuation to its driver: the eigenpairs at values ``p``."""

    __slots__ = ("pts", "p", "derivatives")

    def __init__(self, pts, p, derivatives=True):
        self.pts, self.p, self.derivatives = pts, p, derivatives


class _Judge:
    """A request of a continuation to its driver: :func:`_judge` of a batch of cells."""

    __slots__ = ("args",)

    def __init__(self, *args):
        self.args = args


def _evaluate(requests):
    """Serve :class:`_Eval` requests of one or many problems with shared LAPACK calls.

    Each problem forms its own ``M = E⁻¹A`` (its operator, a few µs); the eigenpairs of
    all of them and the slopes ``dλ/dp`` (T.119) are then computed in single batched
    calls (chunks of :data:`CHUNK` matrices).  Returns, per request, ``(lam, V, W,
    labels, dλ or None)`` or the exception to raise in its continuation; the values of a
    request moved off ``det E = 0`` are changed in place.
    """
    out = [None] * len(requests)
    groups = {}
    for i, r in enumerate(requests):
        prob = r.pts.problem
        d = r.derivatives and prob.derivative is not None
        try:
            q, M, dM = _operator_safely(prob, r.p, d)
        except (np.linalg.LinAlgError, ValueError) as exc:
            out[i] = exc
            continue
        r.p[:] = q
        key = (M.shape[-1], M.dtype.kind, d)
        groups.setdefault(key, []).append((i, M, dM))
    for (_, kind, d), members in groups.items():
        M = np.concatenate([m for _, m, _ in members]) if len(members) > 1 else members[0][1]
        lam, V, dl = [], [], []
        for s in range(0, M.shape[0], CHUNK):
            lc, Vc = np.linalg.eig(M[s : s + CHUNK])
            lam.append(lc)
            V.append(Vc)
        lam = lam[0] if len(lam) == 1 else np.concatenate(lam)
        V = V[0] if len(V) == 1 else np.concatenate(V)
        if d:
            dM = np.concatenate([x for *_, x in members]) if len(members) > 1 else members[0][2]
            dl = np.concatenate(
                [
                    _dlam_grid(lam[s : s + CHUNK], V[s : s + CHUNK], dM[s : s + CHUNK], kind != "c")
                    for s in range(0, M.shape[0], CHUNK)
                ]
            )
        bounds = np.cumsum([0] + [m.shape[0] for _, m, _ in members])
        member_rows = [(i, slice(lo, hi)) for (i, _, _), lo, hi in zip(members, bounds, bounds[1:])]
        _near_singular(
            [(requests[i].pts.problem, requests[i].p, sl) for i, sl in member_rows],
            lam,
            V,
            dl if d else None,
        )
        finite = np.isfinite(lam).all(axis=1)
        ok, slices = [], []
        for i, sl in member_rows:
            r = requests[i]
            if not finite[sl].all():
                prob = r.pts.problem
                bad = r.p[~finite[sl]][0]
                out[i] = ValueError(
                    f"{prob.label}: the eigenvalues at {prob.parameter}={bad:g} are not "
                    "finite: the model has no meaning there (choose another range)"
                )
                continue
            ok.append(i)
            slices.append(sl)
        # weighted vectors and labels in one pass for the problems of one structure
        by_struct = {}
        for i, sl in zip(ok, slices):
            by_struct.setdefault(requests[i].pts.struct, []).append((i, sl))
        for part in by_struct.values():
            if len(part) == len(members):  # the whole batch: no gathering needed
                Vp, lp_ = V, lam
            else:
                rows = np.concatenate([np.arange(sl.start, sl.stop) for _, sl in part])
                Vp, lp_ = V[rows], lam[rows]
            pts0 = requests[part[0][0]].pts
            w = np.concatenate([requests[i].pts.weights_at(requests[i].p) for i, _ in part])
            W, labels = pts0.weighted(Vp, w)
            at = 0
            for i, sl in part:
                r, k = requests[i], sl.stop - sl.start
                cut = slice(at, at + k)
                at += k
                r.pts.evaluations += k
                dli = dl[sl] if d and r.derivatives else None
                out[i] = (lp_[cut], Vp[cut], W[cut], labels[cut], dli)
    return out


def _median_rows(a):
    """``np.median(a, axis=1)`` of a real 2-D array by one sort (the same values, NaN for a
    row with NaN), without numpy's generic reduction machinery."""
    n = a.shape[1]
    s = np.sort(a, axis=1)
    med = s[:, n // 2] if n % 2 else 0.5 * (s[:, n // 2 - 1] + s[:, n // 2])
    nan = np.isnan(s[:, -1])
    return np.where(nan, np.nan, med) if nan.any() else med


def _near_singular(members, lam, V, dl, forms=None):
    """Replace, in place, the eigenpairs (and slopes) of the values where ``E`` is close
    to singular (:data:`FAR_OUT_RATIO`) by those of the inverse form ``A⁻¹E``
    (docs/theory.md §5.5): the far-out eigenvalues, which ``E⁻¹A`` gets right, are kept
    from it.  ``members``: ``(problem, its values, its rows of lam)`` of each problem.

    ``forms``, if given, a pair ``(from_N, norm_N)`` of arrays ``(rows, n)`` of False and
    ``(rows,)`` of NaN, filled where an eigenvalue is taken from ``N = A⁻¹E`` (with the
    Frobenius norm of that ``N``): what the rounding of each eigenvalue is.
    """
    if not any(prob.inverse_form for prob, _, _ in members):
        return
    a = np.abs(lam)
    med = _median_rows(a)
    with np.errstate(invalid="ignore", divide="ignore"):
        far_out = a > FAR_OUT_RATIO * med[:, None]
    far = far_out.any(axis=1)
    if not far.any():
        return
    for prob, p, sl in members:
        rows = np.nonzero(far[sl])[0]
        if not prob.inverse_form or not rows.size:
            continue
        at = sl.start + rows
        try:
            lq, Vq, dq, nN = _inverse_form(prob, p[rows], dl is not None)
        except np.linalg.LinAlgError:  # A singular there too: keep E⁻¹A's values
            continue
        # the better conditioned of the two forms: the smaller spread of |eigenvalue|
        # (where A is close to singular as well, A⁻¹E has the far-out eigenvalue 1/λ)
        with np.errstate(invalid="ignore", divide="ignore"):
            aq = np.abs(lq)
            spread_N = _median_rows(aq) / aq.min(axis=1)
            spread_M = a[at].max(axis=1) / med[at]
        better = spread_N < spread_M
        if not better.any():
            continue
        rows, at, lq, Vq, nN = rows[better], at[better], lq[better], Vq[better], nN[better]
        dq = None if dq is None else dq[better]
        for k, j in enumerate(at):
            big = np.nonzero(far_out[j])[0]  # E⁻¹A's far-out ones for A⁻¹E's smallest 1/λ
            mine = np.argsort(-np.abs(lq[k]))[: big.size]
            lq[k, mine] = lam[j, big]
            if dl is not None:
                dq[k, mine] = dl[j, big]
            if forms is not None:
                forms[0][j] = True
                forms[0][j, mine] = False
                forms[1][j] = nN[k]
        lam[at], V[at] = lq, Vq
        if dl is not None:
            dl[at] = dq


def _inverse_form(problem, q, derivatives):
    """Eigenpairs ``λ = 1/μ`` from ``N = A⁻¹E`` (``N v = μ v``, the same eigenvectors) at
    values ``q``, the slopes ``dλ = -dμ/μ²`` with ``dN = A⁻¹(E' - A'N)`` (T.119), and the
    Frobenius norm of each ``N``: an eigenvalue on its way through infinity is a small
    ``μ``, and the others keep their digits however singular ``E`` is."""
    E, A = problem.matrices(q)[:2]
    N = np.linalg.solve(A, E)
    mu, V = np.linalg.eig(N)
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = 1.0 / mu
        dl = None
        if derivatives:
            dE, dA = problem.derivative(q)[:2]
            dN = np.linalg.solve(A, dE - dA @ N)
            dl = -_dlam_grid(mu, V, dN, not np.iscomplexobj(N)) / mu**2
    return lam, V, dl, np.linalg.norm(N, axis=(1, 2))


def eigenvalues_with_rounding(problems, values):
    """The eigenvalues the engine takes at one value of each problem, and their rounding.

    As in a continuation: those of ``M = E⁻¹A``, or of the inverse form ``N = A⁻¹E`` where
    ``E`` is close to singular (:data:`FAR_OUT_RATIO`, docs/theory.md §5.5); the rounding
    of each eigenvalue is ``eps ‖M‖``, or ``eps ‖N‖ |λ|²`` for one taken from ``N``
    (``δλ = -δμ/μ²``).  One eigenvalue call for all the problems whose matrices have one
    size.

    Parameters
    ----------
    problems : sequence of Problem
    values : sequence of float
        One parameter value per problem.

    Returns
    -------
    list of (ndarray, ndarray)
        Per problem, the eigenvalues ``(n,)`` and the rounding of each ``(n,)``.
    """
    eps = np.finfo(float).eps
    q = [np.array([float(v)]) for v in values]
    mats = [_operator(p, qi, False)[0][0] for p, qi in zip(problems, q)]
    out = [None] * len(mats)
    by_size = {}
    for i, M in enumerate(mats):
        by_size.setdefault(M.shape, []).append(i)
    for idx in by_size.values():
        M = np.stack([mats[i] for i in idx])
        lam, V = np.linalg.eig(M)
        from_N = np.zeros(lam.shape, dtype=bool)
        norm_N = np.full(len(idx), np.nan)
        members = [(problems[i], q[i], slice(k, k + 1)) for k, i in enumerate(idx)]
        _near_singular(members, lam, V, None, forms=(from_N, norm_N))
        noise = np.repeat(eps * np.linalg.norm(M, axis=(1, 2))[:, None], lam.shape[1], axis=1)
        with np.errstate(over="ignore", invalid="ignore"):
            noise = np.where(from_N, eps * norm_N[:, None] * np.abs(lam) ** 2, noise)
        for k, i in enumerate(idx):
            out[i] = (lam[k], noise[k])
    return out


def _judge_all(requests):
    """Serve :class:`_Judge` requests of one or many problems with one :func:`_judge`
    call per shape (the cells of all of them side by side)."""
    out = [None] * len(requests)
    groups = {}
    for i, r in enumerate(requests):
        Wa, dla = r.args[5], r.args[7]
        groups.setdefault((Wa.shape[1:], dla is None), []).append(i)
    for idx in groups.values():
        if len(idx) == 1:
            out[idx[0]] = _judge(*requests[idx[0]].args)
            continue
        cols = list(zip(*(requests[i].args for i in idx)))
        args = [np.concatenate(c) if c[0] is not None else None for c in cols[1:]]
        perm, doubt, flip, sev = _judge(None, *args)
        start = 0
        for i in idx:
            c = requests[i].args[1].shape[0]
            sl = slice(start, start + c)
            start += c
            out[i] = (perm[sl], doubt[sl], flip[sl], sev[sl])
    return out


def _drive(gens):
    """Run continuations (generators of :class:`_Eval`/:class:`_Judge` requests) in
    lockstep: every round, the requests of all of them are served together."""
    results = [None] * len(gens)
    pending = {}

    def advance(i, value):
        g = gens[i]
        try:
            req = g.throw(value) if isinstance(value, BaseException) else g.send(value)
        except StopIteration as stop:
            results[i] = stop.value
            return
        pending[i] = req

    for i in range(len(gens)):
        advance(i, None)
    while pending:
        current = list(pending.items())
        pending.clear()
        ev = [(i, r) for i, r in current if isinstance(r, _Eval)]
        ju = [(i, r) for i, r in current if isinstance(r, _Judge)]
        if ev:
            for (i, _), res in zip(ev, _evaluate([r for _, r in ev])):
                advance(i, res)
        if ju:
            for (i, _), res in zip(ju, _judge_all([r for _, r in ju])):
                advance(i, res)
    return results


def _dlam_grid(lam, V, dM, real=True):
    """``dλ = diag(V⁻¹ M' V)`` for a batch, in real arithmetic (docs/theory.md T.119).

    For a real ``M`` LAPACK's real eigenvector basis ``V_R`` (the real vectors, and
    ``Re v, Im v`` of each conjugate pair, ``Im λ > 0`` first) is recovered from ``V``;
    with ``K = V_R⁻¹ M' V_R`` the derivative of a real eigenvalue is ``K_jj``, and that of
    the pair ``(j, j+1)`` is ``(K_jj + K_j+1,j+1)/2 + i (K_j,j+1 - K_j+1,j)/2``: one real
    inverse instead of a complex one (``real``: ``M`` is real).  NaN where ``V`` is
    singular (defective).
    """
    if not real or np.iscomplexobj(dM) or lam.shape[0] <= 16:  # few: fewer calls
        try:
            return np.einsum("kji,kij->kj", np.linalg.inv(V), dM @ V)
        except np.linalg.LinAlgError:
            return np.full(lam.shape, np.nan + 0j)
    neg = lam.imag < 0
    VR = np.where(neg[:, None, :], -V.imag, V.real)
    try:
        Ri = np.linalg.inv(VR)
    except np.linalg.LinAlgError:
        return np.full(lam.shape, np.nan + 0j)
    X = dM @ VR
    Kd = np.einsum("kji,kij->kj", Ri, X)
    dl = Kd.astype(complex)
    if lam.shape[1] > 1:
        up = np.einsum("kji,kij->kj", Ri[:, :-1], X[:, :, 1:])  # K[j, j+1]
        lo = np.einsum("kji,kij->kj", Ri[:, 1:], X[:, :, :-1])  # K[j+1, j]
        first = lam.imag[:, :-1] > 0
        pair = 0.5 * (Kd[:, :-1] + Kd[:, 1:]) + 0.5j * (up - lo)
        dl[:, :-1] = np.where(first, pair, dl[:, :-1])
        dl[:, 1:] = np.where(first, pair.conj(), dl[:, 1:])
    return dl


class _Points:
    """Evaluated values: eigenvalues, weighted unit eigenvectors, labels, sign det E."""

    def __init__(self, problem):
        self.problem = problem
        self.keep = np.asarray(problem.keep)
        groups = np.asarray(problem.groups)
        self.names = np.asarray(list(dict.fromkeys(problem.groups)), dtype=object)
        # group membership matrix (m, g): energies of all groups in one product
        self.G = (groups[:, None] == self.names[None, :]).astype(float)
        self.evaluations = 0
        # problems with this key share keep, transform and groups (batched together)
        T = problem.transform
        self.struct = (problem.keep, problem.groups, None if T is None else id(T))

    def weights_at(self, p):
        """The state weights ``(k, m)`` at values ``p``."""
        return np.asarray(self.problem.weights(p), dtype=float)

    def weighted(self, V, w):
        """Weighted unit vectors ``W`` (k, m, n) and label indices (k, n) of ``V``."""
        T = self.problem.transform
        X = V if T is None else T @ V
        W = X[:, self.keep, :] * w[:, :, None]
        a2 = W.real**2 + W.imag**2
        nrm = np.sqrt(a2.sum(axis=1, keepdims=True))
        W /= np.where(nrm > 0, nrm, 1.0)
        labels = np.argmax(np.swapaxes(a2, 1, 2) @ self.G, axis=-1)  # group index
        return W, labels


def _match(Wa, Wb, la, lb):
    """Which eigenpair at ``b`` continues each one at ``a``, for a batch of cells.

    The cost is ``1 - MAC`` plus half the relative eigenvalue distance; conjugate
    partners (opposite signs of ``Im λ``, both clearly complex) are kept apart.  Rows
    whose best match is not a permutation get a greedy one-to-one assignment (the cell
    is then in doubt).  Returns ``perm`` (c, n), the MAC of each matched pair (c, n) and
    whether the best match was a permutation (c,).
    """
    G = np.matmul(np.swapaxes(Wa.conj(), 1, 2), Wb)
    mac = G.real**2 + G.imag**2  # (c, n, n)
    sa, sb = np.abs(la), np.abs(lb)
    # clearly complex: |Im λ| > 2e-8 |λ|; +1 / -1 by the sign of Im λ, else 0
    ca = np.sign(la.imag) * (np.abs(la.imag) > 2e-8 * sa)
    cb = np.sign(lb.imag) * (np.abs(lb.imag) > 2e-8 * sb)
    cost = np.abs(la[:, :, None] - lb[:, None, :])
    cost /= sa[:, :, None] + sb[:, None, :] + 1e-300
    cost *= 0.5
    cost += 1.0 - mac
    np.add(cost, 10.0, out=cost, where=ca[:, :, None] * cb[:, None, :] < 0)
    perm = np.argmin(cost, axis=2)
    n = la.shape[1]
    ok = (np.sort(perm, axis=1) == np.arange(n)).all(axis=1)
    if not ok.all():
        perm[~ok] = greedy_assignment(cost[~ok])
    rows = np.arange(perm.shape[0])[:, None]
    return perm, mac[rows, np.arange(n)[None, :], perm], ok


def _judge(problem, pa, pb, la, lb, Wa, Wb, dla, dlb):
    """Continuability of a batch of cells (module notes).

    Returns ``perm`` (c, n), ``doubt`` (c,), ``flip`` (c, n) (indexed at ``a``) and the
    severity (c,): the number of sub-cells the test asks for.  A branch that does not
    cross is in doubt when the cubic (Hermite) model of its path, from the values and the
    closed-form derivatives ``dλ/dp`` at both ends, departs from the straight chord by
    more than ``1/NEAR_FACTOR`` of its distance from the boundary (a straight chord
    between two points on one side never crosses it); without derivatives, when it is
    closer to the boundary than :data:`NEAR_FACTOR` chordal steps.
    """
    perm, mac, ok = _match(Wa, Wb, la, lb)
    rows = np.arange(perm.shape[0])[:, None]
    lbm = lb[rows, perm]
    # the median |λ| of the two ends (2n values: the mean of the middle two)
    srt = np.sort(np.abs(np.concatenate([la, lb], axis=1)), axis=1)
    m = la.shape[1]
    s = ((srt[:, m - 1] + srt[:, m]) / 2)[:, None]
    s = np.where(s > 0, s, 1.0)
    za, zb = la / s, lbm / s
    chord = _chord(za, zb)
    ua, ub = unstable(la), unstable(lbm)
    flip = ua != ub
    neutral = (np.abs(la.real) <= NEUTRAL_TOL * np.abs(la)) & (
        np.abs(lbm.real) <= NEUTRAL_TOL * np.abs(lbm)
    )
    if dla is None:
        h = np.minimum(
            np.abs(za.real) / (1 + np.abs(za) ** 2), np.abs(zb.real) / (1 + np.abs(zb) ** 2)
        )
        near = ~flip & ~neutral & (h < NEAR_FACTOR * chord)
        need = 2.0 * near
    else:
        dlbm = dlb[rows, perm]
        w = (pb - pa)[:, None]
        ta, tb = dla * w / s, dlbm * w / s
        inv = (np.abs(za) > 1) & (np.abs(zb) > 1)  # near infinity: work in 1/z
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            ia, ib = 1 / za, 1 / zb
            a2, b2 = np.where(inv, ia, za), np.where(inv, ib, zb)
            ta2, tb2 = np.where(inv, -ta * ia**2, ta), np.where(inv, -tb * ib**2, tb)
            step = b2 - a2
            dev = np.maximum(np.abs(ta2 - step), np.abs(tb2 - step))
            dist = np.minimum(np.abs(a2.real), np.abs(b2.real))
            need = np.where(~flip & ~neutral, NEAR_FACTOR * dev / dist, 0.0)
            # a branch that changes sign once between the ends may change it three times
            # inside if its path bends away from the chord (through an exceptional point,
            # where a pair becomes real and one of them dips back): its tangents then
            # depart from the chord by more than FLIP_BEND chords
            bent = flip & (dev > FLIP_BEND * np.abs(step))
            need = np.where(bent, 2.0, need)
        need = np.where(np.isnan(need), 2.0, np.minimum(need, float(MAX_SPLIT)))
        near = need > 1
    # (the eigenvalues as a set vary continuously: an ambiguous eigenvector match only
    # matters where a branch is near the boundary or crosses it)
    ambiguous = ((mac.min(axis=1) < MAC_MIN) | ~ok) & (flip | near).any(axis=1)
    sev = np.maximum.reduce(
        [chord.max(axis=1) / CHORD_MAX, 2.0 * ambiguous, need.max(axis=1, initial=0.0)]
    )
    return perm, sev > 1, flip, sev


def _split(a, b, m):
    """``m - 1`` values dividing each ``[a, b]`` into ``m`` cells (geometric for a wide
    ratio), for arrays of cells: the values of all of them in order."""
    cell = np.repeat(np.arange(m.size), m - 1)
    first = np.cumsum(m - 1) - (m - 1)
    t = (np.arange(cell.size) - first[cell] + 1) / m[cell]
    a, b = a[cell], b[cell]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = b / a
        out = np.where((a > 0) & (b > 2 * a), a * r**t, a + (b - a) * t)
        return np.where((b < 0) & (a < 2 * b), -((-a) * r**t), out)


class _Store:
    """Values evaluated with their vectors kept: the ends of the grid cells in doubt or
    with a sign change (ids ``0 .. n_kept - 1``), then every value the subdivision adds.
    The arrays grow by doubling; ``p``, ``lam``, ``lab``, ``W``, ``dl`` are views."""

    def __init__(self, grid, lam_g, lab_g, kept, W0, dl0):
        if kept:
            gi = np.concatenate([g for g, _, _ in kept])
            gi, first = np.unique(gi, return_index=True)  # chunks share an end
            W = np.concatenate([w for _, w, _ in kept])[first]
            dl = None if dl0 is None else np.concatenate([d for *_, d in kept])[first]
        else:
            gi, W, dl = np.zeros(0, dtype=np.intp), W0[:0], None if dl0 is None else dl0[:0]
        self.grid_index, self.n_kept, self.k = gi, gi.size, grid.size
        self._a = [grid[gi], lam_g[gi], lab_g[gi], W, dl]
        self.size = gi.size

    p = property(lambda self: self._a[0][: self.size])
    lam = property(lambda self: self._a[1][: self.size])
    lab = property(lambda self: self._a[2][: self.size])
    W = property(lambda self: self._a[3][: self.size])
    dl = property(lambda self: None if self._a[4] is None else self._a[4][: self.size])

    def id_of(self, c):
        """Store ids of kept grid indices ``c``."""
        return np.searchsorted(self.grid_index, c)

    def add(self, p, lam, lab, W, dl):
        """Append values; their ids."""
        n, new = self.size, p.size
        for j, x in enumerate((p, lam, lab, W, dl)):
            arr = self._a[j]
            if arr is None:
                continue
            if n + new > arr.shape[0]:
                grown = np.empty((max(2 * arr.shape[0], n + new),) + arr.shape[1:], arr.dtype)
                grown[:n] = arr[:n]
                self._a[j] = arr = grown
            arr[n : n + new] = x
        self.size = n + new
        return np.arange(n, n + new)

    def point_of(self, ids):
        """Index of each id in the grid followed by the added values."""
        gi = self.grid_index[np.minimum(ids, self.n_kept - 1)]
        return np.where(ids < self.n_kept, gi, self.k + ids - self.n_kept)


class _Leaves:
    """The cells of the subdivision: store ids of their ends, depth, and their test
    (:func:`_judge`: permutation, sign changes, severity)."""

    def __init__(self, ia, ib, perm, flip, sev):
        self.ia, self.ib, self.perm, self.flip, self.sev = ia, ib, perm, flip, sev
        self.depth = np.zeros(ia.size, dtype=int)

    def split(self, todo, m, ids):
        """Replace the leaves ``todo`` by ``m`` sub-cells each, whose inner ends are the
        new ``ids`` in order; the ends of the new leaves (they come last)."""
        first = np.cumsum(m) - m
        inner = np.ones(int(m.sum()), dtype=bool)
        inner[first] = False  # a sub-cell's start is a new value except the first one's
        ia = np.empty(inner.size, dtype=np.intp)
        ia[first], ia[inner] = self.ia[todo], ids
        ib = np.empty_like(ia)
        last = first + m - 1
        inner[:] = True
        inner[last] = False
        ib[last], ib[inner] = self.ib[todo], ids
        keep = np.ones(self.ia.size, dtype=bool)
        keep[todo] = False
        self.n_new = ia.size
        self.ia, self.ib = np.concatenate([self.ia[keep], ia]), np.concatenate([self.ib[keep], ib])
        self.depth = np.concatenate([self.depth[keep], np.repeat(self.depth[todo] + 1, m)])
        pad = (ia.size,)
        self.perm = np.concatenate([self.perm[keep], np.empty(pad + self.perm.shape[1:], np.intp)])
        self.flip = np.concatenate([self.flip[keep], np.empty(pad + self.flip.shape[1:], bool)])
        self.sev = np.concatenate([self.sev[keep], np.empty(pad)])
        return ia, ib

    def set_new(self, perm, flip, sev):
        """The test of the leaves :meth:`split` added."""
        sl = slice(self.ia.size - self.n_new, None)
        self.perm[sl], self.flip[sl], self.sev[sl] = perm, flip, sev


# ============================================================================ engine
def continuation(problem, grid, *, xtol_rel=XTOL_REL, range_=None, stacklevel=2):
    """Continue the eigenvalues of ``problem`` over ``grid``; crossings and intervals.

    Parameters
    ----------
    problem : Problem
    grid : array_like
        Increasing starting values (at least 2): only a start, cells that are not
        continuable are subdivided (module notes).
    xtol_rel : float
        Relative tolerance of every crossing, in ``(0, 1)``.
    range_ : (float, float), optional
        Stored as :attr:`StabilityResult.U_range` (default the grid's ends).
    stacklevel : int
        Of the warnings, counted from the caller of this function.

    Returns
    -------
    StabilityResult
    """
    return continuation_many(
        [problem], [grid], xtol_rel=xtol_rel, ranges=[range_], stacklevel=stacklevel + 1
    )[0]


def continuation_many(problems, grids, *, xtol_rel=XTOL_REL, ranges=None, stacklevel=2):
    """:func:`continuation` of several problems at once, in lockstep.

    The continuations are independent (each gives exactly the result of
    :func:`continuation` alone); their evaluations and cell tests of one round are served
    together, one batched LAPACK call for all the problems whose matrices have the same
    size, so that many small problems (a parameter study) cost little more than their
    eigenvalues.

    Parameters
    ----------
    problems : sequence of Problem
    grids : sequence of array_like
        One starting grid per problem (or one shared by all).
    xtol_rel : float
        Relative tolerance of every crossing, in ``(0, 1)``.
    ranges : sequence of (float, float) or None, optional
        :attr:`StabilityResult.U_range` of each result (default the grids' ends).
    stacklevel : int
        Of the warnings, counted from the caller of this function.

    Returns
    -------
    list of StabilityResult
        In the order of ``problems``.
    """
    xtol_rel = check_xtol_rel(xtol_rel)
    problems = list(problems)
    grids = list(grids)
    if len(grids) == 1 and len(problems) != 1:
        grids = grids * len(problems)
    ranges = [None] * len(problems) if ranges is None else list(ranges)
    if len(grids) != len(problems) or len(ranges) != len(problems):
        raise ValueError(
            f"one grid and range per problem: {len(problems)} problems, {len(grids)} "
            f"grids, {len(ranges)} ranges"
        )
    checked = []
    for g in grids:
        g = np.array(g, dtype=float)
        if g.ndim != 1 or g.size < 2 or np.any(np.diff(g) <= 0):
            raise ValueError("grid must be a 1-D increasing array of at least 2 values")
        checked.append(g)
    # frames between a warning and this function's caller: the continuation's generator,
    # the driver's advance() and _drive(), and this function
    gens = [
        _continue(p, g, xtol_rel, r, stacklevel + 3) for p, g, r in zip(problems, checked, ranges)
    ]
    return _drive(gens)


def _continue(problem, grid, xtol_rel, range_, stacklevel):
    """The continuation of one problem, as a generator of requests to :func:`_drive`."""
    pts = _Points(problem)
    k = grid.size

    # ---------------------------------------------------------------- 1. grid scan
    # Only the ends of cells in doubt or with a sign change keep their vectors (memory
    # stays bounded for any grid): they become the first points of the store `S`.
    lam_parts, lab_parts, perm_parts, sev_parts, flip_parts = [], [], [], [], []
    kept = []  # (grid indices, W, dλ) of those ends, per chunk
    prev = None
    for s in range(0, k, CHUNK):
        q = grid[s : s + CHUNK]
        lam, V, W, lab, dl = yield _Eval(pts, q)
        if prev is not None:
            lam_c = np.concatenate([prev[0], lam])
            W_c = np.concatenate([prev[1], W])
            dl_c = None if dl is None else np.concatenate([prev[2], dl])
            off = s - 1
        else:
            lam_c, W_c, dl_c, off = lam, W, dl, s
        p_c = grid[off : s + q.size]
        perm, doubt, flip, sev = yield _Judge(
            problem,
            p_c[:-1],
            p_c[1:],
            lam_c[:-1],
            lam_c[1:],
            W_c[:-1],
            W_c[1:],
            None if dl_c is None else dl_c[:-1],
            None if dl_c is None else dl_c[1:],
        )
        c = np.nonzero(doubt | flip.any(axis=1))[0]
        if c.size:
            e = np.union1d(c, c + 1)
            kept.append((off + e, W_c[e], None if dl_c is None else dl_c[e]))
        lam_parts.append(lam)
        lab_parts.append(lab)
        perm_parts.append(perm)
        sev_parts.append(sev)
        flip_parts.append(flip)
        prev = (lam[-1:], W[-1:], None if dl is None else dl[-1:])
    cat = np.concatenate
    lam_g, lab_g = cat(lam_parts), cat(lab_parts)
    perm_g, sev_g, flip_g = cat(perm_parts), cat(sev_parts), cat(flip_parts)
    S = _Store(grid, lam_g, lab_g, kept, W, dl)

    # ---------------------------------------------------------------- 2. subdivision
    # The cells in doubt are leaves (store ids of their ends, depth, test); every round
    # splits the leaves still in doubt, evaluates only the new values and tests only the
    # new leaves.
    c = np.nonzero(sev_g > 1)[0]
    leaf = _Leaves(S.id_of(c), S.id_of(c + 1), perm_g[c], flip_g[c], sev_g[c])
    new_points, rounds, unresolved = 0, 0, None
    while True:
        a, b = S.p[leaf.ia], S.p[leaf.ib]
        todo = np.nonzero((leaf.sev > 1) & (b - a > xtol_rel * np.maximum(abs(a), abs(b))))[0]
        if not todo.size:
            break
        # a cell still in doubt after splits (a branch point, where the test is
        # scale-free) is split finer each time: 2, 2, 4, 8 ... sub-cells
        m = np.maximum(np.ceil(leaf.sev[todo]), 2)
        m = np.minimum(np.maximum(m, 2.0 ** leaf.depth[todo] // 2), MAX_SPLIT).astype(int)
        if rounds >= MAX_ROUNDS or new_points + int((m - 1).sum()) > MAX_NEW_POINTS:
            unresolved = a[todo].min(), b[todo].max(), todo.size
            break
        rounds += 1
        mids = _split(a[todo], b[todo], m)
        lam, V, W, lab, dl = yield _Eval(pts, mids)
        new_points += mids.size
        ids = S.add(mids, lam, lab, W, dl)
        # sub-cell j of leaf i runs from chain[j] to chain[j + 1], chain = [a, mids, b]
        ia, ib = leaf.split(todo, m, ids)
        perm, doubt, flip, sev = yield _Judge(
            problem,
            S.p[ia],
            S.p[ib],
            S.lam[ia],
            S.lam[ib],
            S.W[ia],
            S.W[ib],
            None if S.dl is None else S.dl[ia],
            None if S.dl is None else S.dl[ib],
        )
        leaf.set_new(perm, flip, sev)
    if unresolved:
        lo, hi, cnt = unresolved
        warnings.warn(
            f"{problem.label}: the eigenvalues in {cnt} cells between "
            f"{problem.parameter} = {lo:.6g} and {hi:.6g} could not be followed within the "
            f"bounds of the subdivision ({MAX_ROUNDS} rounds, {MAX_NEW_POINTS} values); "
            "the stability there is uncertain",
            UnresolvedCrossingWarning,
            stacklevel=stacklevel + 1,
        )

    # ---------------------------------------------------------------- 3. assemble
    # The leaves partition the cells in doubt, so the values in order are the grid and
    # the new values sorted together; each cell's permutation and sign changes come from
    # the grid scan or from its leaf.
    if new_points:
        values = cat([grid, S.p[S.n_kept :]])
        order = np.argsort(values, kind="stable")
        pos = np.empty(order.size, dtype=np.intp)
        pos[order] = np.arange(order.size)
        P = values[order]
        L = cat([lam_g, S.lam[S.n_kept :]])[order]
        LAB = cat([lab_g, S.lab[S.n_kept :]])[order]
        PERM = np.empty((P.size - 1, lam_g.shape[1]), dtype=np.intp)
        FLIP = np.zeros(PERM.shape, dtype=bool)
        keep_g = sev_g <= 1
        PERM[pos[: k - 1][keep_g]] = perm_g[keep_g]
        FLIP[pos[: k - 1][keep_g]] = flip_g[keep_g]
        at = pos[S.point_of(leaf.ia)]
        PERM[at], FLIP[at] = leaf.perm, leaf.flip
        sid = np.full(P.size, -1, dtype=np.intp)  # store id of each value (or -1)
        sid[pos[S.point_of(np.arange(S.p.size))]] = np.arange(S.p.size)
    else:
        P, L, LAB, PERM, FLIP = grid, lam_g, lab_g, perm_g.astype(np.intp), flip_g
        sid = np.full(k, -1, dtype=np.intp)
        sid[S.grid_index] = np.arange(S.n_kept)
    # crossing candidates: (cell, eigen index at its start, W and dλ at both ends)
    cand = []
    for cell, r in zip(*np.nonzero(FLIP)):
        ia, ib = sid[cell], sid[cell + 1]
        da, db = (None, None) if S.dl is None else (S.dl[ia], S.dl[ib])
        cand.append((cell, r, S.W[ia], S.W[ib], da, db))
    nb = L.shape[1]
    # compose the cell permutations: order[i] = PERM[i-1][order[i-1]], as an inclusive
    # scan of the composition (Hillis-Steele: log2 of the number of values in steps)
    order = np.empty((len(P), nb), dtype=np.intp)
    order[0] = np.lexsort((-L[0].imag, L[0].real))
    order[1:] = PERM[: len(P) - 1]
    d, flat = 1, order.reshape(-1)
    base = np.arange(len(P))[:, None] * nb  # row offsets into the flat array
    while d < len(P):
        order[d:] = flat[order[:-d] + base[d:]]
        d *= 2
    branch_of = np.empty_like(order)  # eigen index at point i -> column
    np.put_along_axis(branch_of, order, np.arange(nb)[None, :], 1)
    lam_t = np.take_along_axis(L, order, 1)
    lab_t = pts.names[np.take_along_axis(LAB, order, 1)]

    # ---------------------------------------------------------------- 4. crossings
    crossings = yield from _refine(
        problem, pts, P, L, LAB, PERM, branch_of, cand, xtol_rel, stacklevel
    )
    _warn_clusters(problem, crossings, stacklevel)
    count = unstable_count(L)
    intervals = yield from _intervals(pts, P, count, crossings, range_)
    start = []
    for j in np.nonzero(unstable(lam_t[0]))[0]:
        l0 = lam_t[0, j]
        if l0.imag < -1e-9 * (abs(l0) + 1):
            continue
        kind = "flutter" if abs(l0.imag) > 1e-9 * (abs(l0) + 1) else "divergence"
        start.append((kind, str(lab_t[0, j]), complex(l0)))
    rng = tuple(float(x) for x in (range_ or (grid[0], grid[-1])))
    return StabilityResult(
        problem.label,
        P,
        lam_t,
        lab_t,
        crossings,
        intervals,
        start,
        U_range=rng,
        parameter=problem.parameter,
        unit=problem.unit,
        state_names=tuple(problem.state_names),
        evaluations=pts.evaluations,
    )


def _warn_clusters(problem, crossings, stacklevel):
    """Warn where more than :data:`CLUSTER_MAX` sign changes fall within 1e-6 relative of
    each other: eigenvalues at the rounding of the eigenproblem (a model whose ``E`` and
    ``A`` are both close to singular there), not stability changes one can trust."""
    vals = [c.value for c in crossings]
    i = 0
    while i < len(vals):
        j = i
        while j + 1 < len(vals) and vals[j + 1] - vals[j] <= 1e-6 * abs(vals[j + 1]):
            j += 1
        if j - i + 1 > CLUSTER_MAX:
            warnings.warn(
                f"{problem.label}: {j - i + 1} sign changes of Re λ between "
                f"{problem.parameter} = {vals[i]:.9g} and {vals[j]:.9g}: the eigenvalues "
                "there are at the rounding of the eigenproblem; the stability there is "
                "uncertain",
                UnresolvedCrossingWarning,
                stacklevel=stacklevel + 1,
            )
        i = j + 1


def _normalise(v, w_keep, keep):
    """Unit eigenvector with its largest weighted component real and positive."""
    vk = v[keep]
    j = int(np.argmax(np.abs(vk * w_keep)))
    a = abs(vk[j])
    v = v * (a / vk[j]) if a > 0 else v.copy()
    return v / math.sqrt(float(np.vdot(v, v).real))


def _refine(problem, pts, P, L, LAB, PERM, branch_of, cand, xtol_rel, stacklevel):
    """Locate every candidate sign change (all together, one batch per iteration)."""
    items = []
    for cell, r, Wa, Wb, da, db in cand:
        la = L[cell, r]
        rb = PERM[cell, r]
        lb = L[cell + 1, rb]
        if la.imag < -1e-9 * (abs(la) + 1) and lb.imag < -1e-9 * (abs(lb) + 1):
            continue  # the conjugate of a branch handled with Im > 0
        big = abs(la) >= np.abs(L[cell]).max() * (1 - 1e-12) and abs(lb) >= np.abs(
            L[cell + 1]
        ).max() * (1 - 1e-12)
        real = abs(la.imag) <= 1e-9 * (abs(la) + 1) and abs(lb.imag) <= 1e-9 * (abs(lb) + 1)
        singular = False
        if big and real:  # a real eigenvalue through infinity where det E changes sign
            sa, sb = np.linalg.slogdet(problem.matrices(np.array([P[cell], P[cell + 1]]))[0])[0]
            singular = sa != sb
        items.append(
            dict(
                a=P[cell],
                b=P[cell + 1],
                a0=P[cell],
                b0=P[cell + 1],
                fa=None,
                fb=None,
                la=la,
                lb=lb,
                Wa=Wa[:, r],
                Wb=Wb[:, rb],
                singular=singular,
                da=None if da is None else da[r].real,
                db=None if db is None else db[rb].real,
                direction=1 if unstable(lb) else -1,
                branch=int(branch_of[cell, r]),
                label=str(pts.names[LAB[cell, r]]),
                x=None,
                lam=None,
                v=None,
                done=False,
                side=0,
            )
        )
    if not items:
        return []
    for it in items:
        if it["singular"]:
            it["fa"], it["fb"] = None, None
        else:
            # f = Re λ; where that has one sign at both ends (an end within NEUTRAL_TOL of
            # the axis), f = Re λ - NEUTRAL_TOL |λ|, the test of `unstable` itself
            it["shift"] = (it["la"].real > 0) == (it["lb"].real > 0)
            it["fa"], it["fb"] = _f(it["la"], it["shift"]), _f(it["lb"], it["shift"])
    # singular: values of det E at the ends
    sing = [it for it in items if it["singular"]]
    if sing:
        ends = np.array([[it["a"], it["b"]] for it in sing]).ravel()
        E = problem.matrices(ends)[0]
        sgn, logd = np.linalg.slogdet(E)
        for i, it in enumerate(sing):
            ref = 0.5 * (logd[2 * i] + logd[2 * i + 1])
            it["ref"] = ref
            it["fa"] = sgn[2 * i] * math.exp(logd[2 * i] - ref)
            it["fb"] = sgn[2 * i + 1] * math.exp(logd[2 * i + 1] - ref)
    for it in items:  # first step: root of the Hermite cubic, else regula falsi
        a, b, fa, fb = it["a"], it["b"], it["fa"], it["fb"]
        it["next"] = a - fa * (b - a) / (fb - fa)
        if not it["singular"] and it["da"] is not None:
            root = _hermite_root(a, b, fa, fb, it["da"], it["db"])
            if root is not None:
                it["next"], it["K"] = root
    for _ in range(MAX_ITERATIONS):
        live = [it for it in items if not it["done"]]
        if not live:
            break
        x = np.array([it["next"] for it in live])
        yield from _evaluate_safely(problem, pts, live, x, xtol_rel)
        for it in live:
            _step(it, xtol_rel)
    for it in items:
        if it["singular"] and it["done"] and problem.derivative is not None:
            it["x"] = _polish_singular(problem, it["x"], it["a0"], it["b0"])
    out = []
    for it in items:
        if not it["done"]:
            warnings.warn(
                f"{problem.label}: the crossing between {problem.parameter} = "
                f"{it['a']:.6g} and {it['b']:.6g} was not located to xtol_rel={xtol_rel:g} "
                f"in {MAX_ITERATIONS} iterations",
                UnresolvedCrossingWarning,
                stacklevel=stacklevel + 2,
            )
        if it["singular"]:
            out.append(
                Crossing(
                    float(it["x"]),
                    "singular",
                    it["direction"],
                    0.0,
                    it["label"],
                    complex(np.inf),
                    it["branch"],
                    bool(it["done"]),
                    it["v"],
                    problem.parameter,
                    problem.unit,
                )
            )
            continue
        lam0 = complex(it["lam"])
        flutter = abs(lam0.imag) > 1e-6 * max(abs(lam0), 1.0)
        out.append(
            Crossing(
                float(it["x"]),
                "flutter" if flutter else "divergence",
                it["direction"],
                float(abs(lam0.imag)) if flutter else 0.0,
                it["mode"],
                lam0 if flutter else complex(lam0.real),
                it["branch"],
                bool(it["done"]),
                it["v"],
                problem.parameter,
                problem.unit,
            )
        )
    out.sort(key=lambda c: c.value)
    # the two halves of a conjugate pair found from two branches in one cell: keep one
    dedup = []
    for c in out:
        if dedup and (
            abs(c.value - dedup[-1].value) <= 4 * xtol_rel * abs(c.value)
            and c.kind == dedup[-1].kind == "flutter"
            and abs(c.eigenvalue - dedup[-1].eigenvalue.conjugate())
            <= 1e-6 * (abs(c.eigenvalue) + 1)
        ):
            continue
        dedup.append(c)
    return dedup


def _polish_singular(problem, x, a, b):
    """A root of ``det E`` located to rounding: Newton on ``det E`` alone.

    The step is ``-1/tr(E⁻¹ E')`` (``d det E/dp = det E tr(E⁻¹E')``); no eigenvalues are
    needed, so the few steps cost microseconds.  The located value is kept if a step
    leaves the bracket ``[a, b]`` or does not converge.
    """
    y = x
    for _ in range(8):
        q = np.array([y])
        E, dE = problem.matrices(q)[0][0], problem.derivative(q)[0][0]
        try:
            t = float(np.trace(np.linalg.solve(E, dE)))
        except np.linalg.LinAlgError:  # exactly singular: the root itself
            return y
        if not (math.isfinite(t) and t != 0):
            return x
        yn = y - 1.0 / t
        if not a <= yn <= b:
            return x
        if abs(yn - y) <= 4 * np.finfo(float).eps * abs(y):
            return yn
        y = yn
    return x


def _evaluate_safely(problem, pts, live, x, xtol_rel):
    """:func:`_evaluate_iterates`, stepping off values where the model is undefined.

    A linearized model may have no equilibrium exactly at its static divergence; an
    iterate that lands there is moved by half the tolerance into the bracket.
    """
    try:
        return (yield from _evaluate_iterates(problem, pts, live, x))
    except ValueError:
        if len(live) > 1:
            for it, xi in zip(live, x):
                yield from _evaluate_safely(problem, pts, [it], np.array([xi]), xtol_rel)
            return None
        it, xi = live[0], float(x[0])
        for j in range(1, 4):
            nudged = xi - 0.5**j * xtol_rel * abs(xi) * (1 if xi > it["a"] else -1)
            try:
                return (yield from _evaluate_iterates(problem, pts, live, np.array([nudged])))
            except ValueError:
                continue
        raise


def _evaluate_iterates(problem, pts, live, x):
    """Eigenpairs at the iterates; select each item's branch; ``f`` and ``df/dp``."""
    asked = x.copy()  # det E = 0 exactly: the eigenpairs are taken just beside it
    lam, V, W, lab, dl = yield _Eval(pts, x, True)
    if any(it["singular"] for it in live):
        E0 = problem.matrices(asked)[0]
        der = problem.derivative(x) if problem.derivative is not None else None
        E = E0 if np.array_equal(asked, x) else problem.matrices(x)[0]
    for i, it in enumerate(live):
        if it["singular"]:
            s, ld = np.linalg.slogdet(E0[i])
            it["f"] = s * math.exp(ld - it["ref"]) if s != 0 else 0.0
            x[i] = asked[i]
            j = int(np.argmax(np.abs(lam[i])))
            it["lam_x"], it["j"] = lam[i, j], j
            it["df"] = None
            if der is not None:  # d det E/dp = det E tr(E⁻¹ E')
                try:
                    it["df"] = it["f"] * np.trace(np.linalg.solve(E[i], der[0][i]))
                except np.linalg.LinAlgError:
                    pass
        else:
            t = (x[i] - it["a"]) / (it["b"] - it["a"])
            pred = it["la"] + t * (it["lb"] - it["la"])
            Wi = W[i]
            mac = (
                np.abs(it["Wa"].conj() @ Wi) ** 2 * (1 - t) + np.abs(it["Wb"].conj() @ Wi) ** 2 * t
            )
            scale = abs(it["la"]) + abs(it["lb"]) + 1e-300
            cost = (1 - mac) + np.abs(lam[i] - pred) / scale
            if it["la"].imag > 0 or it["lb"].imag > 0:
                cost = cost + 10.0 * (lam[i].imag < -1e-12 * np.abs(lam[i]))
            j = int(np.argmin(cost))
            it["lam_x"], it["j"] = lam[i, j], j
            it["f"] = _f(lam[i, j], it["shift"])
            it["df"] = None
            if dl is not None and np.isfinite(dl[i, j]):
                it["df"] = float(dl[i, j].real)
                it["dlam_x"] = complex(dl[i, j])
        it["x_now"] = x[i]
        it["lab_x"] = str(pts.names[lab[i, it["j"]]])
    w = np.asarray(problem.weights(x), dtype=float)
    for i, it in enumerate(live):  # the critical eigenvector, normalised
        vfull = V[i][:, it["j"]]
        if problem.transform is not None:
            vfull = problem.transform @ vfull
        it["v_x"] = _normalise(vfull, w[i], pts.keep)


def _hermite_root(a, b, fa, fb, da, db):
    """The root in ``(a, b)`` of the cubic with values ``fa, fb`` and slopes ``da, db``.

    ``fa`` and ``fb`` have opposite signs; a safeguarded Newton iteration on the cubic
    (a few scalar steps, no evaluation of the problem).  Returns ``(root, K)`` with ``K``
    the cubic's ``|f''/(2f')|`` there, or None if the slopes are not finite.
    """
    if not (math.isfinite(da) and math.isfinite(db)):
        return None
    h = b - a
    ma, mb = da * h, db * h
    c0, c1 = fa, ma  # p(t) = c0 + c1 t + c2 t² + c3 t³ on t in [0, 1]
    c2 = 3 * (fb - fa) - 2 * ma - mb
    c3 = 2 * (fa - fb) + ma + mb
    lo, hi = 0.0, 1.0
    t = fa / (fa - fb)
    for _ in range(30):
        p = c0 + t * (c1 + t * (c2 + t * c3))
        if p == 0:
            break
        if (p > 0) == (fa > 0):
            lo = t
        else:
            hi = t
        dp = c1 + t * (2 * c2 + 3 * t * c3)
        tn = t - p / dp if dp != 0 else 0.5 * (lo + hi)
        if not lo < tn < hi:
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= 1e-15:
            t = tn
            break
        t = tn
    if not 0.0 < t < 1.0:
        return None
    # curvature of the cubic at the root, f''/(2 f') in units of 1/p: a Newton step s
    # from near the root leaves an error of about K s² (quadratic convergence)
    d1 = c1 + t * (2 * c2 + 3 * t * c3)
    K = abs((2 * c2 + 6 * t * c3) / (2 * d1 * h)) if d1 != 0 else math.inf
    return a + t * h, K


def _f(lam, shift):
    """``Re λ``, or ``Re λ - NEUTRAL_TOL |λ|`` (positive exactly where :func:`unstable` is)."""
    return lam.real - NEUTRAL_TOL * abs(lam) if shift else lam.real


def _step(it, xtol_rel):
    """One safeguarded Newton (or Illinois) step on the bracket of ``it``."""
    x, f = it["x_now"], it["f"]
    a, b, fa, fb = it["a"], it["b"], it["fa"], it["fb"]
    tol = xtol_rel * max(abs(x), 1e-300)
    if it["x"] is None or a <= x <= b:
        it["x"], it["lam"], it["v"], it["mode"] = x, it["lam_x"], it["v_x"], it["lab_x"]
    if not (a < x < b and np.isfinite(f)):  # moved off the bracket or undefined: bisect
        if b - a <= 2 * tol:
            it["done"] = True
        it["next"] = 0.5 * (a + b)
        return
    if f == 0:
        it["done"] = True
        return
    if (f > 0) == (fa > 0):
        it["a"], it["fa"] = x, f
        if it["side"] == -1:
            it["fb"] = fb / 2  # Illinois
        it["side"] = -1
    else:
        it["b"], it["fb"] = x, f
        if it["side"] == 1:
            it["fa"] = fa / 2
        it["side"] = 1
    a, b, fa, fb = it["a"], it["b"], it["fa"], it["fb"]
    if b - a <= 2 * tol:
        it["done"] = True
        return
    nxt = None
    df = it.get("df")
    if df is not None and df != 0 and np.isfinite(df):
        cand = x - f / df
        margin = 0.01 * (b - a)
        # inside the bracket, away from its ends or a small step from the iterate
        # (which is now one of the ends): the Newton step
        if (a < cand < b and (a + margin < cand < b - margin or abs(cand - x) <= margin)) or (
            abs(cand - x) <= tol
        ):
            nxt = cand
            step, prev = cand - x, it.get("s_prev")
            # error after this step ≈ K step² (T.120; K from the cubic and from the ratio
            # of the last two steps, the larger): accept it without another evaluation
            K = max(it.get("K") or 0.0, abs(step) / prev**2 if prev else 0.0)
            it["s_prev"] = step
            if K > 0 and NEWTON_SAFETY * K * step**2 <= tol and "dlam_x" in it:
                it["x"], it["done"] = cand, True
                it["lam"] = it["lam_x"] + it["dlam_x"] * step
                return
    if nxt is None:
        nxt = a - fa * (b - a) / (fb - fa)
        if not (a < nxt < b):
            nxt = 0.5 * (a + b)
    if abs(nxt - x) <= tol:
        it["done"] = True
        return
    it["next"] = nxt


def _intervals(pts, P, count, crossings, range_):
    """Stable intervals between consecutive crossings (count from the evaluated values)."""
    lo_end, hi_end = range_ or (P[0], P[-1])
    edges = [float(P[0])] + [c.value for c in crossings] + [float(P[-1])]
    ends = [None] + list(crossings) + [None]
    stable = np.zeros(len(edges) - 1, dtype=bool)
    missing = []
    cuts = np.searchsorted(P, edges, side="right"), np.searchsorted(P, edges, side="left")
    last = len(edges) - 2
    for s in range(len(edges) - 1):
        # a value strictly inside the segment tells its count (the first segment also
        # owns the first value, the last one the last value): the middle one of them
        i0, i1 = int(cuts[0][s]), int(cuts[1][s + 1])
        if s == 0 and count.size:
            i0 = 0
        if s == last:
            i1 = len(P)
        if i1 > i0:
            stable[s] = count[i0 + (i1 - i0) // 2] == 0
        else:
            missing.append(s)
    if missing:
        mids = np.array([0.5 * (edges[s] + edges[s + 1]) for s in missing])
        lam = (yield _Eval(pts, mids, False))[0]
        for s, cnt in zip(missing, unstable_count(lam)):
            stable[s] = cnt == 0
    out = []
    i = 0
    while i < len(stable):
        if not stable[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(stable) and stable[j + 1]:
            j += 1
        out.append(StableInterval(edges[i], edges[j + 1], ends[i], ends[j + 1]))
        i = j + 1
    return out
