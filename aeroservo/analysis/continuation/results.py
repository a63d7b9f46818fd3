"""Results of a continuation and their queries (docs/theory.md §5)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..._io import ResultMixin
from .problem import unstable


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
        from ...plotting import plot_stability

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
