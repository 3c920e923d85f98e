"""Input constraints: the octahedron of eq. (3) and the reference margin of eq. (5).

Eq. (3), equivalent to ``|v_iw| <= V`` for the four wheels of eq. (2)::

    |v_x| / V + |v_y| / V + |omega| / (V / d) <= 1

Eq. (5) asks the same of the *reference* inputs with a margin ``0 < eps < 1``::

    |v_xr| / V + |v_yr| / V + |omega_r| / (V / d) <= 1 - eps

(the text prints eq. (5) with the robot's symbols v_x, v_y, omega; claim ``eq5`` records that
the reference inputs are meant, as the use of (5) in (12) shows).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..util.validate import check_finite_array, check_open_interval, check_positive

__all__ = [
    "octahedron_load",
    "ReferenceCheck",
    "check_reference",
    "require_reference",
]


def octahedron_load(vx: np.ndarray, vy: np.ndarray, omega: np.ndarray, *, V: float, d: float) -> np.ndarray:
    """Left-hand side of eq. (3): ``(|v_x| + |v_y| + d |omega|) / V``.

    A value <= 1 means every wheel speed of eq. (2) satisfies ``|v_iw| <= V``; the load equals
    ``max_i |v_iw| / V``.
    """
    V = check_positive("V", V)
    d = check_positive("d", d)
    vx = check_finite_array("vx", vx)
    vy = check_finite_array("vy", vy)
    omega = check_finite_array("omega", omega)
    return (np.abs(vx) + np.abs(vy) + d * np.abs(omega)) / V


@dataclass(frozen=True)
class ReferenceCheck:
    """Result of checking reference inputs against eq. (5).

    Attributes
    ----------
    ok : bool
        True when ``load <= 1 - eps`` at every sample.
    max_load : float
        Largest load ``(|v_xr| + |v_yr| + d |omega_r|) / V`` over the samples.
    bound : float
        ``1 - eps``.
    worst_index : int
        Flat index of the sample with the largest load.
    worst_time : float | None
        Time of that sample when times were given.
    excess : float
        ``max_load - bound`` (positive when eq. (5) fails, by that much).
    n_failing : int
        Number of samples that break eq. (5).
    """

    ok: bool
    max_load: float
    bound: float
    worst_index: int
    worst_time: float | None
    excess: float
    n_failing: int

    def message(self) -> str:
        """One line that says whether eq. (5) holds, and where and by how much it fails."""
        where = f"t = {self.worst_time:.6g}" if self.worst_time is not None else f"sample {self.worst_index}"
        if self.ok:
            return f"eq. (5) holds: max load {self.max_load:.6g} <= 1 - eps = {self.bound:.6g} (at {where})"
        return (
            f"reference breaks eq. (5) at {where}: load {self.max_load:.6g} > 1 - eps = {self.bound:.12g} "
            f"(by {self.excess:.3g}; {self.n_failing} sample(s) fail)"
        )


def check_reference(
    vxr: np.ndarray | Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]],
    vyr: np.ndarray | None = None,
    wr: np.ndarray | None = None,
    *,
    V: float,
    d: float,
    eps: float,
    t: np.ndarray | None = None,
) -> ReferenceCheck:
    """Check reference inputs against eq. (5) and say where and by how much it fails.

    Parameters
    ----------
    vxr, vyr, wr : array_like
        Reference inputs (any broadcastable shape).  Alternatively pass a callable as ``vxr``
        that maps times ``t`` to ``(v_xr, v_yr, omega_r)`` and give ``t``.
    V, d : float
        Wheel-speed limit and wheel lever arm, both > 0.
    eps : float
        Margin of eq. (5), ``0 < eps < 1``.
    t : array_like, optional
        Sample times (required with a callable, optional label otherwise).
    """
    V = check_positive("V", V)
    d = check_positive("d", d)
    eps = check_open_interval("eps", eps, 0.0, 1.0)
    times = None if t is None else check_finite_array("t", t)
    if callable(vxr):
        if times is None:
            raise ValueError("t must be given (an array of times) when the reference is a callable")
        vxr, vyr, wr = vxr(times)
    if vyr is None or wr is None:
        raise ValueError("vyr and wr must be given with array reference inputs")
    load = octahedron_load(vxr, vyr, wr, V=V, d=d)
    flat = load.ravel()
    i = int(np.argmax(flat))
    bound = 1.0 - eps
    worst_time = None
    if times is not None:
        tb = np.broadcast_to(times, load.shape).ravel() if times.size > 1 else np.full(flat.shape, float(times))
        worst_time = float(tb[i])
    return ReferenceCheck(
        ok=bool(flat[i] <= bound),
        max_load=float(flat[i]),
        bound=bound,
        worst_index=i,
        worst_time=worst_time,
        excess=float(flat[i] - bound),
        n_failing=int(np.count_nonzero(flat > bound)),
    )


def require_reference(*args, **kwargs) -> ReferenceCheck:
    """Like :func:`check_reference`, but raise ValueError (naming time and margin) when eq. (5) fails."""
    res = check_reference(*args, **kwargs)
    if not res.ok:
        raise ValueError(res.message())
    return res
