"""Seconds per proof: every solver obligation that ``verify`` runs, timed for z3 and cvc5 (``bench --proofs``).

The list of obligations is not kept here: the caller passes the obligations its claim checks asked
(:func:`omniproof.claims.obligations.obligation_table`, gathered by :func:`omniproof.proofs.smt.collect` while
the checks ran), each with a group (the claim that asked it first).  Each is run ``repeat`` times afresh
(:func:`omniproof.proofs.smt.prove_obligation`, no memory of earlier answers): z3 on the obligation, z3 on
its hypotheses alone, cvc5 on its SMT-LIB text.  The figures are the median seconds per solver.  A benchmark
prints figures; it asserts nothing about speed.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass

from ..util.validate import check_int
from .smt import Obligation, prove_obligation

__all__ = ["ProofTiming", "ProofBench", "run_proof_bench", "format_proof_bench"]


@dataclass(frozen=True)
class ProofTiming:
    """One obligation: its group, name, both solvers' answers, median / max seconds per solver over the repeats."""

    group: str
    name: str
    status: str
    cvc5: str
    median_seconds: float
    max_seconds: float
    cvc5_median_seconds: float
    cvc5_max_seconds: float
    hypotheses_median_seconds: float

    def to_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass(frozen=True)
class ProofBench:
    """All obligations timed; ``total_median_seconds`` sums z3's medians, ``cvc5_total_median_seconds`` cvc5's."""

    repeat: int
    timings: tuple[ProofTiming, ...]

    @property
    def total_median_seconds(self) -> float:
        return sum(t.median_seconds for t in self.timings)

    @property
    def cvc5_total_median_seconds(self) -> float:
        return sum(t.cvc5_median_seconds for t in self.timings)

    @property
    def hypotheses_total_median_seconds(self) -> float:
        return sum(t.hypotheses_median_seconds for t in self.timings)

    def to_dict(self) -> dict:
        n = max(1, len(self.timings))
        return {
            "repeat": self.repeat,
            "obligations": len(self.timings),
            "total_median_seconds": self.total_median_seconds,
            "seconds_per_proof": self.total_median_seconds / n,
            "hypotheses_total_median_seconds": self.hypotheses_total_median_seconds,
            "cvc5_total_median_seconds": self.cvc5_total_median_seconds,
            "cvc5_seconds_per_proof": self.cvc5_total_median_seconds / n,
            "timings": [t.to_dict() for t in self.timings],
        }


def _joined(values: set[str]) -> str:
    return next(iter(values)) if len(values) == 1 else "/".join(sorted(values))


def run_proof_bench(obligations: Sequence[tuple[str, Obligation]], repeat: int = 3) -> ProofBench:
    """Run every obligation ``repeat`` times (fresh solvers each time) and return the timings.

    Parameters
    ----------
    obligations : sequence of (group, Obligation)
        What to time, for example from :func:`omniproof.claims.obligations.obligation_table`.
    repeat : int
        Runs per obligation (>= 1).
    """
    repeat = check_int("repeat", repeat, 1)
    timings = []
    for group, ob in obligations:
        runs = [prove_obligation(ob) for _ in range(repeat)]
        z3s = [r.seconds for r in runs]
        cvs = [r.cvc5_seconds for r in runs]
        timings.append(
            ProofTiming(
                group,
                ob.name,
                _joined({r.status for r in runs}),
                _joined({r.cvc5 for r in runs}),
                statistics.median(z3s),
                max(z3s),
                statistics.median(cvs),
                max(cvs),
                statistics.median(r.hypotheses_seconds for r in runs),
            )
        )
    return ProofBench(repeat, tuple(timings))


def format_proof_bench(b: ProofBench) -> str:
    """Per group: obligations, answers, median seconds of z3 and cvc5; then the totals and the slowest five."""
    lines = [f"solver obligations, median of {b.repeat} run(s) each (fresh solvers per run):"]
    groups = list(dict.fromkeys(t.group for t in b.timings))
    w = max((len(g) for g in groups), default=10)
    for group in groups:
        ts = [t for t in b.timings if t.group == group]
        z3c = {s: sum(t.status == s for t in ts) for s in sorted({t.status for t in ts})}
        cvc = {s: sum(t.cvc5 == s for t in ts) for s in sorted({t.cvc5 for t in ts})}
        z3t = sum(t.median_seconds for t in ts)
        cvt = sum(t.cvc5_median_seconds for t in ts)
        lines.append(
            f"  {group:<{w}} {len(ts):3d}: z3 {z3t:.4f} s ({', '.join(f'{n} {s}' for s, n in z3c.items())}); "
            f"cvc5 {cvt:.4f} s ({', '.join(f'{n} {s}' for s, n in cvc.items())})"
        )
    n = max(1, len(b.timings))
    lines.append(
        f"  all: {len(b.timings)} obligations; z3 {b.total_median_seconds:.3f} s ({b.total_median_seconds / n:.4f} s "
        f"per proof) + hypotheses {b.hypotheses_total_median_seconds:.3f} s; cvc5 {b.cvc5_total_median_seconds:.3f} s "
        f"({b.cvc5_total_median_seconds / n:.4f} s per proof)"
    )
    lines.append("  slowest (z3 + cvc5):")
    for t in sorted(b.timings, key=lambda t: -(t.median_seconds + t.cvc5_median_seconds))[:5]:
        lines.append(
            f"    z3 {t.median_seconds:.4f} s, cvc5 {t.cvc5_median_seconds:.4f} s  {t.group}: {t.name} "
            f"(z3 {t.status}, cvc5 {t.cvc5})"
        )
    return "\n".join(lines)
