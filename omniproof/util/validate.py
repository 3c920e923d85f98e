"""Input validation shared by every public helper.

Every check raises :class:`ValueError` whose message names the parameter, the value it got and the
allowed range, so that a user (or the CLI, which prints it as one line) knows what to change.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "check_positive",
    "check_open_interval",
    "check_finite_array",
    "check_choice",
    "check_arrays",
    "check_int",
]


def _as_float(name: str, value: Any) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number; got {value!r}") from None
    return out


def check_positive(name: str, value: Any) -> float:
    """Return ``value`` as a float if it is finite and > 0, else raise ValueError."""
    out = _as_float(name, value)
    if not (math.isfinite(out) and out > 0.0):
        raise ValueError(f"{name} must be finite and > 0 (allowed range: 0 < {name} < inf); got {value!r}")
    return out


def check_open_interval(name: str, value: Any, lo: float, hi: float) -> float:
    """Return ``value`` as a float if ``lo < value < hi``, else raise ValueError."""
    out = _as_float(name, value)
    if not (math.isfinite(out) and lo < out < hi):
        raise ValueError(f"{name} must satisfy {lo:g} < {name} < {hi:g}; got {value!r}")
    return out


def check_finite_array(name: str, value: Any, *, allow_empty: bool = False) -> np.ndarray:
    """Return ``value`` as a float array if every entry is finite (and it is non-empty)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of real numbers; got {value!r}") from None
    if arr.size == 0 and not allow_empty:
        raise ValueError(f"{name} must not be empty (allowed: at least one finite value); got an empty array")
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].ravel()[0]
        raise ValueError(f"{name} must be finite (allowed range: -inf < {name} < inf); got {float(bad)!r}")
    return arr


def check_choice(name: str, value: Any, choices: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``choices``, else raise ValueError."""
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, choices))}; got {value!r}")
    return value


def check_arrays(**named: Any) -> list[np.ndarray]:
    """Check each named value is a non-empty finite array and that all broadcast together.

    Returns the arrays broadcast to their common shape (read-only views), in the order given.
    """
    arrays = {name: check_finite_array(name, value) for name, value in named.items()}
    try:
        return list(np.broadcast_arrays(*arrays.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {v.shape}" for k, v in arrays.items())
        raise ValueError(f"{', '.join(arrays)} must have broadcastable shapes; got {shapes}") from None


def check_int(name: str, value: Any, lo: int) -> int:
    """Return ``value`` as an int if it is an integer (not a bool) with ``value >= lo``, else raise ValueError."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lo:
        raise ValueError(f"{name} must be an integer >= {lo} (allowed range: {lo} <= {name}); got {value!r}")
    return int(value)
