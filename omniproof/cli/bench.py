"""``omniproof bench``: how fast the Sec. 4 simulation (eq. 1, 6, 15 under RK4) runs, the plain numpy way
and the fast numba kernel side by side (:mod:`omniproof.simulation.bench`); or, with ``--proofs``, seconds
per proof, z3 and cvc5, for every obligation ``verify`` runs (:mod:`omniproof.proofs.bench`).  A benchmark
prints figures; it asserts nothing about speed.
"""

from __future__ import annotations

import argparse
import inspect
import json

from ..proofs.bench import run_proof_bench
from ..simulation.bench import PLAIN_DT, format_bench, run_bench
from ..simulation.bench_campaign import run_campaign_bench
from ..simulation.bench_zoh import run_zoh_bench
from .modes import ModeOptions

__all__ = ["add_cli", "GLOSSARY", "verify_obligations"]

_SIMULATION, _PROOFS, _CAMPAIGN, _ZOH = "the simulation benchmark", "--proofs", "--campaign", "--zoh"
_OPTIONS = ModeOptions("bench")
#: The library's defaults, shown in the help and used when an option is not given (one source).
_SIM = {k: v.default for k, v in inspect.signature(run_bench).parameters.items()}
_PRF = {k: v.default for k, v in inspect.signature(run_proof_bench).parameters.items()}
_CMP = {k: v.default for k, v in inspect.signature(run_campaign_bench).parameters.items()}
_ZH = {k: v.default for k, v in inspect.signature(run_zoh_bench).parameters.items()}

_DESCRIPTION = (
    "Time the Sec. 4 simulation (N robots with random initial poses tracking the Sec. 4 reference under "
    "the derived law (15), V = 2, d = 0.7, classical RK4) in four ways, and measure how accurate each "
    "is. With --proofs, time every solver proof instead (z3 and cvc5). The figures depend on the machine and its load; "
    "nothing is asserted about speed."
)

#: What every word of ``bench --help`` and of its output means.
GLOSSARY = (
    "the four ways (rows of the output):\n"
    f"  plain         the project's numpy simulator (omniproof.simulation.closed_loop.simulate), as verify and\n"
    f"                the notebooks use it: the law evaluated by numpy for all robots at once, RK4 with a\n"
    f"                fixed step of {PLAIN_DT * 1e3:g} ms, recording loads, gains and V at every step\n"
    "  plain_bare    'bare' numpy: the same law and RK4 with no recording at all, the fastest plain numpy way\n"
    "                (skip it with --no-bare)\n"
    f"  fast_same_dt  the fast numba kernel (omniproof.simulation.fastsim) at the plain step of {PLAIN_DT * 1e3:g} ms\n"
    "                and without refinement: the same trajectories as plain (to about 1e-14), only faster\n"
    "  fast          the fast numba kernel at the step --dt, with kink refinement\n"
    "\n"
    "words:\n"
    "  kink               a point where the law is not smooth: |x|, sign(x) and eta(|x|) change slope where\n"
    "                     an error or an input crosses zero; a RK4 step across a kink loses accuracy\n"
    "  kink refinement    a step that crosses a kink is redone as --refine equal substeps\n"
    "  tight reference    the same trajectories solved far more accurately (casadi's CVODES integrator with\n"
    "                     tolerances 1e-13; without casadi, RK4 with a step of 1e-5 s), taken as the truth\n"
    "  worst pose error   the largest of |x - x*|, |y - y*|, |theta - theta*| over the robots compared and\n"
    "                     a 10 ms time grid, where * is the tight reference\n"
    "  subset             the first --subset robots: only they are compared with the tight reference,\n"
    "                     which is slow\n"
    "  accuracy horizon   the simulated seconds over which the fast ways' subset is also compared (longer\n"
    "                     than --horizon: the errors of a long run show there)\n"
    "  robot-steps per second    robots x RK4 steps / wall-clock seconds: speed at equal step size\n"
    "  robot-seconds per second  robots x simulated seconds / wall-clock seconds: speed when the steps differ;\n"
    "                     the speedup is its ratio, fast over plain\n"
    "  numba compile      the fast kernel is compiled (or loaded from numba's cache) once first; that time\n"
    "                     is reported apart and not counted\n"
    "\n"
    "--proofs: every solver obligation that verify runs (recorded while the claim checks that may use a\n"
    "solver run: eq. (2)-(3), (5), (12), the k_t bound (13)-(14), the Sec. 3.2 chain, the invariance of\n"
    "{V <= V(0)}, the construction (15), derived and as printed) is asked --repeat times, each time in\n"
    "fresh solvers: z3, z3 on its hypotheses alone, cvc5 on its SMT-LIB text; the figures are the\n"
    "median seconds per solver.\n"
    "\n"
    "--campaign: the Monte Carlo campaign of 'omniproof montecarlo' (same draws for the same --seed and\n"
    "--samples; 60 s horizon, RK4 dt 0.01 s) simulated by the plain numpy simulator and by the fast kernel\n"
    "(omniproof.simulation.fastbatch) in one run; trajectories per second and robot-steps per second for\n"
    "each, their ratio (fast over plain), and the largest difference between the two in any reported\n"
    "campaign statistic and in any per-trajectory statistic.\n"
    "\n"
    "--zoh: the zero-order-hold simulation of 'omniproof compare --scenario montecarlo' (same draws for the\n"
    "same --seed and --samples; law (15) computed every --period and held, RK4 substeps of at most 1 ms)\n"
    "by the numpy simulator (omniproof.simulation.sampled) and by the compiled kernel\n"
    "(omniproof.simulation.fastzoh) in one run: runs, robot-samples (control steps) and robot-substeps per\n"
    "second for each, their ratio, and the largest relative difference in any per-run statistic.\n"
    "\n"
    "exit codes: 0 done, 2 bad input, 130 interrupted"
)


def verify_obligations(ids: list[str] | None = None, *, results: list | None = None) -> list:
    """(group, Obligation) for every solver obligation that ``verify`` runs: the claim checks that may use a
    solver (:func:`omniproof.claims.obligations.solver_claim_ids`, or ``ids``) are run (or their ``results``
    given) and every :func:`omniproof.proofs.smt.prove` call they made is kept; the group is the first claim
    that asked it."""
    from ..claims import run_claims
    from ..claims.obligations import obligation_table, solver_claim_ids

    if results is None:
        results = run_claims(ids or solver_claim_ids())
    table = obligation_table(results)
    return [(rec.asked_by[0], rec.obligation) for rec in table if rec.obligation is not None]


def _cmd(args: argparse.Namespace) -> int:
    mode = _PROOFS if args.proofs else (_CAMPAIGN if args.campaign else (_ZOH if args.zoh else _SIMULATION))
    _OPTIONS.check(args, mode)
    if args.zoh:
        from ..simulation.bench_zoh import format_zoh_bench

        kw = {k: getattr(args, k) for k in ("samples", "seed", "variant", "period") if getattr(args, k) is not None}
        zb = run_zoh_bench(**kw)
        print(json.dumps(zb.to_dict(), indent=2) if args.json else format_zoh_bench(zb))
        return 0
    if args.campaign:
        from ..simulation.bench_campaign import format_campaign_bench

        kw = {k: getattr(args, k) for k in ("samples", "seed", "variant", "threads") if getattr(args, k) is not None}
        cb = run_campaign_bench(**kw)
        print(json.dumps(cb.to_dict(), indent=2) if args.json else format_campaign_bench(cb))
        return 0
    if args.proofs:
        from ..proofs.bench import format_proof_bench
        from ..util.validate import check_int

        repeat = check_int("repeat", _PRF["repeat"] if args.repeat is None else args.repeat, 1)
        pb = run_proof_bench(verify_obligations(), repeat)
        print(json.dumps(pb.to_dict(), indent=2) if args.json else format_proof_bench(pb))
        return 0
    given = {k: getattr(args, k) for k in _SIM if getattr(args, k, None) is not None}
    res = run_bench(**(_SIM | given | {"bare": not args.no_bare}))
    print(json.dumps(res.to_dict(), indent=2) if args.json else format_bench(res))
    return 0


def add_cli(sub: argparse._SubParsersAction) -> None:
    """Register the ``bench`` subcommand."""
    p = sub.add_parser(
        "bench",
        help="time the plain numpy simulator and the fast kernel side by side (Sec. 4), or the z3 proofs",
        description=_DESCRIPTION,
        epilog=GLOSSARY,
    )
    sim = (_SIMULATION,)
    mode = p.add_argument_group("mode (default: the simulation benchmark)").add_mutually_exclusive_group()
    mode.add_argument(
        "--campaign", action="store_true", help="instead: the Monte Carlo campaign on the plain and the fast engine"
    )
    mode.add_argument(
        "--zoh", action="store_true", help="instead: the zero-order-hold simulation of compare, numpy and fast kernel"
    )
    mode.add_argument(
        "--proofs", action="store_true", help="instead: seconds per proof (z3, cvc5), every obligation verify runs"
    )

    g = p.add_argument_group("simulation benchmark")
    add = _OPTIONS.add
    add(g, sim, "--robots", type=int, metavar="N", shown=_SIM["robots"], help="robots of the timed runs")
    add(g, sim, "--horizon", type=float, metavar="SECONDS", shown=f"{_SIM['horizon']:g}",
        help="simulated seconds of the timed runs (a multiple of 10 ms)")  # fmt: skip
    add(g, sim, "--dt", type=float, metavar="SECONDS", shown=f"{_SIM['dt']:g}",
        help="RK4 step of the fast way (must divide 10 ms)")  # fmt: skip
    add(g, sim, "--refine", type=int, metavar="M", shown=_SIM["refine"],
        help="substeps of the fast way for a step that crosses a kink (1 to 1024; 1: plain RK4)")  # fmt: skip
    add(g, sim, "--subset", type=int, metavar="K", shown=_SIM["subset"],
        help="robots compared with the tight reference (1 to 16)")  # fmt: skip
    add(g, sim, "--accuracy-horizon", type=float, metavar="SECONDS", shown=f"{_SIM['accuracy_horizon']:g}",
        help="simulated seconds of the fast ways' accuracy runs on the subset")  # fmt: skip
    add(g, (_SIMULATION, _CAMPAIGN, _ZOH), "--seed", type=int, shown=_SIM["seed"],
        help="seed of the random initial poses (x, y uniform in [-1, 1] m, theta in [-pi, pi]); with --campaign "
        f"the campaign seed; with --zoh the compare seed (default {_ZH['seed']})")  # fmt: skip
    add(g, (_SIMULATION, _CAMPAIGN), "--threads", type=int, metavar="T", shown="all cores numba sees",
        help="numba threads of the fast kernel")  # fmt: skip
    add(g, sim, "--no-bare", action="store_true", help="skip the plain_bare run")

    c = p.add_argument_group("--campaign")
    add(c, (_CAMPAIGN, _ZOH), "--samples", type=int, metavar="N", shown=f"{_CMP['samples']}; --zoh: {_ZH['samples']}",
        help="trajectories")  # fmt: skip
    add(c, (_CAMPAIGN, _ZOH), "--variant", choices=("derived", "printed"), shown=_CMP["variant"], help="law (15)")
    z = p.add_argument_group("--zoh")
    add(z, (_ZOH,), "--period", type=float, metavar="H", shown=f"{_ZH['period']:g}", help="control period (s)")

    q = p.add_argument_group("--proofs")
    add(q, (_PROOFS,), "--repeat", type=int, metavar="R", shown=_PRF["repeat"], help="runs per obligation (median)")

    p.add_argument_group("output").add_argument("--json", action="store_true", help="print a JSON object")
    p.set_defaults(func=_cmd)
