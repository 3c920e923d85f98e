"""Reference trajectories as sums of sinusoids, vectorised over robots (paper eq. 4 and 5, Sec. 4).

Each coordinate ``q in (x_r, y_r, theta_r)`` of robot ``n`` is::

    q(t) = c_q + sum_k a_qk sin(w_qk t + p_qk)
    qdot(t) = sum_k a_qk w_qk cos(w_qk t + p_qk)                      (exact derivative)

and the reference inputs follow from eq. (4), ``(xdot_r, ydot_r, thetadot_r) = R(theta_r) (v_xr, v_yr, omega_r)``::

    (v_xr, v_yr) = R(theta_r)^T (xdot_r, ydot_r),   omega_r = thetadot_r.

Eq. (5) (on the reference inputs, claim ``eq5``) asks ``(|v_xr| + |v_yr| + d |omega_r|) / V <= 1 - eps``.
A bound that holds for *every* t: with ``S_q = sum_k |a_qk w_qk|``,
``|v_xr| + |v_yr| <= sqrt(2) |(v_xr, v_yr)|_2 = sqrt(2) |(xdot_r, ydot_r)|_2 <= sqrt(2) sqrt(S_x^2 + S_y^2)``
and ``|omega_r| <= S_theta``, so the load is at most ``(sqrt(2) sqrt(S_x^2 + S_y^2) + d S_theta) / V``
(:meth:`SinusoidReference.load_bound`).  :func:`random_reference` scales random sums so that this bound is
below ``1 - eps``; eq. (5) then holds at all times, not only on a grid.

Sec. 4 of the paper: ``x_r = 0.75 sin(2 pi t/45)``, ``y_r = sin(4 pi t/45)``, ``theta_r = pi cos(pi t/16)/4``
(:func:`sec4_reference`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..util.validate import check_finite_array, check_int, check_positive
from .constraints import ReferenceCheck, check_reference, require_reference

__all__ = [
    "SinusoidReference",
    "ReferenceState",
    "FeasibilityCheck",
    "sec4_reference",
    "random_reference",
    "check_feasible",
    "per_robot",
    "ReferenceStepper",
]


def per_robot(name: str, value, n: int | None = None, *, positive: bool = True, lo=None, hi=None) -> np.ndarray:
    """Validate a per-robot parameter (scalar or shape ``(N,)``) and return a 1-D float array.

    Raises ValueError naming ``name``, the offending value and the allowed range.
    """
    arr = check_finite_array(name, value)
    if arr.ndim > 1:
        raise ValueError(f"{name} must be a scalar or a 1-D array over robots; got shape {arr.shape}")
    arr = np.atleast_1d(arr)
    if n is not None and arr.size not in (1, n):
        raise ValueError(f"{name} must be a scalar or have shape ({n},) (one value per robot); got shape {arr.shape}")
    if positive and np.any(arr <= 0):
        bad = arr[arr <= 0][0]
        raise ValueError(f"{name} must be finite and > 0 (allowed range: 0 < {name} < inf); got {bad!r}")
    if lo is not None and hi is not None and np.any((arr <= lo) | (arr >= hi)):
        bad = arr[(arr <= lo) | (arr >= hi)][0]
        raise ValueError(f"{name} must satisfy {lo:g} < {name} < {hi:g}; got {bad!r}")
    if n is not None and arr.size == 1 and n > 1:
        arr = np.full(n, arr[0])
    return arr


@dataclass(frozen=True)
class ReferenceState:
    """Reference pose and inputs at given times; every field has shape ``t.shape + (N,)``.

    Attributes
    ----------
    x_r, y_r, theta_r : numpy.ndarray
        Reference pose.
    v_xr, v_yr, omega_r : numpy.ndarray
        Reference inputs of eq. (4): ``(v_xr, v_yr) = R(theta_r)^T (xdot_r, ydot_r)``, ``omega_r = thetadot_r``.
    """

    x_r: np.ndarray
    y_r: np.ndarray
    theta_r: np.ndarray
    v_xr: np.ndarray
    v_yr: np.ndarray
    omega_r: np.ndarray


@dataclass(frozen=True)
class SinusoidReference:
    """Sum-of-sinusoids reference for ``N`` robots (``N = 1``: one reference shared by all robots).

    Attributes
    ----------
    amplitude, frequency, phase : numpy.ndarray
        Shape ``(3, N, K)``: coordinate (x_r, y_r, theta_r), robot, term; ``q = c + sum a sin(w t + p)``.
        Unused terms have amplitude 0.
    offset : numpy.ndarray
        Shape ``(3, N)``: the constants ``c_x, c_y, c_theta``.
    """

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray
    offset: np.ndarray

    def __post_init__(self) -> None:
        arrs = {}
        for name in ("amplitude", "frequency", "phase"):
            a = check_finite_array(name, getattr(self, name))
            if a.ndim == 2:
                a = a[:, None, :]
            if a.ndim != 3 or a.shape[0] != 3:
                raise ValueError(f"{name} must have shape (3, N, K) (x_r, y_r, theta_r; robots; terms); got {a.shape}")
            arrs[name] = a
        try:
            shape = np.broadcast_shapes(*(a.shape for a in arrs.values()))
        except ValueError:
            shapes = ", ".join(f"{k}{v.shape}" for k, v in arrs.items())
            raise ValueError(f"amplitude, frequency, phase must have broadcastable shapes; got {shapes}") from None
        off = check_finite_array("offset", self.offset)
        if off.ndim == 1:
            off = off[:, None]
        if off.ndim != 2 or off.shape[0] != 3 or off.shape[1] not in (1, shape[1]):
            raise ValueError(f"offset must have shape (3, N) or (3,) with N = {shape[1]}; got {off.shape}")
        n = max(shape[1], off.shape[1])
        shape = (3, n, shape[2])
        for name, a in arrs.items():
            a = np.array(np.broadcast_to(a, shape), dtype=float)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        off = np.array(np.broadcast_to(off, (3, n)), dtype=float)
        off.setflags(write=False)
        object.__setattr__(self, "offset", off)

    @property
    def n_robots(self) -> int:
        """Number of robots ``N`` (1 for a shared reference)."""
        return int(self.amplitude.shape[1])

    @property
    def n_terms(self) -> int:
        """Number of sinusoid terms ``K`` per coordinate."""
        return int(self.amplitude.shape[2])

    def _phases(self, t) -> tuple[np.ndarray, np.ndarray]:
        t = np.asarray(t, dtype=float)
        arg = self.frequency * t[..., None, None, None] + self.phase  # t.shape + (3, N, K)
        return np.sin(arg), np.cos(arg)

    def evaluate(self, t) -> ReferenceState:
        """Pose and inputs at times ``t`` (scalar or array); fields have shape ``t.shape + (N,)``."""
        s, c = self._phases(t)
        q = self.offset + np.sum(self.amplitude * s, axis=-1)
        qd = np.sum(self.amplitude * self.frequency * c, axis=-1)
        x, y, th = q[..., 0, :], q[..., 1, :], q[..., 2, :]
        xd, yd, thd = qd[..., 0, :], qd[..., 1, :], qd[..., 2, :]
        ct, st = np.cos(th), np.sin(th)
        return ReferenceState(x, y, th, ct * xd + st * yd, -st * xd + ct * yd, thd)

    def pose(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference pose ``(x_r, y_r, theta_r)`` at ``t``; each of shape ``t.shape + (N,)``."""
        r = self.evaluate(t)
        return r.x_r, r.y_r, r.theta_r

    def rates(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World-frame derivatives ``(xdot_r, ydot_r, thetadot_r)`` at ``t`` (exact, analytic)."""
        _, c = self._phases(t)
        qd = np.sum(self.amplitude * self.frequency * c, axis=-1)
        return qd[..., 0, :], qd[..., 1, :], qd[..., 2, :]

    def inputs(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference inputs ``(v_xr, v_yr, omega_r)`` of eq. (4) at ``t``; each of shape ``t.shape + (N,)``."""
        r = self.evaluate(t)
        return r.v_xr, r.v_yr, r.omega_r

    def rate_bounds(self) -> np.ndarray:
        """``S_q = sum_k |a_qk w_qk|`` per coordinate and robot, shape ``(3, N)``: ``|qdot(t)| <= S_q`` for all t."""
        return np.sum(np.abs(self.amplitude * self.frequency), axis=-1)

    def load_bound(self, *, V, d) -> np.ndarray:
        """Upper bound, valid for every t, of the reference load ``(|v_xr| + |v_yr| + d|omega_r|)/V`` (eq. 5).

        ``(sqrt(2) sqrt(S_x^2 + S_y^2) + d S_theta) / V`` per robot, shape ``(N,)`` (module docstring).
        ``V`` and ``d`` may be scalars or shape ``(N,)``.
        """
        S = self.rate_bounds()
        n = max(self.n_robots, np.size(V), np.size(d))
        V = per_robot("V", V, n)
        d = per_robot("d", d, n)
        return (math.sqrt(2.0) * np.hypot(S[0], S[1]) + d * S[2]) / V

    def stepper(self, h: float, *, reseed_every: int = 256) -> ReferenceStepper:
        """A :class:`ReferenceStepper` that evaluates this reference at ``0, h, 2h, ...`` by phasor rotation."""
        return ReferenceStepper(self, h, reseed_every=reseed_every)

    def select(self, idx) -> SinusoidReference:
        """The reference of the robots ``idx`` (an index array or slice); a shared reference is kept."""
        if self.n_robots == 1:
            return self
        idx = np.atleast_1d(np.arange(self.n_robots)[idx])
        return SinusoidReference(
            self.amplitude[:, idx], self.frequency[:, idx], self.phase[:, idx], self.offset[:, idx]
        )


def sec4_reference() -> SinusoidReference:
    """The reference of Sec. 4: ``x_r = 0.75 sin(2 pi t/45)``, ``y_r = sin(4 pi t/45)``,
    ``theta_r = pi cos(pi t/16)/4`` (written as ``(pi/4) sin(pi t/16 + pi/2)``)."""
    amp = np.array([[[0.75]], [[1.0]], [[math.pi / 4.0]]])
    freq = np.array([[[2.0 * math.pi / 45.0]], [[4.0 * math.pi / 45.0]], [[math.pi / 16.0]]])
    phase = np.array([[[0.0]], [[0.0]], [[math.pi / 2.0]]])
    return SinusoidReference(amp, freq, phase, np.zeros((3, 1)))


def random_reference(
    rng: np.random.Generator,
    n: int,
    *,
    V,
    d,
    eps,
    n_terms: int = 3,
    freq_range: tuple[float, float] = (0.05, 1.0),
    fill: float | tuple[float, float] = 0.9,
    offset_scale: float = 1.0,
) -> SinusoidReference:
    """Random sum-of-sinusoids references for ``n`` robots that satisfy eq. (5) at every time.

    Amplitudes (normal), frequencies (uniform in ``freq_range``, rad/s), phases (uniform in
    ``[0, 2 pi)``) and offsets (normal times ``offset_scale``) are drawn; then each robot's amplitudes
    are scaled by one factor so that the provable bound :meth:`SinusoidReference.load_bound` equals
    ``fill * (1 - eps)``.  Hence ``(|v_xr| + |v_yr| + d|omega_r|)/V <= fill (1 - eps) < 1 - eps`` for
    all t (margin ``(1 - fill)(1 - eps)``).

    Parameters
    ----------
    rng : numpy.random.Generator
        Source of randomness (explicit seed for determinism).
    n : int
        Number of robots (>= 1).
    V, d, eps : float or array of shape (n,)
        Wheel-speed limit (> 0), lever arm (> 0), margin of eq. (5) (``0 < eps < 1``).
    n_terms : int
        Terms ``K`` per coordinate (>= 1).
    freq_range : (float, float)
        ``0 < lo <= hi``: angular frequencies in rad/s.
    fill : float or (float, float)
        ``0 < fill < 1``; a pair draws one fill per robot uniformly in ``[lo, hi]``.
    offset_scale : float
        Standard deviation of the offsets (>= 0).
    """
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator (numpy.random.default_rng(seed)); got {rng!r}")
    n = check_int("n", n, 1)
    n_terms = check_int("n_terms", n_terms, 1)
    V = per_robot("V", V, n)
    d = per_robot("d", d, n)
    eps = per_robot("eps", eps, n, lo=0.0, hi=1.0)
    lo, hi = (check_positive("freq_range[0]", freq_range[0]), check_positive("freq_range[1]", freq_range[1]))
    if hi < lo:
        raise ValueError(f"freq_range must satisfy 0 < lo <= hi; got {freq_range!r}")
    if np.ndim(fill) == 0:
        f = per_robot("fill", fill, n, lo=0.0, hi=1.0)
    else:
        f_lo, f_hi = per_robot("fill", fill, 2, lo=0.0, hi=1.0)
        if f_hi < f_lo:
            raise ValueError(f"fill must satisfy 0 < lo <= hi < 1; got {fill!r}")
        f = rng.uniform(f_lo, f_hi, size=n)
    if not (math.isfinite(float(offset_scale)) and float(offset_scale) >= 0):
        raise ValueError(f"offset_scale must be finite and >= 0; got {offset_scale!r}")
    amp = rng.normal(size=(3, n, n_terms))
    freq = rng.uniform(lo, hi, size=(3, n, n_terms))
    phase = rng.uniform(0.0, 2.0 * math.pi, size=(3, n, n_terms))
    offset = float(offset_scale) * rng.normal(size=(3, n))
    raw = SinusoidReference(amp, freq, phase, offset).load_bound(V=V, d=d)
    scale = f * (1.0 - eps) / raw
    return SinusoidReference(amp * scale[None, :, None], freq, phase, offset)


@dataclass(frozen=True)
class FeasibilityCheck:
    """Eq. (5) for a (multi-robot) reference: on a time grid and by the all-time bound.

    Attributes
    ----------
    ok : bool
        True when the grid check passes for every robot.
    worst_robot : int
        Robot with the smallest margin ``(1 - eps) - load`` on the grid.
    grid : ReferenceCheck
        :func:`omniproof.model.constraints.check_reference` of that robot on the grid (time, load, excess).
    margin : float
        Smallest ``(1 - eps) - max_t load`` over the robots (negative when eq. (5) fails).
    provable_ok : bool
        True when :meth:`SinusoidReference.load_bound` ``<= 1 - eps`` for every robot (eq. (5) for all t).
    provable_margin : float
        Smallest ``(1 - eps) - load_bound`` over the robots.
    """

    ok: bool
    worst_robot: int
    grid: ReferenceCheck
    margin: float
    provable_ok: bool
    provable_margin: float

    def message(self) -> str:
        """One line: the grid verdict of the worst robot and the all-time bound."""
        return (
            f"robot {self.worst_robot}: {self.grid.message()}; all-time bound "
            f"{'holds' if self.provable_ok else 'fails'} (margin {self.provable_margin:.3g})"
        )


def check_feasible(
    reference: SinusoidReference, *, V, d, eps, t_grid, raise_on_failure: bool = True
) -> FeasibilityCheck:
    """Check eq. (5), ``(|v_xr| + |v_yr| + d|omega_r|)/V <= 1 - eps``, on ``t_grid`` for every robot.

    ``V``, ``d``, ``eps`` may be scalars or shape ``(N,)``.  The robot with the smallest margin is
    checked by :func:`omniproof.model.constraints.require_reference` (or ``check_reference`` when
    ``raise_on_failure`` is False), so a failing reference raises ValueError naming the time, the load
    and the margin it misses by.
    """
    if not isinstance(reference, SinusoidReference):
        raise ValueError(f"reference must be a SinusoidReference; got {type(reference).__name__}")
    t = check_finite_array("t_grid", t_grid)
    if t.ndim != 1:
        raise ValueError(f"t_grid must be a 1-D array of times; got shape {t.shape}")
    n = max(reference.n_robots, np.size(V), np.size(d), np.size(eps))
    V = per_robot("V", V, n)
    d = per_robot("d", d, n)
    eps = per_robot("eps", eps, n, lo=0.0, hi=1.0)
    r = reference.evaluate(t)  # (M, N_ref)
    load = (np.abs(r.v_xr) + np.abs(r.v_yr) + d * np.abs(r.omega_r)) / V  # (M, n)
    margins = (1.0 - eps) - load.max(axis=0)
    j = int(np.argmin(margins))
    jr = j if reference.n_robots > 1 else 0
    fn = require_reference if raise_on_failure else check_reference
    try:
        grid = fn(r.v_xr[:, jr], r.v_yr[:, jr], r.omega_r[:, jr], V=float(V[j]), d=float(d[j]), eps=float(eps[j]), t=t)
    except ValueError as exc:
        raise ValueError(f"robot {j}: {exc}") from None
    pmargin = (1.0 - eps) - reference.load_bound(V=V, d=d)
    return FeasibilityCheck(
        ok=bool(grid.ok),
        worst_robot=j,
        grid=grid,
        margin=float(margins[j]),
        provable_ok=bool(np.all(pmargin >= 0)),
        provable_margin=float(pmargin.min()),
    )


class ReferenceStepper:
    """Evaluate a :class:`SinusoidReference` on the grid ``t_j = j h`` cheaply (used by the simulators).

    ``sin(w t_{j+1} + p)`` and ``cos(w t_{j+1} + p)`` follow from those at ``t_j`` by one rotation by
    ``w h`` (angle addition); every ``reseed_every`` points they are recomputed directly, so rounding
    does not accumulate (the drift stays below ``reseed_every * 1e-16`` relative).  The values agree with
    :meth:`SinusoidReference.evaluate` to about 1e-13 (test ``test_stepper_matches_evaluate``).
    """

    def __init__(self, reference: SinusoidReference, h: float, *, reseed_every: int = 256) -> None:
        self.h = check_positive("h", h)
        reseed_every = check_int("reseed_every", reseed_every, 1)
        self.reseed_every = int(reseed_every)
        # Layout (K, 3, N): sums over terms become K - 1 contiguous vector additions.
        self._a = np.ascontiguousarray(np.moveaxis(reference.amplitude, 2, 0))
        self._w = np.ascontiguousarray(np.moveaxis(reference.frequency, 2, 0))
        self._p = np.ascontiguousarray(np.moveaxis(reference.phase, 2, 0))
        self._aw = self._a * self._w
        self._off = reference.offset
        self._cr = np.cos(self._w * self.h)
        self._sr = np.sin(self._w * self.h)
        self.j = 0
        self._seed()

    def _seed(self) -> None:
        arg = self._w * (self.j * self.h) + self._p
        self._s, self._c = np.sin(arg), np.cos(arg)

    @property
    def t(self) -> float:
        """Current time ``j h``."""
        return self.j * self.h

    def state(self) -> ReferenceState:
        """Reference pose and inputs at the current time; fields of shape ``(N,)``."""
        q = self._off + (self._a * self._s).sum(axis=0)
        qd = (self._aw * self._c).sum(axis=0)
        th = q[2]
        ct, st = np.cos(th), np.sin(th)
        return ReferenceState(q[0], q[1], th, ct * qd[0] + st * qd[1], -st * qd[0] + ct * qd[1], qd[2])

    def advance(self) -> ReferenceState:
        """Move to ``t + h`` and return the state there."""
        self.j += 1
        if self.j % self.reseed_every == 0:
            self._seed()
        else:
            s, c = self._s, self._c
            self._s, self._c = s * self._cr + c * self._sr, c * self._cr - s * self._sr
        return self.state()
