"""``omniproof montecarlo``: random set-ups simulated under the law (15), in four modes.

* a campaign (the default): N random references satisfying eq. (5), random initial poses and
  parameters, checks (a) inputs inside the octahedron (3), (b) V of eq. (10) never increases, (c) gains
  >= 0, (d) errors converge; optionally one chunk of it (``--chunk i --chunks n``);
* ``--kt-probe``: the same set-ups with k_t multiplied by each of ``--factors`` (how conservative is (13)?);
* ``--merge FILE ...``: chunk summaries merged into the unchunked totals;
* ``--replay JSON|FILE``: one case re-simulated alone.

See :mod:`omniproof.simulation.montecarlo`, :mod:`omniproof.simulation.kt_probe` and
:mod:`omniproof.simulation.replay`.  An option that does not apply to the chosen mode is bad input
(one line on stderr, exit code 2), never silently ignored.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

from ..claims.montecarlo import SEED
from ..model.controller import VARIANTS
from ..simulation.kt_probe import default_probe_horizon, default_probe_samples, kt_probe
from ..simulation.montecarlo import (
    DT,
    ENGINES,
    KT_RULES,
    PROBE_FACTORS,
    default_horizon,
    default_samples,
    merge_summaries,
    run_chunk,
    summary_lines,
)
from ..simulation.replay import load_case, replay
from ..util import config
from ..util.validate import check_int
from .modes import ModeOptions

__all__ = ["add_cli", "MODES"]

#: The modes, as named in error messages.
MODES = ("a campaign", "--kt-probe", "--merge", "--replay")
_CAMPAIGN, _PROBE, _MERGE, _REPLAY = MODES

#: Which options apply to which modes (an option given in another mode is bad input).
_OPTIONS = ModeOptions("montecarlo")

_DESCRIPTION = (
    "Monte Carlo evidence for the constrained law (15): random references that satisfy eq. (5), random "
    "initial poses, random V, d, eps, alpha, mu and eta, simulated by RK4. Each trajectory is checked for "
    "(a) inputs inside the octahedron (3), (b) V of eq. (10) never increasing, (c) gains k_x, k_y, "
    "k_theta >= 0 and (d) errors below 1e-3 by the horizon. Evidence, not proof. Without a mode option, "
    "a campaign runs (or one chunk of it, with --chunk and --chunks)."
)

_EPILOG = (
    "examples:\n"
    "  omniproof montecarlo --samples 10000 --seed 1 --variant printed --json\n"
    "  omniproof montecarlo --seed 1 --chunk 0 --chunks 4 --json > c0.json   # ... c1-c3, any machine\n"
    "  omniproof montecarlo --merge c0.json c1.json c2.json c3.json          # = the unchunked totals\n"
    "  omniproof montecarlo --replay c0.json                                 # its worst case alone\n"
    "  omniproof montecarlo --samples 1000000 --chunks 400 --dask tcp://host:8786 --json  # on a cluster\n"
    "  omniproof montecarlo --kt-probe --json\n"
    "\n"
    "Trajectory i of a campaign is drawn from child i of numpy's SeedSequence(seed), so results do not\n"
    f"depend on chunking. The default seed, {SEED}, is the one the claims of 'omniproof verify' and the\n"
    "notebooks use.\n"
    "\n"
    "exit codes: 0 done (violations found are results, not errors), 2 bad input, 130 interrupted"
)


def _mode(args: argparse.Namespace) -> str:
    if args.replay is not None:
        return _REPLAY
    if args.merge is not None:
        return _MERGE
    return _PROBE if args.kt_probe else _CAMPAIGN


def _replay(args: argparse.Namespace) -> int:
    case = load_case(args.replay)
    t0 = time.perf_counter()
    res = replay(case)
    out = {"case": replace(case, result=None).to_dict(), "result": res.to_dict()}
    if case.result is not None:
        out["reproduces"] = res.to_dict() == case.result.to_dict()
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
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


def _merge(args: argparse.Namespace) -> int:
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


def _common(args: argparse.Namespace) -> dict:
    return dict(
        variant=args.variant or "derived",
        horizon=args.horizon,
        dt=DT if args.dt is None else args.dt,
        kt_rule=args.kt_rule or "closed-form",
        engine=args.engine or "fast",
    )


def _cmd(args: argparse.Namespace) -> int:
    mode = _mode(args)
    _OPTIONS.check(args, mode)
    if mode == _REPLAY:
        return _replay(args)
    if mode == _MERGE:
        return _merge(args)
    if args.fast:
        config.set_fast_mode(True)
    samples = None if args.samples is None else check_int("samples", args.samples, 1)
    seed = SEED if args.seed is None else args.seed
    if mode == _PROBE:
        factors = PROBE_FACTORS if args.factors is None else args.factors
        probe = kt_probe(samples, seed, factors=factors, **_common(args))
        print(json.dumps(probe.to_dict(), indent=2) if args.json else "\n".join(probe.table_lines()))
        return 0
    kt_factor = 1.0 if args.kt_factor is None else args.kt_factor
    if args.dask is not None:
        return _dask(args, seed, samples, kt_factor)
    chunk = 0 if args.chunk is None else args.chunk
    chunks = 1 if args.chunks is None else args.chunks
    camp = run_chunk(seed, chunk, chunks, samples=samples, kt_factor=kt_factor, **_common(args))
    if args.json:
        print(camp.to_json())
    else:
        print("\n".join(camp.summary_lines()))
        print(f"{camp.seconds:.1f} s (wall)", file=sys.stderr)
    return 0


def _dask(args: argparse.Namespace, seed: int, samples: int | None, kt_factor: float) -> int:
    from ..simulation.dask_campaign import run_dask

    if args.chunk is not None:
        raise ValueError(
            "montecarlo: --chunk does not apply with --dask (each chunk is a Dask task; --chunks sets how many)"
        )
    address = None if args.dask == "local" else args.dask
    out = run_dask(seed, samples, chunks=args.chunks, address=address, kt_factor=kt_factor, **_common(args))
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print("\n".join(summary_lines(out)))
        dk = out["dask"]
        print(f"{dk['seconds']:.1f} s (wall), {dk['tasks']} Dask tasks on {dk['workers']} workers ({dk['scheduler']})",
              file=sys.stderr)  # fmt: skip
    return 0


def _both(fn, unit: str = "") -> str:
    """'FULL (fast mode FAST)' for a fast-mode-aware default such as :func:`default_samples`."""
    with config.forced(False):
        full = fn()
    with config.forced(True):
        fast = fn()
    return f"{full:g}{unit}, fast mode {fast:g}{unit}"


def add_cli(sub: argparse._SubParsersAction) -> None:
    """Register the ``montecarlo`` subcommand."""
    p = sub.add_parser(
        "montecarlo",
        help="Monte Carlo campaign of the constrained law (eq. 15): campaign, chunks, merge, replay, k_t probe",
        description=_DESCRIPTION,
        epilog=_EPILOG,
    )
    both = (_CAMPAIGN, _PROBE)
    mode = p.add_argument_group("mode (at most one; default: a campaign)").add_mutually_exclusive_group()
    mode.add_argument(
        "--kt-probe",
        action="store_true",
        help="the campaign's trajectories with k_t times each of --factors: how conservative is the bound (13)?",
    )
    mode.add_argument(
        "--merge",
        nargs="+",
        metavar="FILE",
        help="merge the --json outputs of the chunks of one campaign into its totals (printed as JSON)",
    )
    mode.add_argument(
        "--replay",
        metavar="JSON|FILE",
        help="re-simulate one case alone: JSON text or a file, a case or a --json output (its 'worst' case)",
    )

    g = p.add_argument_group("campaign and --kt-probe")
    _OPTIONS.add(
        g,
        both,
        "--samples",
        type=int,
        metavar="N",
        help=f"number of trajectories (default: {_both(default_samples)}; "
        f"with --kt-probe {_both(default_probe_samples)})",
    )
    _OPTIONS.add(
        g,
        both,
        "--seed",
        type=int,
        metavar="SEED",
        help=f"campaign seed, >= 0 (default: {SEED}, the seed of the claims and the notebooks)",
    )
    _OPTIONS.add(
        g,
        both,
        "--variant",
        choices=VARIANTS,
        help="law (15) as derived (d|omega_B|, eta_3) or exactly as printed (default: derived)",
    )
    _OPTIONS.add(
        g,
        both,
        "--horizon",
        type=float,
        metavar="SECONDS",
        help=f"simulated time per trajectory (default: {_both(default_horizon, ' s')}; "
        f"with --kt-probe {_both(default_probe_horizon, ' s')})",
    )
    _OPTIONS.add(g, both, "--dt", type=float, metavar="SECONDS", help=f"RK4 step (default: {DT:g} s)")
    _OPTIONS.add(
        g,
        both,
        "--kt-rule",
        choices=KT_RULES,
        help="k_t by the closed form after (13) (eq. 14) or by (13) as printed, solved (default: closed-form)",
    )
    _OPTIONS.add(
        g,
        both,
        "--engine",
        choices=ENGINES,
        help="simulator: the compiled kernel (fast) or the plain numpy reference (numpy); they agree to rounding "
        "(default: fast)",
    )
    _OPTIONS.add(g, both, "--fast", action="store_true", help="fast-mode sizes (same code and checks)")

    c = p.add_argument_group("campaign only")
    _OPTIONS.add(c, (_CAMPAIGN,), "--kt-factor", type=float, metavar="F", help="multiply every k_t by F (default: 1)")
    _OPTIONS.add(
        c, (_CAMPAIGN,), "--chunk", type=int, metavar="I", help="run only chunk I (0-based) of --chunks (default: 0)"
    )
    _OPTIONS.add(
        c,
        (_CAMPAIGN,),
        "--chunks",
        type=int,
        metavar="N",
        help="split the campaign into N chunks of consecutive trajectories (default: 1)",
    )

    _OPTIONS.add(
        c,
        (_CAMPAIGN,),
        "--dask",
        nargs="?",
        const="local",
        metavar="ADDRESS",
        help="run the chunks as Dask tasks: on a local cluster (no ADDRESS) or on the scheduler at ADDRESS "
        "(tcp://host:8786); the same JSON as the serial run plus a 'dask' entry; needs omniproof[dask] "
        "(default: off, the chunks run here one after the other)",
    )

    k = p.add_argument_group("--kt-probe only")
    shown = " ".join(f"{f:g}" for f in PROBE_FACTORS)
    _OPTIONS.add(
        k, (_PROBE,), "--factors", type=float, nargs="+", metavar="F", help=f"k_t multipliers (default: {shown})"
    )

    p.add_argument_group("output").add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd)
