"""The whole comparison of one scenario: gain sweep, head-to-head, control period, noise and motor lag.

:func:`run_study` runs, for the laws of :data:`omniproof.simulation.compare.LAWS` on one scenario:

1. ``main``: every law at the main period (default 10 ms), no noise, no lag; the eq9 laws over the
   whole gain sweep :data:`~omniproof.simulation.compare.GAINS`; the best admissible gain of each
   (:func:`~omniproof.simulation.compare.best_gain`: smallest mean IAE among the gains that converge in
   every run and keep the limit);
2. ``period``: every law at each period of :data:`~omniproof.simulation.compare.PERIODS` (zero-order
   hold), the eq9 gain chosen again at each period (below); the largest safe period of each law
   (:func:`~omniproof.simulation.compare.largest_safe_period`, from the list: every run converges and
   keeps the limit at it and at every smaller period); then (part ``refine``) a bisection on ``T/h``
   between each law's largest safe period and the next listed one;
3. ``noise``: every law at the main period with pose noise sigma in
   :data:`~omniproof.simulation.compare.NOISES`;
4. ``lag``: every law at the main period with a first-order motor lag tau in
   :data:`~omniproof.simulation.compare.LAGS`.

In 3 and 4 the eq9 laws use their best gain of 1, and again (parts ``noise-tuned``, ``lag-tuned``) a gain
chosen for that noise level or lag.  A gain chosen again (in 2, 3, 4) comes from the sweep on the first
``sweep_samples`` cases, ranked by mean IAE among the admissible gains there, and is validated on every
case: candidates run in turn until one is admissible on all (:data:`MAX_VALIDATE`).

The NMPC runs on the first ``nmpc_samples`` cases in 1 and on the first ``nmpc_study_samples`` in 2-4
(one IPOPT solve per robot and sample; 0 leaves it out of 2-4, as fast mode does).  Noise draws come
from ``SeedSequence(seed, spawn_key=(case index,))``: every law sees the same noise.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from ..util import config
from ..util.markdown import Tabular, md_table
from ..util.progress import progress
from ..util.validate import check_choice, check_int, check_positive
from .compare import (
    DEFAULT_PERIOD,
    GAINS,
    LAGS,
    LAWS,
    NOISES,
    PERIODS,
    Row,
    best_gain,
    default_nmpc_samples,
    gain_label,
    largest_safe_period,
    replay,
    run_rows,
)
from .scenarios import SCENARIOS, scenario_cases

__all__ = [
    "Study",
    "run_study",
    "default_sweep_samples",
    "default_nmpc_study_samples",
    "default_periods",
    "default_refine",
    "default_noises",
    "default_lags",
    "head_to_head",
    "rows_of",
    "rows_markdown",
    "study_markdown",
    "GainChoices",
    "ReplayCheck",
    "replay_rows",
    "MAX_VALIDATE",
]


def default_sweep_samples() -> int:
    """Cases on which the eq9 gain is re-chosen at each period: 100 (fast mode 4)."""
    return config.pick(100, 4)


def default_nmpc_study_samples() -> int:
    """Cases the NMPC runs on in the period, noise and lag studies: 2 (fast mode 0: not run there)."""
    return config.pick(2, 0)


def default_refine() -> int:
    """Bisection steps refining the largest safe period: 4 (fast mode 0)."""
    return config.pick(4, 0)


def default_periods() -> tuple[float, ...]:
    """Periods of the period study: :data:`~omniproof.simulation.compare.PERIODS` (fast mode: without 1 ms)."""
    return config.pick(PERIODS, tuple(p for p in PERIODS if p > 1e-3))


def default_noises() -> tuple[float, ...]:
    """Noise levels of the noise study: :data:`~omniproof.simulation.compare.NOISES` (fast mode: 1e-3 only)."""
    return config.pick(NOISES, (1e-3,))


def default_lags() -> tuple[float, ...]:
    """Motor time constants of the lag study: :data:`~omniproof.simulation.compare.LAGS` (fast mode: 0.05 s only)."""
    return config.pick(LAGS, (0.05,))


def head_to_head(rows: Sequence[Row], best: dict[str, tuple | None]) -> list[Row]:
    """One row per law: the eq9 laws at their best gain (or, with none admissible, their best by converged
    runs then IAE), the others as they are."""
    out = []
    for law in dict.fromkeys(r.law for r in rows):
        mine = [r for r in rows if r.law == law]
        if law.startswith("eq9"):
            g = best.get(law)
            pick = [r for r in mine if r.gain == g] if g is not None else []
            out.append(pick[0] if pick else max(mine, key=lambda r: (r.converged_runs, -r.iae)))
        else:
            out.append(mine[0])
    return out


@dataclass(frozen=True)
class Study:
    """All rows of one scenario's comparison, the chosen gains and the safe periods."""

    scenario: str
    seed: int
    samples: int
    horizon: float
    base: str
    period: float
    laws: tuple[str, ...]
    rows: tuple[Row, ...]
    best: dict[str, tuple | None]
    period_gains: dict[str, dict[float, tuple | None]]
    safe_periods: dict[str, float | None]
    settings: dict[str, Any]
    seconds: float = field(default=0.0, compare=False)
    refined: dict[str, tuple[float, float | None]] = field(default_factory=dict)
    tuned: dict[str, dict[str, dict[float, tuple | None]]] = field(default_factory=dict)

    def part(self, name: str) -> list[Row]:
        """Rows of ``main``, ``period``, ``noise`` or ``lag``."""
        return [r for r in self.rows if r.part == name]

    def head_to_head(self) -> list[Row]:
        """The main rows, one per law (eq9 at the best gain)."""
        return head_to_head(self.part("main"), self.best)

    def markdown(self, *, timings: bool = True) -> str:
        """Markdown tables of every part (timings as ``x ms (wall)``; ``timings=False`` leaves them out)."""
        return study_markdown(self, timings=timings)

    def size_note(self) -> str:
        """The sizes this study ran at, with the full-mode ones (:func:`omniproof.util.config.size_note`)."""
        from .scenarios import default_scenario_horizon, default_scenario_samples

        def both(fn):
            with config.forced(False):
                full = fn()
            with config.forced(True):
                fast = fn()
            return full, fast

        sizes = [
            (config.Size("{:,} run(s)", *both(lambda: default_scenario_samples(self.scenario))), self.samples),
            (config.Size("horizon {:g} s", *both(lambda: default_scenario_horizon(self.scenario))), self.horizon),
            (config.Size("{} control periods", *both(lambda: len(default_periods()))), len(self.settings["periods"])),
            (config.Size("{} noise levels", *both(lambda: len(default_noises()))), len(self.settings["noises"])),
            (config.Size("{} lags", *both(lambda: len(default_lags()))), len(self.settings["lags"])),
        ]
        return f"{self.scenario}, seed {self.seed}: " + config.size_note(*sizes)

    def gains(self) -> GainChoices:
        """The eq9 gains chosen (main period and each period) and every law's largest safe period."""
        return GainChoices(self)

    def traces(self):
        """Errors and loads over time of the first case under each head-to-head law (for :func:`plot_traces`)."""
        from .compare import run_traces

        h2h = self.head_to_head()
        return run_traces(
            [(r.law, r.gain) for r in h2h], scenario=self.scenario, seed=self.seed, horizon=self.horizon,
            period=self.period, noise=self.settings["noise"], lag=self.settings["lag"], base=self.base,
        )  # fmt: skip

    def _repr_markdown_(self) -> str:
        return study_markdown(self, timings=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: settings, best gains, safe periods and every row."""
        return {
            "scenario": self.scenario,
            "seed": self.seed,
            "samples": self.samples,
            "horizon": self.horizon,
            "base": self.base,
            "period": self.period,
            "laws": list(self.laws),
            "settings": self.settings,
            "best_gain": {k: None if v is None else list(v) for k, v in self.best.items()},
            "period_gains": {
                law: {f"{h:g}": None if g is None else list(g) for h, g in d.items()}
                for law, d in self.period_gains.items()
            },
            "largest_safe_period": self.safe_periods,
            "refined_safe_period": {k: list(v) for k, v in self.refined.items()},
            "tuned_gains": {
                part: {law: {f"{v:g}": None if g is None else list(g) for v, g in d.items()} for law, d in laws.items()}
                for part, laws in self.tuned.items()
            },
            "seconds": self.seconds,
            "rows": [r.to_dict() for r in self.rows],
        }


def run_study(
    scenario: str,
    *,
    laws: Sequence[str] = LAWS,
    samples: int | None = None,
    seed: int = 0,
    horizon: float | None = None,
    base: str = "paper",
    period: float = DEFAULT_PERIOD,
    noise: float = 0.0,
    lag: float = 0.0,
    periods: Sequence[float] | None = None,
    noises: Sequence[float] | None = None,
    lags: Sequence[float] | None = None,
    gains: Sequence[tuple[float, float, float]] = GAINS,
    sweep_samples: int | None = None,
    nmpc_samples: int | None = None,
    nmpc_study_samples: int | None = None,
    refine: int | None = None,
) -> Study:
    """Run the four parts of the module docstring on ``scenario``; see :class:`Study`.

    ``noise`` and ``lag`` apply to parts 1 and 2 (0 by default); an empty ``periods``, ``noises`` or
    ``lags`` leaves that part out.  ``refine`` (default :func:`default_refine`) bisection steps refine the
    largest safe period of each law but the NMPC between it and the next listed period (rows of part
    ``refine``; :attr:`Study.refined` holds the bracket ``(safe, failing)``).
    """
    t0 = time.perf_counter()
    scenario = check_choice("scenario", scenario, SCENARIOS)
    laws = tuple(check_choice("laws", law, LAWS) for law in laws)
    period = check_positive("period", period)
    periods = tuple(default_periods() if periods is None else periods)
    periods = tuple(sorted({check_positive("periods", p) for p in periods} | {period})) if periods else (period,)
    noises = tuple(default_noises() if noises is None else noises)
    lags = tuple(default_lags() if lags is None else lags)
    cases = scenario_cases(scenario, samples=samples, seed=seed, horizon=horizon)

    def size(name, value, default):
        return default() if value is None else check_int(name, value, 1)

    n_sweep = min(len(cases), size("sweep_samples", sweep_samples, default_sweep_samples))
    n_nmpc = size("nmpc_samples", nmpc_samples, default_nmpc_samples)
    n_nmpc_study = (
        default_nmpc_study_samples()
        if nmpc_study_samples is None
        else check_int("nmpc_study_samples", nmpc_study_samples, 0)
    )
    study_laws = tuple(law for law in laws if law != "nmpc" or n_nmpc_study > 0)
    kw = dict(seed=seed, base=base)
    kw12 = dict(seed=seed, base=base, noise=noise, lag=lag)
    eq9 = [law for law in laws if law.startswith("eq9")]
    rows: list[Row] = []

    def add(new: list[Row], part: str) -> list[Row]:
        new = [replace(r, part=part) for r in new]
        rows.extend(new)
        return new

    # 1. main: every law, the whole sweep
    main = add(run_rows(scenario, laws, cases=cases, period=period, gains=gains, nmpc_samples=n_nmpc, **kw12), "main")
    best = {law: (lambda b: None if b is None else b.gain)(best_gain(main, law)) for law in eq9}
    h2h = {r.law: r for r in head_to_head(main, best)}
    fixed = {law: [h2h[law].gain] for law in eq9}  # the best gain, or the best by converged runs if none is admissible

    # 2. period: the gain chosen again at each period (sweep on the first n_sweep cases, validated on all)
    period_gains: dict[str, dict[float, tuple | None]] = {law: {period: best[law]} for law in eq9}
    choices: dict[str, dict] = {}
    for h in progress([p for p in periods if p != period], desc=f"{scenario} periods"):
        other = [law for law in study_laws if not law.startswith("eq9")]
        got = (
            run_rows(scenario, other, cases=cases, period=h, nmpc_samples=max(1, n_nmpc_study), **kw12) if other else []
        )
        for law in eq9:
            row, info = _choose_gain(scenario, law, cases, n_sweep, gains, dict(kw12, period=h))
            period_gains[law][h] = row.gain if info["admissible"] else None
            choices[f"period {h:g} {law}"] = info
            got.append(row)
        add(got, "period")
    period_gains = {law: dict(sorted(d.items())) for law, d in period_gains.items()}
    per_rows = [r for r in main if not r.law.startswith("eq9") or r.gain == fixed[r.law][0]] + rows_of(rows, "period")
    safe = {law: largest_safe_period(per_rows, law) for law in study_laws}
    n_refine = default_refine() if refine is None else check_int("refine", refine, 0)
    refined = {}
    for law in (law for law in study_laws if law != "nmpc" and n_refine > 0):
        h = safe[law]
        above = [p for p in periods if h is None or p > h]
        if h is None or not above:
            continue
        g = period_gains.get(law, {}).get(h) if law.startswith("eq9") else None
        got, bracket = _bisect(scenario, law, cases, h, above[0], g, n_refine, kw12)
        add(got, "refine")
        refined[law] = bracket

    # 3, 4. noise and lag at the main period: eq9 at the main period's best gain, and at a gain chosen again
    tuned: dict[str, dict[str, dict[float, tuple | None]]] = {"noise": {}, "lag": {}}
    for part, values in (("noise", noises), ("lag", lags)):
        for v in progress(list(values), desc=f"{scenario} {part}"):
            extra = {"noise": v, **kw} if part == "noise" else {"lag": v, **kw}
            got = run_rows(
                scenario, study_laws, cases=cases, period=period, gains=fixed, nmpc_samples=max(1, n_nmpc_study),
                **extra,
            )  # fmt: skip
            add(got, part)
            for law in eq9:
                row, info = _choose_gain(scenario, law, cases, n_sweep, gains, dict(extra, period=period))
                tuned[part].setdefault(law, {})[v] = row.gain if info["admissible"] else None
                choices[f"{part} {v:g} {law}"] = info
                add([row], f"{part}-tuned")

    settings = {
        "gains": [list(g) for g in gains],
        "periods": list(periods),
        "noises": list(noises),
        "lags": list(lags),
        "noise": noise,
        "lag": lag,
        "sweep_samples": n_sweep,
        "nmpc_samples": n_nmpc,
        "nmpc_study_samples": n_nmpc_study,
        "gain_rule": "smallest mean IAE among gains converging in every run with no sample over the limit",
        "gain_rechoice": f"at other periods and under noise or lag: the sweep on the first {n_sweep} cases ranks "
        "the admissible gains by mean IAE; each in turn runs on every case until one is admissible there too "
        f"(at most {MAX_VALIDATE}); the table row is that run",
        "gain_choices": choices,
        "safe_period_rule": "largest listed h with every run converged and within the limit at h and every smaller h",
    }
    settings["refine"] = n_refine
    return Study(
        scenario, seed, len(cases), float(cases[0].horizon), base, period, laws, tuple(rows), best, period_gains,
        safe, settings, time.perf_counter() - t0, refined, tuned,
    )  # fmt: skip


#: At most this many candidate gains (ranked on the sweep subset) are run on every case.
MAX_VALIDATE = 4


def _choose_gain(scenario, law, cases, n_sweep, gains, kw) -> tuple[Row, dict]:
    """The gain of ``law`` under the conditions ``kw`` (period, noise, lag): sweep on the first ``n_sweep``
    cases, rank the admissible gains by (mean IAE, gain), run them in turn on every case until one is
    admissible there too (at most :data:`MAX_VALIDATE`).  Returns its row on every case and what was tried;
    with no admissible gain, the row of the best by (converged runs, -IAE) and ``admissible=False``."""
    sweep = run_rows(scenario, [law], cases=cases[:n_sweep], gains=gains, **kw)
    ok = sorted((r for r in sweep if r.converged and r.steps_over_limit == 0), key=lambda r: (r.iae, sum(r.gain)))
    fallback = max(sweep, key=lambda r: (r.converged_runs, -r.iae))
    if n_sweep == len(cases):
        best = ok[0] if ok else fallback
        return best, {"tried": [list(best.gain)], "admissible": bool(ok), "subset": n_sweep}
    tried, last = [], None
    for cand in ok[:MAX_VALIDATE]:
        (last,) = run_rows(scenario, [law], cases=cases, gains=[cand.gain], **kw)
        tried.append(list(cand.gain))
        if last.converged and last.steps_over_limit == 0:
            return last, {"tried": tried, "admissible": True, "subset": n_sweep}
    if last is None:
        (last,) = run_rows(scenario, [law], cases=cases, gains=[fallback.gain], **kw)
        tried.append(list(fallback.gain))
    return last, {"tried": tried, "admissible": False, "subset": n_sweep}


def _bisect(scenario, law, cases, h_ok, h_bad, gain, steps, kw) -> tuple[list[Row], tuple[float, float]]:
    """Bisect on ``n = T/h`` (integers, so that every period divides the horizon) between a period where
    every run converged within the limit and the next one where some did not; geometric midpoints."""
    T = cases[0].horizon
    n_ok, n_bad = round(T / h_ok), round(T / h_bad)
    rows = []
    for _ in range(steps):
        n_mid = round(math.sqrt(n_ok * n_bad))
        if n_mid in (n_ok, n_bad):
            break
        gains = [gain] if gain is not None else GAINS
        (r,) = run_rows(scenario, [law], cases=cases, period=T / n_mid, gains=gains, **kw)
        rows.append(r)
        if r.converged and r.steps_over_limit == 0:
            n_ok = n_mid
        else:
            n_bad = n_mid
    return rows, (T / n_ok, T / n_bad)


def rows_of(rows: Sequence[Row], part: str) -> list[Row]:
    """Rows of one part."""
    return [r for r in rows if r.part == part]


def _f(x: float, fmt: str = ".3g") -> str:
    return "inf" if x == float("inf") else ("-" if x != x else format(x, fmt))


def _ms(x: float | None) -> str:
    return "-" if x is None or x != x else f"{x * 1e3:.3g} ms (wall)"


def rows_markdown(rows: Sequence[Row], *, timings: bool = True, title: str = "") -> str:
    """One Markdown table of rows: the issue's metrics, rounded (inf where never converged)."""
    head = ["law", "gain", "h [ms]", "noise", "lag [s]", "runs", "max load", "max cmd load", "over limit",
            "worst t_tol [s]", "median t_tol", "mean IAE", "max final err", "converged", "V rose (runs)",
            "slip max"]  # fmt: skip
    if timings:
        head += ["per step", "solve median", "solve p95"]
    lines = ([f"**{title}**", ""] if title else []) + ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [
            r.law, gain_label(r.gain), f"{r.period * 1e3:g}", f"{r.noise:g}", f"{r.lag:g}",
            f"{r.runs}" + (" (subset)" if r.subset else ""), _f(r.max_load, ".4f"), _f(r.max_command_load, ".3f"),
            str(r.steps_over_limit), _f(r.time_to_tol), _f(r.time_to_tol_median), _f(r.iae), _f(r.final_error, ".2e"),
            f"{r.converged_runs}/{r.runs}", f"{r.lyapunov_increase_runs}", _f(r.slip_max, ".3f"),
        ]  # fmt: skip
        if timings:
            cells += [_ms(r.seconds_per_step), _ms(r.extra.get("solve_median")), _ms(r.extra.get("solve_p95"))]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def study_markdown(study: Study, *, timings: bool = True) -> str:
    """All tables of a study, with its settings, seeds and chosen gains."""
    st = study.settings
    out = [
        f"Scenario **{study.scenario}**: {study.samples} run(s), seed {study.seed}, horizon {study.horizon:g} s, "
        f"base {study.base}; main control period {study.period * 1e3:g} ms; RK4 substeps <= 1 ms; "
        f"tolerance 1e-3. Gain rule: {st['gain_rule']}. The NMPC ran on "
        f"{min(st['nmpc_samples'], study.samples)} run(s) in the main part and "
        f"{min(st['nmpc_study_samples'], study.samples)} in the others. Under noise, time_to_tol is the last "
        "time the error entered the tolerance for good: close to the horizon it says the noise floor sits "
        "near the tolerance, not that the run settled.",
        "",
        rows_markdown(study.head_to_head(), timings=timings, title="Head to head (eq9 at its best gain)"),
        "",
        rows_markdown([r for r in study.part("main") if r.gain is not None], timings=False, title="Gain sweep"),
        "",
        "Best admissible gain: "
        + "; ".join(f"{law} {gain_label(g) if g is not None else 'none'}" for law, g in study.best.items()),
    ]
    per = study.part("period")
    if per:
        rows = sorted(study.head_to_head() + per, key=lambda r: (list(study.laws).index(r.law), r.period))
        out += ["", rows_markdown(rows, timings=timings, title="Control period (zero-order hold)"), ""]
        safe = "; ".join(
            f"{law} {('%g ms' % (h * 1e3)) if h is not None else 'none'}" for law, h in study.safe_periods.items()
        )
        out.append(f"Largest safe period ({st['safe_period_rule']}): {safe}.")
        if study.refined:
            ref = "; ".join(
                f"{law} safe at {a * 1e3:.4g} ms, not at {b * 1e3:.4g} ms" for law, (a, b) in study.refined.items()
            )
            out += ["", f"Refined by bisection on T/h (every run again): {ref}."]
    for part, title in (("noise", "Pose noise"), ("lag", "Motor lag")):
        if study.part(part):
            out += [
                "",
                rows_markdown(study.part(part), timings=timings, title=title + " (eq9 at the main-period gain)"),
            ]
        if study.part(f"{part}-tuned"):
            out += ["", rows_markdown(study.part(f"{part}-tuned"), timings=timings,
                                      title=title + ": eq9 at the gain chosen again for it")]  # fmt: skip
    fails = [(r, f) for r in study.rows if r.law == "nmpc" for f in r.extra.get("failures", [])]
    n_fail = sum(r.extra.get("failed_solves", 0) for r in study.rows if r.law == "nmpc")
    n_solve = sum(r.extra.get("solves", 0) for r in study.rows if r.law == "nmpc")
    if n_solve:
        out += ["", f"NMPC: {n_solve} solves, {n_fail} failed" + (":" if fails else ".")]
        for r, f in fails[:20]:
            out.append(
                f"- {r.part} h = {r.period * 1e3:g} ms, run {f['index']}, t = {f['t']:.3f} s: {f['status']}; "
                f"applied {f['fallback']}"
            )
    return "\n".join(out)


@dataclass(frozen=True, repr=False)
class GainChoices(Tabular):
    """Per law: the gain chosen at the main period and at each period, the largest safe period and its
    bisection bracket (:meth:`Study.gains`)."""

    study: Study

    def _rows(self) -> list[list[str]]:
        st = self.study
        out = []
        for law in st.laws:
            per = st.period_gains.get(law, {})
            chosen = "; ".join(f"{h * 1e3:g} ms: {gain_label(g) if g is not None else 'none'}" for h, g in per.items())
            h = st.safe_periods.get(law, "not run")
            safe = h if isinstance(h, str) else ("none" if h is None else f"{h * 1e3:g} ms")
            ref = st.refined.get(law)
            bracket = "-" if ref is None else f"safe {ref[0] * 1e3:.4g} ms, not {ref[1] * 1e3:.4g} ms"
            best = gain_label(st.best[law]) if law in st.best and st.best[law] is not None else "-"
            out.append([law, best, chosen or "-", safe, bracket])
        return out

    _HEAD = ("law", "best gain (main period)", "gain chosen at each period", "largest safe period", "bisection")

    def table(self) -> str:
        """Plain text, one line per law."""
        return "\n".join(" | ".join(r) for r in [list(self._HEAD), *self._rows()])

    def markdown(self) -> str:
        """Markdown table."""
        return md_table(self._HEAD, self._rows())


@dataclass(frozen=True, repr=False)
class ReplayCheck(Tabular):
    """Worst runs of rows re-run alone (:func:`replay_rows`): does each reproduce its row exactly?"""

    rows: tuple[tuple[str, str, str, int, bool], ...]  # law, gain, scenario, index, reproduces

    @property
    def all_reproduce(self) -> bool:
        """True when every replay gave the stored numbers exactly."""
        return all(r[-1] for r in self.rows)

    _HEAD = ("law", "gain", "scenario", "worst run", "reproduces exactly")

    def _cells(self):
        return [[law, g, sc, str(i), str(ok)] for law, g, sc, i, ok in self.rows]

    def table(self) -> str:
        """Plain text."""
        return "\n".join(" | ".join(r) for r in [list(self._HEAD), *self._cells()])

    def markdown(self) -> str:
        """Markdown table."""
        return md_table(self._HEAD, self._cells())


def replay_rows(rows: Sequence[Row]) -> ReplayCheck:
    """:func:`omniproof.simulation.compare.replay` of each row's worst run, from its JSON."""
    out = []
    for r in rows:
        res = replay(r.to_dict())
        out.append((r.law, gain_label(r.gain), r.scenario, int(r.worst["spec"]["index"]), bool(res["reproduces"])))
    return ReplayCheck(tuple(out))
