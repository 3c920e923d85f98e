"""Solver plumbing for the proofs: one obligation, two solvers (z3 and cvc5), a vacuity check, one verdict rule.

An obligation is *hypotheses => conclusion* over exact reals.  :func:`prove` asks

1. z3 whether ``hypotheses AND NOT conclusion`` is satisfiable (fresh solver, timeout): ``unsat`` proves the
   obligation, ``sat`` yields a model that becomes a concrete counterexample (exact rationals, also as floats),
   ``unknown`` (for example a timeout) proves nothing;
2. z3 whether the hypotheses alone are satisfiable, with a witness (``hypotheses_sat``): if they are not, the
   proof is vacuous (it would prove anything) and the obligation decides nothing;
3. cvc5 the same question as 1, from the standard SMT-LIB 2.6 text of the obligation
   (:func:`omniproof.proofs.smtlib.to_smtlib`; the text is kept in ``ProofResult.smt2`` and is what
   ``verify --report`` writes), under its own time limit (:mod:`omniproof.proofs.second_solver`).

:func:`solver_status` is the one rule that turns obligations into a status (used by every solver-proof
claim, through :func:`omniproof.claims.decide`); :func:`solver_summary` also says why.  Keep obligations
small and chain them (``../shared/notes/field-notes.md``: a monolithic formula may never return).
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import z3

from .second_solver import cvc5_budgets as cvc5_budgets_default
from .second_solver import cvc5_check
from .smtlib import free_constants, to_smtlib

__all__ = [
    "ProofResult",
    "Obligation",
    "SolverSummary",
    "prove",
    "prove_obligation",
    "obligation_smtlib",
    "solver_status",
    "solver_summary",
    "unique_results",
    "collect",
    "clear_memo",
    "obligations_markdown",
    "zabs",
    "zsign",
    "chain_status",
    "to_fraction",
    "DEFAULT_TIMEOUT_MS",
    "HYPOTHESES_TIMEOUT_MS",
]

DEFAULT_TIMEOUT_MS = 20_000
#: z3 time limit for the satisfiability of the hypotheses alone (ms).
HYPOTHESES_TIMEOUT_MS = 10_000
_STATUSES = ("proved", "counterexample", "unknown")


def zabs(x: z3.ArithRef) -> z3.ArithRef:
    """``|x|`` as a z3 term."""
    return z3.If(x >= 0, x, -x)


def zsign(x: z3.ArithRef) -> z3.ArithRef:
    """``sign(x)`` as a z3 term, with ``sign(0) = 0``."""
    return z3.If(x > 0, z3.RealVal(1), z3.If(x < 0, z3.RealVal(-1), z3.RealVal(0)))


def to_fraction(val: z3.ExprRef) -> Fraction | float:
    """An exact Fraction for a rational z3 value, a float approximation for an algebraic one."""
    if z3.is_rational_value(val):
        return Fraction(val.numerator_as_long(), val.denominator_as_long())
    if z3.is_algebraic_value(val):
        return float(val.approx(20).as_fraction())
    if z3.is_int_value(val):
        return Fraction(val.as_long())
    raise TypeError(f"not a numeric z3 value: {val}")


@dataclass(frozen=True)
class ProofResult:
    """Outcome of one obligation, from both solvers.

    Attributes
    ----------
    name : str
        Obligation name (lemma id).
    statement : str
        What is proved, in words/formula.
    status : str
        z3's answer: ``"proved"`` (violation unsat), ``"counterexample"`` (sat), or ``"unknown"``.
    seconds : float
        z3's wall time on the obligation.
    model : dict or None
        For a counterexample: variable name -> exact value as a string (``"3/2"``).
    values : dict or None
        The same values as floats.
    reason : str
        z3's reason for ``unknown``.
    smt2 : str
        The obligation as a standard SMT-LIB 2.6 script (exactly the text cvc5 checked).
    hypotheses_sat : bool or None
        The hypotheses alone are satisfiable (True), unsatisfiable, i.e. the obligation is vacuous (False), or
        undecided (None).
    witness : dict or None
        Values satisfying the hypotheses (every variable of the hypotheses; exact where rational).  For a
        counterexample it is the counterexample itself.
    witness_checked : bool or None
        The hypotheses evaluate to true at the exact rational witness (None when a value is irrational).
    hypotheses_seconds : float
        z3's wall time on the hypotheses alone (0 for a counterexample).
    cvc5 : str
        cvc5's answer on ``smt2``: ``"proved"``, ``"counterexample"``, ``"unknown"`` or ``"unavailable"``.
    cvc5_seconds : float
        cvc5's wall time (parsing and checking).
    cvc5_reason : str
        Why cvc5 did not decide.
    cvc5_config : str
        The cvc5 configuration that decided (:data:`omniproof.proofs.second_solver.CVC5_CONFIGS`).
    cvc5_resources : int
        cvc5 resource units spent (its deterministic budget measure).
    logic : str
        The SMT-LIB logic declared in ``smt2``.
    """

    name: str
    statement: str
    status: str
    seconds: float
    model: dict[str, str] | None = None
    values: dict[str, float] | None = None
    reason: str = ""
    smt2: str = field(default="", repr=False)
    hypotheses_sat: bool | None = None
    witness: dict[str, str] | None = field(default=None, repr=False)
    witness_checked: bool | None = None
    hypotheses_seconds: float = 0.0
    cvc5: str = "unknown"
    cvc5_seconds: float = 0.0
    cvc5_reason: str = ""
    cvc5_config: str = ""
    cvc5_resources: int = 0
    logic: str = ""

    @property
    def outcome(self) -> str:
        """The obligation's status by :func:`solver_status` (both solvers, vacuity): ``proved``,
        ``counterexample``, ``unknown`` or ``inconclusive``."""
        return solver_status([self])

    @property
    def proved(self) -> bool:
        """z3 proved it, cvc5 did not contradict, and the hypotheses are satisfiable."""
        return self.outcome == "proved"

    @property
    def refuted(self) -> bool:
        """z3 found a counterexample and cvc5 did not contradict."""
        return self.outcome == "counterexample"

    @property
    def disagreement(self) -> bool:
        """Both solvers decided, differently."""
        return self.status in _STATUSES[:2] and self.cvc5 in _STATUSES[:2] and self.status != self.cvc5

    @property
    def vacuous(self) -> bool:
        """The hypotheses alone are unsatisfiable (a 'proof' of anything)."""
        return self.hypotheses_sat is False

    @property
    def solver_seconds(self) -> dict[str, float]:
        """Seconds per solver: ``z3`` (obligation), ``z3_hypotheses`` (vacuity check), ``cvc5``."""
        return {"z3": self.seconds, "z3_hypotheses": self.hypotheses_seconds, "cvc5": self.cvc5_seconds}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``name, statement, z3, cvc5, hypotheses_sat, witness, seconds`` (per solver), and the
        counterexample ``model`` and the reasons where there are any."""
        out: dict[str, Any] = {
            "name": self.name,
            "statement": self.statement,
            "z3": self.status,
            "cvc5": self.cvc5,
            "hypotheses_sat": self.hypotheses_sat,
            "witness": self.witness,
            "witness_checked": self.witness_checked,
            "seconds": {k: round(v, 4) for k, v in self.solver_seconds.items()},
            "outcome": self.outcome,
            "logic": self.logic,
            "cvc5_config": self.cvc5_config,
            "cvc5_resources": self.cvc5_resources,
            "model": self.model,
        }
        if self.reason:
            out["z3_reason"] = self.reason
        if self.cvc5_reason:
            out["cvc5_reason"] = self.cvc5_reason
        return out


@dataclass(frozen=True)
class Obligation:
    """An obligation as asked (so that it can be asked again, for example by ``bench --proofs``)."""

    name: str
    hypotheses: tuple[z3.BoolRef, ...]
    conclusion: z3.BoolRef
    variables: dict[str, z3.ArithRef]
    statement: str
    timeout_ms: int
    cvc5_budgets: tuple[int, ...]
    logic: str | None


_COLLECTORS: list[list[tuple[Obligation, ProofResult]]] = []


@contextlib.contextmanager
def collect() -> Iterator[list[tuple[Obligation, ProofResult]]]:
    """Record every :func:`prove` call made inside the ``with`` block: a list of (Obligation, ProofResult).

    Collectors nest; each sees every call made while it is open.
    """
    log: list[tuple[Obligation, ProofResult]] = []
    _COLLECTORS.append(log)
    try:
        yield log
    finally:
        _COLLECTORS.remove(log)


def _exact(v: z3.ExprRef) -> tuple[str, bool]:
    exact = to_fraction(v)
    return str(exact), isinstance(exact, Fraction)


def _witness(m: z3.ModelRef, hypotheses: Sequence[z3.BoolRef]) -> tuple[dict[str, str], bool | None]:
    """Model values of every variable of the hypotheses, and whether they satisfy them exactly."""
    consts = free_constants(*hypotheses) if hypotheses else {}
    wit, subs, rational = {}, [], True
    for name, c in consts.items():
        v = m.eval(c, model_completion=True)
        text, is_rat = _exact(v)
        wit[name] = text
        rational = rational and is_rat
        if is_rat:
            subs.append((c, v))
    if not rational:
        return wit, None
    holds = z3.simplify(z3.substitute(z3.And(*hypotheses), *subs)) if hypotheses else z3.BoolVal(True)
    return wit, bool(z3.is_true(holds))


def obligation_smtlib(ob: Obligation) -> str:
    """The standard SMT-LIB 2.6 text of ``ob`` (:func:`omniproof.proofs.smtlib.to_smtlib`)."""
    return to_smtlib(list(ob.hypotheses), ob.conclusion, name=ob.name, statement=ob.statement, logic=ob.logic)


def prove_obligation(ob: Obligation, *, second_solver: bool = True, smt2: str | None = None) -> ProofResult:
    """Ask both solvers about ``ob`` (see :func:`prove`); ``second_solver=False`` skips cvc5."""
    hyps, conclusion, variables = list(ob.hypotheses), ob.conclusion, ob.variables
    smt2 = smt2 if smt2 is not None else obligation_smtlib(ob)
    logic = next(line[len("(set-logic ") : -1] for line in smt2.splitlines() if line.startswith("(set-logic "))
    solver = z3.SolverFor(ob.logic) if ob.logic else z3.Solver()
    solver.set("timeout", int(ob.timeout_ms))
    solver.add(*hyps, z3.Not(conclusion))
    t0 = time.perf_counter()
    res = solver.check()
    seconds = time.perf_counter() - t0
    common: dict[str, Any] = {"smt2": smt2, "logic": logic}
    if res == z3.sat:
        m = solver.model()
        model, values = {}, {}
        for key, var in variables.items():
            exact = to_fraction(m.eval(var, model_completion=True))
            model[key] = str(exact)
            values[key] = float(exact)
        wit, checked = _witness(m, hyps)
        z3res = ProofResult(ob.name, ob.statement, "counterexample", seconds, model, values, **common,
                            hypotheses_sat=True, witness=wit, witness_checked=checked)  # fmt: skip
    else:
        status = "proved" if res == z3.unsat else "unknown"
        reason = "" if res == z3.unsat else solver.reason_unknown()
        hs = z3.Solver()
        hs.set("timeout", int(min(ob.timeout_ms, HYPOTHESES_TIMEOUT_MS)))
        hs.add(*hyps)
        t1 = time.perf_counter()
        hres = hs.check()
        hsec = time.perf_counter() - t1
        wit, checked, hsat = None, None, None
        if hres == z3.sat:
            hsat = True
            wit, checked = _witness(hs.model(), hyps)
        elif hres == z3.unsat:
            hsat = False
        z3res = ProofResult(ob.name, ob.statement, status, seconds, reason=reason, **common, hypotheses_sat=hsat,
                            witness=wit, witness_checked=checked, hypotheses_seconds=hsec)  # fmt: skip
    if not second_solver:
        return z3res
    second = cvc5_check(smt2, budgets=ob.cvc5_budgets)
    return _replace(
        z3res,
        cvc5=second.status,
        cvc5_seconds=second.seconds,
        cvc5_reason=second.reason,
        cvc5_config=second.config,
        cvc5_resources=second.resources,
    )


def _replace(r: ProofResult, **kw: Any) -> ProofResult:
    import dataclasses

    return dataclasses.replace(r, **kw)


def prove(
    name: str,
    *,
    hypotheses: Sequence[z3.BoolRef],
    conclusion: z3.BoolRef,
    variables: Mapping[str, z3.ArithRef] | None = None,
    statement: str = "",
    timeout_ms: int = DEFAULT_TIMEOUT_MS,
    cvc5_budgets: Sequence[int] | None = None,
    logic: str | None = None,
) -> ProofResult:
    """Prove ``hypotheses => conclusion`` with z3, check the hypotheses alone, and re-check with cvc5.

    Parameters
    ----------
    name, statement : str
        Id and human-readable statement of the obligation.
    hypotheses : sequence of z3.BoolRef
        The assumptions of the obligation (checked for satisfiability on their own).
    conclusion : z3.BoolRef
        What the hypotheses must imply.
    variables : mapping
        Variables to read back from a counterexample (name -> z3 term).
    timeout_ms : int
        z3 timeout for the obligation; always set.
    cvc5_budgets : sequence of int, optional
        cvc5's own limits, in its resource units, per configuration
        (default :func:`omniproof.proofs.second_solver.cvc5_budgets`, smaller in fast mode).
    logic : str, optional
        For example ``"QF_NRA"``; default: z3 chooses, the SMT-LIB file declares
        :func:`omniproof.proofs.smtlib.logic_of`.

    Returns
    -------
    ProofResult
        Recorded by every open :func:`collect`.  The same obligation asked again in the same process (same
        SMT-LIB text, variables and limits) is answered from memory with the first answer and its seconds
        (:func:`clear_memo` forgets them).
    """
    if hypotheses is None or conclusion is None:
        raise ValueError(f"obligation {name!r}: give hypotheses and conclusion")
    ob = Obligation(
        name,
        tuple(hypotheses),
        conclusion,
        dict(variables or {}),
        statement,
        int(timeout_ms),
        tuple(int(b) for b in (cvc5_budgets if cvc5_budgets is not None else cvc5_budgets_default())),
        logic,
    )
    smt2 = obligation_smtlib(ob)
    key = (smt2, tuple((k, v.sexpr()) for k, v in ob.variables.items()), ob.timeout_ms, ob.cvc5_budgets)
    result = _MEMO.get(key)
    if result is None:
        result = _MEMO[key] = prove_obligation(ob, smt2=smt2)
    for log in _COLLECTORS:
        log.append((ob, result))
    return result


#: Answers already computed in this process, by obligation (its SMT-LIB text, read-back variables, limits).
_MEMO: dict[tuple, ProofResult] = {}


def clear_memo() -> None:
    """Forget every answer :func:`prove` has computed in this process (the next call asks the solvers again)."""
    _MEMO.clear()


def solver_status(results: Iterable[ProofResult]) -> str:
    """THE rule that turns obligations into one status (every solver-proof claim uses it).

    * ``"inconclusive"`` if any obligation has z3 and cvc5 deciding differently, or was proved by z3 while its
      hypotheses are unsatisfiable (vacuous) or not shown satisfiable;
    * else ``"proved"`` if z3 proved every obligation (cvc5 proved it too or did not decide: then that
      obligation rests on z3 alone, which :func:`solver_summary` says);
    * else ``"counterexample"`` if z3 found one for some obligation (cvc5 agreeing or undecided);
    * else ``"unknown"`` (z3 did not decide some obligation).
    """
    results = list(results)
    for r in results:
        if r.disagreement:
            return "inconclusive"
        if r.status == "proved" and r.hypotheses_sat is not True:
            return "inconclusive"
    if all(r.status == "proved" for r in results):
        return "proved"
    if any(r.status == "counterexample" for r in results):
        return "counterexample"
    return "unknown"


def chain_status(results: Iterable[ProofResult]) -> str:
    """Status of a chained proof: :func:`solver_status` (proved if every lemma is, by the rule)."""
    return solver_status(results)


@dataclass(frozen=True)
class SolverSummary:
    """:func:`solver_status` with its reasons and the per-obligation counts.

    Attributes
    ----------
    status : str
        :func:`solver_status` of the obligations.
    n : int
        Distinct obligations.
    both : int
        Decided by both solvers, with the same answer.
    z3_only : int
        Decided by z3; cvc5 did not decide (time limit, incomplete, unavailable).
    disagreements, vacuous, hypotheses_unknown, z3_unknown : tuple of str
        Names of the obligations in each case.
    cvc5_undecided : tuple of str
        Names of the z3-only obligations.
    seconds : dict
        Total seconds per solver.
    """

    status: str
    n: int
    both: int
    z3_only: int
    disagreements: tuple[str, ...]
    vacuous: tuple[str, ...]
    hypotheses_unknown: tuple[str, ...]
    z3_unknown: tuple[str, ...]
    cvc5_undecided: tuple[str, ...]
    seconds: dict[str, float]

    @property
    def problems(self) -> list[str]:
        """One sentence per reason for ``inconclusive`` (disagreement, vacuity)."""
        out = [f"z3 and cvc5 disagree on {n}" for n in self.disagreements]
        out += [f"hypotheses of {n} are unsatisfiable (vacuous proof)" for n in self.vacuous]
        out += [f"hypotheses of {n} not shown satisfiable" for n in self.hypotheses_unknown]
        return out

    @property
    def note(self) -> str:
        """A short line for a claim's evidence: who decided what."""
        if not self.n:
            return ""
        if self.problems:
            return "INCONCLUSIVE: " + "; ".join(self.problems)
        parts = [f"z3 and cvc5 agree on {self.both}/{self.n}"]
        if self.cvc5_undecided:
            names = ", ".join(self.cvc5_undecided)
            parts.append(f"cvc5 undecided on {names}: z3 alone there")
        if self.z3_unknown:
            parts.append(f"z3 undecided on {', '.join(self.z3_unknown)}")
        return "; ".join(parts) + "; hypotheses satisfiable"

    def to_dict(self) -> dict[str, Any]:
        return {
            "status": self.status,
            "n": self.n,
            "both": self.both,
            "z3_only": self.z3_only,
            "disagreements": list(self.disagreements),
            "vacuous": list(self.vacuous),
            "hypotheses_unknown": list(self.hypotheses_unknown),
            "z3_unknown": list(self.z3_unknown),
            "cvc5_undecided": list(self.cvc5_undecided),
            "seconds": {k: round(v, 4) for k, v in self.seconds.items()},
        }


def unique_results(results: Iterable[ProofResult]) -> list[ProofResult]:
    """The results without repeats (the same object, or the same name and SMT-LIB text), in order."""
    seen: set[tuple[str, str]] = set()
    out = []
    for r in results:
        key = (r.name, r.smt2)
        if key not in seen:
            seen.add(key)
            out.append(r)
    return out


def solver_summary(results: Iterable[ProofResult]) -> SolverSummary:
    """:func:`solver_status` of the obligations, with counts and the names behind each reason."""
    rs = unique_results(results)
    decided = ("proved", "counterexample")
    both = [r for r in rs if r.status in decided and r.cvc5 == r.status]
    undecided = [r for r in rs if r.status in decided and r.cvc5 not in decided]
    secs = {"z3": 0.0, "z3_hypotheses": 0.0, "cvc5": 0.0}
    for r in rs:
        for k, v in r.solver_seconds.items():
            secs[k] += v
    return SolverSummary(
        solver_status(rs),
        len(rs),
        len(both),
        len(undecided),
        tuple(r.name for r in rs if r.disagreement),
        tuple(r.name for r in rs if r.status == "proved" and r.hypotheses_sat is False),
        tuple(r.name for r in rs if r.status == "proved" and r.hypotheses_sat is None),
        tuple(r.name for r in rs if r.status == "unknown"),
        tuple(r.name for r in undecided),
        secs,
    )


_HYP_TEXT = {True: "sat", False: "UNSAT (vacuous)", None: "unknown"}


def obligations_markdown(results: Iterable[ProofResult]) -> str:
    """Markdown table of obligations: name, statement, z3, cvc5, hypotheses alone, seconds per solver
    (``|`` escaped in statements)."""
    rows = [
        "| obligation | statement | z3 | cvc5 | hypotheses | z3 s | cvc5 s |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in results:
        stmt = r.statement.replace("|", "\\|")  # absolute values would split the Markdown table cell
        rows.append(
            f"| `{r.name}` | {stmt} | {r.status} | {r.cvc5} | {_HYP_TEXT[r.hypotheses_sat]} | "
            f"{r.seconds + r.hypotheses_seconds:.4f} | {r.cvc5_seconds:.4f} |"
        )
    return "\n".join(rows)
