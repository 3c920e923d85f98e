"""The law of eq. (15) in casadi symbols, and a tight cvodes reference for the RK4 simulator.

This module writes the closed loop a second time, independently of numpy: the reference of
eq. (4) (sums of sinusoids), the errors of eq. (6), the law (15) ("derived" and "printed" as in
:mod:`omniproof.model.controller`) and the kinematics of eq. (1), all as casadi ``SX`` expressions.  Guards:
``sin(theta_e)/theta_e`` is ``if_else(theta_e == 0, 1, sin(theta_e)/theta_e')`` with ``theta_e' = 1`` at 0,
so both branches are finite; the gains divide the same way (0 when the error is 0); casadi's
``sign(0) = 0`` as numpy's.

:func:`reference_trajectory` integrates a few robots with casadi's adaptive BDF integrator cvodes
(``integrator(name, "cvodes", dae, t0, tout)``, abstol = reltol = 1e-12 by default, 1e-13 in the study).
:func:`accuracy_study` measures the worst pose error of fixed-step RK4
(:func:`omniproof.simulation.closed_loop.simulate`) against it along the whole trajectory for several steps dt,
and the observed order ``log(err(dt_1)/err(dt_2)) / log(dt_1/dt_2)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..model.controller import VARIANTS
from ..model.references import SinusoidReference, per_robot
from ..util.validate import check_choice, check_finite_array, check_positive

__all__ = [
    "CASADI_ETAS",
    "law_function",
    "law_numeric",
    "reference_trajectory",
    "CvodesTrajectory",
    "AccuracyStudy",
    "accuracy_study",
]

#: The shipped eta functions of :mod:`omniproof.model.eta`, written in casadi.
CASADI_ETAS = {
    "tanh": lambda x: ca.tanh(x),
    "rational": lambda x: x / (1.0 + x),
    "exp": lambda x: -ca.expm1(-x),
}


def _check_eta(eta: str) -> str:
    return check_choice("eta", eta, tuple(CASADI_ETAS))


def _sinc(x):
    safe = ca.if_else(x == 0, 1.0, x)
    return ca.if_else(x == 0, 1.0, ca.sin(safe) / safe)


def _safe_div(num, den):
    safe = ca.if_else(den == 0, 1.0, den)
    return ca.if_else(den == 0, 0.0, num / safe)


def _law(xe, ye, te, vxr, vyr, wr, V, d, kt, eta: str, variant: str):
    """Eq. (15) in casadi expressions; mirrors :func:`omniproof.model.controller._control_core` term by term."""
    f = CASADI_ETAS[eta]
    c = ca.cos(te)
    ax = vxr * c
    ay = vyr * c
    wB = wr + kt * (vxr * ye - vyr * xe) * _sinc(te)
    dwB = d * ca.fabs(wB) if variant == "derived" else d * wB
    vx = ax + f(ca.fabs(xe)) * (ca.sign(xe) * (V - ca.fabs(ay) - dwB) - ax)
    vy = ay + f(ca.fabs(ye)) * (ca.sign(ye) * (V - ca.fabs(vx) - dwB) - ay)
    dP = ca.sign(te) * (V - ca.fabs(vx) - ca.fabs(vy)) / d - wB
    omega = wB + f(ca.fabs(te)) * dP  # eta_3 (derived) or eta_2 (printed): the same function here
    kx = _safe_div(vx - ax, xe)
    ky = _safe_div(vy - ay, ye)
    kth = _safe_div(omega - wB, te) if variant == "derived" else f(ca.fabs(te)) * dP
    load_B = (ca.fabs(ax) + ca.fabs(ay) + d * ca.fabs(wB)) / V
    return vx, vy, omega, kx, ky, kth, wB, load_B


def law_function(*, eta: str = "tanh", variant: str = "derived") -> ca.Function:
    """casadi Function ``(x_e, y_e, theta_e, v_xr, v_yr, omega_r, V, d, k_t) -> (v_x, v_y, omega, k_x, k_y,
    k_theta, omega_B, load_B)`` of eq. (15) on scalars (``.map(n)`` for many points)."""
    eta = _check_eta(eta)
    variant = check_choice("variant", variant, VARIANTS)
    names = ["xe", "ye", "theta_e", "vxr", "vyr", "wr", "V", "d", "kt"]
    syms = [ca.SX.sym(n) for n in names]
    outs = _law(*syms, eta, variant)
    out_names = ["vx", "vy", "omega", "kx", "ky", "k_theta", "omega_B", "load_B"]
    return ca.Function(f"law_{variant}_{eta}", syms, list(outs), names, out_names)


def law_numeric(xe, ye, theta_e, vxr, vyr, wr, *, V, d, kt, eta: str = "tanh", variant: str = "derived"):
    """Evaluate the casadi law at 1-D arrays of points (same length ``n``); returns 8 arrays of shape ``(n,)``.

    Used to check the numpy kernel against an independent implementation.
    """
    cols = [
        check_finite_array(k, v).ravel()
        for k, v in zip(("xe", "ye", "theta_e", "vxr", "vyr", "wr"), (xe, ye, theta_e, vxr, vyr, wr), strict=True)
    ]
    n = max(c.size for c in cols)
    cols = [np.broadcast_to(c, (n,)) for c in cols]
    p = [per_robot(k, v, n) for k, v in (("V", V), ("d", d), ("kt", kt))]
    f = law_function(eta=eta, variant=variant).map(n)
    res = f(*[ca.DM(np.asarray(c, dtype=float)).T for c in cols + p])
    return tuple(np.asarray(r, dtype=float).ravel() for r in res)


def _reference_sx(reference: SinusoidReference, j: int, t):
    """Reference pose and inputs of robot ``j`` at symbolic time ``t`` (eq. 4)."""
    a, w, p, off = reference.amplitude[:, j], reference.frequency[:, j], reference.phase[:, j], reference.offset[:, j]
    q, qd = [], []
    for i in range(3):
        q.append(off[i] + sum(a[i, k] * ca.sin(w[i, k] * t + p[i, k]) for k in range(a.shape[1])))
        qd.append(sum(a[i, k] * w[i, k] * ca.cos(w[i, k] * t + p[i, k]) for k in range(a.shape[1])))
    ct, st = ca.cos(q[2]), ca.sin(q[2])
    return q[0], q[1], q[2], ct * qd[0] + st * qd[1], -st * qd[0] + ct * qd[1], qd[2]


@dataclass(frozen=True)
class CvodesTrajectory:
    """Poses integrated by cvodes at ``t``: ``x, y, theta`` of shape ``(M, N)``; tolerances used."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    abstol: float
    reltol: float
    eta: str
    variant: str

    @property
    def pose(self) -> np.ndarray:
        """Poses stacked as ``(M, 3, N)``."""
        return np.stack([self.x, self.y, self.theta], axis=1)


def reference_trajectory(
    reference: SinusoidReference,
    pose0,
    *,
    V,
    d,
    kt,
    t_out,
    eta: str = "tanh",
    variant: str = "derived",
    abstol: float = 1e-12,
    reltol: float = 1e-12,
    max_robots: int = 16,
) -> CvodesTrajectory:
    """Integrate the closed loop (1), (6), (15) of a few robots with cvodes, output at ``t_out``.

    Parameters are those of :func:`omniproof.simulation.closed_loop.simulate` (``pose0`` shape ``(3,)`` or
    ``(N, 3)``; ``V``, ``d``, ``kt`` scalars or ``(N,)``).  ``t_out`` is an increasing 1-D array
    starting at 0.  At most ``max_robots`` robots (this is an accuracy reference, not a batch simulator).
    """
    if not isinstance(reference, SinusoidReference):
        raise ValueError(f"reference must be a SinusoidReference; got {type(reference).__name__}")
    eta = _check_eta(eta)
    variant = check_choice("variant", variant, VARIANTS)
    abstol = check_positive("abstol", abstol)
    reltol = check_positive("reltol", reltol)
    p0 = check_finite_array("pose0", pose0)
    if p0.ndim == 1:
        p0 = p0[None, :]
    if p0.ndim != 2 or p0.shape[1] != 3:
        raise ValueError(f"pose0 must have shape (3,) or (N, 3); got {p0.shape}")
    n = max(reference.n_robots, p0.shape[0], np.size(V), np.size(d), np.size(kt))
    if n > max_robots:
        raise ValueError(f"reference_trajectory is for a few robots: N must be <= max_robots = {max_robots}; got {n}")
    V, d, kt = (per_robot(k, v, n) for k, v in (("V", V), ("d", d), ("kt", kt)))
    p0 = np.broadcast_to(p0, (n, 3))
    t_out = check_finite_array("t_out", t_out)
    if t_out.ndim != 1 or t_out[0] != 0.0 or np.any(np.diff(t_out) <= 0):
        raise ValueError("t_out must be a strictly increasing 1-D array starting at 0")
    t = ca.SX.sym("t")
    xs = ca.SX.sym("pose", 3 * n)
    rhs = []
    for j in range(n):
        x, y, th = xs[3 * j], xs[3 * j + 1], xs[3 * j + 2]
        xr, yr, thr, vxr, vyr, wr = _reference_sx(reference, j if reference.n_robots > 1 else 0, t)
        c, s = ca.cos(th), ca.sin(th)
        xe = c * (xr - x) + s * (yr - y)
        ye = -s * (xr - x) + c * (yr - y)
        te = thr - th
        vx, vy, w = _law(xe, ye, te, vxr, vyr, wr, float(V[j]), float(d[j]), float(kt[j]), eta, variant)[:3]
        rhs += [c * vx - s * vy, s * vx + c * vy, w]
    dae = {"x": xs, "t": t, "ode": ca.vertcat(*rhs)}
    opts = {"abstol": abstol, "reltol": reltol, "max_num_steps": 10**7}
    F = ca.integrator("omniproof_cvodes", "cvodes", dae, 0.0, t_out[1:], opts)
    out = np.asarray(F(x0=ca.DM(p0.ravel()))["xf"], dtype=float)  # (3n, M-1)
    traj = np.concatenate([p0.ravel()[:, None], out], axis=1).reshape(n, 3, -1)
    return CvodesTrajectory(t_out, traj[:, 0].T, traj[:, 1].T, traj[:, 2].T, abstol, reltol, eta, variant)


@dataclass(frozen=True)
class AccuracyStudy:
    """Worst pose error of RK4 against cvodes along the trajectory, for several steps.

    Attributes
    ----------
    dts : tuple of float
        RK4 steps.
    worst_pose_error : tuple of float
        ``max over records and robots of max(|x - x_ref|, |y - y_ref|, |theta - theta_ref|)``.
    worst_time : tuple of float
        Time of that worst error.
    final_pose_error : tuple of float
        The same at T only (says little: errors peak early).
    observed_order : tuple of float
        ``log(err_i / err_{i+1}) / log(dt_i / dt_{i+1})`` for consecutive steps.
    fitted_order : float
        Slope of the least-squares line through ``(log dt, log err)`` over all steps (nan for one step).
    reference_error : float
        Worst pose difference between cvodes at the tolerances used and at 10x looser ones (an upper
        estimate of its error): how far the reference itself can be trusted (well below the RK4 errors).
    record_interval, T, abstol, reltol : float
        Comparison grid spacing, horizon and cvodes tolerances.
    eta, variant : str
        The law used.
    """

    dts: tuple[float, ...]
    worst_pose_error: tuple[float, ...]
    worst_time: tuple[float, ...]
    final_pose_error: tuple[float, ...]
    observed_order: tuple[float, ...]
    fitted_order: float
    reference_error: float
    record_interval: float
    T: float
    abstol: float
    reltol: float
    eta: str
    variant: str

    def error_at(self, dt: float) -> float:
        """Worst pose error measured for step ``dt`` (ValueError when it was not studied)."""
        for a, e in zip(self.dts, self.worst_pose_error, strict=True):
            if math.isclose(a, dt, rel_tol=1e-12):
                return e
        raise ValueError(f"dt must be one of the studied steps {self.dts}; got {dt!r}")

    def table(self, digits: int = 2) -> str:
        """Rows ``dt  worst error  at t  order``, errors to ``digits`` decimals of their mantissa, orders to
        ``digits`` decimals.  ``digits=0`` gives one significant digit and leaves out the time of the worst
        error (near-ties move it): coarse enough to print the same on any machine."""
        if not isinstance(digits, int) or digits < 0:
            raise ValueError(f"digits must be an integer >= 0; got {digits!r}")
        lines = ["dt        worst pose error   " + ("at t [s]   " if digits else "") + "observed order"]
        for i, (dt, e, tw) in enumerate(zip(self.dts, self.worst_pose_error, self.worst_time, strict=True)):
            order = f"{self.observed_order[i - 1]:.{digits}f}" if i > 0 else "-"
            at = f"{tw:<10.2f} " if digits else ""
            lines.append(f"{dt:<9.0e} {e:<18.{digits}e} {at}{order}")
        ref = f"{self.reference_error:.{max(digits - 1, 0)}e}"
        lines.append(f"fitted order {self.fitted_order:.{digits}f}; cvodes reference trusted to {ref}")
        return "\n".join(lines)


def accuracy_study(
    reference: SinusoidReference,
    pose0,
    *,
    V,
    d,
    kt,
    dts=(1e-2, 5e-3, 2e-3, 1e-3),
    T: float = 60.0,
    record_interval: float = 1e-2,
    eta: str = "tanh",
    variant: str = "derived",
    abstol: float = 1e-13,
    reltol: float = 1e-13,
) -> AccuracyStudy:
    """RK4 (:func:`omniproof.simulation.closed_loop.simulate`) vs cvodes (:func:`reference_trajectory`) for each ``dt``.

    The comparison uses every point of a grid of spacing ``record_interval`` over ``[0, T]`` (each
    ``dt`` must divide it), so the worst error along the trajectory is measured, not only at T.
    """
    from .closed_loop import simulate

    record_interval = check_positive("record_interval", record_interval)
    T = check_positive("T", T)
    dts = tuple(check_positive("dts", x) for x in dts)
    if not dts:
        raise ValueError("dts must name at least one step")
    n_rec = int(round(T / record_interval))
    if abs(T / record_interval - n_rec) > 1e-9 * n_rec:
        raise ValueError(f"record_interval must divide T; got T = {T!r}, record_interval = {record_interval!r}")
    t_out = np.arange(n_rec + 1) * record_interval
    kw = dict(V=V, d=d, kt=kt, t_out=t_out, eta=eta, variant=variant)
    ref = reference_trajectory(reference, pose0, abstol=abstol, reltol=reltol, **kw)
    loose = reference_trajectory(reference, pose0, abstol=10 * abstol, reltol=10 * reltol, **kw)
    ref_err = float(np.max(np.abs(ref.pose - loose.pose)))
    worst, at, final = [], [], []
    for dt in dts:
        every = int(round(record_interval / dt))
        if every < 1 or abs(record_interval / dt - every) > 1e-9 * every:
            raise ValueError(f"dts must divide record_interval = {record_interval!r}; got dt = {dt!r}")
        r = simulate(reference, pose0, V=V, d=d, kt=kt, eta=eta, variant=variant, dt=dt, T=T, record_every=every)
        err = np.max(np.abs(r.pose - ref.pose), axis=1)  # (M, N)
        i, _ = np.unravel_index(int(np.argmax(err)), err.shape)
        worst.append(float(err.max()))
        at.append(float(r.t[i]))
        final.append(float(err[-1].max()))
    order = tuple(float(math.log(worst[i] / worst[i + 1]) / math.log(dts[i] / dts[i + 1])) for i in range(len(dts) - 1))
    fitted = float(np.polyfit(np.log(dts), np.log(worst), 1)[0]) if len(dts) > 1 else float("nan")
    return AccuracyStudy(
        dts,
        tuple(worst),
        tuple(at),
        tuple(final),
        order,
        fitted,
        ref_err,
        record_interval,
        T,
        abstol,
        reltol,
        eta,
        variant,
    )
