"""``omniproof verify``: run every registered claim check and print the verdict table.

Options: ``--json`` (a JSON list of claim objects), ``--only ID ...`` (a subset), ``--report DIR``
(a Markdown report with the table, each claim's derivation or counterexample, and the figures),
``--fast`` (smaller sample counts; same code, same assertions).
"""

from __future__ import annotations

import argparse
import json
import sys

from ..claims import ClaimResult, registry, run_claims
from ..claims.obligations import obligation_table
from ..proofs.smt import solver_summary
from ..util import config
from ..util.progress import progress_enabled

__all__ = ["add_cli", "format_table", "run_verify", "solver_report"]


def format_table(results: list[ClaimResult], *, width: int = 96) -> str:
    """Plain-text table: id, verdict, method, one-line evidence (cut to ``width``)."""
    rows = [("id", "verdict", "method", "evidence")]
    rows += [(r.id, r.verdict, r.method, r.evidence) for r in results]
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    w2 = max(len(r[2]) for r in rows)
    lines = []
    for i, (a, b, c, e) in enumerate(rows):
        e = e if len(e) <= width else e[: width - 3] + "..."
        lines.append(f"{a:<{w0}}  {b:<{w1}}  {c:<{w2}}  {e}")
        if i == 0:
            lines.append("-" * min(len(lines[0]) + 10, w0 + w1 + w2 + 6 + width))
    counts = {v: sum(r.verdict == v for r in results) for v in ("verified", "corrected", "refuted", "inconclusive")}
    lines.append("")
    lines.append(", ".join(f"{n} {v}" for v, n in counts.items()) + f"; {len(results)} claims")
    return "\n".join(lines)


def solver_report(results: list[ClaimResult]) -> list[str]:
    """Lines for stderr: each disagreement between z3 and cvc5 and each vacuous proof (with its claim), then
    one line of counts over the distinct obligations and the seconds per solver."""
    lines = []
    for r in results:
        for problem in solver_summary(r.proofs).problems:
            lines.append(f"omniproof: {r.id}: {problem}: the claim is inconclusive")
    table = obligation_table(results)
    if table:
        s = solver_summary(rec.result for rec in table)
        lines.append(
            f"omniproof: {s.n} solver obligations: {s.both} decided by z3 and cvc5 alike, {s.z3_only} by z3 alone "
            f"(cvc5 undecided), {len(s.disagreements)} disagreements, {len(s.vacuous)} vacuous; "
            f"z3 {s.seconds['z3'] + s.seconds['z3_hypotheses']:.1f} s, cvc5 {s.seconds['cvc5']:.1f} s"
        )
    return lines


def run_verify(ids: list[str] | None = None) -> list[ClaimResult]:
    """Run the checks (all, or ``ids``) and return their results, with progress on a terminal."""
    bar = None
    if progress_enabled():
        from tqdm import tqdm

        bar = tqdm(total=len(ids or registry()), desc="verify", file=sys.stderr, leave=False)

    def step(cid: str) -> None:
        if bar is not None:
            bar.set_postfix_str(cid)
            bar.update(0 if step.first else 1)
            step.first = False

    step.first = True
    try:
        return run_claims(ids, progress=step)
    finally:
        if bar is not None:
            bar.close()


def _cmd(args: argparse.Namespace) -> int:
    if args.fast:
        config.set_fast_mode(True)
    reg = registry()
    if args.only:
        unknown = [i for i in args.only if i not in reg]
        if unknown:
            raise ValueError(f"unknown claim id(s) {', '.join(unknown)}; known ids: {', '.join(reg)}")
    results = run_verify(args.only or None)
    if args.json:
        print(json.dumps([r.to_dict() for r in results], indent=2, default=str))
    else:
        print(format_table(results))
    if args.report:
        from ..report.writer import write_report

        path = write_report(results, args.report)
        if not args.json:
            print(f"report written to {path}")
    for line in solver_report(results):
        print(line, file=sys.stderr)
    crashed = [r.id for r in results if r.error]
    if crashed:
        print(f"omniproof: check(s) crashed: {', '.join(crashed)}", file=sys.stderr)
        return 1
    return 0


def add_cli(sub: argparse._SubParsersAction) -> None:
    """Register the ``verify`` subcommand."""
    p = sub.add_parser("verify", help="run every claim check and print the verdicts")
    p.add_argument("--json", action="store_true", help="print a JSON list of claim results")
    p.add_argument("--only", nargs="+", metavar="ID", help="run only these claim ids")
    p.add_argument("--report", metavar="DIR", help="write a Markdown report (with figures) to DIR")
    p.add_argument("--fast", action="store_true", help="smaller sample counts (same checks)")
    p.set_defaults(func=_cmd)
