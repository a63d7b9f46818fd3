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

The package, by role
--------------------
:mod:`.problem` the continued :class:`Problem`, the constants and argument checks;
:mod:`.results` the crossings, intervals and the result with their queries;
:mod:`.eigen` the batched eigenpairs, their slopes and the inverse form where ``E`` is
close to singular; :mod:`.cells` the cell test and the matching; :mod:`.refine` the
location of the crossings; :mod:`.driver` :func:`continuation`, :func:`continuation_many`
and the four phases of one continuation.
"""

from __future__ import annotations

from .driver import continuation, continuation_many
from .eigen import eigenvalues_with_rounding
from .problem import (
    CHORD_MAX,
    CHUNK,
    CLUSTER_MAX,
    DEFAULT_N,
    FAR_OUT_RATIO,
    FLIP_BEND,
    MAC_MIN,
    MAX_ITERATIONS,
    MAX_NEW_POINTS,
    MAX_ROUNDS,
    MAX_SPLIT,
    NEAR_FACTOR,
    NEUTRAL_TOL,
    NEWTON_SAFETY,
    XTOL_REL,
    Problem,
    check_grid_size,
    check_xtol_rel,
    unstable,
    unstable_count,
)
from .results import (
    ContinuationResult,
    Crossing,
    LimitQueries,
    StableInterval,
    first_crossing,
    lower_limit,
    unit_key,
    upper_limit,
)

__all__ = [
    "Problem",
    "Crossing",
    "StableInterval",
    "ContinuationResult",
    "LimitQueries",
    "unit_key",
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

# the engine's internals that tests and benchmarks reach for, under their former names
from .cells import _judge, _match  # noqa: E402, F401
from .eigen import _dlam_grid, _Eval, _evaluate, _Points  # noqa: E402, F401
from .refine import _hermite_root  # noqa: E402, F401
