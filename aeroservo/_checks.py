"""Argument checks shared by the parameter dataclasses.

A value of the wrong *kind* (a string, ``None``, a complex or boolean number, an object
numpy cannot read as real numbers) raises :class:`TypeError`; a real number out of range
(NaN, infinite, negative, outside an interval) raises :class:`ValueError`.  Both name the
parameter, the value and what is allowed, so that bad input never reaches numpy as a NaN or
a cryptic traceback.

A plain ``float`` (or ``numpy.float64``), the common case of every dataclass field, takes a
fast path with :mod:`math` instead of numpy: the same checks, messages and return values,
at a tenth of the cost (models are built by the hundred in a sweep).
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = [
    "check_real",
    "check_finite",
    "check_scalar",
    "check_positive",
    "check_nonnegative",
    "check_in_open_interval",
    "check_int",
    "check_speed_range",
    "as_speeds",
]


#: The types of the fast path (module notes): one real number, no numpy call needed.
_FLOATS = (float, np.float64)


def _kind(value) -> str:
    return type(value).__name__


def check_real(name, value):
    """``value`` as a float array; :class:`TypeError` unless it is real numbers.

    Rejects strings, bytes, ``None``, booleans, complex numbers and anything numpy does
    not read as an array of real numbers (integers and floats, scalars or arrays, pass).
    """
    if value is None or isinstance(value, (str, bytes, bool, np.bool_)):
        raise TypeError(f"{name} must be a real number, got {value!r} ({_kind(value)})")
    if isinstance(value, numbers.Number) and not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {value!r} ({_kind(value)})")
    try:
        raw = np.asarray(value)
    except Exception:
        raise TypeError(f"{name} must be a real number, got {value!r} ({_kind(value)})") from None
    if raw.dtype.kind not in "iuf":
        if raw.dtype.kind == "O":
            try:
                return np.asarray(value, dtype=float)
            except (TypeError, ValueError):
                pass
        raise TypeError(
            f"{name} must be a real number (or an array of them), got {value!r} "
            f"({_kind(value)} of {raw.dtype})"
        )
    return raw.astype(float)


def _finite(name, value):
    if type(value) in _FLOATS:
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
        return value
    arr = check_real(name, value)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return arr


def check_finite(name, value):
    """Raise unless ``value`` (scalar or array) is real (TypeError) and finite (ValueError)."""
    _finite(name, value)
    return value


def check_scalar(name, value):
    """``value`` as a finite ``float``: TypeError unless one real number, ValueError if
    NaN or infinite."""
    if type(value) in _FLOATS:
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
        return float(value)
    arr = check_real(name, value)
    if arr.ndim != 0 and arr.size != 1:
        raise TypeError(f"{name} must be one real number, got {value!r} (shape {arr.shape})")
    if arr.ndim != 0:
        raise TypeError(f"{name} must be one real number, not an array, got {value!r}")
    if not math.isfinite(float(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return float(arr)


def check_positive(name, value):
    """Raise unless ``value`` is a finite number > 0."""
    arr = _finite(name, value)
    ok = arr > 0 if type(arr) in _FLOATS else np.all(arr > 0)
    if not ok:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return value


def check_nonnegative(name, value):
    """Raise unless ``value`` is a finite number >= 0."""
    arr = _finite(name, value)
    ok = arr >= 0 if type(arr) in _FLOATS else np.all(arr >= 0)
    if not ok:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return value


def check_in_open_interval(name, value, lo, hi, what):
    """Raise unless ``lo < value < hi``; ``what`` describes the interval to the user."""
    arr = _finite(name, value)
    if type(arr) in _FLOATS and type(lo) in _FLOATS and type(hi) in _FLOATS:
        inside = lo < arr < hi
    else:
        inside = np.all((lo < arr) & (arr < hi))
    if not inside:
        raise ValueError(f"{name}={value!r} must lie inside {what}: {lo} < {name} < {hi}")
    return value


def check_int(name, value, minimum=None):
    """``value`` as an ``int``: TypeError unless integral, ValueError below ``minimum``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, float)):
        raise TypeError(f"{name} must be an integer, got {value!r} ({_kind(value)})")
    if isinstance(value, float) and not (math.isfinite(value) and value == int(value)):
        raise ValueError(f"{name}={value!r} must be a whole number")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ValueError(f"{name}={value!r} must be an integer >= {minimum}")
    return value


def check_speed(value, name="U"):
    """One flow speed [m/s] as a float: TypeError unless a real number, ValueError unless
    finite and > 0 (the message names ``name``)."""
    return float(check_positive(name, check_scalar(name, value)))


def check_speed_range(U_min, U_max, name="speed range"):
    """Raise unless ``0 < U_min < U_max`` (finite), the flow speeds of a sweep in m/s."""
    for n, v in (("U_min", U_min), ("U_max", U_max)):
        check_finite(n, v)
    if not (U_min > 0 and U_max > U_min and math.isfinite(U_max)):
        raise ValueError(
            f"{name} ({U_min!r}, {U_max!r}) m/s is empty or invalid: need 0 < U_min < U_max"
        )
    return float(U_min), float(U_max)


def as_speeds(U):
    """Flow speeds as a 1-D float array; raise unless every one is finite and > 0 m/s."""
    if type(U) is np.ndarray and U.dtype == np.float64 and U.ndim == 1:
        U = U.astype(float)  # the engine's arrays: a copy, as check_real makes
    else:
        U = np.atleast_1d(check_real("flow speeds U0", U))
    if U.ndim != 1 or not np.all(np.isfinite(U)) or np.any(U <= 0):
        raise ValueError(f"flow speeds U0 must be finite and > 0 m/s, got {U!r}")
    return U
