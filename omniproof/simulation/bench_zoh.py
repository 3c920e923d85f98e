"""``omniproof bench --zoh``: the zero-order-hold simulation of the comparison, numpy and the fast kernel side by side.

The Monte Carlo cases of ``omniproof compare --scenario montecarlo`` (the same draws for the same seed; a
reference, V, d, k_t and etas per case, eq. 4-5, 14) run under the construction (15) (``derived`` or
``printed``) computed at the control period ``h`` and held, the plant (1) integrated by RK4 substeps of at
most 1 ms between samples: once by the numpy simulator (:func:`omniproof.simulation.sampled.simulate_sampled`)
and once by the compiled kernel (:func:`omniproof.simulation.fastzoh.simulate_sampled_fast`), in one run.
For each: runs per second, robot-samples (control steps) per second and robot-substeps (RK4 steps) per
second, wall and CPU seconds, and ``ratio`` (fast over numpy); then the largest relative difference between
the two in any per-run statistic.  The kernel is compiled (or loaded from numba's cache) first and that time
is reported apart.  A measurement, not a test: the figures depend on the machine and its load.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ..util.validate import check_choice, check_int, check_positive
from . import fastzoh
from .sampled import default_substeps

__all__ = ["ZohBench", "ZohFigures", "format_zoh_bench", "run_zoh_bench"]

#: Per-run statistics compared between the two paths.
STATISTICS = (
    "max_load",
    "max_command_load",
    "steps_over_limit",
    "time_to_tol",
    "iae",
    "final_error",
    "max_lyapunov_increase_rel",
    "lyapunov_increases",
)


@dataclass(frozen=True)
class ZohFigures:
    """Throughput of one path (simulation only; drawing the cases is not timed)."""

    engine: str
    runs: int
    samples_per_run: int
    substeps: int
    wall_seconds: float
    cpu_seconds: float
    runs_per_second: float
    robot_samples_per_second: float
    robot_substeps_per_second: float


@dataclass(frozen=True)
class ZohBench:
    """Everything ``omniproof bench --zoh`` measured (``to_dict`` is the ``--json`` object)."""

    samples: int
    seed: int
    variant: str
    period: float
    horizon: float
    compile_seconds: float
    plain: ZohFigures
    fast: ZohFigures
    max_relative_difference: float
    max_statistic: str

    @property
    def ratio(self) -> float:
        """Runs per second, fast over numpy."""
        return self.fast.runs_per_second / self.plain.runs_per_second

    def to_dict(self) -> dict[str, Any]:
        """JSON object: ratio and difference first, then each path's figures and the set-up."""
        return {
            "ratio": self.ratio,
            "max_relative_difference": self.max_relative_difference,
            "max_statistic": self.max_statistic,
            "plain": asdict(self.plain),
            "fast": asdict(self.fast),
            "samples": self.samples,
            "seed": self.seed,
            "variant": self.variant,
            "period": self.period,
            "horizon": self.horizon,
            "compile_seconds": self.compile_seconds,
        }


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    same = (a == b) | (np.isnan(a) & np.isnan(b))  # equal infinities too
    with np.errstate(invalid="ignore"):
        d = np.where(same, 0.0, np.abs(a - b) / np.maximum(np.abs(a), 1e-300))
    return float(np.max(d)) if d.size else 0.0


def run_zoh_bench(
    samples: int = 200, seed: int = 0, *, variant: str = "derived", period: float = 1e-2, horizon: float | None = None
) -> ZohBench:
    """Draw the Monte Carlo cases once and run them on both paths (module docstring).

    Parameters
    ----------
    samples, seed : int
        Cases (>= 1) and seed (>= 0), as ``omniproof compare --scenario montecarlo --samples --seed``.
    variant : {"derived", "printed"}
        Law (15) as derived or as printed.
    period : float
        Control period h (s); the horizon must be a whole number of periods.
    horizon : float, optional
        Default: the scenario's (:func:`omniproof.simulation.scenarios.default_scenario_horizon`).
    """
    from .compare import _simulate
    from .scenarios import scenario_cases

    samples = check_int("samples", samples, 1)
    seed = check_int("seed", seed, 0)
    variant = check_choice("variant", variant, ("derived", "printed"))
    period = check_positive("period", period)
    compile_seconds = fastzoh.warm_up()
    cases = scenario_cases("montecarlo", samples=samples, seed=seed, horizon=horizon)
    sub = default_substeps(period)
    kw = dict(period=period, noise=0.0, lag=0.0, seed=seed, base="paper", substeps=sub, desc=None)
    res, figs = {}, {}
    for engine in ("numpy", "fast"):
        w0, c0 = time.perf_counter(), time.process_time()
        res[engine], _ = _simulate(variant, cases, [None] * samples, engine=engine, **kw)
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        n_s = res[engine].n_samples
        figs[engine] = ZohFigures(
            "plain" if engine == "numpy" else "fast", samples, n_s, sub, wall, cpu,
            samples / wall, samples * n_s / wall, samples * n_s * sub / wall,
        )  # fmt: skip
    diffs = {k: _rel(getattr(res["numpy"], k), getattr(res["fast"], k)) for k in STATISTICS}
    stat = max(STATISTICS, key=diffs.__getitem__)
    return ZohBench(
        samples, seed, variant, period, float(cases[0].horizon), compile_seconds, figs["numpy"], figs["fast"],
        diffs[stat], stat,
    )  # fmt: skip


def format_zoh_bench(res: ZohBench) -> str:
    """Plain-text table of the figures (rounded)."""
    lines = [
        f"omniproof bench --zoh: {res.samples} Monte Carlo cases (seed {res.seed}, {res.variant} law) at control "
        f"period {res.period * 1e3:g} ms, horizon {res.horizon:g} s ({res.plain.samples_per_run} samples of "
        f"{res.plain.substeps} RK4 substeps each)",
        f"{'engine':<7} {'runs/s':>9} {'robot-samples/s':>16} {'robot-substeps/s':>17} {'wall s':>8} {'cpu s':>8}",
    ]
    for f in (res.plain, res.fast):
        lines.append(
            f"{f.engine:<7} {f.runs_per_second:>9.1f} {f.robot_samples_per_second:>16.3e} "
            f"{f.robot_substeps_per_second:>17.3e} {f.wall_seconds:>8.2f} {f.cpu_seconds:>8.2f}"
        )
    lines.append(f"ratio (fast / plain): {res.ratio:.2f}x")
    lines.append(
        f"largest relative difference in a per-run statistic: {res.max_relative_difference:.2e} ({res.max_statistic})"
    )
    lines.append(f"numba compile/cache load {res.compile_seconds:.2f} s (not timed)")
    return "\n".join(lines)
