"""Is the design worth it?  The law of eq. (15) against practitioners' baselines under one wheel limit.

Laws (:data:`LAWS`, :mod:`omniproof.model.baselines`, :mod:`omniproof.simulation.nmpc`): ``derived`` and
``printed`` (the construction of eq. 15), ``eq9-clip`` and ``eq9-scale`` (law 9 with constant gains, then
per-wheel clipping or direction-keeping scaling), ``nmpc`` (casadi Opti + IPOPT).  Every law runs at a
control period ``h`` with a zero-order hold (:func:`omniproof.simulation.sampled.simulate_sampled`, or its
compiled twin :mod:`omniproof.simulation.fastzoh` for every law but nmpc), on
the scenarios of :mod:`omniproof.simulation.scenarios`, on the paper's robot (``A = W(d)`` of eq. 2,
``V_i = V``) or the three-wheel kiwi base (``omniproof.OmniBase.kiwi(d, V)``: radius d, limit V).  On the
kiwi base ``derived`` is the construction of Sec. 3.2 on its polytope by ray casting (``control(base=...)``),
``printed`` does not apply, and k_t follows the paper's rule with ``d`` replaced by the base's lever
(:func:`kt_for`).

Constant gains: the whole sweep :data:`GAINS` runs (one gain for all three errors, 14 log-spaced values
from 0.5 to 200, and 4 mixed ``k_x = k_y != k_theta``); k_t by the paper's rule (eq. 14, the case's k_t).
The best admissible gain (:func:`best_gain`) is the one with the smallest mean IAE among the gains that
converge in every run and never exceed the limit; ties go to the smaller gain.  Nothing is picked by hand.

A :class:`Row` aggregates the runs of one (law, gain, scenario, period, noise, lag, base): largest loads
and the total of samples over the limit, the worst ``time_to_tol`` (``inf`` if any run never reached
the tolerance), the mean IAE, the largest final error, ``converged`` (every run), the law's compute
time per control step and robot, the Lyapunov check at the samples, the roller slip (clip), and for
nmpc the solve times and failures.  In JSON (:meth:`Row.to_dict`) a non-finite number (``inf``) is
written as ``null``; ``converged`` (false) says that ``time_to_tol`` was infinite, and ``diverged_runs``
counts runs that blew up.  ``worst`` names the run with the latest convergence (or, if some never
converged, the largest final error), with all it takes to :func:`replay` it alone.

The NMPC solves one problem per robot and sample, and the construction on a non-paper base is evaluated
per robot (each case has its own base): both run on the first ``nmpc_samples`` cases of a scenario
(:func:`default_nmpc_samples`), stated in each row (``runs``, ``subset``).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model.base import OmniBase
from ..model.baselines import BaseConstructionLaw, ConstantGainLaw, ConstructionLaw, WheelLimit
from ..model.gains import kt_closed_form
from ..model.references import SinusoidReference
from ..util import config
from ..util.validate import check_choice, check_int, check_positive
from .engine import ENGINE_CHOICES, simulate_sampled
from .montecarlo import Case
from .sampled import CONV_TOL, LOAD_TOL, SampledResult, default_substeps
from .scenarios import SCENARIOS, rebuild_case, scenario_cases

__all__ = [
    "LAWS",
    "BASES",
    "PERIODS",
    "DEFAULT_PERIOD",
    "SINGLE_GAINS",
    "MIXED_GAINS",
    "GAINS",
    "NOISES",
    "LAGS",
    "Row",
    "run_rows",
    "best_gain",
    "largest_safe_period",
    "replay",
    "default_nmpc_samples",
    "limit_for",
    "bases_for",
    "kt_for",
    "gain_label",
    "TIMING_CALLS",
    "run_traces",
    "within_limit",
]

LAWS = ("derived", "printed", "eq9-clip", "eq9-scale", "nmpc")
BASES = ("paper", "kiwi")
#: Control periods of the zero-order-hold study (s).
PERIODS = (1e-3, 5e-3, 1e-2, 2e-2, 5e-2, 1e-1)
#: The period of the main comparison (s): 100 Hz.
DEFAULT_PERIOD = 1e-2
#: One gain for all three errors: 0.5 * 10^(0.2 i), i = 0..13 (0.5 to 200, log-spaced; 4 sig. digits).
SINGLE_GAINS = tuple(float(f"{0.5 * 10 ** (0.2 * i):.4g}") for i in range(14))
#: Mixed choices ``(k_x = k_y, k_theta)``.
MIXED_GAINS = ((0.5, 5.0), (5.0, 0.5), (2.0, 20.0), (20.0, 2.0))
#: The sweep: ``(k_x, k_y, k_theta)`` triples.
GAINS = tuple((g, g, g) for g in SINGLE_GAINS) + tuple((a, a, b) for a, b in MIXED_GAINS)
#: Pose-noise levels of the noise study (m and rad).
NOISES = (1e-4, 1e-3, 1e-2)
#: Motor time constants of the lag study (s).
LAGS = (0.01, 0.05, 0.1)


def default_nmpc_samples() -> int:
    """Cases the NMPC runs on per scenario: 20 (fast 1); one solve per robot and sample."""
    return config.pick(20, 1)


def gain_label(gain) -> str:
    """``"5"`` for ``(5, 5, 5)``, ``"kxy=2,kth=20"`` for ``(2, 2, 20)``; ``"-"`` for None."""
    if gain is None:
        return "-"
    kx, ky, kth = gain
    if kx == ky == kth:
        return f"{kx:g}"
    if kx == ky:
        return f"kxy={kx:g},kth={kth:g}"
    return f"kx={kx:g},ky={ky:g},kth={kth:g}"


def bases_for(cases: Sequence[Case], base: str) -> list[OmniBase] | None:
    """One :class:`omniproof.OmniBase` per case for a non-paper ``base`` (kiwi: radius d, limit V), else None."""
    base = check_choice("base", base, BASES)
    if base == "paper":
        return None
    return [_kiwi(c.d, c.V) for c in cases]


@functools.lru_cache(maxsize=4096)
def _kiwi(R: float, V: float) -> OmniBase:
    return OmniBase.kiwi(R, V)


def limit_for(cases: Sequence[Case], base: str) -> WheelLimit:
    """The wheel limit of ``cases`` on ``base``: the paper's W(d) with V (eq. 2, 3), or ``OmniBase.kiwi(d, V)``."""
    bases = bases_for(cases, base)
    if bases is None:
        return WheelLimit.paper(np.array([c.V for c in cases]), np.array([c.d for c in cases]))
    return WheelLimit.from_bases(bases, base)


def kt_for(case: Case, base: str) -> float:
    """k_t by the paper's rule (eq. 14) on ``base``: the case's k_t on the paper's robot; on another base the
    closed form with ``d`` replaced by the base's lever ``D`` (``OmniBase.kt_lever``) and the case's eps,
    alpha, mu (the reference keeps margin eps on the kiwi base too: its load there is at most the
    octahedron's)."""
    bases = bases_for([case], base)
    if bases is None:
        return case.kt
    D = float(bases[0].kt_lever())
    return kt_closed_form(*case.errors0, d=D, eps=case.eps, alpha=case.alpha, mu=case.mu)


def _batch_reference(cases: Sequence[Case]) -> SinusoidReference:
    names = ("amplitude", "frequency", "phase", "offset")
    return SinusoidReference(*(np.concatenate([getattr(c.reference, a) for c in cases], axis=1) for a in names))


def _json(x: float) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class Row:
    """One law, gain, scenario, period, noise, lag and base, over its runs (see the module docstring).

    ``gain`` is ``(k_x, k_y, k_theta)`` or None; times in s, loads ``max_i |w_i| / V_i``, IAE in m s
    (+ rad s).  ``seconds_per_step`` is the law's wall time per control step for one robot (median of
    :data:`TIMING_CALLS` calls on one robot; for nmpc the mean over every solve of the run),
    ``seconds_per_step_batch`` the batch run's law time divided by samples and robots.  ``worst`` holds
    the replay spec and metrics of the worst run; ``part`` which study the row belongs to; ``extra``
    the nmpc solve times (``solve_median``, ``solve_p95``), settings and failures; ``engine`` the simulator
    that ran it (``"fast"``: the compiled kernel, whose ``seconds_per_step_batch`` is nan since the law is not
    timed apart there; ``"numpy"``) and ``engine_note`` why numpy ran under ``engine="auto"``.
    """

    law: str
    gain: tuple[float, float, float] | None
    scenario: str
    period: float
    noise: float
    lag: float
    base: str
    seed: int
    horizon: float
    substeps: int
    runs: int
    subset: bool
    max_load: float
    max_command_load: float
    steps_over_limit: int
    time_to_tol: float
    time_to_tol_median: float
    iae: float
    iae_max: float
    final_error: float
    converged: bool
    converged_runs: int
    diverged_runs: int
    lyapunov_increase_runs: int
    max_lyapunov_increase_rel: float
    slip_max: float
    slip_mean: float
    seconds_per_step: float
    wall_seconds: float
    worst: dict[str, Any]
    seconds_per_step_batch: float = math.nan
    part: str = "main"
    extra: dict[str, Any] = field(default_factory=dict)
    engine: str = "numpy"
    engine_note: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: the issue's keys first; non-finite numbers as ``null`` (module docstring)."""
        out: dict[str, Any] = {
            "law": self.law,
            "gain": None if self.gain is None else list(self.gain),
            "scenario": self.scenario,
            "period": self.period,
            "max_load": _json(self.max_load),
            "max_command_load": _json(self.max_command_load),
            "steps_over_limit": self.steps_over_limit,
            "time_to_tol": _json(self.time_to_tol),
            "iae": _json(self.iae),
            "final_error": _json(self.final_error),
            "converged": self.converged,
            "seconds_per_step": self.seconds_per_step,
        }
        if self.law == "nmpc":
            out["solve_median"] = self.extra.get("solve_median")
            out["solve_p95"] = self.extra.get("solve_p95")
        out.update(
            {
                "noise": self.noise,
                "lag": self.lag,
                "base": self.base,
                "seed": self.seed,
                "horizon": self.horizon,
                "substeps": self.substeps,
                "tol": CONV_TOL,
                "runs": self.runs,
                "subset": self.subset,
                "converged_runs": self.converged_runs,
                "diverged_runs": self.diverged_runs,
                "time_to_tol_median": _json(self.time_to_tol_median),
                "iae_max": _json(self.iae_max),
                "lyapunov_increase_runs": self.lyapunov_increase_runs,
                "max_lyapunov_increase_rel": _json(self.max_lyapunov_increase_rel),
                "slip_max": _json(self.slip_max),
                "slip_mean": _json(self.slip_mean),
                "seconds_per_step_batch": _json(self.seconds_per_step_batch),
                "wall_seconds": self.wall_seconds,
                "part": self.part,
                "engine": self.engine,
                "engine_note": self.engine_note,
                "worst": self.worst,
            }
        )
        for k, v in self.extra.items():
            if k not in out:
                out[k] = v
        return out


def _metrics(res: SampledResult, j: int) -> dict[str, Any]:
    return {
        "max_load": _json(res.max_load[j]),
        "max_command_load": _json(res.max_command_load[j]),
        "steps_over_limit": int(res.steps_over_limit[j]),
        "time_to_tol": _json(res.time_to_tol[j]),
        "iae": _json(res.iae[j]),
        "final_error": _json(res.final_error[j]),
        "converged": bool(res.converged[j]),
        "diverged": bool(res.diverged[j]),
        "max_lyapunov_increase_rel": _json(res.max_lyapunov_increase_rel[j]),
        "slip_max": _json(res.slip_max[j]),
    }


def _worst_index(res: SampledResult, idx: np.ndarray) -> int:
    """The run that converged last, or (if some never did) the one with the largest final error."""
    conv = res.converged[idx]
    keys = [
        (not bool(conv[i]), float(res.final_error[j]) if not conv[i] else float(res.time_to_tol[j]), float(res.iae[j]))
        for i, j in enumerate(idx)
    ]
    return int(idx[max(range(len(idx)), key=lambda i: keys[i])])


def _make_law(law: str, cases: Sequence[Case], gains: Sequence, limit: WheelLimit, reference, period: float, base):
    kts = [kt_for(c, base) for c in cases]
    if law in ("derived", "printed") and limit.name != "paper":
        if law == "printed":
            raise ValueError(f"law 'printed' is eq. (15) as printed, for the paper's robot only; not on {base!r}")
        return BaseConstructionLaw(
            bases_for(cases, base), kt=kts, eta1=[c.eta1 for c in cases], eta2=[c.eta2 for c in cases],
            eta3=[c.eta3 for c in cases],
        )  # fmt: skip
    if law in ("derived", "printed"):
        return ConstructionLaw(
            law,
            V=[c.V for c in cases],
            d=[c.d for c in cases],
            kt=kts,
            eta1=[c.eta1 for c in cases],
            eta2=[c.eta2 for c in cases],
            eta3=[c.eta3 for c in cases],
        )
    if law in ("eq9-clip", "eq9-scale"):
        g = np.asarray(gains, dtype=float)  # (N, 3), one triple per robot
        return ConstantGainLaw(law.split("-")[1], kx=g[:, 0], ky=g[:, 1], k_theta=g[:, 2], kt=kts, limit=limit)
    from .nmpc import NMPCLaw  # casadi only when the NMPC is used

    return NMPCLaw(reference, limit, period=period)


#: Calls of a law on one robot timed for ``seconds_per_step``.
TIMING_CALLS = 200


def _time_one_robot(law_name: str, case: Case, gain, base: str, period: float) -> float:
    """Median wall time of one call of the law on one robot (the case's state at t = 0)."""
    limit = limit_for([case], base)
    law = _make_law(law_name, [case], [gain], limit, case.reference, period, base)
    r = case.reference.evaluate(0.0)
    args = [np.array([v]) for v in (*case.errors0, r.v_xr[0], r.v_yr[0], r.omega_r[0])]
    times = []
    for _ in range(TIMING_CALLS):
        t0 = time.perf_counter()
        law(0.0, *args)
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def _simulate(
    law_name, cases, gains, *, period, noise, lag, seed, base, substeps, desc, record_every=None, engine="auto"
):
    limit = limit_for(cases, base)
    ref = _batch_reference(cases)
    law = _make_law(law_name, cases, gains, limit, ref, period, base)
    pose0 = np.array([c.pose0 for c in cases], dtype=float)
    kt = np.array([kt_for(c, base) for c in cases])
    T = cases[0].horizon
    n_samples = int(round(T / period))
    res = simulate_sampled(
        ref, pose0, law, kt=kt, h=period, T=T, substeps=substeps, noise=noise, lag=lag, seed=seed,
        noise_keys=[c.index for c in cases], record_every=record_every or n_samples, desc=desc, engine=engine,
    )  # fmt: skip
    return res, law


def run_rows(
    scenario: str,
    laws: Sequence[str] = LAWS,
    *,
    cases: Sequence[Case] | None = None,
    samples: int | None = None,
    seed: int = 0,
    horizon: float | None = None,
    period: float = DEFAULT_PERIOD,
    noise: float = 0.0,
    lag: float = 0.0,
    base: str = "paper",
    gains: Sequence[tuple[float, float, float]] | dict[str, Sequence] = GAINS,
    nmpc_samples: int | None = None,
    substeps: int | None = None,
    progress_desc: str | None = None,
    engine: str = "auto",
) -> list[Row]:
    """Run ``laws`` on ``scenario`` at control period ``period``; one :class:`Row` per law (and per gain).

    Parameters
    ----------
    scenario : {"sec4", "montecarlo", "hard"}
    laws : sequence of str
        Names in :data:`LAWS`.
    cases : sequence of Case, optional
        The scenario's cases (default :func:`omniproof.simulation.scenarios.scenario_cases` with
        ``samples``, ``seed``, ``horizon``).
    period, noise, lag : float
        Control period h (s), pose-noise sigma (m, rad), motor time constant (s).
    base : {"paper", "kiwi"}
    gains : sequence of (k_x, k_y, k_theta), or a dict law -> sequence
        The constant gains of the eq9 laws (default: the sweep :data:`GAINS`); all gains of a law run
        in one batch (robots = cases x gains).
    nmpc_samples : int, optional
        The NMPC runs on the first this many cases (default :func:`default_nmpc_samples`).
    substeps : int, optional
        RK4 substeps per period (default: substep <= 1 ms).
    progress_desc : str, optional
        Prefix of the progress bars (shown on a terminal only).
    engine : {"auto", "fast", "numpy"}
        The simulator (:func:`omniproof.simulation.engine.simulate_sampled`): ``"auto"`` runs every law but
        ``nmpc`` on the compiled zero-order-hold kernel and ``nmpc`` on numpy; each row
        says which (``engine``, ``engine_note``).  The rows agree to rounding, law (9) bit for bit
        (``tests/test_fastzoh.py``).
    """
    scenario = check_choice("scenario", scenario, SCENARIOS)
    laws = [check_choice("laws", law, LAWS) for law in laws]
    if not laws:
        raise ValueError(f"laws must name at least one of {', '.join(LAWS)}")
    base = check_choice("base", base, BASES)
    seed = check_int("seed", seed, 0)
    period = check_positive("period", period)
    engine = check_choice("engine", engine, ENGINE_CHOICES)
    if cases is None:
        cases = scenario_cases(scenario, samples=samples, seed=seed, horizon=horizon)
    cases = list(cases)
    nmpc_n = default_nmpc_samples() if nmpc_samples is None else check_int("nmpc_samples", nmpc_samples, 1)
    sub = default_substeps(period) if substeps is None else check_int("substeps", substeps, 1)
    rows: list[Row] = []
    for law in laws:
        law_gains = gains.get(law, GAINS) if isinstance(gains, dict) else gains
        if law.startswith("eq9"):
            gl = [tuple(float(k) for k in g) for g in law_gains]
            if not gl:
                raise ValueError(f"gains must hold at least one (k_x, k_y, k_theta) for {law}")
            batch = [c for _ in gl for c in cases]
            per_robot = [g for g in gl for _ in cases]
        else:
            gl = [None]
            looped = law == "nmpc" or (law == "derived" and base != "paper")  # one solve or base group per robot
            batch = cases[: min(nmpc_n, len(cases))] if looped else cases
            per_robot = [None] * len(batch)
        desc = f"{progress_desc or scenario} {law}"
        t0 = time.perf_counter()
        res, law_obj = _simulate(
            law, batch, per_robot, period=period, noise=noise, lag=lag, seed=seed, base=base, substeps=sub, desc=desc,
            engine=engine,
        )  # fmt: skip
        wall = time.perf_counter() - t0
        n_case = len(batch) // len(gl)
        if law == "nmpc":
            per_step = res.seconds_per_step
        else:
            per_step = _time_one_robot(law, batch[0], per_robot[0], base, period)
        extra: dict[str, Any] = {}
        if law == "nmpc":
            extra = {
                **law_obj.solve_time_percentiles(),
                "nmpc": law_obj.settings.to_dict(period),
                "nmpc_description": law_obj.settings.describe(period),
                "failed_solves": len(law_obj.failures),
                "failures": [f.to_dict() | {"index": batch[f.robot].index} for f in law_obj.failures],
                "max_overshoot": law_obj.max_overshoot,
                "solves": len(law_obj.solve_seconds),
            }
        for gi, g in enumerate(gl):
            idx = np.arange(gi * n_case, (gi + 1) * n_case)
            w = _worst_index(res, idx)
            spec = {
                "scenario": scenario,
                "seed": seed,
                "index": batch[w].index,
                "horizon": batch[w].horizon,
                "law": law,
                "gain": None if g is None else list(g),
                "period": period,
                "noise": noise,
                "lag": lag,
                "base": base,
                "substeps": sub,
            }
            conv = res.converged[idx]
            ttol = res.time_to_tol[idx]
            rows.append(
                Row(
                    law=law,
                    gain=g,
                    scenario=scenario,
                    period=period,
                    noise=float(noise),
                    lag=float(lag),
                    base=base,
                    seed=seed,
                    horizon=float(batch[0].horizon),
                    substeps=sub,
                    runs=n_case,
                    subset=n_case < len(cases),
                    max_load=float(res.max_load[idx].max()),
                    max_command_load=float(res.max_command_load[idx].max()),
                    steps_over_limit=int(res.steps_over_limit[idx].sum()),
                    time_to_tol=float(ttol.max()),
                    time_to_tol_median=float(np.median(ttol)),
                    iae=float(res.iae[idx].mean()),
                    iae_max=float(res.iae[idx].max()),
                    final_error=float(res.final_error[idx].max()),
                    converged=bool(conv.all()),
                    converged_runs=int(conv.sum()),
                    diverged_runs=int(res.diverged[idx].sum()),
                    lyapunov_increase_runs=int((res.lyapunov_increases[idx] > 0).sum()),
                    max_lyapunov_increase_rel=float(res.max_lyapunov_increase_rel[idx].max()),
                    slip_max=float(res.slip_max[idx].max()),
                    slip_mean=float(res.slip_mean[idx].mean()),
                    seconds_per_step=per_step,
                    seconds_per_step_batch=res.seconds_per_step,
                    wall_seconds=wall / len(gl),
                    worst={"spec": spec, "metrics": _metrics(res, w)},
                    extra=extra,
                    engine=res.engine,
                    engine_note=res.engine_note,
                )
            )
    return rows


def within_limit(rows: Sequence[Row]) -> bool:
    """True when no sample of any row sent a wheel speed above its limit (load <= 1 + LOAD_TOL)."""
    return all(r.steps_over_limit == 0 and r.max_load <= 1.0 + LOAD_TOL for r in rows)


def best_gain(rows: Sequence[Row], law: str) -> Row | None:
    """The admissible gain of ``law`` with the smallest mean IAE (ties: the smaller gain), or None.

    Admissible: converged in every run and no sample over the wheel limit.
    """
    cands = [r for r in rows if r.law == law and r.gain is not None and r.converged and r.steps_over_limit == 0]
    if not cands:
        return None
    return min(cands, key=lambda r: (r.iae, sum(r.gain)))


def largest_safe_period(rows: Sequence[Row], law: str) -> float | None:
    """The largest period ``h`` such that ``law`` converged in every run at ``h`` and at every smaller period
    of ``rows`` (and kept the limit); None if even the smallest fails."""
    by_h = sorted((r.period, r.converged and r.steps_over_limit == 0) for r in rows if r.law == law)
    best = None
    for h, ok in by_h:
        if not ok:
            break
        best = h
    return best


def replay(row: Row | dict[str, Any]) -> dict[str, Any]:
    """Re-run the worst run of a row alone (from its JSON) and compare with the stored metrics.

    Returns ``{"spec", "stored", "replayed", "reproduces"}``; ``reproduces`` is True when every
    stored metric is equal (the simulator works elementwise over robots, so a run does not depend on
    the batch it ran in).
    """
    d = row.to_dict() if isinstance(row, Row) else row
    if not isinstance(d, dict) or not isinstance(d.get("worst"), dict) or "spec" not in d["worst"]:
        raise ValueError("replay needs a row (a JSON object of omniproof compare --json) with a 'worst' spec")
    spec = d["worst"]["spec"]
    need = ("scenario", "seed", "index", "horizon", "law", "gain", "period", "noise", "lag", "base", "substeps")
    missing = [k for k in need if k not in spec]
    if missing:
        raise ValueError(f"the row's worst spec is missing {', '.join(missing)}")
    case = rebuild_case(spec["scenario"], int(spec["seed"]), int(spec["index"]), float(spec["horizon"]))
    gain = None if spec["gain"] is None else tuple(float(k) for k in spec["gain"])
    law = check_choice("law", spec["law"], LAWS)
    res, _ = _simulate(
        law, [case], [gain], period=float(spec["period"]), noise=float(spec["noise"]), lag=float(spec["lag"]),
        seed=int(spec["seed"]), base=spec["base"], substeps=int(spec["substeps"]), desc=None,
    )  # fmt: skip
    replayed = _metrics(res, 0)
    stored = d["worst"].get("metrics", {})
    return {"spec": spec, "stored": stored, "replayed": replayed, "reproduces": stored == replayed}


def run_traces(
    runs: Sequence[tuple[str, tuple[float, float, float] | None]],
    *,
    scenario: str = "sec4",
    seed: int = 0,
    index: int = 0,
    horizon: float | None = None,
    period: float = DEFAULT_PERIOD,
    noise: float = 0.0,
    lag: float = 0.0,
    base: str = "paper",
    record_dt: float | None = None,
) -> dict[str, SampledResult]:
    """Errors and loads over time of one case under each ``(law, gain)`` of ``runs`` (for figures).

    Records every sample, or every ``record_dt`` seconds; keys are ``"law"`` or ``"law gain"``.
    """
    from .scenarios import default_scenario_horizon

    horizon = default_scenario_horizon(scenario) if horizon is None else horizon
    case = rebuild_case(scenario, seed, index, horizon)
    every = 1 if record_dt is None else max(1, int(round(check_positive("record_dt", record_dt) / period)))
    out = {}
    for law, gain in runs:
        law = check_choice("law", law, LAWS)
        res, _ = _simulate(
            law, [case], [gain], period=period, noise=noise, lag=lag, seed=seed, base=base,
            substeps=default_substeps(period), desc=None, record_every=every,
        )  # fmt: skip
        out[law if gain is None else f"{law} {gain_label(gain)}"] = res
    return out
