"""Seconds per proof: every z3 obligation of omniproof, timed (``omniproof bench --proofs``).

The obligations are those of the Sec. 3.2 chain (:func:`omniproof.proofs.chain.prove_chain`), the k_t bound
(:func:`omniproof.proofs.kt_bound.eq13_uniqueness_proofs`,
:func:`omniproof.proofs.kt_bound.alpha_inside_guarantee_proof`)
and the construction of eq. (15), derived and printed (:func:`omniproof.proofs.construction.all_lemmas`).  Each is
run ``repeat`` times, each time in a fresh solver; the figure is the median solver time.  A benchmark
prints figures; it asserts nothing about speed.
"""

from __future__ import annotations

import statistics
from collections.abc import Callable
from dataclasses import dataclass

from ..util.validate import check_int
from .smt import ProofResult

__all__ = ["ProofTiming", "ProofBench", "GROUPS", "run_proof_bench", "format_proof_bench"]


def _chain() -> list[ProofResult]:
    from .chain import prove_chain

    c = prove_chain()
    return [r for s in c.steps for r in s.lemmas] + [c.conclusion, c.step5_eq14, c.step2_without_vbound]


def _kt() -> list[ProofResult]:
    from .kt_bound import alpha_inside_guarantee_proof, eq13_uniqueness_proofs

    return [*eq13_uniqueness_proofs(), alpha_inside_guarantee_proof()]


def _construction(variant: str) -> Callable[[], list[ProofResult]]:
    def run() -> list[ProofResult]:
        from .construction import all_lemmas

        return list(all_lemmas(variant).values())

    return run


#: Obligation groups: name -> function returning that group's ProofResults.
GROUPS: dict[str, Callable[[], list[ProofResult]]] = {
    "eq13 chain (Sec. 3.2)": _chain,
    "eq13/eq14 k_t bound": _kt,
    "eq15 construction, derived": _construction("derived"),
    "eq15 construction, printed": _construction("printed"),
}


@dataclass(frozen=True)
class ProofTiming:
    """One obligation: its group, name, status, and median / max solver seconds over the repeats."""

    group: str
    name: str
    status: str
    median_seconds: float
    max_seconds: float


@dataclass(frozen=True)
class ProofBench:
    """All obligations timed; ``total_median_seconds`` sums the medians."""

    repeat: int
    timings: tuple[ProofTiming, ...]

    @property
    def total_median_seconds(self) -> float:
        return sum(t.median_seconds for t in self.timings)

    def to_dict(self) -> dict:
        return {
            "repeat": self.repeat,
            "obligations": len(self.timings),
            "total_median_seconds": self.total_median_seconds,
            "seconds_per_proof": self.total_median_seconds / max(1, len(self.timings)),
            "timings": [t.__dict__ for t in self.timings],
        }


def run_proof_bench(repeat: int = 3) -> ProofBench:
    """Run every obligation ``repeat`` times (fresh solver each time) and return the timings."""
    repeat = check_int("repeat", repeat, 1)
    timings = []
    for group, make in GROUPS.items():
        runs = [make() for _ in range(repeat)]
        for i, first in enumerate(runs[0]):
            secs = [r[i].seconds for r in runs]
            statuses = {r[i].status for r in runs}
            status = first.status if len(statuses) == 1 else "/".join(sorted(statuses))
            timings.append(ProofTiming(group, first.name, status, statistics.median(secs), max(secs)))
    return ProofBench(repeat, tuple(timings))


def format_proof_bench(b: ProofBench) -> str:
    """Per group: obligations, statuses, median seconds per proof and in total; then the slowest five."""
    lines = [f"z3 obligations, median of {b.repeat} runs each (fresh solver per run):"]
    for group in GROUPS:
        ts = [t for t in b.timings if t.group == group]
        counts = {s: sum(t.status == s for t in ts) for s in sorted({t.status for t in ts})}
        total = sum(t.median_seconds for t in ts)
        status = ", ".join(f"{n} {s}" for s, n in counts.items())
        lines.append(
            f"  {group:<30} {len(ts):3d} obligations ({status}): {total:.4f} s, {total / len(ts):.4f} s per proof"
        )
    lines.append(f"  all: {len(b.timings)} obligations, {b.total_median_seconds:.3f} s, "
                 f"{b.total_median_seconds / len(b.timings):.4f} s per proof")  # fmt: skip
    lines.append("  slowest:")
    for t in sorted(b.timings, key=lambda t: -t.median_seconds)[:5]:
        lines.append(f"    {t.median_seconds:.4f} s  {t.group}: {t.name} ({t.status})")
    return "\n".join(lines)
