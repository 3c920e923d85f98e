"""``omniproof bench``: simulation throughput (:mod:`omniproof.simulation.bench`) and seconds per proof
(:mod:`omniproof.proofs.bench`: every obligation ``verify`` runs, z3 and cvc5)."""

from __future__ import annotations

import argparse
import json

from ..simulation.bench import format_bench, run_bench

__all__ = ["add_cli", "verify_obligations"]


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
    if args.proofs:
        from ..proofs.bench import format_proof_bench, run_proof_bench
        from ..util.validate import check_int

        check_int("repeat", args.repeat, 1)
        pb = run_proof_bench(verify_obligations(), args.repeat)
        print(json.dumps(pb.to_dict(), indent=2) if args.json else format_proof_bench(pb))
        return 0
    res = run_bench(
        robots=args.robots,
        dt=args.dt,
        refine=args.refine,
        horizon=args.horizon,
        seed=args.seed,
        subset=args.subset,
        accuracy_horizon=args.accuracy_horizon,
        bare=not args.no_bare,
        threads=args.threads,
    )
    if args.json:
        print(json.dumps(res.to_dict(), indent=2))
    else:
        print(format_bench(res))
    return 0


def add_cli(sub: argparse._SubParsersAction) -> None:
    """Register the ``bench`` subcommand."""
    p = sub.add_parser("bench", help="time the plain numpy simulator and the fast kernel side by side (Sec. 4)")
    p.add_argument("--robots", type=int, default=10_000, help="robots (default 10000)")
    p.add_argument("--dt", type=float, default=2.5e-3, help="RK4 step of the fast way (default 2.5e-3)")
    p.add_argument("--refine", type=int, default=16, help="substeps of the fast way at a kink (default 16)")
    p.add_argument("--horizon", type=float, default=5.0, help="simulated seconds of the timed runs (default 5)")
    p.add_argument("--accuracy-horizon", type=float, default=60.0, help="fast way's accuracy run (default 60)")
    p.add_argument("--subset", type=int, default=8, help="robots compared with the tight reference (default 8)")
    p.add_argument("--seed", type=int, default=2026, help="seed of the random initial poses (default 2026)")
    p.add_argument("--threads", type=int, default=None, help="numba threads for the fast kernel (default: all)")
    p.add_argument("--no-bare", action="store_true", help="skip the bare numpy RK4 run")
    p.add_argument("--json", action="store_true", help="print a JSON object")
    p.add_argument(
        "--proofs",
        action="store_true",
        help="instead: seconds per solver obligation, z3 and cvc5 (omniproof.proofs.bench)",
    )
    p.add_argument("--repeat", type=int, default=3, help="with --proofs: runs per obligation (default 3)")
    p.set_defaults(func=_cmd)
