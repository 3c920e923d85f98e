"""The claim registry: every checked statement of the paper, its check, and its computed verdict.

A claim has an id built from the paper's numbering (``eq3``, ``eq7``, ``sec3.1-convergence``), the
statement as printed, the method (the kind of evidence), the assumptions it uses, and a check: a
function that runs and returns an :class:`Outcome`.  The verdict is never typed in: a check builds it
with :func:`decide` from what it computed.

Verdicts
--------
``verified``      the printed statement holds (by the method named).
``corrected``     the printed form fails, a derived form holds; both are shown.
``refuted``       the printed statement fails; a concrete counterexample replays.
``inconclusive``  the check could not decide (for example a solver timeout).

Methods (kinds of evidence, kept apart)
---------------------------------------
``symbolic identity`` (sympy simplification to zero plus random numeric evaluation),
``solver proof`` (z3: the negation is unsat; cvc5 agrees or is undecided; the hypotheses are satisfiable;
see :func:`decide`), ``sampling`` (random points; evidence, not proof),
``simulation`` (integrated trajectories; evidence, not proof), ``text consistency`` (the printed
text compared with itself or with the derivation).

Layer 5, the claims: this registry and one module of checks per part of the paper (``sec2``, ``sec3_1``,
``sec3_2_kt``, ``sec3_2_construction``, ``sec4``, ``montecarlo``), and ``layouts`` (the paper's statements on
other wheel layouts).

May import: :mod:`omniproof.util`, :mod:`omniproof.model`, :mod:`omniproof.symbolic`, :mod:`omniproof.proofs`,
:mod:`omniproof.simulation`; never the report or the command line.
"""

from __future__ import annotations

import importlib
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..proofs.smt import Obligation, ProofResult, collect, solver_summary, unique_results

__all__ = [
    "VERDICTS",
    "METHODS",
    "Outcome",
    "Claim",
    "ClaimResult",
    "claim",
    "decide",
    "registry",
    "get_claim",
    "run_claim",
    "run_claims",
]

VERDICTS = ("verified", "corrected", "refuted", "inconclusive")
METHODS = ("symbolic identity", "solver proof", "sampling", "simulation", "text consistency")

# Modules that register claims, in the paper's reading order.
_CLAIM_MODULES = ("sec2", "sec3_1", "sec3_2_kt", "sec3_2_construction", "sec4", "montecarlo", "layouts")


@dataclass(frozen=True)
class Outcome:
    """What a check computed.  Build it with :func:`decide` so that the verdict follows the evidence.

    Attributes
    ----------
    verdict : str
        One of :data:`VERDICTS`.
    evidence : str
        One line for the table.
    details : str
        Markdown: the derivation, the obligations, or the counterexample.
    corrected : str or None
        The derived form that holds, for ``corrected`` claims.
    counterexample : dict or None
        Concrete numbers that replay through the numeric implementation, for ``refuted`` claims
        (and for the printed form of ``corrected`` ones when it has one).
    data : dict
        Numbers the check measured (kept in the JSON output).
    proofs : tuple of ProofResult
        The solver obligations the verdict rests on (``data["obligations"]`` is their JSON form).
    """

    verdict: str
    evidence: str
    details: str = ""
    corrected: str | None = None
    counterexample: dict[str, Any] | None = None
    data: dict[str, Any] = field(default_factory=dict)
    proofs: tuple[ProofResult, ...] = ()

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict must be one of {VERDICTS}; got {self.verdict!r}")


def _gate(out: Outcome, obligations: Sequence[ProofResult]) -> Outcome:
    """``out`` resting on ``obligations`` by the rule of :func:`omniproof.proofs.smt.solver_status`: inconclusive
    on a disagreement between z3 and cvc5 or a vacuous proof; the obligations kept in ``data``."""
    proofs = tuple(unique_results(obligations))
    summary = solver_summary(proofs)
    data = dict(out.data)
    data["obligations"] = [r.to_dict() for r in proofs]
    data["solvers"] = summary.to_dict()
    if summary.status == "inconclusive":
        evidence = f"{summary.note}; {out.evidence}"
        return Outcome("inconclusive", evidence, out.details, out.corrected, None, data, proofs)
    return Outcome(out.verdict, f"{out.evidence} [{summary.note}]", out.details, out.corrected,
                   out.counterexample, data, proofs)  # fmt: skip


def decide(
    printed_holds: bool | None,
    evidence: str,
    *,
    corrected_holds: bool | None = None,
    corrected: str | None = None,
    counterexample: dict[str, Any] | None = None,
    details: str = "",
    data: dict[str, Any] | None = None,
    obligations: Sequence[ProofResult] | None = None,
) -> Outcome:
    """Turn computed truth values into a verdict.

    ``printed_holds`` True -> verified.  False -> corrected when a derived form was checked and holds
    (``corrected_holds`` True, with ``corrected`` naming it), else refuted (a counterexample is then
    required).  None (undecided) -> inconclusive.

    ``obligations``: every solver obligation the check used (required for a solver proof).  By the rule of
    :func:`omniproof.proofs.smt.solver_status`, a disagreement between z3 and cvc5 or a vacuous proof in any
    of them makes the verdict inconclusive, whatever the truth values say; the evidence line then starts
    with the reason, otherwise it ends with who decided what (:attr:`SolverSummary.note`).  They are kept
    in ``data["obligations"]`` ({name, z3, cvc5, hypotheses_sat, seconds, ...} each) and
    ``data["solvers"]`` (the counts).  A check that names no obligations but asks the solvers gets the same
    rule applied by :func:`run_claim` to every obligation it asked.
    """
    data = dict(data or {})
    proofs: tuple[ProofResult, ...] = ()
    if obligations:
        if "obligations" in data:
            raise ValueError("data must not hold 'obligations' when obligations are given (decide writes them)")
        proofs = tuple(unique_results(obligations))
        summary = solver_summary(proofs)
        data["obligations"] = [r.to_dict() for r in proofs]
        data["solvers"] = summary.to_dict()
        if summary.status == "inconclusive":
            printed_holds, corrected_holds = None, None
            counterexample = None
            evidence = f"{summary.note}; {evidence}"
        else:
            evidence = f"{evidence} [{summary.note}]"
    if printed_holds is None:
        verdict = "inconclusive"
    elif printed_holds:
        verdict = "verified"
    elif corrected_holds:
        if not corrected:
            raise ValueError("corrected must name the derived form when corrected_holds is True")
        verdict = "corrected"
    elif corrected_holds is None and counterexample is None:
        verdict = "inconclusive"
    else:
        if counterexample is None:
            raise ValueError("a refuted claim needs a concrete counterexample")
        verdict = "refuted"
    return Outcome(verdict, evidence, details, corrected, counterexample, data, proofs)


@dataclass(frozen=True)
class Claim:
    """A registered claim: its metadata and the check that computes its verdict."""

    id: str
    section: str
    statement: str
    method: str
    assumptions: tuple[str, ...]
    check: Callable[[], Outcome]


@dataclass(frozen=True)
class ClaimResult:
    """A claim with the outcome of running its check and the seconds it took."""

    id: str
    section: str
    statement: str
    method: str
    assumptions: tuple[str, ...]
    verdict: str
    evidence: str
    details: str
    corrected: str | None
    counterexample: dict[str, Any] | None
    data: dict[str, Any]
    seconds: float
    error: str | None = None
    proofs: tuple[ProofResult, ...] = field(default=(), repr=False)
    asked: tuple[tuple[Obligation, ProofResult], ...] = field(default=(), repr=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (``id``, ``verdict``, ``method``, ``statement``, ``evidence``, ``seconds``, ...)."""
        return {
            "id": self.id,
            "section": self.section,
            "verdict": self.verdict,
            "method": self.method,
            "statement": self.statement,
            "assumptions": list(self.assumptions),
            "evidence": self.evidence,
            "corrected": self.corrected,
            "counterexample": self.counterexample,
            "data": self.data,
            "seconds": round(self.seconds, 4),
            "error": self.error,
        }


_REGISTRY: dict[str, Claim] = {}
_loaded = False


def claim(
    id: str, *, section: str, statement: str, method: str, assumptions: tuple[str, ...] = ()
) -> Callable[[Callable[[], Outcome]], Callable[[], Outcome]]:
    """Decorator that registers ``check`` as the check of claim ``id``."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}; got {method!r}")

    def wrap(check: Callable[[], Outcome]) -> Callable[[], Outcome]:
        if id in _REGISTRY:
            raise ValueError(f"claim id {id!r} is registered twice")
        _REGISTRY[id] = Claim(id, section, statement, method, tuple(assumptions), check)
        return check

    return wrap


def _load() -> None:
    global _loaded
    if not _loaded:
        for name in _CLAIM_MODULES:
            try:
                importlib.import_module(f"{__name__}.{name}")
            except ModuleNotFoundError as exc:
                if exc.name != f"{__name__}.{name}":
                    raise
        _loaded = True


def _order(c: Claim) -> tuple[int, int]:
    module = c.check.__module__.rsplit(".", 1)[-1]
    rank = _CLAIM_MODULES.index(module) if module in _CLAIM_MODULES else len(_CLAIM_MODULES)
    return rank, list(_REGISTRY).index(c.id)


def registry() -> dict[str, Claim]:
    """All registered claims by id, in the paper's reading order (whatever order modules were imported in)."""
    _load()
    return {c.id: c for c in sorted(_REGISTRY.values(), key=_order)}


def get_claim(claim_id: str) -> Claim:
    """The claim registered as ``claim_id``; ValueError naming the known ids otherwise."""
    reg = registry()
    if claim_id not in reg:
        raise ValueError(f"unknown claim id {claim_id!r}; known ids: {', '.join(reg)}")
    return reg[claim_id]


def run_claim(claim_id: str) -> ClaimResult:
    """Run one claim's check; a check that raises gives ``error`` set (and verdict inconclusive).

    Every :func:`omniproof.proofs.smt.prove` call made during the check is kept in ``ClaimResult.asked``.
    """
    c = get_claim(claim_id)
    t0 = time.perf_counter()
    error = None
    with collect() as asked:  # every solver obligation the check asks (omniproof.claims.obligations)
        try:
            out = c.check()
            if not isinstance(out, Outcome):
                raise TypeError(f"check of {c.id} returned {type(out).__name__}, not Outcome")
        except Exception as exc:  # noqa: BLE001 - a crashing check is reported, not hidden
            error = f"{type(exc).__name__}: {exc}"
            out = Outcome("inconclusive", f"check crashed: {error}", details="```\n" + traceback.format_exc() + "```")
    if asked and not out.proofs and error is None and "obligations" not in out.data:
        out = _gate(out, [r for _, r in asked])  # a check that asked the solvers but named no obligations
    seconds = time.perf_counter() - t0
    return ClaimResult(
        c.id,
        c.section,
        c.statement,
        c.method,
        c.assumptions,
        out.verdict,
        out.evidence,
        out.details,
        out.corrected,
        out.counterexample,
        out.data,
        seconds,
        error,
        out.proofs,
        tuple(asked),
    )


def run_claims(ids: list[str] | None = None, progress: Callable[[str], None] | None = None) -> list[ClaimResult]:
    """Run the claims ``ids`` (all when None) in registry order; ``progress(id)`` before each."""
    reg = registry()
    chosen = list(reg) if not ids else ids
    for cid in chosen:
        get_claim(cid)  # unknown ids fail before anything runs
    results = []
    for cid in chosen:
        if progress is not None:
            progress(cid)
        results.append(run_claim(cid))
    return results
