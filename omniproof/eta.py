"""The shaping functions eta_1, eta_2, eta_3 of Sec. 3.2 (used in eq. 15).

The paper states only three properties of eta: ``eta(x) in [0, 1]`` for ``x in [0, inf)``,
eta non-decreasing, and ``eta(0) = 0``, ``eta(inf) = 1``.  It never says which eta its simulation
used.  omniproof ships three admissible choices and checks any user-supplied one against the stated
properties.  Two further properties matter for the gains (claims ``sec3.2-gains-positive`` and
``sec3.1-convergence-time-varying``): ``eta(x) > 0`` for ``x > 0`` (else a gain is zero on a whole
interval of errors) and ``eta(x) < 1`` for finite ``x`` (else a point of the construction can reach
the boundary, and the next gain can vanish).  :func:`check_eta` reports them as ``strict``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["ETAS", "EtaCheck", "check_eta", "get_eta", "eta_tanh", "eta_rational", "eta_exp"]

EtaFunction = Callable[[np.ndarray], np.ndarray]


def eta_tanh(x: np.ndarray) -> np.ndarray:
    """``eta(x) = tanh(x)``."""
    return np.tanh(x)


def eta_rational(x: np.ndarray) -> np.ndarray:
    """``eta(x) = x / (1 + x)``."""
    return x / (1.0 + x)


def eta_exp(x: np.ndarray) -> np.ndarray:
    """``eta(x) = 1 - exp(-x)``."""
    return -np.expm1(-x)


#: Admissible eta functions by name (all satisfy the paper's properties, and the strict ones).
ETAS: dict[str, EtaFunction] = {"tanh": eta_tanh, "rational": eta_rational, "exp": eta_exp}

# Sample grid for checking a user-supplied eta: dense near 0, out to 1e8 for eta(inf) = 1.
_GRID = np.concatenate([[0.0], np.logspace(-9, 8, 4000)])


@dataclass(frozen=True)
class EtaCheck:
    """Sampled check of an eta function against the properties of Sec. 3.2.

    ``paper`` is True when the paper's three stated properties hold on the grid; ``strict`` when,
    in addition, ``0 < eta(x) < 1`` for every sampled ``x > 0``.  This is sampling evidence on a
    fixed grid of 4001 points in [0, 1e8], not a proof.
    """

    name: str
    paper: bool
    strict: bool
    problems: tuple[str, ...]


def check_eta(eta: EtaFunction, name: str = "eta") -> EtaCheck:
    """Check ``eta`` on a grid against the paper's properties (and the strict ones)."""
    with np.errstate(all="ignore"):
        try:
            y = np.asarray(eta(_GRID.copy()), dtype=float)
        except Exception as exc:  # noqa: BLE001 - a user function may raise anything
            return EtaCheck(name, False, False, (f"{name} raised {type(exc).__name__}: {exc}",))
    problems: list[str] = []
    if y.shape != _GRID.shape:
        return EtaCheck(name, False, False, (f"{name} must be elementwise; returned shape {y.shape}",))
    if not np.all(np.isfinite(y)):
        problems.append(f"{name}(x) is not finite at x = {_GRID[~np.isfinite(y)][0]:.3g}")
    else:
        if np.any((y < 0) | (y > 1)):
            j = int(np.argmax((y < 0) | (y > 1)))
            problems.append(f"{name}(x) must lie in [0, 1]; {name}({_GRID[j]:.3g}) = {y[j]:.6g}")
        if np.any(np.diff(y) < -1e-12):
            j = int(np.argmax(np.diff(y) < -1e-12))
            problems.append(f"{name} must be non-decreasing; it falls after x = {_GRID[j]:.3g}")
        if y[0] != 0.0:
            problems.append(f"{name}(0) must be 0; got {y[0]:.6g}")
        if abs(y[-1] - 1.0) > 1e-6:
            problems.append(f"{name}(inf) must be 1; {name}(1e8) = {y[-1]:.6g}")
    paper = not problems
    strict = paper and bool(np.all(y[1:] > 0) and np.all(y[1:-1] < 1))
    return EtaCheck(name, paper, strict, tuple(problems))


def get_eta(eta: str | EtaFunction, name: str = "eta") -> EtaFunction:
    """Resolve ``eta`` (a name in :data:`ETAS` or a callable) and check the paper's properties.

    Raises
    ------
    ValueError
        When the name is unknown or the function breaks a property the paper states.
    """
    if isinstance(eta, str):
        if eta not in ETAS:
            raise ValueError(f"{name} must be one of {', '.join(map(repr, ETAS))} or a callable; got {eta!r}")
        return ETAS[eta]
    if not callable(eta):
        raise ValueError(f"{name} must be a name ({', '.join(ETAS)}) or a callable; got {eta!r}")
    res = check_eta(eta, name)
    if not res.paper:
        raise ValueError(f"{name} breaks the properties of Sec. 3.2: " + "; ".join(res.problems))
    return eta
