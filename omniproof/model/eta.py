"""The shaping functions eta_1, eta_2, eta_3 of Sec. 3.2 (used in eq. 15).

The paper states only three properties of eta: ``eta(x) in [0, 1]`` for ``x in [0, inf)``,
eta non-decreasing, and ``eta(0) = 0``, ``eta(inf) = 1``.  It never says which eta its simulation
used.  omniproof ships three admissible choices (:data:`ETAS`) and checks any user-supplied one
against the stated properties.

Two further properties matter for the gains (claims ``sec3.2-gains-positive`` and
``sec3.2-eta-properties``): ``eta(x) > 0`` for ``x > 0`` (else every gain is zero on a whole box of
errors) and ``eta(x) < 1`` for finite ``x`` (else a point of the construction can reach the
boundary, and the next gain can vanish).  :func:`check_eta` reports them as ``strict``.
:data:`NONSTRICT_ETAS` holds two functions that satisfy the paper's properties but not the strict
ones; they are the counterexamples of those claims.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = [
    "ETAS",
    "NONSTRICT_ETAS",
    "EtaCheck",
    "EtaFunction",
    "check_eta",
    "get_eta",
    "eta_tanh",
    "eta_rational",
    "eta_exp",
    "eta_clip",
    "eta_step",
    "EtaPerRobot",
    "resolve_eta",
]

EtaFunction = Callable[[np.ndarray], np.ndarray]


def eta_tanh(x: np.ndarray) -> np.ndarray:
    """``eta(x) = tanh(x)`` (strict: ``0 < eta(x) < 1`` for ``0 < x < inf``)."""
    return np.tanh(x)


def eta_rational(x: np.ndarray) -> np.ndarray:
    """``eta(x) = x / (1 + x)`` (strict)."""
    return x / (1.0 + x)


def eta_exp(x: np.ndarray) -> np.ndarray:
    """``eta(x) = 1 - exp(-x)`` (strict)."""
    return -np.expm1(-x)


def eta_clip(x: np.ndarray) -> np.ndarray:
    """``eta(x) = min(x, 1)``: satisfies the paper's three properties but reaches 1 at ``x = 1``."""
    return np.minimum(x, 1.0)


def eta_step(x: np.ndarray) -> np.ndarray:
    """``eta(x) = max(0, tanh(x - 1))``: satisfies the paper's three properties but is 0 on [0, 1]."""
    return np.maximum(0.0, np.tanh(np.asarray(x, dtype=float) - 1.0))


#: Admissible eta functions by name (all satisfy the paper's properties, and the strict ones).
ETAS: dict[str, EtaFunction] = {"tanh": eta_tanh, "rational": eta_rational, "exp": eta_exp}

#: Functions with the paper's three properties that break the strict ones (counterexamples).
NONSTRICT_ETAS: dict[str, EtaFunction] = {"clip": eta_clip, "step": eta_step}

# Sample grid for checking a user-supplied eta: dense near 0, out to 1e8 for eta(inf) = 1.
_GRID = np.concatenate([[0.0], np.logspace(-9, 8, 4000)])
# eta(x) < 1 is sampled only where float64 can resolve it for the shipped functions
# (tanh(x) rounds to exactly 1.0 for x > 19.06, 1 - exp(-x) for x > 36.7).
_STRICT_BELOW_ONE_UP_TO = 10.0


@dataclass(frozen=True)
class EtaCheck:
    """Sampled check of an eta function against the properties of Sec. 3.2.

    ``paper`` is True when the paper's three stated properties hold on the grid; ``strict`` when,
    in addition, ``eta(x) > 0`` for every sampled ``x > 0`` and ``eta(x) < 1`` for every sampled
    ``0 < x <= 10`` (beyond that float64 rounds tanh to 1).  This is sampling evidence on a fixed
    grid of 4001 points in [0, 1e8], not a proof.
    """

    name: str
    paper: bool
    strict: bool
    problems: tuple[str, ...]


def check_eta(eta: EtaFunction, name: str = "eta") -> EtaCheck:
    """Check ``eta`` on a grid against the paper's properties (and the strict ones).

    Parameters
    ----------
    eta : callable
        Elementwise function of a float array.
    name : str
        Name used in the problem messages (``"eta1"``, ...).
    """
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
            problems.append(
                f"{name}(x) must lie in [0, 1] (allowed range: 0 <= {name}(x) <= 1); "
                f"{name}({_GRID[j]:.3g}) = {y[j]:.6g}"
            )
        if np.any(np.diff(y) < -1e-12):
            j = int(np.argmax(np.diff(y) < -1e-12))
            problems.append(f"{name} must be non-decreasing; it falls after x = {_GRID[j]:.3g}")
        if y[0] != 0.0:
            problems.append(f"{name}(0) must be 0; got {y[0]:.6g}")
        if abs(y[-1] - 1.0) > 1e-6:
            problems.append(f"{name}(inf) must be 1; {name}(1e8) = {y[-1]:.6g}")
    paper = not problems
    resolvable = (_GRID > 0) & (_GRID <= _STRICT_BELOW_ONE_UP_TO)
    strict = paper and bool(np.all(y[1:] > 0) and np.all(y[resolvable] < 1))
    return EtaCheck(name, paper, strict, tuple(problems))


def get_eta(eta: str | EtaFunction, name: str = "eta") -> EtaFunction:
    """Resolve ``eta`` (a name in :data:`ETAS` or :data:`NONSTRICT_ETAS`, or a callable).

    A callable is checked against the paper's three properties (:func:`check_eta`).

    Raises
    ------
    ValueError
        When the name is unknown or the function breaks a property the paper states.
    """
    names = {**ETAS, **NONSTRICT_ETAS}
    if isinstance(eta, str):
        if eta not in names:
            raise ValueError(f"{name} must be one of {', '.join(map(repr, names))} or a callable; got {eta!r}")
        return names[eta]
    if not callable(eta):
        raise ValueError(f"{name} must be a name ({', '.join(names)}) or a callable; got {eta!r}")
    res = check_eta(eta, name)
    if not res.paper:
        raise ValueError(f"{name} breaks the properties of Sec. 3.2: " + "; ".join(res.problems))
    return eta


class EtaPerRobot:
    """One eta per robot, by name (``ETAS`` only): ``eta(x)[..., j] = ETAS[names[j]](x[..., j])``.

    Lets robots with different etas share one simulator call (the Monte Carlo on a base); elementwise, so a
    robot's values are those of its own eta.
    """

    def __init__(self, names, param: str = "eta") -> None:
        names = tuple(names)
        bad = [n for n in names if n not in ETAS]
        if not names or bad:
            raise ValueError(f"{param} per robot must be names in {', '.join(map(repr, ETAS))}; got {bad or names!r}")
        self.names = names
        arr = np.array(names)
        self._masks = tuple((ETAS[n], arr == n) for n in sorted(set(names)))
        self._one = ETAS[names[0]] if len(self._masks) == 1 else None
        self.__name__ = "per-robot"

    def __call__(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if x.shape[-1:] != (len(self.names),):
            raise ValueError(f"eta per robot expects a last axis of {len(self.names)} robots; got shape {x.shape}")
        if self._one is not None:
            return self._one(x)
        (f0, _), *rest = self._masks
        out = f0(x)  # every function on every robot, then each robot's own (elementwise: the same bits)
        for fn, m in rest:
            out = np.where(m, fn(x), out)
        return out


def resolve_eta(eta, name: str, n: int) -> EtaFunction:
    """:func:`get_eta`, or :class:`EtaPerRobot` for a sequence of ``n`` names (one per robot)."""
    if isinstance(eta, (list, tuple, np.ndarray)):
        if len(eta) != n:
            raise ValueError(f"{name} per robot must have one name per robot ({n}); got {len(eta)}")
        return EtaPerRobot(eta, name)
    return get_eta(eta, name)
