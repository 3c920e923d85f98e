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

Any other reference (the protocol :class:`Reference`: ``evaluate(t) -> ReferenceState`` and ``n_robots``):
:class:`CallableReference` (a function ``t -> (x_r, y_r, theta_r, xdot_r, ydot_r, thetadot_r)``) and
:class:`SplineReference` (waypoints made into a C2 cubic spline by ``scipy.interpolate.CubicSpline``, so the
reference inputs are continuous).  :func:`check_reference_condition` checks any of them against the reference
condition of a base (eq. 5 generalised) on a dense time grid: evidence, not proof (only the sum of sinusoids
has an all-time bound).

Sec. 4 of the paper: ``x_r = 0.75 sin(2 pi t/45)``, ``y_r = sin(4 pi t/45)``, ``theta_r = pi cos(pi t/16)/4``
(:func:`sec4_reference`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ..util.validate import check_finite_array, check_int, check_open_interval, check_positive
from .base import OmniBase
from .constraints import ReferenceCheck, check_reference, require_reference

__all__ = [
    "Reference",
    "SinusoidReference",
    "CallableReference",
    "SplineReference",
    "ReferenceConditionCheck",
    "check_reference_condition",
    "reference_inputs",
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

    def load_bound(self, *, V=None, d=None, base: OmniBase | None = None) -> np.ndarray:
        """Upper bound, valid for every t, of the reference load ``(|v_xr| + |v_yr| + d|omega_r|)/V`` (eq. 5).

        ``(sqrt(2) sqrt(S_x^2 + S_y^2) + d S_theta) / V`` per robot, shape ``(N,)`` (module docstring).
        ``V`` and ``d`` may be scalars or shape ``(N,)``.  With ``base`` instead: the bound of
        ``base.reference_load`` (the load of ``(v_xr, v_yr, +-omega_r)``),
        ``max_i (|(a_ix, a_iy)|_2 sqrt(S_x^2 + S_y^2) + |a_iw| S_theta) / V_i`` (Cauchy-Schwarz on each row,
        ``|(v_xr, v_yr)|_2 = |(xdot_r, ydot_r)|_2``); on the paper's robot it is the bound above.
        """
        S = self.rate_bounds()
        if base is not None:
            if V is not None or d is not None:
                raise ValueError("give either base or V and d, not both")
            A, lim = base.matrix, base.limits
            lin = np.hypot(A[:, 0], A[:, 1])[:, None] * np.hypot(S[0], S[1])[None, :]
            return ((lin + np.abs(A[:, 2])[:, None] * S[2][None, :]) / lim[:, None]).max(axis=0)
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
    V=None,
    d=None,
    eps,
    base: OmniBase | None = None,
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
    base : OmniBase, optional
        Instead of V and d: scale to the all-time bound of ``base.reference_load`` (the reference condition
        of any base, :meth:`SinusoidReference.load_bound`).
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
    if base is None:
        if V is None or d is None:
            raise ValueError("V and d must be given (the paper's robot), or a base (omniproof.OmniBase)")
        V = per_robot("V", V, n)
        d = per_robot("d", d, n)
    elif V is not None or d is not None:
        raise ValueError("give either base or V and d, not both")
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
    raw_ref = SinusoidReference(amp, freq, phase, offset)
    raw = raw_ref.load_bound(V=V, d=d) if base is None else raw_ref.load_bound(base=base)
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


# ------------------------------------------------------------------------------------- any reference


@runtime_checkable
class Reference(Protocol):
    """What the simulator and the checks need of a reference: ``n_robots`` and ``evaluate(t)``.

    ``evaluate(t)`` returns a :class:`ReferenceState` whose fields have shape ``t.shape + (N,)``: the pose
    ``(x_r, y_r, theta_r)`` and the body-frame inputs of eq. (4).  Implemented by :class:`SinusoidReference`,
    :class:`CallableReference` and :class:`SplineReference`.
    """

    @property
    def n_robots(self) -> int: ...  # pragma: no cover - protocol

    def evaluate(self, t) -> ReferenceState: ...  # pragma: no cover - protocol


def reference_inputs(theta_r, xdot_r, ydot_r, thetadot_r) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body-frame reference inputs of eq. (4) from world-frame rates: ``(v_xr, v_yr) = R(theta_r)^T (xdot_r,
    ydot_r)``, ``omega_r = thetadot_r``."""
    c, s = np.cos(theta_r), np.sin(theta_r)
    return c * xdot_r + s * ydot_r, -s * xdot_r + c * ydot_r, np.asarray(thetadot_r, dtype=float)


def _state(t: np.ndarray, n: int, pose_rates: tuple, who: str) -> ReferenceState:
    """Broadcast six arrays to ``t.shape + (n,)`` and compute the inputs of eq. (4)."""
    out = []
    shape = t.shape + (n,)
    for name, a in zip(("x_r", "y_r", "theta_r", "xdot_r", "ydot_r", "thetadot_r"), pose_rates, strict=True):
        arr = check_finite_array(f"{who} {name}", a)
        if arr.shape == t.shape and n >= 1:
            arr = arr[..., None]
        try:
            out.append(np.broadcast_to(arr, shape))
        except ValueError:
            raise ValueError(
                f"{who} must return arrays of shape t.shape {t.shape} or t.shape + (N,) = {shape}; "
                f"{name} has shape {arr.shape}"
            ) from None
    x, y, th, xd, yd, thd = out
    return ReferenceState(x, y, th, *reference_inputs(th, xd, yd, thd))


class CallableReference:
    """A reference given by a function of time: ``fn(t) -> (x_r, y_r, theta_r, xdot_r, ydot_r, thetadot_r)``.

    ``fn`` receives a float array ``t`` and returns six arrays of shape ``t.shape`` (one robot) or
    ``t.shape + (N,)``: the pose and its exact time derivatives.  The inputs of eq. (4) follow,
    ``(v_xr, v_yr) = R(theta_r)^T (xdot_r, ydot_r)``, ``omega_r = thetadot_r``.

    Parameters
    ----------
    fn : callable
    n_robots : int, optional
        Number of robots N; found by calling ``fn`` at ``t = 0`` when omitted.
    """

    def __init__(self, fn: Callable[[np.ndarray], tuple], n_robots: int | None = None) -> None:
        if not callable(fn):
            raise ValueError(f"fn must be a callable t -> (x_r, y_r, theta_r, xdot_r, ydot_r, thetadot_r); got {fn!r}")
        self.fn = fn
        if n_robots is None:
            out = self._call(np.zeros(1))
            shapes = {np.shape(a) for a in out}
            n_robots = max((s[1] if len(s) == 2 else 1) for s in shapes)
        self._n = check_int("n_robots", n_robots, 1)
        self.evaluate(np.zeros(1))  # fail early on a malformed fn

    def _call(self, t: np.ndarray) -> tuple:
        out = self.fn(t)
        if not isinstance(out, (tuple, list)) or len(out) != 6:
            raise ValueError(
                "fn must return six arrays (x_r, y_r, theta_r, xdot_r, ydot_r, thetadot_r); "
                f"got {type(out).__name__} of length {len(out) if hasattr(out, '__len__') else '?'}"
            )
        return tuple(out)

    @property
    def n_robots(self) -> int:
        """Number of robots N."""
        return self._n

    def evaluate(self, t) -> ReferenceState:
        """Pose and inputs (eq. 4) at ``t``; fields of shape ``t.shape + (N,)``."""
        t = check_finite_array("t", t)
        return _state(t, self._n, self._call(t), "fn")


class SplineReference:
    """A reference through sampled waypoints: a C2 cubic spline per coordinate (``scipy.interpolate.CubicSpline``).

    The pose is the spline, its rates the spline's exact derivative, so ``v_r`` of eq. (4) is continuous
    (C1) in t.  Times outside ``[t[0], t[-1]]`` are refused (no extrapolation).

    Build it with :meth:`from_waypoints`.
    """

    def __init__(self, t_knots: np.ndarray, splines: tuple, n_robots: int) -> None:
        self.t_knots = t_knots
        self._splines = splines
        self._n = n_robots

    @classmethod
    def from_waypoints(cls, t, x, y, theta, *, bc_type: str = "not-a-knot", unwrap: bool = True) -> SplineReference:
        """Waypoints ``(x, y, theta)`` at strictly increasing times ``t``, shape ``(K,)`` or ``(K, N)``, K >= 4.

        Parameters
        ----------
        t : array_like, shape (K,)
            Strictly increasing times.
        x, y, theta : array_like, shape (K,) or (K, N)
            Waypoints; theta in radians.
        bc_type : str
            ``CubicSpline``'s end conditions: ``"not-a-knot"`` (default), ``"natural"``, ``"clamped"``
            (zero velocity at both ends) or ``"periodic"``.
        unwrap : bool
            Apply ``numpy.unwrap`` to theta first (default): headings given modulo 2 pi would otherwise make the
            spline spin through the jumps.
        """
        from scipy.interpolate import CubicSpline

        t = check_finite_array("t", t)
        if t.ndim != 1 or t.size < 4:
            raise ValueError(f"t must be a 1-D array of at least 4 waypoint times; got shape {t.shape}")
        if np.any(np.diff(t) <= 0):
            j = int(np.argmax(np.diff(t) <= 0))
            raise ValueError(
                f"t must be strictly increasing; t[{j}] = {float(t[j])!r} >= t[{j + 1}] = {float(t[j + 1])!r}"
            )
        bc_type = str(bc_type)
        if bc_type not in ("not-a-knot", "natural", "clamped", "periodic"):
            raise ValueError(f"bc_type must be one of 'not-a-knot', 'natural', 'clamped', 'periodic'; got {bc_type!r}")
        coords = []
        for name, q in (("x", x), ("y", y), ("theta", theta)):
            a = check_finite_array(name, q)
            if a.ndim == 1:
                a = a[:, None]
            if a.ndim != 2 or a.shape[0] != t.size:
                raise ValueError(f"{name} must have shape ({t.size},) or ({t.size}, N); got {np.shape(q)}")
            coords.append(a)
        n = max(a.shape[1] for a in coords)
        if any(a.shape[1] not in (1, n) for a in coords):
            raise ValueError(f"x, y, theta must agree on the number of robots; got {[a.shape for a in coords]}")
        coords = [np.broadcast_to(a, (t.size, n)) for a in coords]
        if unwrap:
            coords[2] = np.unwrap(coords[2], axis=0)
        try:
            splines = tuple(CubicSpline(t, a, axis=0, bc_type=bc_type) for a in coords)
        except ValueError as exc:
            raise ValueError(f"waypoints cannot be splined with bc_type={bc_type!r}: {exc}") from None
        t.setflags(write=False)
        return cls(t, splines, n)

    @property
    def n_robots(self) -> int:
        """Number of robots N."""
        return self._n

    @property
    def t_range(self) -> tuple[float, float]:
        """The time span ``(t[0], t[-1])`` of the waypoints."""
        return float(self.t_knots[0]), float(self.t_knots[-1])

    def evaluate(self, t) -> ReferenceState:
        """Pose and inputs (eq. 4) at ``t`` inside the waypoint span; fields of shape ``t.shape + (N,)``."""
        t = check_finite_array("t", t)
        lo, hi = self.t_range
        span = (hi - lo) * 1e-12
        if np.any((t < lo - span) | (t > hi + span)):
            bad = t[(t < lo - span) | (t > hi + span)].ravel()[0]
            raise ValueError(f"t must lie in the waypoint span [{lo:g}, {hi:g}] (no extrapolation); got {float(bad)!r}")
        tc = np.clip(t, lo, hi)
        pose = [sp(tc) for sp in self._splines]
        rates = [sp(tc, 1) for sp in self._splines]
        return ReferenceState(pose[0], pose[1], pose[2], *reference_inputs(pose[2], *rates))


def _as_reference(reference: Any, name: str = "reference") -> Reference:
    if not isinstance(reference, Reference):
        raise ValueError(
            f"{name} must be a reference (SinusoidReference, CallableReference, SplineReference, or an object "
            f"with n_robots and evaluate(t) -> ReferenceState); got {type(reference).__name__}"
        )
    return reference


@dataclass(frozen=True)
class ReferenceConditionCheck:
    """The reference condition of a base checked on a time grid (evidence, not proof).

    Attributes
    ----------
    ok : bool
        True when ``reference_load <= 1 - eps`` at every grid time for every robot: the condition that keeps
        OA of eq. (12) in ``(1 - eps) P`` for every theta_e (eq. 5 on an omega-symmetric base).
    eq5_ok : bool
        True when the load of ``(v_xr, v_yr, omega_r)`` itself is ``<= 1 - eps`` (eq. 5 as printed, generalised).
    max_load, max_reference_load : float
        Largest load (eq. 5) and largest ``reference_load`` over the grid.
    worst_time : float
        Grid time of ``max_reference_load``; ``worst_robot`` its robot.
    bound : float
        ``1 - eps``.
    n_times : int
        Grid size.
    provable_ok : bool or None
        For a :class:`SinusoidReference`: its all-time bound holds (a proof for every t); None otherwise.
    """

    ok: bool
    eq5_ok: bool
    max_load: float
    max_reference_load: float
    worst_time: float
    worst_robot: int
    bound: float
    n_times: int
    provable_ok: bool | None

    def message(self) -> str:
        """One line: the verdict, where, and what kind of evidence it is."""
        kind = (
            f"the all-time bound (a proof) and a grid of {self.n_times} times"
            if self.provable_ok
            else f"a grid of {self.n_times} times (evidence, not proof)"
        )
        head = "holds" if self.ok else "fails"
        return (
            f"reference condition {head}: max load of (v_xr, v_yr, +-omega_r) {self.max_reference_load:.6g} "
            f"{'<=' if self.ok else '>'} 1 - eps = {self.bound:.12g} (robot {self.worst_robot}, t = "
            f"{self.worst_time:.6g}); eq. (5) load {self.max_load:.6g}; checked by {kind}"
        )


def check_reference_condition(
    reference: Reference,
    *,
    eps,
    t_grid,
    base: OmniBase | None = None,
    V=None,
    d=None,
    raise_on_failure: bool = True,
) -> ReferenceConditionCheck:
    """Check any reference against the reference condition of a base on the times ``t_grid``.

    The condition (eq. 5 generalised, made sufficient for eq. 12 at every theta_e): ``max(load(v_xr, v_yr,
    omega_r), load(v_xr, v_yr, -omega_r)) <= 1 - eps`` (:meth:`OmniBase.reference_load`); on the paper's robot
    (``V``, ``d``) and on any omega-symmetric base it is eq. (5).  A grid check is evidence, not proof: a
    reference may break the condition between grid times (only :class:`SinusoidReference` also has an all-time
    bound, reported as ``provable_ok``).

    Raises
    ------
    ValueError
        When the condition fails on the grid (``raise_on_failure``), naming robot, time, load and margin.
    """
    reference = _as_reference(reference)
    eps = check_open_interval("eps", eps, 0.0, 1.0)
    t = check_finite_array("t_grid", t_grid)
    if t.ndim != 1:
        raise ValueError(f"t_grid must be a 1-D array of times; got shape {t.shape}")
    if base is None:
        if V is None or d is None:
            raise ValueError("V and d must be given (the paper's robot), or a base (omniproof.OmniBase)")
        V, d = check_positive("V", V), check_positive("d", d)
    elif V is not None or d is not None:
        raise ValueError("give either base or V and d, not both")
    r = reference.evaluate(t)
    if base is None:
        load = (np.abs(r.v_xr) + np.abs(r.v_yr) + d * np.abs(r.omega_r)) / V
        ref_load = load
    else:
        load = base._load(r.v_xr, r.v_yr, r.omega_r)
        ref_load = np.maximum(load, base._load(r.v_xr, r.v_yr, -r.omega_r))
    bound = 1.0 - eps
    i, j = np.unravel_index(int(np.argmax(ref_load)), ref_load.shape)
    provable = None
    if isinstance(reference, SinusoidReference):
        lb = reference.load_bound(V=V, d=d) if base is None else reference.load_bound(base=base)
        provable = bool(np.all(lb <= bound))
    res = ReferenceConditionCheck(
        ok=bool(ref_load.max() <= bound),
        eq5_ok=bool(load.max() <= bound),
        max_load=float(load.max()),
        max_reference_load=float(ref_load[i, j]),
        worst_time=float(t[i]),
        worst_robot=int(j),
        bound=bound,
        n_times=int(t.size),
        provable_ok=provable,
    )
    if raise_on_failure and not res.ok:
        raise ValueError(
            f"reference breaks the reference condition at t = {res.worst_time:.6g} (robot {res.worst_robot}): "
            f"load {res.max_reference_load:.6g} > 1 - eps = {bound:.12g} (by {res.max_reference_load - bound:.3g})"
        )
    return res
