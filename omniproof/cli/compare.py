"""``omniproof compare``: the law of eq. (15) against practitioners' baselines under one wheel limit.

Findings beyond the paper (evidence, not proof): the construction (15) as derived and as printed, law (9)
with constant gains and per-wheel clipping or direction-keeping scaling, and an NMPC (casadi + IPOPT),
each sampled at a control period with a zero-order hold, on Sec. 4, the Monte Carlo draws or hard cases
(:mod:`omniproof.simulation.compare`, :mod:`omniproof.simulation.study`).  Three modes: a comparison (the
default), ``--study`` (also the period, noise and lag studies) and ``--replay`` (one row's worst run).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from ..claims.montecarlo import SEED
from ..simulation.compare import BASES, DEFAULT_PERIOD, GAINS, LAWS, PERIODS, default_nmpc_samples, replay, run_rows
from ..simulation.scenarios import SCENARIOS, default_scenario_horizon, default_scenario_samples
from ..simulation.study import (
    default_lags,
    default_nmpc_study_samples,
    default_noises,
    default_periods,
    rows_markdown,
    run_study,
)
from ..util import config
from .modes import ModeOptions

__all__ = ["add_cli", "MODES", "laws_for"]

MODES = ("a comparison", "--study", "--replay")
_RUN, _STUDY, _REPLAY = MODES
_OPTIONS = ModeOptions("compare")

_DESCRIPTION = (
    "Is the design worth it? The paper's law (15), as derived and as printed, against what practitioners "
    "use, under the same wheel limit |v_iw| <= V: law (9) with constant gains and each wheel speed clipped "
    "(eq9-clip; the body moves with the least-squares twist, the rollers slip) or all wheel speeds scaled by "
    "one factor (eq9-scale), and a nonlinear MPC with casadi Opti and IPOPT (nmpc; hard wheel limits, "
    "multiple shooting, RK4, warm start). Every law is computed at the control period and held (zero-order "
    "hold); the robot moves by RK4 substeps of at most 1 ms. The constant gains are swept (0.5 to 200 and "
    "four mixed choices) and the best admissible one is chosen by rule: the smallest mean IAE among the "
    "gains that converge in every run without exceeding the limit. Findings beyond the paper: evidence, "
    "not proof."
)

_EPILOG = (
    "examples:\n"
    "  omniproof compare                                   # Sec. 4, every law, 10 ms\n"
    "  omniproof compare --scenario montecarlo --laws derived eq9-scale --period 0.05 --json\n"
    "  omniproof compare --scenario hard --noise 0.001 --lag 0.05 --out cmp-hard\n"
    "  omniproof compare --scenario montecarlo --study --out cmp-mc    # + periods, noise, lag\n"
    "  omniproof compare --replay rows.json                # the worst run of each row, alone\n"
    "\n"
    "--json prints a list of rows with the keys law, gain ([k_x, k_y, k_theta] or null), scenario, period,\n"
    "max_load (wheel speeds sent, max_i |w_i|/V_i), max_command_load (the command before limiting),\n"
    "steps_over_limit, time_to_tol (the earliest time after which max(|x_e|, |y_e|, |theta_e|) <= 1e-3 to\n"
    "the end), iae, final_error, converged and seconds_per_step; nmpc rows add solve_median and\n"
    "solve_p95, and every row the settings, counts and its worst run ('worst', replayable). A number that\n"
    "is infinite (time_to_tol of a run that never converged) is written as null; converged is then false.\n"
    "\n"
    "Run i of the montecarlo scenario is trajectory i of 'omniproof montecarlo' with the same seed; the\n"
    f"default seed, {SEED}, is the claims'. Hard cases come from another stream of the same seed.\n"
    "\n"
    "exit codes: 0 done (laws that fail are findings, not errors), 2 bad input, 130 interrupted"
)


def laws_for(base: str) -> tuple[str, ...]:
    """Default laws on ``base``: all of them on the paper's robot; all but ``printed`` (the paper's robot only)
    elsewhere."""
    return LAWS if base == "paper" else tuple(law for law in LAWS if law != "printed")


def _mode(args: argparse.Namespace) -> str:
    if args.replay is not None:
        return _REPLAY
    return _STUDY if args.study else _RUN


def _load_rows(spec: str) -> list[dict]:
    text = spec.strip()
    if not text.startswith(("{", "[")):
        path = Path(text)
        if not path.is_file():
            raise ValueError(f"replay must be JSON text or the path of a JSON file; no file {text!r}")
        text = path.read_text()
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"replay is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    if isinstance(data, dict) and "rows" in data:
        data = data["rows"]
    rows = data if isinstance(data, list) else [data]
    if not rows or not all(isinstance(r, dict) for r in rows):
        raise ValueError("replay must hold a row or a list of rows (omniproof compare --json)")
    return rows


def _replay(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    results = [replay(r) for r in _load_rows(args.replay)]
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        for res in results:
            sp, m = res["spec"], res["replayed"]
            ttol = "inf" if m["time_to_tol"] is None else f"{m['time_to_tol']:.3f} s"
            print(
                f"{sp['scenario']} run {sp['index']} (seed {sp['seed']}), {sp['law']} gain {sp['gain']}, "
                f"h = {sp['period'] * 1e3:g} ms, noise {sp['noise']:g}, lag {sp['lag']:g}: time_to_tol {ttol}, "
                f"final error {m['final_error']:.3g}, max load {m['max_load']:.4f}; "
                f"reproduces the stored row exactly: {res['reproduces']}"
            )
    print(f"{time.perf_counter() - t0:.1f} s (wall)", file=sys.stderr)
    return 0


def _write_out(outdir: str, study, laws, scenario: str, rows: list[dict]) -> list[str]:
    from ..report.plotting.compare import save_figures
    from ..simulation.compare import run_traces

    out = Path(outdir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"out must be a directory; got the file {outdir!r}")
    out.mkdir(parents=True, exist_ok=True)
    h2h = study.head_to_head()
    traces = run_traces(
        [(r.law, r.gain) for r in h2h], scenario=scenario, seed=study.seed, index=h2h[0].worst["spec"]["index"],
        horizon=study.horizon, period=study.period, noise=study.settings["noise"], lag=study.settings["lag"],
        base=study.base,
    )  # fmt: skip
    figs = save_figures(study, traces, out)
    (out / "table.md").write_text(f"# omniproof compare: {scenario}\n\n" + study.markdown() + "\n")
    (out / "rows.json").write_text(json.dumps(rows, indent=2) + "\n")
    return [str(out / f) for f, _ in figs] + [str(out / "table.md"), str(out / "rows.json")]


def _cmd(args: argparse.Namespace) -> int:
    mode = _mode(args)
    _OPTIONS.check(args, mode)
    if mode == _REPLAY:
        return _replay(args)
    if args.fast:
        config.set_fast_mode(True)
    scenario = args.scenario or "sec4"
    base = args.base or "paper"
    laws = tuple(args.laws) if args.laws else laws_for(base)
    seed = SEED if args.seed is None else args.seed
    period = DEFAULT_PERIOD if args.period is None else args.period
    common = dict(
        samples=args.samples, seed=seed, horizon=args.horizon, base=base, period=period,
        noise=0.0 if args.noise is None else args.noise, lag=0.0 if args.lag is None else args.lag,
        nmpc_samples=args.nmpc_samples,
    )  # fmt: skip
    t0 = time.perf_counter()
    study = None
    if mode == _STUDY or args.out is not None:
        extra = {} if mode == _STUDY else {"noises": (), "lags": ()}
        study = run_study(scenario, laws=laws, **common, **extra)
        rows = list(study.rows)
    else:
        rows = run_rows(scenario, laws, gains=GAINS, progress_desc=scenario, **common)
    dicts = [r.to_dict() for r in rows]
    written = _write_out(args.out, study, laws, scenario, dicts) if args.out is not None else []
    if args.json:
        print(json.dumps(dicts, indent=2))
    else:
        if study is not None:
            print(study.markdown())
        else:
            print(rows_markdown(rows))
        for w in written:
            print(f"wrote {w}")
    print(f"{time.perf_counter() - t0:.1f} s (wall)", file=sys.stderr)
    return 0


def _both(fn, unit: str = "", fmt: str = "g") -> str:
    with config.forced(False):
        full = fn()
    with config.forced(True):
        fast = fn()
    if isinstance(full, tuple):
        full, fast = (" ".join(f"{v:g}" for v in x) for x in (full, fast))
        return f"{full}{unit}; fast mode {fast}{unit}"
    return f"{full:{fmt}}{unit}, fast mode {fast:{fmt}}{unit}"


def add_cli(sub: argparse._SubParsersAction) -> None:
    """Register the ``compare`` subcommand."""
    p = sub.add_parser(
        "compare",
        help="the law (15) against clipping, scaling and NMPC under one wheel limit, sampled (beyond the paper)",
        description=_DESCRIPTION,
        epilog=_EPILOG,
    )
    run = (_RUN, _STUDY)
    mode = p.add_argument_group("mode (at most one; default: a comparison)").add_mutually_exclusive_group()
    mode.add_argument(
        "--study",
        action="store_true",
        help="also the period, noise and lag studies: every law at each period (eq9 gains chosen again at each "
        f"period), at each noise sigma ({_both(default_noises)}) and motor time constant ({_both(default_lags, ' s')})",
    )
    mode.add_argument(
        "--replay", metavar="JSON|FILE", help="re-run the worst run of each row of a --json output alone and compare"
    )
    g = p.add_argument_group("comparison and --study")
    samples = ", ".join(
        f"{s} {_both(lambda s=s: default_scenario_samples(s))}" for s in SCENARIOS if s != "sec4"
    )  # fmt: skip
    _OPTIONS.add(g, run, "--scenario", choices=SCENARIOS, help="the set-ups (default: sec4)")
    _OPTIONS.add(
        g, run, "--laws", nargs="+", choices=LAWS, metavar="LAW",
        help=f"laws to run, among {' '.join(LAWS)} (default: all; on the kiwi base all but printed)",
    )  # fmt: skip
    _OPTIONS.add(
        g, run, "--period", type=float, metavar="H",
        help=f"control period in s, the law held in between (default: {DEFAULT_PERIOD:g}); --study adds "
        f"{' '.join(f'{h:g}' for h in PERIODS)} (fast mode without 0.001)",
    )  # fmt: skip
    _OPTIONS.add(
        g, run, "--noise", type=float, metavar="S", help="pose measurement noise sigma, m and rad (default: 0)"
    )
    _OPTIONS.add(g, run, "--lag", type=float, metavar="TAU", help="motor time constant in s; 0: no lag (default: 0)")
    _OPTIONS.add(g, run, "--samples", type=int, metavar="N", help=f"runs (default: sec4 1; {samples})")
    _OPTIONS.add(g, run, "--seed", type=int, metavar="SEED", help=f"seed of the draws and the noise (default: {SEED})")
    _OPTIONS.add(
        g, run, "--horizon", type=float, metavar="SECONDS",
        help=f"simulated time per run (default: sec4 {_both(lambda: default_scenario_horizon('sec4'), ' s')}; "
        f"others {_both(lambda: default_scenario_horizon('montecarlo'), ' s')})",
    )  # fmt: skip
    _OPTIONS.add(
        g, run, "--base", choices=BASES,
        help="the paper's four-wheel robot (eq. 2), or OmniBase.kiwi(d, V): three omni wheels at 120 degrees, radius d "
        "(default: paper)",
    )  # fmt: skip
    _OPTIONS.add(
        g, run, "--nmpc-samples", type=int, metavar="N",
        help="the NMPC, and derived on the kiwi base, run on the first N runs "
        f"(default: {_both(default_nmpc_samples)}; in the --study parts "
        f"{_both(default_nmpc_study_samples)})",
    )  # fmt: skip
    _OPTIONS.add(g, run, "--fast", action="store_true", help="fast-mode sizes (same code)")
    o = p.add_argument_group("output")
    _OPTIONS.add(
        o, run, "--out", metavar="DIR",
        help="write figures (errors and load over time, gain sweep, time_to_tol against period), table.md and "
        f"rows.json into DIR; runs the period study too ({_both(default_periods, ' s')}) (default: none, no files)",
    )  # fmt: skip
    o.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.set_defaults(func=_cmd)
