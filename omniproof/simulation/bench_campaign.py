"""``omniproof bench --campaign``: the Monte Carlo campaign on the plain and the fast engine side by side.

The campaign of ``omniproof montecarlo`` (the same draws: trajectory i from child i of
``SeedSequence(seed)``; random references satisfying eq. (5), random poses and parameters, every eta
combination, law (15), RK4 with dt = 0.01 s over the horizon, checks (a)-(d) at every step) is drawn once and
simulated twice in one run: by the plain numpy simulator (:func:`omniproof.simulation.closed_loop.simulate`,
one call per eta combination and batch) and by the fast kernel (:func:`omniproof.simulation.fastbatch.simulate_batch`,
one call).  For each: trajectories per second and robot-steps per second (wall clock; CPU seconds too),
and ``ratio`` = fast over plain.  Then the largest difference between the two engines in any reported
campaign statistic (the numbers of :meth:`~omniproof.simulation.montecarlo.Campaign.to_dict`), and in any
per-trajectory statistic, and whether every count, worst case and printed summary line agrees.
The numba kernel is compiled (or loaded from its cache) first and that time is reported apart.
A measurement, not a test: the figures depend on the machine and its load.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from typing import Any

import numba as nb

from ..util.validate import check_choice, check_int
from . import fastbatch
from .montecarlo import DT, Campaign, _run_cases, default_horizon, draw_case

__all__ = ["CampaignBench", "EngineFigures", "format_campaign_bench", "run_campaign_bench"]

#: The statistics of a campaign summary that are compared (counts and extremes).
STATISTICS = (
    "violations",
    "max_load",
    "max_load_B",
    "lyapunov_increases",
    "max_lyapunov_increase_relative",
    "negative_gains",
    "min_gain",
    "converged",
    "max_final_error",
    "max_time_to_tol",
)
_TRAJECTORY = (
    "max_load",
    "max_load_time",
    "max_load_B",
    "lyapunov0",
    "max_lyapunov_increase",
    "lyapunov_increase_rel",
    "min_kx",
    "min_ky",
    "min_k_theta",
    "final_error",
    "time_to_tol",
)


@dataclass(frozen=True)
class EngineFigures:
    """Throughput of one engine on the campaign (simulation only; the draws are shared and not timed)."""

    engine: str
    trajectories: int
    steps: int
    wall_seconds: float
    cpu_seconds: float
    trajectories_per_second: float
    robot_steps_per_second: float


@dataclass(frozen=True)
class CampaignBench:
    """Everything ``omniproof bench --campaign`` measured (``to_dict`` is the ``--json`` object)."""

    samples: int
    seed: int
    variant: str
    horizon: float
    dt: float
    threads: int
    compile_seconds: float
    draw_seconds: float
    plain: EngineFigures
    fast: EngineFigures
    max_statistic_difference: float
    max_statistic: str
    max_trajectory_difference: float
    max_trajectory_field: str
    counts_equal: bool
    worst_cases_equal: bool
    summary_equal: bool

    @property
    def ratio(self) -> float:
        """Trajectories per second, fast over plain."""
        return self.fast.trajectories_per_second / self.plain.trajectories_per_second

    def to_dict(self) -> dict[str, Any]:
        """JSON object: ratio and differences first, then each engine's figures and the set-up."""
        return {
            "ratio": self.ratio,
            "max_statistic_difference": self.max_statistic_difference,
            "max_statistic": self.max_statistic,
            "max_trajectory_difference": self.max_trajectory_difference,
            "max_trajectory_field": self.max_trajectory_field,
            "counts_equal": self.counts_equal,
            "worst_cases_equal": self.worst_cases_equal,
            "summary_equal": self.summary_equal,
            "plain": asdict(self.plain),
            "fast": asdict(self.fast),
            "samples": self.samples,
            "seed": self.seed,
            "variant": self.variant,
            "horizon": self.horizon,
            "dt": self.dt,
            "threads": self.threads,
            "compile_seconds": self.compile_seconds,
            "draw_seconds": self.draw_seconds,
        }


def _diff(a: Any, b: Any) -> float:
    if a is None or b is None:
        return 0.0 if a is b else math.inf
    return abs(float(a) - float(b))


def run_campaign_bench(
    samples: int = 10_000,
    seed: int = 2026,
    *,
    variant: str = "derived",
    horizon: float | None = None,
    dt: float = DT,
    threads: int | None = None,
) -> CampaignBench:
    """Draw the campaign once and simulate it on both engines (module docstring).

    Parameters
    ----------
    samples, seed : int
        Trajectories (>= 1) and campaign seed (>= 0), as ``omniproof montecarlo --samples --seed``
        (default 10,000 and 2026, the claims' campaign).
    variant : {"derived", "printed"}
        Law (15) as derived or as printed.
    horizon, dt : float
        Horizon (default :func:`~omniproof.simulation.montecarlo.default_horizon`, 60 s) and RK4 step.
    threads : int, optional
        numba threads of the fast kernel (default: all).
    """
    samples = check_int("samples", samples, 1)
    seed = check_int("seed", seed, 0)
    variant = check_choice("variant", variant, ("derived", "printed"))
    horizon = default_horizon() if horizon is None else horizon
    n_threads = nb.config.NUMBA_NUM_THREADS
    if threads is not None and (isinstance(threads, bool) or not 1 <= int(threads) <= n_threads):
        raise ValueError(f"threads must be an integer in [1, {n_threads}]; got {threads!r}")
    compile_seconds = fastbatch.warm_up()
    t0 = time.perf_counter()
    base = [draw_case(seed, i, variant=variant, dt=dt, horizon=horizon) for i in range(samples)]
    draw_seconds = time.perf_counter() - t0
    steps = int(round(base[0].horizon / base[0].dt))
    camps, figs = {}, {}
    for engine in ("numpy", "fast"):
        cases = [c if engine == "fast" else _with_engine(c, engine) for c in base]
        old = nb.get_num_threads()
        nb.set_num_threads(old if threads is None or engine == "numpy" else int(threads))
        try:
            w0, c0 = time.perf_counter(), time.process_time()
            done = _run_cases(cases, desc=f"bench {engine}")
            wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        finally:
            nb.set_num_threads(old)
        camps[engine] = Campaign(samples, seed, variant, "closed-form", 1.0, horizon, dt, 0, 1, tuple(done), wall)
        figs[engine] = EngineFigures(
            "plain" if engine == "numpy" else "fast", samples, steps, wall, cpu, samples / wall, samples * steps / wall
        )
    dp, df = camps["numpy"].to_dict(), camps["fast"].to_dict()
    stat = max(STATISTICS, key=lambda k: _diff(dp[k], df[k]))
    best_traj, best_field = 0.0, _TRAJECTORY[0]
    for cp, cf in zip(camps["numpy"].cases, camps["fast"].cases, strict=True):
        for name in _TRAJECTORY:
            d = _diff(getattr(cp.result, name), getattr(cf.result, name))
            if d > best_traj:
                best_traj, best_field = d, name
    counts = ("violations", "lyapunov_increases", "negative_gains", "converged")
    return CampaignBench(
        samples=samples,
        seed=seed,
        variant=variant,
        horizon=float(horizon),
        dt=float(dt),
        threads=nb.get_num_threads() if threads is None else int(threads),
        compile_seconds=compile_seconds,
        draw_seconds=draw_seconds,
        plain=figs["numpy"],
        fast=figs["fast"],
        max_statistic_difference=_diff(dp[stat], df[stat]),
        max_statistic=stat,
        max_trajectory_difference=best_traj,
        max_trajectory_field=best_field,
        counts_equal=all(dp[k] == df[k] for k in counts),
        worst_cases_equal=all(
            dp["worst_cases"][k]["index"] == df["worst_cases"][k]["index"] for k in dp["worst_cases"]
        ),
        summary_equal=camps["numpy"].summary_lines() == camps["fast"].summary_lines(),
    )


def _with_engine(case, engine: str):
    from dataclasses import replace

    return replace(case, engine=engine)


def format_campaign_bench(res: CampaignBench) -> str:
    """Plain-text table of the figures (rounded)."""
    lines = [
        f"omniproof bench --campaign: {res.samples} trajectories (seed {res.seed}, {res.variant} law), horizon "
        f"{res.horizon:g} s, RK4 dt {res.dt:g} s ({int(round(res.horizon / res.dt))} steps each)",
        f"{'engine':<7} {'trajectories/s':>15} {'robot-steps/s':>14} {'wall s':>8} {'cpu s':>8}",
    ]
    for f in (res.plain, res.fast):
        lines.append(
            f"{f.engine:<7} {f.trajectories_per_second:>15.1f} {f.robot_steps_per_second:>14.3e} "
            f"{f.wall_seconds:>8.2f} {f.cpu_seconds:>8.2f}"
        )
    lines.append(f"ratio (fast / plain): {res.ratio:.2f}x")
    lines.append(
        f"largest difference in a reported statistic: {res.max_statistic_difference:.2e} ({res.max_statistic}); "
        f"in a per-trajectory statistic: {res.max_trajectory_difference:.2e} ({res.max_trajectory_field})"
    )
    lines.append(
        f"counts equal: {res.counts_equal}; worst cases equal: {res.worst_cases_equal}; "
        f"summary lines equal: {res.summary_equal}"
    )
    lines.append(
        f"numba compile/cache load {res.compile_seconds:.2f} s and drawing {res.draw_seconds:.2f} s (not timed); "
        f"fast threads: {res.threads}"
    )
    return "\n".join(lines)
