"""Batch simulation of the closed loop: eq. (1) robot, eq. (4) reference, eq. (6) errors, eq. (15) law.

State per robot: the pose ``(x, y, theta)``.  At every evaluation the reference pose and inputs
(eq. 4) give the errors of eq. (6)::

    x_e =  cos(theta) (x_r - x) + sin(theta) (y_r - y)
    y_e = -sin(theta) (x_r - x) + cos(theta) (y_r - y)
    theta_e = theta_r - theta

the law (:func:`omniproof.model.controller._control_core`, eq. 15, "derived" or "printed") gives
``(v_x, v_y, omega)``, and the kinematics of eq. (1) move the robot::

    (xdot, ydot, thetadot) = R(theta) (v_x, v_y, omega).

Integration: classical fixed-step RK4 with step ``dt`` over ``[0, T]`` for all robots at once (arrays
over robots; no Python loop per robot).  Every ``record_every`` steps the run records the pose, the
errors (6), the inputs, the wheel speeds of eq. (2), the octahedron load ``(|v_x| + |v_y| + d|omega|)/V``
(eq. 3), the Lyapunov value of eq. (10), ``V = (x_e^2 + y_e^2 + theta_e^2/k_t)/2``, the gains
k_x, k_y, k_theta and ``omega_B``, ``load_B`` (eq. 11).  At *every* step (not only recorded ones) it
tracks per robot the largest load and wheel speed, the largest increase of V between consecutive
steps, the smallest gains and the last time an error exceeded a tolerance, so that checks do not miss
peaks between records.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.base import OmniBase
from ..model.constraints import require_reference
from ..model.controller import VARIANTS, _control_core
from ..model.error_model import TrackingErrors, wrap_angle
from ..model.error_model import tracking_errors_core as tracking_errors
from ..model.eta import EtaFunction, resolve_eta
from ..model.gains import kt_closed_form
from ..model.raycast import OUTSIDE, SCALE_TO, _base_core, check_target
from ..model.references import Reference, SinusoidReference, _as_reference, per_robot
from ..util.progress import progress
from ..util.validate import check_choice, check_finite_array, check_open_interval, check_positive

__all__ = [
    "SimResult",
    "ErrorState",
    "simulate",
    "initial_errors",
    "tracking_errors",
    "kt_sec4",
    "closed_loop_rhs",
]


#: Tracking errors of eq. (6) (``x_e``, ``y_e``, ``theta_e``): the error model's own result type.
ErrorState = TrackingErrors


def _check_reference(reference) -> Reference:
    return _as_reference(reference)


def _check_pose0(pose0) -> np.ndarray:
    p = check_finite_array("pose0", pose0)
    if p.ndim == 1:
        p = p[None, :]
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"pose0 must have shape (3,) or (N, 3) (x, y, theta per robot); got {p.shape}")
    return p


def _check_steps(T: float, dt: float) -> int:
    """Number of RK4 steps ``T/dt``; ValueError unless it is a positive integer (to 1e-9 relative)."""
    dt = check_positive("dt", dt)
    T = check_positive("T", T)
    ratio = T / dt
    n_steps = int(round(ratio))
    if n_steps < 1 or abs(ratio - n_steps) > 1e-9 * max(1.0, ratio):
        raise ValueError(
            f"T/dt must be a positive integer number of steps; got T = {T!r}, dt = {dt!r} (T/dt = {ratio!r})"
        )
    return n_steps


def _check_record_every(record_every, n_steps: int) -> int:
    """Record interval in steps: an integer >= 1, or None for ``n_steps`` (only 0 and T)."""
    if record_every is None:
        return n_steps
    if isinstance(record_every, bool) or not isinstance(record_every, (int, np.integer)) or record_every < 1:
        raise ValueError(f"record_every must be an integer >= 1 or None; got {record_every!r}")
    return int(record_every)


def _n_robots(reference: Reference, pose0: np.ndarray, *params) -> int:
    sizes = {reference.n_robots, pose0.shape[0], *(np.size(p) for p in params)} - {1}
    if len(sizes) > 1:
        raise ValueError(
            "reference, pose0, V, d, kt must agree on the number of robots N (or be shared, size 1); "
            f"got reference N = {reference.n_robots}, pose0 N = {pose0.shape[0]}, "
            + ", ".join(f"size {np.size(p)}" for p in params)
        )
    return sizes.pop() if sizes else 1


def initial_errors(reference: Reference, pose0, *, wrap_heading: bool = False) -> ErrorState:
    """Eq. (6) at ``t = 0``; shape ``(N,)``.  Sec. 4: ``(0.5, -0.2, pi/4)`` for pose ``(-0.5, 0.2, 0)``."""
    reference = _check_reference(reference)
    p = _check_pose0(pose0)
    n = _n_robots(reference, p)
    r = reference.evaluate(0.0)
    p = np.broadcast_to(p, (n, 3))
    return tracking_errors(p[:, 0], p[:, 1], p[:, 2], r.x_r, r.y_r, r.theta_r, wrap_heading=bool(wrap_heading))


def kt_sec4(
    reference: Reference,
    pose0,
    *,
    d=None,
    eps,
    alpha: float = 1.0,
    mu: float = 0.99,
    base: OmniBase | None = None,
    wrap_heading: bool = False,
) -> np.ndarray:
    """k_t per robot by the closed form (eq. 14, :func:`omniproof.kt_closed_form`) from the initial errors.

    Sec. 4 (V = 2, d = 0.7, eps = 0.01, alpha = 1, mu = 0.99, pose (-0.5, 0.2, 0)) gives 1.6203e-04.
    ``d`` and ``eps`` may be per-robot arrays.  With ``base`` instead of ``d``: the base's lever
    ``D = base.kt_lever()`` takes the place of d (the k_t bound on P).  Returns shape ``(N,)``.
    """
    e = initial_errors(reference, pose0, wrap_heading=wrap_heading)
    n = e.x_e.size
    if base is not None:
        if d is not None:
            raise ValueError("give either base or d, not both")
        d = float(base.kt_lever())
    d = per_robot("d", d, n)
    eps = per_robot("eps", eps, n, lo=0.0, hi=1.0)
    return np.array(
        [kt_closed_form(e.x_e[i], e.y_e[i], e.theta_e[i], d=d[i], eps=eps[i], alpha=alpha, mu=mu) for i in range(n)]
    )


@dataclass(frozen=True)
class SimResult:
    """A batch run.  Recorded arrays have shape ``(M, N)`` (``M`` records, ``N`` robots); ``wheel`` ``(M, n, N)``
    (``n = 4`` wheels for the paper's robot, ``base.n_wheels`` for a base).

    Attributes
    ----------
    t : numpy.ndarray
        Record times, shape ``(M,)`` (always includes 0 and T).
    x, y, theta : numpy.ndarray
        Robot pose.
    x_r, y_r, theta_r, v_xr, v_yr, omega_r : numpy.ndarray
        Reference pose and inputs (eq. 4).
    x_e, y_e, theta_e : numpy.ndarray
        Tracking errors (eq. 6).
    vx, vy, omega : numpy.ndarray
        Inputs of the law (eq. 15).
    wheel : numpy.ndarray
        Wheel speeds of eq. (2), ``(M, 4, N)`` (a base: its rim speeds ``a_i . u``, ``(M, n, N)``).
    load : numpy.ndarray
        Octahedron load ``(|v_x| + |v_y| + d|omega|)/V`` (eq. 3); a base: ``max_i |a_i . u| / V_i``; ``<= 1``
        means inside.
    lyapunov : numpy.ndarray
        V(t) of eq. (10).
    kx, ky, k_theta, omega_B, load_B : numpy.ndarray
        Gains and point B of the construction (eq. 11, 15).
    max_load, max_load_time, max_wheel_speed : numpy.ndarray
        Per robot, over *every* step: largest load, its time, largest ``|v_iw|``; shape ``(N,)``.
    max_lyapunov_increase : numpy.ndarray
        Per robot, largest ``V(t_{k+1}) - V(t_k)`` over consecutive steps (``<= 0`` when V never increased).
    min_kx, min_ky, min_k_theta : numpy.ndarray
        Per robot, smallest gains over every step.
    max_load_B : numpy.ndarray
        Per robot, largest load of B over every step (the construction needs ``< 1``).
    time_to_tol : numpy.ndarray
        Per robot, the first step time after which ``max(|x_e|, |y_e|, |theta_e|) <= tol`` at every step
        to the end (``nan`` when the error is above ``tol`` at T).
    V, d, kt : numpy.ndarray
        Per-robot parameters, shape ``(N,)`` (V and d are NaN when a base is given).
    eta, variant : str
        The eta (name or callable's name) and the law's variant.
    dt, T, tol : float
        Step, horizon, error tolerance for ``time_to_tol``.
    n_steps, record_every : int
        Number of RK4 steps; record interval in steps.
    base : OmniBase or None
        The wheel layout (None: the paper's robot with V and d).
    wrap_heading : bool
        Whether theta_e was wrapped to ``(-pi, pi]``.
    outside : str
        What the run did where B of eq. (11) left P: ``"raise"`` (it never did), ``"record"`` or ``"scale"``.
    b_outside_steps : numpy.ndarray
        Per robot, number of steps at which ``load_B >= 1`` (the input is then outside P or, with
        ``"scale"``, B was pulled back: no proof at those steps); shape ``(N,)``.
    engine : str
        ``"numpy"`` (this module) or ``"fast"`` (:func:`omniproof.simulation.fastbatch.simulate_batch`).
    engine_note : str or None
        Why the numpy path ran when the fast one was asked for (:func:`omniproof.simulation.engine.simulate`).
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    x_r: np.ndarray
    y_r: np.ndarray
    theta_r: np.ndarray
    v_xr: np.ndarray
    v_yr: np.ndarray
    omega_r: np.ndarray
    x_e: np.ndarray
    y_e: np.ndarray
    theta_e: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    omega: np.ndarray
    wheel: np.ndarray
    load: np.ndarray
    lyapunov: np.ndarray
    kx: np.ndarray
    ky: np.ndarray
    k_theta: np.ndarray
    omega_B: np.ndarray
    load_B: np.ndarray
    max_load: np.ndarray
    max_load_time: np.ndarray
    max_wheel_speed: np.ndarray
    max_lyapunov_increase: np.ndarray
    min_kx: np.ndarray
    min_ky: np.ndarray
    min_k_theta: np.ndarray
    max_load_B: np.ndarray
    time_to_tol: np.ndarray
    V: np.ndarray
    d: np.ndarray
    kt: np.ndarray
    eta: str
    variant: str
    dt: float
    T: float
    tol: float
    n_steps: int
    record_every: int
    base: OmniBase | None = None
    wrap_heading: bool = False
    outside: str = "raise"
    b_outside_steps: np.ndarray | None = None
    engine: str = "numpy"
    engine_note: str | None = None

    @property
    def n_robots(self) -> int:
        """Number of robots N."""
        return int(self.x.shape[1])

    @property
    def pose(self) -> np.ndarray:
        """Recorded pose stacked as ``(M, 3, N)``."""
        return np.stack([self.x, self.y, self.theta], axis=1)

    @property
    def errors(self) -> np.ndarray:
        """Recorded errors (eq. 6) stacked as ``(M, 3, N)``."""
        return np.stack([self.x_e, self.y_e, self.theta_e], axis=1)

    @property
    def final_errors(self) -> np.ndarray:
        """Errors at T, shape ``(3, N)``."""
        return np.stack([self.x_e[-1], self.y_e[-1], self.theta_e[-1]])


def closed_loop_rhs(
    t,
    pose,
    reference,
    *,
    V=None,
    d=None,
    kt,
    eta1,
    eta2,
    eta3,
    variant,
    base=None,
    wrap_heading=False,
    outside="record",
):
    """Right-hand side of the closed loop, eq. (1) with the law (15) and errors (6); no validation.

    ``pose`` has shape ``(3, N)``; returns ``(pose_dot, extras)`` where ``extras`` is the tuple
    ``(ErrorState, ReferenceState, control outputs of _control_core)``.  With ``base`` the law is the ray-casting
    construction on its P (:func:`omniproof.model.raycast._base_core`).
    """
    r = reference.evaluate(t)
    return _rhs_from_ref(pose, r, V, d, kt, eta1, eta2, eta3, variant, base, wrap_heading, outside)


def _rhs_from_ref(pose, r, V, d, kt, eta1, eta2, eta3, variant, base=None, wrap=False, outside="record"):
    x, y, th = pose
    c, s = np.cos(th), np.sin(th)
    dx, dy = r.x_r - x, r.y_r - y
    xe = c * dx + s * dy
    ye = -s * dx + c * dy
    te = r.theta_r - th
    if wrap:
        te = wrap_angle(te)
    if base is None:
        out = _control_core(xe, ye, te, r.v_xr, r.v_yr, r.omega_r, V, d, kt, eta1, eta2, eta3, variant)
    else:
        mode = "scale" if outside == "scale" else "record"
        out = _base_core(xe, ye, te, r.v_xr, r.v_yr, r.omega_r, base, kt, eta1, eta2, eta3, mode, SCALE_TO)[:8]
    vx, vy, w = out[0], out[1], out[2]
    pd = np.stack([c * vx - s * vy, s * vx + c * vy, w])
    return pd, (ErrorState(xe, ye, te), r, out)


def _eta_name(eta) -> str:
    if isinstance(eta, (list, tuple, np.ndarray)):
        return "per-robot"
    return eta if isinstance(eta, str) else getattr(eta, "__name__", type(eta).__name__)


def simulate(
    reference: Reference,
    pose0,
    *,
    V=None,
    d=None,
    kt,
    eta: str | EtaFunction = "tanh",
    eta1: str | EtaFunction | None = None,
    eta2: str | EtaFunction | None = None,
    eta3: str | EtaFunction | None = None,
    variant: str = "derived",
    dt: float = 1e-3,
    T: float = 60.0,
    record_every: int | None = 10,
    tol: float = 1e-3,
    eps: float | None = None,
    base: OmniBase | None = None,
    wrap_heading: bool = False,
    outside: str = "raise",
) -> SimResult:
    """Simulate ``N`` robots tracking ``reference`` under the law (15) with fixed-step RK4.

    Parameters
    ----------
    reference : Reference
        ``N`` references, or one shared by all robots: a :class:`~omniproof.model.references.SinusoidReference`
        (evaluated by phasor rotation), a :class:`~omniproof.model.references.CallableReference`, a
        :class:`~omniproof.model.references.SplineReference` or any object with ``n_robots`` and ``evaluate(t)``.
    pose0 : array_like
        Initial pose ``(x, y, theta)``: shape ``(3,)`` (shared) or ``(N, 3)``.
    V, d : float or array of shape (N,)
        Wheel-speed limit and lever arm ``d = L_x + L_y`` of the paper's robot (> 0); omit them with ``base``.
    kt : float or array of shape (N,)
        The constant gain k_t > 0.
    eta, eta1, eta2, eta3 : str or callable
        Shaping functions (see :func:`omniproof.control`); a sequence of N names gives one per robot.
    variant : {"derived", "printed"}
        The law as derived or eq. (15) exactly as printed (the paper's robot only).
    dt, T : float
        RK4 step and horizon (> 0); ``T/dt`` must be an integer (to 1e-9 relative).
    record_every : int or None
        Record every this many steps (and always at 0 and T); None records only 0 and T.
    tol : float
        Error tolerance for :attr:`SimResult.time_to_tol` (> 0).
    eps : float, optional
        When given, the reference condition with this margin is required of the reference (``0 < eps < 1``;
        eq. (5) on the paper's robot, ``base.reference_load <= 1 - eps`` on a base); otherwise the law's own
        requirement, load < 1, is checked.  Checked by the all-time bound of a sum of sinusoids, else on
        every RK4 stage time (a grid: evidence, not proof).
    base : OmniBase, optional
        Any wheel layout: the construction on its polytope P (:mod:`omniproof.model.raycast`); loads and wheel
        speeds are the base's.
    wrap_heading : bool
        Wrap theta_e to ``(-pi, pi]`` (default off: the paper's law; see :func:`omniproof.control`).
    outside : {"raise", "record", "scale"}
        Where B of eq. (11) leaves P (``load_B >= 1``) at an RK4 stage: ``"raise"`` (default) raises
        ValueError naming robot, time and load_B; ``"record"`` applies the law from B as it is (an input
        outside P, counted in ``b_outside_steps`` and seen by the load checks; the Monte Carlo and the k_t probe
        use it); ``"scale"`` pulls B back into P (a base only; fallback without proof,
        :func:`omniproof.model.raycast.pull_back`).

    Returns
    -------
    SimResult
    """
    reference = _check_reference(reference)
    p0 = _check_pose0(pose0)
    outside = check_choice("outside", outside, OUTSIDE)
    wrap = bool(wrap_heading)
    check_target(base, V, d, variant)
    if base is None and outside == "scale":
        raise ValueError("outside='scale' needs a base (omniproof.OmniBase.mecanum(lx, ly, V) for the paper's robot)")
    kt_in = check_finite_array("kt", kt)
    if base is None:
        V_in, d_in = check_finite_array("V", V), check_finite_array("d", d)
        n = _n_robots(reference, p0, V_in, d_in, kt_in)
        V = per_robot("V", V_in, n)
        d = per_robot("d", d_in, n)
    else:
        n = _n_robots(reference, p0, kt_in)
        V = np.full(n, np.nan)
        d = np.full(n, np.nan)
    kt = per_robot("kt", kt_in, n)
    variant = check_choice("variant", variant, VARIANTS)
    dt = check_positive("dt", dt)
    T = check_positive("T", T)
    tol = check_positive("tol", tol)
    n_steps = _check_steps(T, dt)
    record_every = _check_record_every(record_every, n_steps)
    e1 = resolve_eta(eta1 if eta1 is not None else eta, "eta1", n)
    e2 = resolve_eta(eta2 if eta2 is not None else eta, "eta2", n)
    e3 = resolve_eta(eta3 if eta3 is not None else eta, "eta3", n)
    _require_reference(reference, V, d, eps, dt, n_steps, base)

    # Per-robot parameters as (N,) arrays; a shared reference broadcasts against them.
    pose = np.array(np.broadcast_to(p0.T, (3, n)), dtype=float)
    h = dt
    rec_steps = list(range(0, n_steps + 1, record_every))
    if rec_steps[-1] != n_steps:
        rec_steps.append(n_steps)
    m = len(rec_steps)
    names2 = (
        "x y theta x_r y_r theta_r v_xr v_yr omega_r x_e y_e theta_e vx vy omega "
        "load lyapunov kx ky k_theta omega_B load_B"
    ).split()
    rec = {k: np.empty((m, n)) for k in names2}
    n_wheels = 4 if base is None else base.n_wheels
    wheel = np.empty((m, n_wheels, n))
    max_load = np.full(n, -np.inf)
    max_load_time = np.zeros(n)
    max_wheel = np.zeros(n)
    max_dV = np.full(n, -np.inf)
    min_kx = np.full(n, np.inf)
    min_ky = np.full(n, np.inf)
    min_kth = np.full(n, np.inf)
    max_load_B = np.full(n, -np.inf)
    b_out = np.zeros(n, dtype=np.int64)
    last_above = np.full(n, -1, dtype=np.int64)
    prev_lyap = None
    j = 0
    stepper = _Stepper(reference, 0.5 * h)  # stage times t_k, t_k + h/2, t_k + h
    r_next = stepper.state()
    args = (V, d, kt, e1, e2, e3, variant, base, wrap, outside)
    check = outside == "raise"
    for k in progress(range(n_steps + 1), total=n_steps + 1, desc="simulate"):
        t = k * h
        r0 = r_next
        k1, (err, _, out) = _rhs_from_ref(pose, r0, *args)
        if check:
            _raise_outside(out, t)
        # --- per-step tracking at t_k (stage 1 of RK4 is the state at the step point) ---
        vx, vy, w = out[0], out[1], out[2]
        if base is None:
            dw = d * w
            wh = np.stack([vx - vy - dw, vx + vy + dw, vx + vy - dw, vx - vy + dw])
            load = (np.abs(vx) + np.abs(vy) + d * np.abs(w)) / V
        else:
            wh = base.matrix[:, 0, None] * vx + base.matrix[:, 1, None] * vy + base.matrix[:, 2, None] * w
            load = (np.abs(wh) / base.limits[:, None]).max(axis=0)
        absw = np.abs(wh).max(axis=0)
        lyap = 0.5 * (err.x_e * err.x_e + err.y_e * err.y_e + err.theta_e * err.theta_e / kt)
        upd = load > max_load
        max_load = np.where(upd, load, max_load)
        max_load_time = np.where(upd, t, max_load_time)
        np.maximum(max_wheel, absw, out=max_wheel)
        if prev_lyap is not None:
            np.maximum(max_dV, lyap - prev_lyap, out=max_dV)
        prev_lyap = lyap
        np.minimum(min_kx, out[3], out=min_kx)
        np.minimum(min_ky, out[4], out=min_ky)
        np.minimum(min_kth, out[5], out=min_kth)
        np.maximum(max_load_B, out[7], out=max_load_B)
        b_out += out[7] >= 1.0
        above = np.maximum(np.maximum(np.abs(err.x_e), np.abs(err.y_e)), np.abs(err.theta_e)) > tol
        last_above = np.where(above, k, last_above)
        if j < m and rec_steps[j] == k:
            vals = (
                pose[0], pose[1], pose[2], r0.x_r, r0.y_r, r0.theta_r, r0.v_xr, r0.v_yr, r0.omega_r,
                err.x_e, err.y_e, err.theta_e, vx, vy, w, load, lyap, out[3], out[4], out[5], out[6], out[7],
            )  # fmt: skip
            for name, v in zip(names2, vals, strict=True):
                rec[name][j] = v
            wheel[j] = wh
            j += 1
        if k == n_steps:
            break
        # --- RK4 step ---
        r_half = stepper.advance()
        r_next = stepper.advance()
        k2, (_, _, o2) = _rhs_from_ref(pose + 0.5 * h * k1, r_half, *args)
        k3, (_, _, o3) = _rhs_from_ref(pose + 0.5 * h * k2, r_half, *args)
        k4, (_, _, o4) = _rhs_from_ref(pose + h * k3, r_next, *args)
        if check:
            for o, ts in ((o2, t + 0.5 * h), (o3, t + 0.5 * h), (o4, t + h)):
                _raise_outside(o, ts)
        pose = pose + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not np.all(np.isfinite(pose)):
            bad = int(np.argmax(~np.all(np.isfinite(pose), axis=0)))
            raise FloatingPointError(f"simulation diverged (non-finite pose) for robot {bad} at t = {(k + 1) * h:.6g}")

    if n_steps == 0:  # pragma: no cover - excluded by validation
        max_dV[:] = 0.0
    ttol = np.where(last_above >= n_steps, np.nan, (last_above + 1) * h)
    t_rec = np.array(rec_steps, dtype=float) * h
    return SimResult(
        t=t_rec,
        **rec,
        wheel=wheel,
        max_load=max_load,
        max_load_time=max_load_time,
        max_wheel_speed=max_wheel,
        max_lyapunov_increase=max_dV,
        min_kx=min_kx,
        min_ky=min_ky,
        min_k_theta=min_kth,
        max_load_B=max_load_B,
        time_to_tol=ttol,
        V=V,
        d=d,
        kt=kt,
        eta=_eta_name(eta) if eta1 is None and eta2 is None and eta3 is None else "custom",
        variant=variant,
        dt=dt,
        T=T,
        tol=tol,
        n_steps=n_steps,
        record_every=record_every,
        base=base,
        wrap_heading=wrap,
        outside=outside,
        b_outside_steps=b_out,
    )


def _raise_outside(out, t: float) -> None:
    """``outside="raise"``: ValueError naming robot, time and load_B where B of eq. (11) is not inside P."""
    load_B = out[7]
    if np.any(load_B >= 1.0):
        i = int(np.argmax(load_B >= 1.0))
        raise ValueError(
            f"B = OA + AB of eq. (11) left the admissible set for robot {i} at t = {t:.6g}: load_B = "
            f"{float(np.ravel(load_B)[i]):.6g} >= 1 (k_t too large for the errors, see eq. (13), or the reference "
            "breaks the base's reference condition); the law would command an input outside P. Pass "
            "outside='record' to apply it and count the violation, or outside='scale' (a base) for a fallback "
            "without proof"
        )


class _Stepper:
    """The reference at ``0, h, 2h, ...``: phasor rotation for a sum of sinusoids, ``evaluate`` otherwise."""

    def __init__(self, reference: Reference, h: float) -> None:
        self._fast = reference.stepper(h) if isinstance(reference, SinusoidReference) else None
        self._ref, self._h, self._j = reference, h, 0

    def _at(self):
        r = self._ref.evaluate(np.asarray(self._j * self._h))
        return r

    def state(self):
        return self._fast.state() if self._fast is not None else self._at()

    def advance(self):
        if self._fast is not None:
            return self._fast.advance()
        self._j += 1
        return self._at()


def _require_reference(reference: Reference, V, d, eps, dt: float, n_steps: int, base: OmniBase | None = None) -> None:
    """The reference condition for the reference (``eps`` None: the law's need, load < 1, taken as eps = 1e-12).

    Paper's robot: eq. (5).  A base: ``base.reference_load <= 1 - eps`` when ``eps`` is given (the condition that
    keeps OA of eq. (12) in P for every theta_e), else its load < 1.  The all-time bound
    :meth:`SinusoidReference.load_bound` settles most sums of sinusoids; for the others (and every other
    reference) the RK4 stage times are checked (chunked: a grid, evidence, not proof) and the worst robot goes
    through :func:`omniproof.model.constraints.require_reference` or the base check, whose ValueError names the
    time and the margin.
    """
    given = eps is not None
    eps = 1e-12 if eps is None else check_open_interval("eps", eps, 0.0, 1.0)
    bound = 1.0 - eps
    n = V.size
    if isinstance(reference, SinusoidReference):
        lb = reference.load_bound(V=V, d=d) if base is None else reference.load_bound(base=base)
        bad_idx = np.flatnonzero(np.broadcast_to(lb, (n,)) > bound)
        if bad_idx.size == 0:
            return
        sub = reference.select(bad_idx)
        terms = sub.n_terms
    else:
        bad_idx = np.arange(n)
        sub = reference
        terms = 1
    Vb, db = V[bad_idx], d[bad_idx]
    times = np.arange(2 * n_steps + 1) * (0.5 * dt)
    chunk = max(1, int(2e6 // max(1, bad_idx.size * terms * 3)))
    for i0 in range(0, times.size, chunk):
        tt = times[i0 : i0 + chunk]
        r = sub.evaluate(tt)
        if base is None:
            load = (np.abs(r.v_xr) + np.abs(r.v_yr) + db * np.abs(r.omega_r)) / Vb
        else:
            load = base._load(r.v_xr, r.v_yr, r.omega_r)
            if given:
                load = np.maximum(load, base._load(r.v_xr, r.v_yr, -r.omega_r))
        load = np.broadcast_to(load, tt.shape + (max(bad_idx.size, load.shape[-1]),))
        if np.any(load > bound):
            jr = int(np.argmax(load.max(axis=0)))
            jref = jr if sub.n_robots > 1 else 0
            robot = int(bad_idx[jr]) if jr < bad_idx.size else jr
            if base is not None:
                k = int(np.argmax(load[:, jr]))
                what = "base.reference_load (the load of (v_xr, v_yr, +-omega_r))" if given else "its load"
                raise ValueError(
                    f"reference of robot {robot} breaks the reference condition of the base at t = {tt[k]:.6g}: "
                    f"{what} {load[k, jr]:.6g} > 1 - eps = {bound:.12g} (by {load[k, jr] - bound:.3g})"
                )
            try:
                require_reference(
                    r.v_xr[:, jref],
                    r.v_yr[:, jref],
                    r.omega_r[:, jref],
                    V=float(Vb[jr]),
                    d=float(db[jr]),
                    eps=eps,
                    t=tt,
                )
            except ValueError as exc:
                raise ValueError(f"reference of robot {robot}: {exc}") from None
