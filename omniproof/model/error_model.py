"""Tracking errors and their dynamics: paper eq. (6) and (7).

Eq. (6) expresses the pose error in the robot frame, ``e = R(theta)^T (p_r - p)``::

    x_e     =  cos(theta) (x_r - x) + sin(theta) (y_r - y)
    y_e     = -sin(theta) (x_r - x) + cos(theta) (y_r - y)
    theta_e =  theta_r - theta

Differentiating (6) along the robot kinematics (1) and the reference kinematics (4) gives eq. (7)::

    xdot_e     = v_xr cos(theta_e) - v_yr sin(theta_e) + omega y_e - v_x
    ydot_e     = v_xr sin(theta_e) + v_yr cos(theta_e) - omega x_e - v_y
    thetadot_e = omega_r - omega

:func:`derive_error_dynamics` performs that derivation in sympy and returns it next to (7) as printed
(claim ``eq7``); :func:`tracking_errors` and :func:`error_dynamics` are the vectorised numpy forms, and
:func:`integrate_errors` integrates (7) with a fixed-step RK4 (no scipy).

Heading wrap (an option, off by default): eq. (6) takes ``theta_e = theta_r - theta`` as it is, so headings that
differ by a full turn give ``|theta_e| > pi`` and the law (9)/(15) turns the robot the long way round.
``wrap_heading=True`` (:func:`wrap_angle`) maps theta_e to ``(-pi, pi]``.  What it does to V of eq. (10),
``V = (x_e^2 + y_e^2 + theta_e^2 / k_t) / 2``: ``theta_e^2`` of the wrapped angle is a continuous function of
the heading (both sides of the cut give ``pi^2``), but the law switches the sign of its heading terms at
``theta_e = +-pi`` (``sign(theta_e)``, ``sin(theta_e)``), so V stays non-increasing on each side of the cut
while the closed loop is discontinuous there (the proof of Sec. 3.1 holds on each side; solutions that meet
the cut are Filippov solutions, which the paper's argument does not cover).  Since V never increases,
``theta_e(t)^2 <= 2 k_t V(0)``: a robot reaches the cut only when ``2 k_t V(0) >= pi^2``.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..util.validate import check_finite_array, check_positive
from .kinematics import kinematic_model, rotation

__all__ = [
    "ErrorSymbols",
    "ErrorDynamicsDerivation",
    "TrackingErrors",
    "ErrorRates",
    "ErrorTrajectory",
    "error_symbols",
    "eq6_matrix",
    "printed_error_dynamics",
    "derive_error_dynamics",
    "tracking_errors",
    "tracking_errors_core",
    "wrap_angle",
    "error_dynamics",
    "integrate_errors",
]


# --------------------------------------------------------------------------------------------------
# symbolic part
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ErrorSymbols:
    """The sympy symbols of eq. (1), (4), (6), (7) (all real)."""

    x: sp.Symbol
    y: sp.Symbol
    theta: sp.Symbol
    x_r: sp.Symbol
    y_r: sp.Symbol
    theta_r: sp.Symbol
    x_e: sp.Symbol
    y_e: sp.Symbol
    theta_e: sp.Symbol
    v_x: sp.Symbol
    v_y: sp.Symbol
    omega: sp.Symbol
    v_xr: sp.Symbol
    v_yr: sp.Symbol
    omega_r: sp.Symbol


def error_symbols() -> ErrorSymbols:
    """Real sympy symbols named as in the paper (``x_e``, ``theta_e``, ``v_xr``, ...)."""
    names = "x y theta x_r y_r theta_r x_e y_e theta_e v_x v_y omega v_xr v_yr omega_r"
    return ErrorSymbols(*sp.symbols(names, real=True))


def eq6_matrix(theta: sp.Expr) -> sp.Matrix:
    """The matrix of eq. (6), ``[[cos, sin, 0], [-sin, cos, 0], [0, 0, 1]]`` (equal to ``R(theta)^T``)."""
    c, s = sp.cos(theta), sp.sin(theta)
    return sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def printed_error_dynamics(s: ErrorSymbols | None = None) -> sp.Matrix:
    """Right-hand side of eq. (7) exactly as printed, in the error variables (x_e, y_e, theta_e)."""
    s = s or error_symbols()
    return sp.Matrix(
        [
            s.v_xr * sp.cos(s.theta_e) - s.v_yr * sp.sin(s.theta_e) + s.omega * s.y_e - s.v_x,
            s.v_xr * sp.sin(s.theta_e) + s.v_yr * sp.cos(s.theta_e) - s.omega * s.x_e - s.v_y,
            s.omega_r - s.omega,
        ]
    )


@dataclass(frozen=True)
class ErrorDynamicsDerivation:
    """Eq. (7) derived from (1), (4), (6), next to the printed (7).

    Attributes
    ----------
    symbols : ErrorSymbols
        The symbols used.
    errors : sympy.Matrix
        Eq. (6): (x_e, y_e, theta_e) as functions of the poses.
    derived_pose : sympy.Matrix
        d/dt of eq. (6) with (1) and (4) substituted, in the pose variables.
    derived : sympy.Matrix
        The same rates rewritten in the error variables (pose of the reference eliminated with the
        inverse of (6)) and simplified.
    printed : sympy.Matrix
        Eq. (7) as printed.
    difference : sympy.Matrix
        ``simplify(derived - printed)`` (zero when (7) is right).
    """

    symbols: ErrorSymbols
    errors: sp.Matrix
    derived_pose: sp.Matrix
    derived: sp.Matrix
    printed: sp.Matrix
    difference: sp.Matrix

    @property
    def holds(self) -> bool:
        """True when every component of :attr:`difference` simplifies to zero."""
        return all(sp.simplify(e) == 0 for e in self.difference)


def derive_error_dynamics() -> ErrorDynamicsDerivation:
    """Differentiate eq. (6) along eq. (1) and (4) and compare with eq. (7).

    With ``p = (x, y, theta)`` and ``p_r = (x_r, y_r, theta_r)`` functions of time,
    ``d/dt e = d/dt [R(theta)^T (p_r - p)]`` where ``pdot = R(theta) u`` (1) and ``p_rdot = R(theta_r) u_r`` (4).
    The reference pose is then eliminated by ``p_r = p + R(theta) e`` (the inverse of (6)).

    The derivation (about a second of sympy) is done once per process and each call gets its own copies;
    eq. (7) as printed (:func:`printed_error_dynamics`) is read and compared with it on every call.
    """
    s, errors, derived_pose, derived = _derivation()
    derived = derived.as_mutable()
    printed = printed_error_dynamics(s)
    difference = (derived - printed).applyfunc(lambda e: sp.simplify(sp.expand_trig(e)))
    return ErrorDynamicsDerivation(s, errors.as_mutable(), derived_pose.as_mutable(), derived, printed, difference)


@functools.cache
def _derivation() -> tuple[ErrorSymbols, sp.ImmutableMatrix, sp.ImmutableMatrix, sp.ImmutableMatrix]:
    """The part of :func:`derive_error_dynamics` that depends on eq. (1), (4), (6) only (immutable, cached)."""
    s = error_symbols()
    t = sp.Symbol("t", real=True)
    fx, fy, fth, fxr, fyr, fthr = (sp.Function(n, real=True)(t) for n in ("x", "y", "theta", "x_r", "y_r", "theta_r"))
    pose = sp.Matrix([fx, fy, fth])
    ref = sp.Matrix([fxr, fyr, fthr])
    e_t = eq6_matrix(fth) * (ref - pose)
    de = e_t.diff(t)
    robot_rates = kinematic_model(fth, s.v_x, s.v_y, s.omega)  # eq. (1)
    ref_rates = kinematic_model(fthr, s.v_xr, s.v_yr, s.omega_r)  # eq. (4)
    subs_rates = {}
    for f, r in zip(list(pose) + list(ref), list(robot_rates) + list(ref_rates), strict=True):
        subs_rates[f.diff(t)] = r
    de = de.subs(subs_rates)
    to_plain = {fx: s.x, fy: s.y, fth: s.theta, fxr: s.x_r, fyr: s.y_r, fthr: s.theta_r}
    derived_pose = sp.simplify(de.subs(to_plain))
    errors = sp.simplify(e_t.subs(to_plain))
    # inverse of (6): p_r = p + R(theta) e
    back = sp.Matrix([s.x, s.y, s.theta]) + rotation(s.theta) * sp.Matrix([s.x_e, s.y_e, s.theta_e])
    elim = {s.x_r: back[0], s.y_r: back[1], s.theta_r: back[2]}
    derived = sp.simplify(sp.expand_trig(derived_pose.subs(elim)))
    derived = derived.applyfunc(lambda e: sp.simplify(sp.trigsimp(e)))
    return s, sp.ImmutableMatrix(errors), sp.ImmutableMatrix(derived_pose), sp.ImmutableMatrix(derived)


# --------------------------------------------------------------------------------------------------
# numeric part
# --------------------------------------------------------------------------------------------------


def _arrays(**named: object) -> list[np.ndarray]:
    arrays = {k: check_finite_array(k, v) for k, v in named.items()}
    try:
        shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
    except ValueError:
        shapes = ", ".join(f"{k}{a.shape}" for k, a in arrays.items())
        raise ValueError(f"{', '.join(arrays)} must have broadcastable shapes; got {shapes}") from None
    return [np.broadcast_to(a, shape) for a in arrays.values()]


@dataclass(frozen=True)
class TrackingErrors:
    """Tracking errors of eq. (6): robot-frame position error and heading error (numpy arrays)."""

    x_e: np.ndarray
    y_e: np.ndarray
    theta_e: np.ndarray


@dataclass(frozen=True)
class ErrorRates:
    """Right-hand side of eq. (7): (xdot_e, ydot_e, thetadot_e) (numpy arrays)."""

    xe_dot: np.ndarray
    ye_dot: np.ndarray
    theta_e_dot: np.ndarray


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """``angle`` wrapped to ``(-pi, pi]``: ``pi - ((pi - angle) mod 2 pi)`` (so ``-pi`` maps to ``pi``).

    Example (issue 8): ``theta_r - theta = (-pi + 0.05) - (pi - 0.05) = -2 pi + 0.1`` wraps to ``0.1``.
    """
    a = np.asarray(angle, dtype=float)
    return np.pi - np.mod(np.pi - a, 2.0 * np.pi)


def tracking_errors(
    x: np.ndarray,
    y: np.ndarray,
    theta: np.ndarray,
    x_r: np.ndarray,
    y_r: np.ndarray,
    theta_r: np.ndarray,
    *,
    wrap_heading: bool = False,
) -> TrackingErrors:
    """Eq. (6): ``x_e = cos(theta)(x_r - x) + sin(theta)(y_r - y)``,
    ``y_e = -sin(theta)(x_r - x) + cos(theta)(y_r - y)``, ``theta_e = theta_r - theta``.

    Parameters
    ----------
    x, y, theta : array_like
        Robot pose (finite, broadcastable).
    x_r, y_r, theta_r : array_like
        Reference pose.
    wrap_heading : bool
        Wrap theta_e to ``(-pi, pi]`` (:func:`wrap_angle`; default off: eq. 6 as printed).  V of eq. (10) then
        uses the wrapped angle; the closed loop is discontinuous at ``theta_e = +-pi`` (module docstring).

    Returns
    -------
    TrackingErrors
        Arrays of the broadcast shape.
    """
    x, y, th, xr, yr, thr = _arrays(x=x, y=y, theta=theta, x_r=x_r, y_r=y_r, theta_r=theta_r)
    return tracking_errors_core(x, y, th, xr, yr, thr, wrap_heading=bool(wrap_heading))


def tracking_errors_core(x, y, theta, x_r, y_r, theta_r, *, wrap_heading: bool = False) -> TrackingErrors:
    """Eq. (6) without validation, for simulators' inner loops (see :func:`tracking_errors`)."""
    c, s = np.cos(theta), np.sin(theta)
    dx, dy = x_r - x, y_r - y
    te = theta_r - theta
    return TrackingErrors(c * dx + s * dy, -s * dx + c * dy, wrap_angle(te) if wrap_heading else te)


def _rates(xe, ye, te, vxr, vyr, wr, vx, vy, w):
    c, s = np.cos(te), np.sin(te)
    return vxr * c - vyr * s + w * ye - vx, vxr * s + vyr * c - w * xe - vy, wr - w


def error_dynamics(
    xe: np.ndarray,
    ye: np.ndarray,
    theta_e: np.ndarray,
    vxr: np.ndarray,
    vyr: np.ndarray,
    wr: np.ndarray,
    vx: np.ndarray,
    vy: np.ndarray,
    omega: np.ndarray,
) -> ErrorRates:
    """Eq. (7): ``xdot_e = v_xr cos(theta_e) - v_yr sin(theta_e) + omega y_e - v_x``,
    ``ydot_e = v_xr sin(theta_e) + v_yr cos(theta_e) - omega x_e - v_y``, ``thetadot_e = omega_r - omega``.

    Parameters
    ----------
    xe, ye, theta_e : array_like
        Tracking errors of eq. (6).
    vxr, vyr, wr : array_like
        Reference inputs (v_xr, v_yr, omega_r) of eq. (4).
    vx, vy, omega : array_like
        Robot inputs (v_x, v_y, omega) of eq. (1).

    Returns
    -------
    ErrorRates
    """
    arrs = _arrays(xe=xe, ye=ye, theta_e=theta_e, vxr=vxr, vyr=vyr, wr=wr, vx=vx, vy=vy, omega=omega)
    return ErrorRates(*(np.asarray(r, dtype=float) for r in _rates(*arrs)))


@dataclass(frozen=True)
class ErrorTrajectory:
    """Samples of an integrated error trajectory of eq. (7).

    Attributes
    ----------
    t : numpy.ndarray
        Times, shape ``(n + 1,)``.
    x_e, y_e, theta_e : numpy.ndarray
        Errors at those times, shape ``(n + 1,) + state shape``.
    dt : float
        RK4 step.
    """

    t: np.ndarray
    x_e: np.ndarray
    y_e: np.ndarray
    theta_e: np.ndarray
    dt: float


InputLaw = Callable[[float, np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, ...]]


def integrate_errors(
    law: InputLaw, xe0: np.ndarray, ye0: np.ndarray, theta_e0: np.ndarray, *, t_end: float, dt: float
) -> ErrorTrajectory:
    """Integrate eq. (7) in closed loop with classical fixed-step RK4.

    Parameters
    ----------
    law : callable
        ``law(t, x_e, y_e, theta_e) -> (v_xr, v_yr, omega_r, v_x, v_y, omega)``: reference and robot inputs.
    xe0, ye0, theta_e0 : array_like
        Initial errors (finite, broadcastable; a batch of robots is integrated at once).
    t_end, dt : float
        Horizon and step, both > 0; the step is shrunk so that ``t_end`` is hit exactly.

    Returns
    -------
    ErrorTrajectory
    """
    t_end = check_positive("t_end", t_end)
    dt = check_positive("dt", dt)
    e = np.stack([np.asarray(a, dtype=float) for a in _arrays(xe0=xe0, ye0=ye0, theta_e0=theta_e0)])
    n = max(1, int(np.ceil(t_end / dt - 1e-9)))
    h = t_end / n

    def f(t: float, z: np.ndarray) -> np.ndarray:
        return np.stack(_rates(z[0], z[1], z[2], *law(t, z[0], z[1], z[2])))

    out = np.empty((n + 1,) + e.shape)
    out[0] = e
    t = 0.0
    for i in range(n):
        k1 = f(t, e)
        k2 = f(t + h / 2, e + h / 2 * k1)
        k3 = f(t + h / 2, e + h / 2 * k2)
        k4 = f(t + h, e + h * k3)
        e = e + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = (i + 1) * h
        out[i + 1] = e
    times = np.linspace(0.0, t_end, n + 1)
    return ErrorTrajectory(times, out[:, 0], out[:, 1], out[:, 2], h)
