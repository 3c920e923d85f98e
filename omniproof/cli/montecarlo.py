"""``omniproof montecarlo``: seeded campaigns, chunks and merges, replay of one case, the k_t probe.

See :mod:`omniproof.simulation.montecarlo` for what is sampled and checked, :mod:`omniproof.simulation.replay` and
:mod:`omniproof.simulation.kt_probe` for the rest.  Bad input gives one line on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

from ..model.controller import VARIANTS
from ..simulation.kt_probe import kt_probe
from ..simulation.montecarlo import (
    DT,
    KT_RULES,
    PROBE_FACTORS,
    _check_int,
    merge_summaries,
    run_chunk,
)
from ..simulation.replay import load_case, replay
from ..util import config

__all__ = ["add_cli"]


def _cmd(args: argparse.Namespace) -> int:
    if args.fast:
        config.set_fast_mode(True)
    if args.replay is not None:
        case = load_case(args.replay)
        t0 = time.perf_counter()
        res = replay(case)
        out = {"case": replace(case, result=None).to_dict(), "result": res.to_dict()}
        if case.result is not None:
            out["reproduces"] = res.to_dict() == case.result.to_dict()
        if args.json:
            print(json.dumps(out, indent=2))
        else:
            print(
                f"replay of trajectory {case.index} (seed {case.seed}, {case.variant}): max load {res.max_load:.6f}, "
                f"max relative V increase {res.lyapunov_increase_rel:.3g}, min gain {res.min_gain:.4g}, "
                f"final error {res.final_error:.3g}; checks (a) {res.load_ok} (b) {res.lyapunov_ok} "
                f"(c) {res.gains_ok} (d) {res.converged}"
            )
            if "reproduces" in out:
                print(f"reproduces the stored result exactly: {out['reproduces']}")
            print(f"{time.perf_counter() - t0:.1f} s (wall)", file=sys.stderr)
        return 0
    samples = args.samples
    if samples is not None:
        samples = _check_int("samples", samples, 1)
    if args.kt_probe:
        probe = kt_probe(
            samples, args.seed, factors=args.factors, variant=args.variant, horizon=args.horizon, dt=args.dt,
            kt_rule=args.kt_rule,
        )  # fmt: skip
        if args.json:
            print(json.dumps(probe.to_dict(), indent=2))
        else:
            print("\n".join(probe.table_lines()))
        return 0
    if args.merge:
        parts = []
        for name in args.merge:
            path = Path(name)
            if not path.is_file():
                raise ValueError(f"merge must name JSON files of chunk summaries; no file {name!r}")
            try:
                parts.append(json.loads(path.read_text()))
            except json.JSONDecodeError as exc:
                raise ValueError(f"merge file {name!r} is not valid JSON: {exc.msg}") from None
        print(json.dumps(merge_summaries(parts), indent=2))
        return 0
    camp = run_chunk(
        args.seed, args.chunk, args.chunks, samples=samples, variant=args.variant, horizon=args.horizon, dt=args.dt,
        kt_rule=args.kt_rule, kt_factor=args.kt_factor,
    )  # fmt: skip
    if args.json:
        print(camp.to_json())
    else:
        print("\n".join(camp.summary_lines()))
        print(f"{camp.seconds:.1f} s (wall)", file=sys.stderr)
    return 0


def add_cli(sub: argparse._SubParsersAction) -> None:
    """Register the ``montecarlo`` subcommand."""
    p = sub.add_parser("montecarlo", help="Monte Carlo campaign of the constrained law (eq. 15)")
    p.add_argument("--samples", type=int, default=None, help="number of trajectories (default 10000; --fast 300)")
    p.add_argument("--seed", type=int, default=0, help="campaign seed (>= 0)")
    p.add_argument("--variant", choices=VARIANTS, default="derived", help="law as derived or eq. (15) as printed")
    p.add_argument("--horizon", type=float, default=None, help="horizon in s (default 60; --fast 30)")
    p.add_argument("--dt", type=float, default=DT, help=f"RK4 step in s (default {DT:g})")
    p.add_argument("--kt-factor", type=float, default=1.0, help="multiply k_t by this factor (default 1)")
    p.add_argument("--kt-rule", choices=KT_RULES, default="closed-form", help="k_t by eq. (14) or eq. (13)")
    p.add_argument("--kt-probe", action="store_true", help="run the k_t conservativeness probe over --factors")
    p.add_argument("--factors", type=float, nargs="+", default=list(PROBE_FACTORS), help="k_t probe factors")
    p.add_argument("--chunk", type=int, default=0, help="run only chunk i (0-based) of --chunks")
    p.add_argument("--chunks", type=int, default=1, help="split the campaign into this many chunks")
    p.add_argument("--merge", nargs="+", metavar="FILE", help="merge chunk summaries (--json output) into one")
    p.add_argument("--replay", metavar="JSON|FILE", help="re-simulate one case (a worst case) alone")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--fast", action="store_true", help="fast-mode sizes (same code)")
    p.set_defaults(func=_cmd)
