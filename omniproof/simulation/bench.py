"""``omniproof bench``: throughput of the Sec. 4 simulation, the plain numpy way and the fast kernel side by side.

N robots (default 10,000) with random initial poses track the Sec. 4 reference (eq. 4:
``x_r = 0.75 sin(2 pi t/45)``, ``y_r = sin(4 pi t/45)``, ``theta_r = pi cos(pi t/16)/4``) under the derived
law (15) with V = 2, d = 0.7, eps = 0.01 and k_t per robot from eq. (14)
(:func:`omniproof.simulation.closed_loop.kt_sec4`);
kinematics (1), errors (6), classical RK4.  In the same run:

* **plain**: :func:`omniproof.simulation.closed_loop.simulate` (the project's numpy simulator: the law as numpy
  ufuncs over all robots, RK4 at dt = 1 ms; it also tracks loads, gains and V at every step);
* **plain_bare**: the same numpy law and RK4 with nothing else, :func:`omniproof.simulation.closed_loop.closed_loop_rhs`
  in a bare RK4 loop (the fastest plain numpy way);
* **fast_same_dt**: :func:`omniproof.simulation.fastsim.simulate_fast` at dt = 1 ms, plain RK4: the same trajectories
  as plain (to about 1e-14), only faster;
* **fast**: :func:`omniproof.simulation.fastsim.simulate_fast` at ``--dt`` (default 2.5 ms) with kink refinement
  (``--refine`` substeps, default 16, for the few steps that cross a kink of the law).

For each: robot-steps per second, simulated robot-seconds per wall-second, wall and CPU seconds, and the
worst pose error ``max over records and robots of max(|x - x*|, |y - y*|, |theta - theta*|)`` of a
subset of the robots against a tight reference (casadi cvodes,
:func:`omniproof.simulation.casadi_ref.reference_trajectory`,
abstol = reltol = 1e-13; or, without casadi, RK4 at dt = 1e-5 by the fast kernel), on a 10 ms grid over the
bench horizon; the fast kernels' subsets also over the whole accuracy horizon (default 60 s).  The speedup
is the ratio of robot-seconds per wall-second.  Numba compilation (or loading its cache) is done first and
reported separately.  This is a measurement, not a test: the figures depend on the machine and its load.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from ..model.paper import SEC4
from ..util.validate import check_int, check_positive

__all__ = ["BenchResult", "MethodFigures", "format_bench", "run_bench"]

#: Sec. 4 parameters.
PLAIN_DT = 1e-3
RECORD_INTERVAL = 1e-2
#: Worst pose errors closer than this count as equal (rounding; the errors themselves are about 1e-7).
SAME_ERROR = 1e-12


@dataclass(frozen=True)
class MethodFigures:
    """Throughput and accuracy of one way of simulating.

    Attributes
    ----------
    name : str
        ``"plain"``, ``"plain_bare"``, ``"fast_same_dt"`` or ``"fast"``.
    dt : float
        RK4 step.
    refine : int
        Substeps of a step that crosses a kink (1: plain RK4).
    robots, steps : int
        Robots and RK4 steps per robot of the throughput run.
    wall_seconds, cpu_seconds : float
        Wall-clock and process CPU seconds of the throughput run.
    robot_steps_per_second, robot_seconds_per_second : float
        ``robots * steps / wall`` and ``robots * T / wall`` (simulated robot-seconds per wall-second).
    max_pose_error, max_pose_error_time : float
        Worst pose error of the subset over the bench horizon against the tight reference, and its time.
    max_pose_error_full, max_pose_error_full_time : float
        The same over the accuracy horizon (nan where not run: the numpy ways on the long horizon).
    refined_fraction : float
        Fraction of robot-steps that were refined in the throughput run (0 for the others).
    """

    name: str
    dt: float
    refine: int
    robots: int
    steps: int
    wall_seconds: float
    cpu_seconds: float
    robot_steps_per_second: float
    robot_seconds_per_second: float
    max_pose_error: float
    max_pose_error_time: float
    max_pose_error_full: float
    max_pose_error_full_time: float
    refined_fraction: float


@dataclass(frozen=True)
class BenchResult:
    """Everything ``omniproof bench`` measured (``to_dict`` gives the ``--json`` object)."""

    robots: int
    horizon: float
    seed: int
    subset: int
    accuracy_horizon: float
    reference_kind: str
    reference_error: float
    compile_seconds: float
    threads: int
    plain: MethodFigures
    plain_bare: MethodFigures | None
    fast_same_dt: MethodFigures
    fast: MethodFigures
    same_dt_max_diff: float

    @property
    def accuracy_ok(self) -> bool:
        """Fast worst pose error equal (to within :data:`SAME_ERROR`) or better than the plain way's."""
        return self.fast.max_pose_error <= self.plain.max_pose_error + SAME_ERROR

    @property
    def speedup(self) -> float:
        """Robot-seconds per wall-second, fast over plain."""
        return self.fast.robot_seconds_per_second / self.plain.robot_seconds_per_second

    @property
    def speedup_bare(self) -> float:
        """Robot-seconds per wall-second, fast over the bare numpy RK4 (nan when it was skipped)."""
        if self.plain_bare is None:
            return float("nan")
        return self.fast.robot_seconds_per_second / self.plain_bare.robot_seconds_per_second

    @property
    def speedup_same_dt(self) -> float:
        """Robot-seconds per wall-second, fast kernel at 1 ms (plain RK4) over plain."""
        return self.fast_same_dt.robot_seconds_per_second / self.plain.robot_seconds_per_second

    def to_dict(self) -> dict:
        """JSON object: the fast way's figures at top level, then every method's, the speedups and the set-up."""
        f = self.fast
        return {
            "robots": self.robots,
            "dt": f.dt,
            "refine": f.refine,
            "horizon": self.horizon,
            "robot_steps_per_second": f.robot_steps_per_second,
            "robot_seconds_per_second": f.robot_seconds_per_second,
            "max_pose_error": f.max_pose_error,
            "max_pose_error_full_horizon": f.max_pose_error_full,
            "speedup": self.speedup,
            "speedup_vs_bare": None if self.plain_bare is None else self.speedup_bare,
            "speedup_same_dt": self.speedup_same_dt,
            "accuracy_ok": self.accuracy_ok,
            "plain": _json_safe(asdict(self.plain)),
            "plain_bare": None if self.plain_bare is None else _json_safe(asdict(self.plain_bare)),
            "fast_same_dt": _json_safe(asdict(self.fast_same_dt)),
            "fast": _json_safe(asdict(f)),
            "same_dt_max_diff": self.same_dt_max_diff,
            "seed": self.seed,
            "subset": self.subset,
            "accuracy_horizon": self.accuracy_horizon,
            "reference_kind": self.reference_kind,
            "reference_error": self.reference_error,
            "compile_seconds": self.compile_seconds,
            "threads": self.threads,
        }


def _json_safe(d: dict) -> dict:
    return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in d.items()}


def _whole_steps(name: str, T: float, dt: float) -> int:
    n = int(round(T / dt))
    if n < 1 or abs(T / dt - n) > 1e-9 * max(1.0, T / dt):
        raise ValueError(f"{name} must be a positive whole number of steps dt = {dt:g}; got {T!r}")
    return n


def _bare_rk4(reference, pose0: np.ndarray, *, kt: np.ndarray, dt: float, T: float, record_every: int) -> np.ndarray:
    """The law as numpy ufuncs over all robots and classical RK4, nothing else; poses ``(M, 3, N)``."""
    from ..model.eta import get_eta
    from .closed_loop import closed_loop_rhs

    e = get_eta("tanh")
    kw = dict(V=SEC4.V, d=SEC4.d, kt=kt, eta1=e, eta2=e, eta3=e, variant="derived")
    n_steps = _whole_steps("horizon", T, dt)
    pose = np.array(pose0.T, dtype=float)  # (3, N)
    out = [pose.copy()]
    for k in range(n_steps):
        t = k * dt
        k1, _ = closed_loop_rhs(t, pose, reference, **kw)
        k2, _ = closed_loop_rhs(t + 0.5 * dt, pose + 0.5 * dt * k1, reference, **kw)
        k3, _ = closed_loop_rhs(t + 0.5 * dt, pose + 0.5 * dt * k2, reference, **kw)
        k4, _ = closed_loop_rhs(t + dt, pose + dt * k3, reference, **kw)
        pose = pose + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if (k + 1) % record_every == 0:
            out.append(pose.copy())
    return np.array(out)


def _timed(fn):
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w0, time.process_time() - c0


def _worst(pose: np.ndarray, ref_pose: np.ndarray, t: np.ndarray) -> tuple[float, float]:
    err = np.max(np.abs(pose - ref_pose), axis=1)  # (M, n)
    i = int(np.argmax(np.max(err, axis=1)))
    return float(err.max()), float(t[i])


def run_bench(
    *,
    robots: int = 10_000,
    dt: float = 2.5e-3,
    refine: int = 16,
    horizon: float = 5.0,
    seed: int = 2026,
    subset: int = 8,
    accuracy_horizon: float = 60.0,
    bare: bool = True,
    threads: int | None = None,
) -> BenchResult:
    """Run the benchmark (see the module docstring); returns a :class:`BenchResult`.

    Parameters
    ----------
    robots : int
        Robots of the throughput runs (>= 1).
    dt : float
        RK4 step of the fast way (the plain ways and fast_same_dt use 1 ms); must divide 10 ms.
    refine : int
        Substeps of the fast way for a step that crosses a kink (1 to 1024; 1 is plain RK4).
    horizon : float
        Simulated seconds of the throughput runs and of the numpy ways' accuracy subset; a multiple of 10 ms.
    seed : int
        Seed of the random initial poses: ``x, y ~ U(-1, 1)`` m, ``theta ~ U(-pi, pi)``.
    subset : int
        Robots (the first ones) compared with the tight reference (1 to 16).
    accuracy_horizon : float
        Horizon of the fast kernels' accuracy runs on the subset (>= horizon, a multiple of 10 ms).
    bare : bool
        Also time the bare numpy RK4 (``plain_bare``).
    threads : int, optional
        numba threads for the fast kernels (default: all).
    """
    from ..model.references import sec4_reference
    from . import fastsim
    from .closed_loop import kt_sec4, simulate

    if isinstance(robots, bool) or int(robots) != robots or robots < 1:
        raise ValueError(f"robots must be an integer >= 1; got {robots!r}")
    robots = int(robots)
    dt = check_positive("dt", dt)
    if isinstance(refine, bool) or int(refine) != refine or not 1 <= refine <= 1024:
        raise ValueError(f"refine must be an integer in [1, 1024]; got {refine!r}")
    refine = int(refine)
    horizon = check_positive("horizon", horizon)
    accuracy_horizon = max(check_positive("accuracy_horizon", accuracy_horizon), horizon)
    _whole_steps("10 ms (record interval)", RECORD_INTERVAL, dt)  # dt must divide the comparison grid
    every_plain = _whole_steps("10 ms", RECORD_INTERVAL, PLAIN_DT)
    m_short = _whole_steps("horizon", horizon, RECORD_INTERVAL) + 1
    t_acc = np.arange(_whole_steps("accuracy_horizon", accuracy_horizon, RECORD_INTERVAL) + 1) * RECORD_INTERVAL
    if isinstance(subset, bool) or int(subset) != subset or not 1 <= subset <= 16:
        raise ValueError(f"subset must be an integer in [1, 16]; got {subset!r}")
    subset = min(int(subset), robots)
    seed = check_int("seed", seed, 0)
    n_threads = fastsim.nb.config.NUMBA_NUM_THREADS
    if threads is not None and (
        isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or not 1 <= threads <= n_threads
    ):
        raise ValueError(f"threads must be an integer in [1, {n_threads}]; got {threads!r}")

    compile_seconds = fastsim.warm_up()
    ref = sec4_reference()
    rng = np.random.default_rng(seed)
    pose0 = np.column_stack(
        [rng.uniform(-1.0, 1.0, robots), rng.uniform(-1.0, 1.0, robots), rng.uniform(-math.pi, math.pi, robots)]
    )
    kt = kt_sec4(ref, pose0, d=SEC4.d, eps=SEC4.eps, alpha=SEC4.alpha, mu=SEC4.mu)
    common = dict(V=SEC4.V, d=SEC4.d)
    sub, kt_sub = pose0[:subset], kt[:subset]

    # --- tight reference on the subset -------------------------------------------------------------
    try:
        from .casadi_ref import reference_trajectory

        tight = reference_trajectory(ref, sub, kt=kt_sub, t_out=t_acc, abstol=1e-13, reltol=1e-13, **common).pose
        loose = reference_trajectory(ref, sub, kt=kt_sub, t_out=t_acc, abstol=1e-12, reltol=1e-12, **common).pose
        kind = "casadi cvodes, abstol = reltol = 1e-13"
    except ImportError:  # pragma: no cover - casadi is a dependency
        h = 1e-5
        every = _whole_steps("10 ms", RECORD_INTERVAL, h)
        tight = fastsim.simulate_fast(ref, sub, kt=kt_sub, dt=h, T=accuracy_horizon, record_every=every, **common).pose
        loose = fastsim.simulate_fast(
            ref, sub, kt=kt_sub, dt=2 * h, T=accuracy_horizon, record_every=every // 2, **common
        ).pose
        kind = "RK4 at dt = 1e-5 (fast kernel; casadi not available)"
    ref_err = float(np.max(np.abs(tight - loose)))
    t_short, tight_short = t_acc[:m_short], tight[:m_short]
    nan = float("nan")

    def figures(name, step, M, wall, cpu, short, full=(nan, nan), refined=0.0):
        steps = _whole_steps("horizon", horizon, step)
        return MethodFigures(
            name, step, M, robots, steps, wall, cpu, robots * steps / wall, robots * horizon / wall,
            short[0], short[1], full[0], full[1], refined,
        )  # fmt: skip

    # --- plain: the project's numpy simulator ---------------------------------------------------------
    _, wall, cpu = _timed(lambda: simulate(ref, pose0, kt=kt, dt=PLAIN_DT, T=horizon, record_every=100, **common))
    acc_p = simulate(ref, sub, kt=kt_sub, dt=PLAIN_DT, T=horizon, record_every=every_plain, **common).pose
    plain = figures("plain", PLAIN_DT, 1, wall, cpu, _worst(acc_p, tight_short, t_short))

    plain_bare = None
    if bare:
        _, wall, cpu = _timed(lambda: _bare_rk4(ref, pose0, kt=kt, dt=PLAIN_DT, T=horizon, record_every=100))
        acc_b = _bare_rk4(ref, sub, kt=kt_sub, dt=PLAIN_DT, T=horizon, record_every=every_plain)
        plain_bare = figures("plain_bare", PLAIN_DT, 1, wall, cpu, _worst(acc_b, tight_short, t_short))

    # --- the fast kernel: at 1 ms as plain, and at dt with kink refinement -------------------------------
    def fast_way(name, step, M):
        every = _whole_steps("10 ms", RECORD_INTERVAL, step)
        run, wall, cpu = _timed(
            lambda: fastsim.simulate_fast(
                ref, pose0, kt=kt, dt=step, T=horizon, record_every=10 * every, refine=M, threads=threads, **common
            )
        )
        acc = fastsim.simulate_fast(
            ref, sub, kt=kt_sub, dt=step, T=accuracy_horizon, record_every=every, refine=M, **common
        )
        fig = figures(
            name, step, M, wall, cpu, _worst(acc.pose[:m_short], tight_short, t_short), _worst(acc.pose, tight, t_acc),
            run.refined_fraction,
        )  # fmt: skip
        return fig, acc.pose, run.threads

    fast_same, acc_same, used = fast_way("fast_same_dt", PLAIN_DT, 1)
    fast, _, _ = fast_way("fast", dt, refine)
    diff = float(np.max(np.abs(acc_same[:m_short] - acc_p)))
    return BenchResult(
        robots, horizon, int(seed), subset, accuracy_horizon, kind, ref_err, compile_seconds, used,
        plain, plain_bare, fast_same, fast, diff,
    )  # fmt: skip


def format_bench(res: BenchResult) -> str:
    """Plain-text table of the figures (rounded)."""
    lines = [
        f"omniproof bench: Sec. 4 reference, {res.robots} robots with random initial poses (seed {res.seed}), "
        f"RK4, {res.horizon:g} s simulated",
        f"{'method':<13} {'dt':>7} {'refine':>6} {'robot-steps/s':>14} {'robot-s/s':>10} {'wall s':>7} {'cpu s':>7} "
        f"{'worst pose error':>17} {'at t':>6} {'over ' + format(res.accuracy_horizon, 'g') + ' s':>10}",
    ]
    for m in (res.plain, res.plain_bare, res.fast_same_dt, res.fast):
        if m is None:
            continue
        full = "-" if math.isnan(m.max_pose_error_full) else f"{m.max_pose_error_full:.2e}"
        lines.append(
            f"{m.name:<13} {m.dt:>7.1e} {m.refine:>6d} {m.robot_steps_per_second:>14.3e} "
            f"{m.robot_seconds_per_second:>10.0f} {m.wall_seconds:>7.2f} {m.cpu_seconds:>7.2f} "
            f"{m.max_pose_error:>17.2e} {m.max_pose_error_time:>6.2f} {full:>10}"
        )
    lines.append(f"speedup (robot-seconds per wall-second), fast / plain: {res.speedup:.2f}x")
    if res.plain_bare is not None:
        lines.append(f"speedup, fast / plain_bare: {res.speedup_bare:.2f}x")
    lines.append(f"speedup, fast_same_dt / plain: {res.speedup_same_dt:.2f}x")
    gap = res.fast.max_pose_error - res.plain.max_pose_error
    if abs(gap) <= SAME_ERROR:
        verdict = f"equal (to within {SAME_ERROR:g}) to"
    else:
        verdict = "better than" if gap < 0 else "WORSE than"
    lines.append(f"fast worst pose error is {verdict} plain's (subset of {res.subset} robots, 0..{res.horizon:g} s)")
    lines.append(
        f"fast: {100 * res.fast.refined_fraction:.3f}% of robot-steps refined; "
        f"fast_same_dt vs plain pose difference (subset): {res.same_dt_max_diff:.1e}"
    )
    lines.append(f"tight reference: {res.reference_kind} (its own error estimate {res.reference_error:.1e})")
    lines.append(f"numba compile/cache load: {res.compile_seconds:.2f} s (excluded); fast threads: {res.threads}")
    return "\n".join(lines)
