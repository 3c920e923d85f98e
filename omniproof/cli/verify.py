"""``omniproof verify``: run every registered claim check (eq. (1) to Sec. 4) and print the verdict table.

``--list`` prints the claims without running them; ``--write-expected FILE`` stores the verdicts as
{claim id: verdict}; ``--expect FILE`` compares with such a file and exits 1 when a verdict changed, a
claim is new or a claim is gone (:mod:`omniproof.claims.expected`).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..claims import Claim, ClaimResult, registry, run_claims
from ..claims.expected import compare_expected, dump_expected, load_expected, parse_expected
from ..claims.obligations import obligation_table
from ..proofs.smt import solver_summary
from ..util import config
from ..util.progress import progress_enabled

__all__ = ["add_cli", "format_list", "format_table", "run_verify", "solver_report", "EXIT_CODES"]

#: Exit codes of ``omniproof verify`` (and of every subcommand: 0, 2 and 130 hold for all).
EXIT_CODES = (
    "exit codes:\n"
    "  0    every check ran (and, with --expect, every verdict matches the file);\n"
    "       a refuted or corrected paper claim is a finding, not a failure\n"
    "  1    a check crashed, or (with --expect) a verdict differs from the file\n"
    "  2    bad input: unknown claim id, bad option or value, missing or malformed file\n"
    "  130  interrupted (Ctrl-C)"
)

_DESCRIPTION = (
    "Run every registered claim check of the paper and print one line per claim: id, verdict, method "
    "and the evidence. Verdicts: verified (the printed statement holds), corrected (the printed form "
    "fails and a derived form holds), refuted (it fails, with a counterexample that replays), "
    "inconclusive (the check could not decide)."
)

_EPILOG = (
    "expected verdicts, for CI:\n"
    "  omniproof verify --fast --write-expected expected-verdicts.json   # store {claim id: verdict}\n"
    "  omniproof verify --fast --expect expected-verdicts.json           # exit 1 if any differs\n"
    "  --expect names every claim whose verdict changed (old -> new), every computed claim the file\n"
    "  lacks (a new claim: rerun with --write-expected) and every claim of the file that was not\n"
    "  computed (removed or renamed). With --only, only the chosen ids are compared, and\n"
    "  --write-expected replaces only their entries, keeping the rest of the file.\n"
    "  A check that crashed is never written to the file.\n"
    "\n"
    "fast mode (--fast, or OMNIPROOF_FAST=1) runs the same checks with smaller sample counts and\n"
    "horizons; the verdicts are the same.\n"
    "\n" + EXIT_CODES
)


def format_list(claims: list[Claim]) -> str:
    """One line per claim, aligned columns: id, section, method, statement (no check is run)."""
    rows = [(c.id, c.section, c.method, " ".join(c.statement.split())) for c in claims]
    if not rows:
        return ""
    w = [max(len(r[i]) for r in rows) for i in range(3)]
    return "\n".join(f"{a:<{w[0]}}  {b:<{w[1]}}  {m:<{w[2]}}  {s}".rstrip() for a, b, m, s in rows)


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


def _kept_entries(path: Path) -> dict[str, str]:
    """With --only, --write-expected keeps the other entries of an existing file (which must be valid)."""
    if not path.exists():
        return {}
    if not path.is_file():
        raise ValueError(f"write-expected {str(path)!r} is not a file")
    return parse_expected(path.read_text(encoding="utf-8"), f"write-expected file {str(path)!r}")


def _cmd(args: argparse.Namespace) -> int:
    if args.fast:
        config.set_fast_mode(True)
    reg = registry()
    if args.only:
        unknown = [i for i in args.only if i not in reg]
        if unknown:
            raise ValueError(f"unknown claim id(s) {', '.join(unknown)}; known ids: {', '.join(reg)}")
    if args.list:
        chosen = [reg[i] for i in dict.fromkeys(args.only)] if args.only else list(reg.values())
        print(format_list(chosen))
        return 0
    # Bad files are bad input: found before any check runs.
    expected = load_expected(args.expect) if args.expect else None
    target = Path(args.write_expected) if args.write_expected else None
    kept: dict[str, str] = {}
    if target is not None:
        if not target.parent.is_dir():
            raise ValueError(f"write-expected: directory {str(target.parent)!r} does not exist")
        if args.only:
            kept = _kept_entries(target)
    results = run_verify(args.only or None)
    if args.json:
        print(json.dumps([r.to_dict() for r in results], indent=2, default=str))
    else:
        print(format_table(results))
    if args.report:
        from ..report.writer import write_report

        path = write_report(results, args.report, findings=not args.only)  # findings: whole-registry reports
        if not args.json:
            print(f"report written to {path}")
    for line in solver_report(results):
        print(line, file=sys.stderr)
    code = 0
    crashed = [r.id for r in results if r.error]
    if crashed:
        print(f"omniproof: check(s) crashed: {', '.join(crashed)}", file=sys.stderr)
        code = 1
    if expected is not None:
        cmp = compare_expected(results, expected, only=args.only or None)
        if not cmp.ok:
            print(f"omniproof: verdicts differ from {args.expect}:", file=sys.stderr)
            for line in cmp.lines(args.expect):
                print(f"  {line}", file=sys.stderr)
            code = 1
        elif not args.json:
            print(f"every verdict matches {args.expect} ({len(cmp.compared)} claims)")
    if target is not None:
        if crashed:
            print(f"omniproof: {target} not written (a check crashed)", file=sys.stderr)
        else:
            target.write_text(dump_expected(kept | {r.id: r.verdict for r in results}), encoding="utf-8")
            if not args.json:
                print(f"expected verdicts written to {target}")
    return code


def add_cli(sub: argparse._SubParsersAction) -> None:
    """Register the ``verify`` subcommand."""
    p = sub.add_parser(
        "verify", help="run every claim check and print the verdicts", description=_DESCRIPTION, epilog=_EPILOG
    )
    p.add_argument("--only", nargs="+", metavar="ID", help="run only these claim ids (see --list)")
    p.add_argument("--list", action="store_true", help="list the claims (id, section, method, statement); run none")
    p.add_argument("--json", action="store_true", help="print a JSON list of claim results")
    p.add_argument("--report", metavar="DIR", help="write a Markdown report (with figures) to DIR")
    p.add_argument("--fast", action="store_true", help="smaller sample counts and horizons (same checks and verdicts)")
    p.add_argument("--expect", metavar="FILE", help="compare the verdicts with FILE; exit 1 if any differs")
    p.add_argument("--write-expected", metavar="FILE", help="write the verdicts to FILE as {claim id: verdict}")
    p.set_defaults(func=_cmd)
