"""Sampled (zero-order-hold) control of the kinematics of eq. (1), batched over robots.

The paper's law (15) is a continuous-time feedback; a robot computes it every control period ``h``
and holds it.  :func:`simulate_sampled` does that for ``N`` robots at once:

- at each sample ``t_k = k h`` the (optionally noisy) pose gives the errors of eq. (6), and the law,
  a function of the errors and the reference inputs of eq. (4)
  (:class:`omniproof.model.baselines.Law`), gives the wheel speeds sent to the motors;
- between samples the wheel commands are held and the plant, eq. (1) with the twist ``A^+ w`` of the
  actual wheel speeds, is integrated by classical RK4 with ``substeps`` substeps of ``delta = h/substeps``
  (default: the fewest substeps with ``delta <= 1 ms``), not at the control period;
- the motors either follow the command at once or through a first-order lag
  ``tau dw/dt = w_cmd - w`` (``lag = tau``; solved exactly within the hold, motors start at rest);
- measurement noise: ``sigma`` times standard normal draws added to ``(x, y, theta)`` (m, m, rad) at
  each sample, from a stream per robot, ``SeedSequence(seed, spawn_key=(key,))`` with ``key =
  noise_keys[j]``, so a robot's noise does not depend on the rest of the batch or on the law.

Measured per robot (true errors, not the noisy ones):

- ``max_load``: ``max_k max_i |w_i(t_k)| / V_i`` of the wheel speeds sent; ``max_command_load`` the same
  of the command before limiting (``A u_cmd``); ``steps_over_limit``: samples with load ``> 1 + LOAD_TOL``;
- ``time_to_tol``: the earliest substep time after which ``max(|x_e|, |y_e|, |theta_e|) <= tol`` for the
  rest of the horizon (``inf`` if the error is above ``tol`` at T); ``converged`` iff finite;
- ``iae = int_0^T (|x_e| + |y_e| + |theta_e|) dt`` by the trapezoid rule on the substep grid;
- ``final_error = max(|x_e|, |y_e|, |theta_e|)`` at T;
- V of eq. (10), ``(x_e^2 + y_e^2 + theta_e^2/k_t)/2``, at the samples: the largest increase between
  consecutive samples relative to V(0), and the number of sample intervals where it rose by more
  than ``LYAP_TOL V(0)``;
- roller slip ``||A A^+ w - w||_2`` at the samples (max, mean); the law's compute time.

A robot whose errors exceed ``DIVERGED`` (1e6) or whose law returns non-finite numbers is marked
``diverged`` and stopped (twist 0) from then on.  The interface is per-robot arrays, the law as a
function of errors and reference inputs, ``h`` and ``substeps`` as numbers, so that a compiled kernel
can mirror it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..model.baselines import Law, LawOutput, WheelLimit
from ..model.references import ReferenceStepper, SinusoidReference
from ..util.progress import progress
from ..util.validate import check_finite_array, check_int, check_positive

__all__ = [
    "SampledResult",
    "simulate_sampled",
    "default_substeps",
    "MAX_SUBSTEP",
    "LOAD_TOL",
    "LYAP_TOL",
    "DIVERGED",
    "CONV_TOL",
]

#: Largest RK4 substep used by default between samples (s).
MAX_SUBSTEP = 1e-3
#: A sample is over the limit when its load exceeds 1 + LOAD_TOL (the Monte Carlo's tolerance).
LOAD_TOL = 1e-12
#: V (eq. 10) counts as increasing over a sample interval when it rose by more than LYAP_TOL V(0).
LYAP_TOL = 1e-8
#: Errors above this mark a robot as diverged.
DIVERGED = 1e6
#: Default convergence tolerance (m and rad), as in issue 9: max(|x_e|, |y_e|, |theta_e|) <= 1e-3.
CONV_TOL = 1e-3
_NOISE_BLOCK = 256


def default_substeps(h: float) -> int:
    """The fewest RK4 substeps per control period with substep ``h / substeps <= MAX_SUBSTEP`` (1 ms)."""
    h = check_positive("h", h)
    return max(1, math.ceil(h / MAX_SUBSTEP - 1e-9))


@dataclass(frozen=True)
class SampledResult:
    """A batch of sampled-control runs.  Per-robot fields have shape ``(N,)``; records ``(M, N)``.

    Attributes
    ----------
    law : str
        The law's name.
    max_load, max_command_load : numpy.ndarray
        Largest wheel load of what was sent to the motors, and of the command before limiting.
    steps_over_limit : numpy.ndarray
        Samples whose sent load exceeded ``1 + LOAD_TOL`` (int).
    time_to_tol : numpy.ndarray
        See the module docstring; ``inf`` when never reached.
    iae, final_error : numpy.ndarray
        Integral of ``|x_e| + |y_e| + |theta_e|`` and ``max |error|`` at T.
    max_lyapunov_increase_rel : numpy.ndarray
        Largest ``(V(t_{k+1}) - V(t_k)) / V(0)`` over sample intervals (``<= 0`` if V never rose).
    lyapunov_increases : numpy.ndarray
        Number of sample intervals where V rose by more than ``LYAP_TOL V(0)`` (int).
    slip_max, slip_mean : numpy.ndarray
        Roller-slip residual at the samples, m/s.
    diverged : numpy.ndarray
        True when the run was stopped (errors above DIVERGED or a non-finite law output).
    law_seconds : float
        Wall time spent in the law over the run (all robots).
    t, x_e, y_e, theta_e, load, command_load : numpy.ndarray
        Records at every ``record_every``-th sample (and at T for the errors): times ``(M,)``, true errors,
        sent and commanded loads (``nan`` at T, where no command is computed).
    h, delta, T, noise, lag, tol : float
        Control period, RK4 substep, horizon, noise sigma, motor time constant (0: none), tolerance.
    substeps, n_samples : int
    engine : str
        ``"numpy"`` (this module) or ``"fast"`` (the compiled kernel,
        :func:`omniproof.simulation.fastzoh.simulate_sampled_fast`, where ``law_seconds`` is nan: the law runs
        inside the kernel and is not timed apart from the plant).
    engine_note : str or None
        Why :func:`omniproof.simulation.engine.simulate_sampled` ran numpy under ``engine="auto"``.
    """

    law: str
    max_load: np.ndarray
    max_command_load: np.ndarray
    steps_over_limit: np.ndarray
    time_to_tol: np.ndarray
    iae: np.ndarray
    final_error: np.ndarray
    max_lyapunov_increase_rel: np.ndarray
    lyapunov_increases: np.ndarray
    slip_max: np.ndarray
    slip_mean: np.ndarray
    diverged: np.ndarray
    law_seconds: float
    t: np.ndarray
    x_e: np.ndarray
    y_e: np.ndarray
    theta_e: np.ndarray
    load: np.ndarray
    command_load: np.ndarray
    h: float
    delta: float
    T: float
    noise: float
    lag: float
    tol: float
    substeps: int
    n_samples: int
    engine: str = "numpy"
    engine_note: str | None = None

    @property
    def n_robots(self) -> int:
        """Number of robots N."""
        return int(self.max_load.shape[0])

    @property
    def converged(self) -> np.ndarray:
        """Per robot: ``time_to_tol`` finite (errors within ``tol`` from some time to T)."""
        return np.isfinite(self.time_to_tol)

    @property
    def seconds_per_step(self) -> float:
        """Law compute time per control step and robot (batch time divided by the robots)."""
        return self.law_seconds / (self.n_samples * self.n_robots)


def _pose0(pose0, n_ref: int) -> np.ndarray:
    p = check_finite_array("pose0", pose0)
    if p.ndim == 1:
        p = p[None, :]
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"pose0 must have shape (3,) or (N, 3) (x, y, theta per robot); got {p.shape}")
    return p


class _Noise:
    """Per-robot normal draws in blocks, one stream per key (robots sharing a key share draws)."""

    def __init__(self, sigma: float, seed: int, keys: np.ndarray) -> None:
        self.sigma = sigma
        self.seed = seed
        self.unique, self.inverse = np.unique(keys, return_inverse=True)
        ss = [np.random.SeedSequence(seed, spawn_key=(int(k),)) for k in self.unique]
        self.gens = [np.random.default_rng(s) for s in ss]
        self.block = None
        self.pos = _NOISE_BLOCK

    def draw(self) -> np.ndarray:
        """Noise for the next sample, shape ``(3, N)``."""
        if self.pos == _NOISE_BLOCK:
            self.block = np.stack([g.standard_normal((_NOISE_BLOCK, 3)) for g in self.gens], axis=-1)
            self.pos = 0
        out = self.block[self.pos][:, self.inverse]
        self.pos += 1
        return self.sigma * out


def _checked(reference, pose0, law, kt, h, T, substeps, noise, lag, tol, seed, record_every, noise_keys):
    """The validated arguments of :func:`simulate_sampled` (shared with the fast kernel,
    :func:`omniproof.simulation.fastzoh.simulate_sampled_fast`, so that both refuse the same input the same way)."""
    if not isinstance(reference, SinusoidReference):
        raise ValueError(f"reference must be a SinusoidReference; got {type(reference).__name__}")
    limit = getattr(law, "limit", None)
    if not isinstance(limit, WheelLimit) or not callable(law):
        raise ValueError("law must be a callable with a WheelLimit 'limit' (see omniproof.model.baselines.Law)")
    p0 = _pose0(pose0, reference.n_robots)
    kt_arr = np.atleast_1d(check_finite_array("kt", kt)).astype(float)
    sizes = {reference.n_robots, p0.shape[0], limit.n_robots, kt_arr.size} - {1}
    if len(sizes) > 1:
        raise ValueError(
            "reference, pose0, the law's wheel limit and kt must agree on the number of robots N (or be shared); "
            f"got {reference.n_robots}, {p0.shape[0]}, {limit.n_robots}, {kt_arr.size}"
        )
    n = sizes.pop() if sizes else 1
    if np.any(kt_arr <= 0):
        raise ValueError(f"kt must be > 0 (allowed range: 0 < kt < inf); got {float(kt_arr[kt_arr <= 0][0])!r}")
    kt_arr = np.broadcast_to(kt_arr, (n,))
    h = check_positive("h", h)
    T = check_positive("T", T)
    ratio = T / h
    n_samples = int(round(ratio))
    if n_samples < 1 or abs(ratio - n_samples) > 1e-9 * max(1.0, ratio):
        raise ValueError(f"T/h must be a positive integer number of control periods; got T = {T!r}, h = {h!r}")
    substeps = default_substeps(h) if substeps is None else check_int("substeps", substeps, 1)
    delta = h / substeps
    noise = float(noise)
    if not (math.isfinite(noise) and noise >= 0):
        raise ValueError(f"noise must be finite and >= 0 (allowed range: 0 <= noise < inf); got {noise!r}")
    lag = float(lag)
    if not (math.isfinite(lag) and lag >= 0):
        raise ValueError(f"lag must be finite and >= 0 (allowed range: 0 <= lag < inf); got {lag!r}")
    if 0 < lag < delta:
        raise ValueError(
            f"lag must be 0 or at least the RK4 substep h/substeps = {delta:g} s (else RK4 cannot resolve it); "
            f"got {lag!r}"
        )
    tol = check_positive("tol", tol)
    seed = check_int("seed", seed, 0)
    record_every = 1 if record_every is None else check_int("record_every", record_every, 1)
    keys = np.arange(n) if noise_keys is None else np.broadcast_to(np.asarray(noise_keys, dtype=np.int64), (n,))
    return (reference, p0, law, limit, kt_arr, n, h, T, n_samples, substeps, delta) + (
        noise,
        lag,
        tol,
        seed,
        record_every,
        keys,
    )


def _untrackable(j: int, t_k: float, load: float) -> ValueError:
    """The error for a reference that breaks eq. (5) under the law's wheel limit at sample time ``t_k``."""
    return ValueError(
        f"the reference of robot {j} is not trackable under the wheel limit at t = {t_k:.6g}: "
        f"reference load {load:.6g} >= 1 (eq. 5 needs < 1)"
    )


def simulate_sampled(
    reference: SinusoidReference,
    pose0,
    law: Law,
    *,
    kt,
    h: float,
    T: float,
    substeps: int | None = None,
    noise: float = 0.0,
    lag: float = 0.0,
    seed: int = 0,
    noise_keys=None,
    tol: float = CONV_TOL,
    record_every: int | None = None,
    desc: str | None = None,
) -> SampledResult:
    """Run ``law`` at control period ``h`` (zero-order hold) on ``N`` robots; see the module docstring.

    Parameters
    ----------
    reference : SinusoidReference
        ``N`` references or one shared.
    pose0 : array_like
        Initial pose, shape ``(3,)`` or ``(N, 3)``.
    law : Law
        Callable ``law(t, x_e, y_e, theta_e, v_xr, v_yr, omega_r) -> LawOutput`` with a ``limit``
        (:class:`omniproof.model.baselines.WheelLimit`) and a ``name``.
    kt : float or array of shape (N,)
        k_t of the Lyapunov function (10) used for the V check (> 0).
    h, T : float
        Control period and horizon (> 0); ``T/h`` must be an integer (to 1e-9 relative).
    substeps : int, optional
        RK4 substeps per period (default :func:`default_substeps`).
    noise : float
        Standard deviation of the pose measurement noise (m for x, y; rad for theta); 0 = exact.
    lag : float
        Motor time constant tau (s); 0 = the motors follow at once.
    seed : int
        Noise seed; ``noise_keys`` (ints, shape ``(N,)``, default ``0..N-1``) pick each robot's stream.
    tol : float
        Tolerance of ``time_to_tol``.
    record_every : int, optional
        Record the errors and loads every this many samples (None: every sample).
    desc : str, optional
        Progress-bar label (a bar shows only on a terminal).

    Returns
    -------
    SampledResult
    """
    args = _checked(reference, pose0, law, kt, h, T, substeps, noise, lag, tol, seed, record_every, noise_keys)
    reference, p0, law, limit, kt_arr, n, h, T, n_samples, substeps, delta = args[:11]
    noise, lag, tol, seed, record_every, keys = args[11:]
    noise_src = _Noise(noise, seed, keys) if noise > 0 else None

    pose = np.array(np.broadcast_to(p0.T, (3, n)), dtype=float)
    ref = _HoldReference(reference, h, substeps)
    n_w = limit.n_wheels
    w_act = np.zeros((n_w, n))  # motors at rest (used with a lag only)
    if lag > 0:
        # exact first-order response within the hold at the RK4 stage offsets (0, delta/2, delta) of each substep
        off = delta * np.arange(substeps)[:, None]
        decay = np.exp(-np.stack([off, off + 0.5 * delta, off + delta]) / lag)  # (3, S, 1)

    max_load = np.full(n, -np.inf)
    max_cmd = np.full(n, -np.inf)
    over = np.zeros(n, dtype=np.int64)
    slip_max = np.zeros(n)
    slip_sum = np.zeros(n)
    max_dv = np.full(n, -np.inf)
    n_incr = np.zeros(n, dtype=np.int64)
    iae = np.zeros(n)
    diverged = np.zeros(n, dtype=bool)
    last_above = np.full(n, -1, dtype=np.int64)
    law_seconds = 0.0
    rec_idx = list(range(0, n_samples, record_every))
    m = len(rec_idx) + 1
    rec = {k: np.full((m, n), np.nan) for k in ("x_e", "y_e", "theta_e", "load", "command_load")}
    t_rec = np.array([k * h for k in rec_idx] + [T])
    j_rec = 0

    r = ref.state()
    xe, ye, te = _errors(pose[0], pose[1], pose[2], r.x_r, r.y_r, r.theta_r)
    f_prev = np.abs(xe) + np.abs(ye) + np.abs(te)
    emax0 = np.maximum(np.maximum(np.abs(xe), np.abs(ye)), np.abs(te))
    last_above = np.where(emax0 > tol, 0, last_above)
    lyap0 = 0.5 * (xe * xe + ye * ye + te * te / kt_arr)
    lyap_prev = lyap0
    scale0 = np.where(lyap0 > 0, lyap0, 1.0)
    it = range(n_samples)
    if desc is not None:
        it = progress(it, total=n_samples, desc=desc)
    for k in it:
        t_k = k * h
        # --- sample: reference trackability (eq. 5 under this base), measurement, law ---
        ref_u = np.stack(np.broadcast_arrays(r.v_xr, r.v_yr, r.omega_r))
        ref_load = limit.load(ref_u)
        if np.any(ref_load >= 1.0):
            j = int(np.argmax(ref_load))
            raise _untrackable(j, t_k, float(ref_load[j]))
        if noise_src is not None:
            mp = pose + noise_src.draw()
            mx, my, mt = _errors(mp[0], mp[1], mp[2], r.x_r, r.y_r, r.theta_r)
        else:
            mx, my, mt = xe, ye, te
        t0 = time.perf_counter()
        out: LawOutput = law(t_k, mx, my, mt, *np.broadcast_arrays(r.v_xr, r.v_yr, r.omega_r))
        law_seconds += time.perf_counter() - t0
        w_cmd = np.array(np.broadcast_to(out.wheels, (n_w, n)), dtype=float)
        tw = np.array(np.broadcast_to(out.twist, (3, n)), dtype=float)
        bad = ~(np.isfinite(w_cmd).all(axis=0) & np.isfinite(tw).all(axis=0))
        if bad.any():
            diverged |= bad
        if diverged.any():
            w_cmd[:, diverged] = 0.0
            tw[:, diverged] = 0.0
        load = limit.wheel_load(w_cmd)
        cmd = np.broadcast_to(out.command, (3, n))
        cmd_ok = np.isfinite(cmd).all(axis=0)
        cmd_load = limit.load(cmd) if cmd_ok.all() else np.where(cmd_ok, limit.load(np.where(cmd_ok, cmd, 0.0)), np.inf)
        if bad.any():
            load = np.where(bad, np.inf, load)
        np.maximum(max_load, load, out=max_load)
        np.maximum(max_cmd, cmd_load, out=max_cmd)
        over += load > 1.0 + LOAD_TOL
        res = np.broadcast_to(out.residual, (n,))
        res = np.where(np.isnan(res), np.inf, res)
        np.maximum(slip_max, res, out=slip_max)
        slip_sum += res
        if k % record_every == 0:
            for name, v in (("x_e", xe), ("y_e", ye), ("theta_e", te), ("load", load), ("command_load", cmd_load)):
                rec[name][j_rec] = v
            j_rec += 1
        # --- hold: RK4 substeps of the plant (1) with the twist of the actual wheel speeds ---
        if lag > 0:
            w_cmd[:, diverged] = 0.0
            w_act[:, diverged] = 0.0
            ws = w_cmd[:, None, :] + (w_act - w_cmd)[:, None, :] * decay[:, None]  # (3 stages, n_w, S, N)
            u_a, u_b, u_c = (limit.twist(ws[i]) for i in range(3))
            w_act = w_cmd + (w_act - w_cmd) * math.exp(-h / lag)
        else:
            u_a = u_b = u_c = tw[:, None, :]
        pose_seq = _hold_rk4(pose, u_a, u_b, u_c, delta, substeps)  # (3, S, N): states after each substep
        pose = pose_seq[:, -1]
        xr, yr, thr = ref.hold_poses()  # (S, N)
        xs, ys, ts = _errors(pose_seq[0], pose_seq[1], pose_seq[2], xr, yr, thr)
        f = np.abs(xs) + np.abs(ys) + np.abs(ts)
        inner = np.cumsum(f[:-1], axis=0)[-1] if substeps > 1 else 0.0  # sequential: batch-independent rounding
        iae += 0.5 * delta * (f_prev + f[-1]) + delta * inner  # trapezoid rule on the substeps
        f_prev = f[-1]
        emax = np.maximum(np.maximum(np.abs(xs), np.abs(ys)), np.abs(ts))
        above = emax > tol
        any_above = above.any(axis=0)
        last_in_hold = substeps - np.argmax(above[::-1], axis=0)  # 1..S: last substep above tol
        last_above = np.where(any_above, k * substeps + last_in_hold, last_above)
        blown = ~np.all(np.isfinite(emax), axis=0) | np.any(emax > DIVERGED, axis=0)
        diverged |= blown
        r = ref.advance()
        xe, ye, te = xs[-1], ys[-1], ts[-1]
        if np.any(diverged):
            pose[:, diverged] = np.nan_to_num(pose[:, diverged], nan=0.0, posinf=0.0, neginf=0.0)
        lyap = 0.5 * (xe * xe + ye * ye + te * te / kt_arr)
        dv = (lyap - lyap_prev) / scale0
        np.maximum(max_dv, np.where(diverged, -np.inf, dv), out=max_dv)
        n_incr += (dv > LYAP_TOL) & ~diverged
        lyap_prev = lyap
    idx = n_samples * substeps
    for name, v in (("x_e", xe), ("y_e", ye), ("theta_e", te)):
        rec[name][-1] = v
    final = np.maximum(np.maximum(np.abs(xe), np.abs(ye)), np.abs(te))
    ttol = np.where(last_above >= idx, np.inf, (last_above + 1) * delta)
    ttol = np.where(diverged, np.inf, ttol)
    return SampledResult(
        law=str(getattr(law, "name", type(law).__name__)),
        max_load=max_load,
        max_command_load=max_cmd,
        steps_over_limit=over,
        time_to_tol=ttol,
        iae=iae,
        final_error=final,
        max_lyapunov_increase_rel=max_dv,
        lyapunov_increases=n_incr,
        slip_max=slip_max,
        slip_mean=slip_sum / n_samples,
        diverged=diverged,
        law_seconds=law_seconds,
        t=t_rec,
        **rec,
        h=h,
        delta=delta,
        T=T,
        noise=noise,
        lag=lag,
        tol=tol,
        substeps=substeps,
        n_samples=n_samples,
    )


def _errors(x, y, th, x_r, y_r, theta_r):
    """Eq. (6) on arrays: ``(x_e, y_e, theta_e)``."""
    c, s = np.cos(th), np.sin(th)
    dx, dy = x_r - x, y_r - y
    return c * dx + s * dy, -s * dx + c * dy, theta_r - th


def _hold_rk4(pose: np.ndarray, u_a, u_b, u_c, delta: float, substeps: int) -> np.ndarray:
    """Classical RK4 for eq. (1) over one hold, where the twist is a known function of time.

    ``u_a, u_b, u_c`` (shape ``(3, S, N)`` or ``(3, 1, N)``) are the twists at each substep's stage times
    ``(0, delta/2, delta)``.  Since eq. (1) depends on the state only through theta, and thetadot = omega(t),
    the stages are ``k1 = R(th) u_a``, ``k2 = R(th + delta/2 omega_a) u_b``, ``k3 = R(th + delta/2 omega_b) u_b``,
    ``k4 = R(th + delta omega_b) u_c``, with ``th`` the substep's start; the substep increments are
    accumulated in order (``numpy.cumsum``), which is the sequential RK4 recursion.  Returns the states
    after each substep, shape ``(3, S, N)``.
    """
    n = pose.shape[1]
    S = substeps
    if S == 1 and u_a is u_b and u_b is u_c:  # one substep, constant twist: the same RK4 formulas, unrolled
        u = u_a[:, 0]
        w = u[2]
        th = pose[2]
        c1, s1 = np.cos(th), np.sin(th)
        th2 = th + 0.5 * delta * w
        c2, s2 = np.cos(th2), np.sin(th2)
        th4 = th + delta * w
        c4, s4 = np.cos(th4), np.sin(th4)
        dx = (delta / 6.0) * (
            (c1 * u[0] - s1 * u[1])
            + 2.0 * (c2 * u[0] - s2 * u[1])
            + 2.0 * (c2 * u[0] - s2 * u[1])
            + (c4 * u[0] - s4 * u[1])
        )
        dy = (delta / 6.0) * (
            (s1 * u[0] + c1 * u[1])
            + 2.0 * (s2 * u[0] + c2 * u[1])
            + 2.0 * (s2 * u[0] + c2 * u[1])
            + (s4 * u[0] + c4 * u[1])
        )
        dth = (delta / 6.0) * (w + 4.0 * w + w)
        return np.stack([pose[0] + dx, pose[1] + dy, pose[2] + dth])[:, None, :]
    wa, wb, wc = (np.broadcast_to(u[2], (S, n)) for u in (u_a, u_b, u_c))
    dth = (delta / 6.0) * (wa + 4.0 * wb + wc)
    th_all = np.cumsum(np.concatenate([pose[2][None], dth]), axis=0)  # (S + 1, N)
    th = th_all[:-1]

    def rot(angle, u):
        c, s = np.cos(angle), np.sin(angle)
        return c * u[0] - s * u[1], s * u[0] + c * u[1]

    x1, y1 = rot(th, u_a)
    x2, y2 = rot(th + 0.5 * delta * wa, u_b)
    x3, y3 = rot(th + 0.5 * delta * wb, u_b)
    x4, y4 = rot(th + delta * wb, u_c)
    dx = (delta / 6.0) * (x1 + 2.0 * x2 + 2.0 * x3 + x4)
    dy = (delta / 6.0) * (y1 + 2.0 * y2 + 2.0 * y3 + y4)
    xs = np.cumsum(np.concatenate([pose[0][None], dx]), axis=0)[1:]
    ys = np.cumsum(np.concatenate([pose[1][None], dy]), axis=0)[1:]
    return np.stack([xs, ys, th_all[1:]])


class _HoldReference(ReferenceStepper):
    """A :class:`~omniproof.model.references.ReferenceStepper` over the samples ``k h`` that also gives the
    reference pose at the substeps ``k h + m delta`` of each hold, by rotating the sample's phasors by the
    precomputed ``w m delta`` (the stepper reseeds every 256 samples, so rounding does not accumulate).
    """

    def __init__(self, reference: SinusoidReference, h: float, substeps: int) -> None:
        super().__init__(reference, h)
        m = (h / substeps) * np.arange(1, substeps + 1)
        ang = self._w[None] * m[:, None, None, None]  # (S, K, 3, N)
        self._cm, self._sm = np.cos(ang), np.sin(ang)

    def hold_poses(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference pose at the substeps ``k h + m delta``, ``m = 1..S``; each of shape ``(S, N)``."""
        s = self._s[None] * self._cm + self._c[None] * self._sm  # (S, K, 3, N)
        q = self._off[None] + (self._a[None] * s).sum(axis=1)
        return q[:, 0], q[:, 1], q[:, 2]
