"""z3 plumbing for the solver proofs: one obligation, one fresh solver, one timeout.

Each obligation is stated as *"a violation exists"*: ``unsat`` proves the claim, ``sat`` yields a
model that becomes a concrete counterexample (exact rationals, also as floats), ``unknown`` (for
example a timeout) proves nothing.  Keep obligations small and chain them (see
``../shared/notes/field-notes.md``: a monolithic formula may never return).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import z3

__all__ = [
    "ProofResult",
    "prove",
    "obligations_markdown",
    "zabs",
    "zsign",
    "chain_status",
    "to_fraction",
    "DEFAULT_TIMEOUT_MS",
]

DEFAULT_TIMEOUT_MS = 20_000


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
    """Outcome of one obligation.

    Attributes
    ----------
    name : str
        Obligation name (lemma id).
    statement : str
        What is proved, in words/formula.
    status : str
        ``"proved"`` (violation unsat), ``"counterexample"`` (sat), or ``"unknown"``.
    seconds : float
        Solver wall time.
    model : dict or None
        For a counterexample: variable name -> exact value as a string (``"3/2"``).
    values : dict or None
        The same values as floats.
    reason : str
        z3's reason for ``unknown``.
    smt2 : str
        The obligation in SMT-LIB 2 (an archive of exactly what was asked).
    """

    name: str
    statement: str
    status: str
    seconds: float
    model: dict[str, str] | None = None
    values: dict[str, float] | None = None
    reason: str = ""
    smt2: str = field(default="", repr=False)

    @property
    def proved(self) -> bool:
        return self.status == "proved"


def prove(
    name: str,
    violation: z3.BoolRef | None = None,
    variables: Mapping[str, z3.ArithRef] | None = None,
    *,
    hypotheses: Sequence[z3.BoolRef] | None = None,
    conclusion: z3.BoolRef | None = None,
    statement: str = "",
    timeout_ms: int = DEFAULT_TIMEOUT_MS,
    logic: str | None = None,
) -> ProofResult:
    """Ask z3 whether the violation is satisfiable; ``unsat`` proves the obligation.

    Two ways to state an obligation: ``hypotheses`` and ``conclusion`` (preferred: the hypotheses alone
    can then be checked for satisfiability), or one ``violation`` formula (hypotheses AND NOT conclusion).

    Parameters
    ----------
    name, statement : str
        Id and human-readable statement of the obligation.
    violation : z3.BoolRef, optional
        Assumptions AND NOT(conclusion); give it or ``hypotheses`` with ``conclusion``.
    variables : mapping
        Variables to read back from a model (name -> z3 term).
    hypotheses : sequence of z3.BoolRef, optional
        The assumptions of the obligation.
    conclusion : z3.BoolRef, optional
        What the hypotheses must imply.
    timeout_ms : int
        Solver timeout; always set.
    logic : str, optional
        For example ``"QF_NRA"``; default lets z3 choose.
    """
    if (violation is None) == (hypotheses is None or conclusion is None):
        raise ValueError(f"obligation {name!r}: give either violation, or hypotheses and conclusion")
    if violation is None:
        violation = z3.And(*hypotheses, z3.Not(conclusion))
    variables = dict(variables or {})
    solver = z3.SolverFor(logic) if logic else z3.Solver()
    solver.set("timeout", int(timeout_ms))
    solver.add(violation)
    smt2 = solver.to_smt2()
    t0 = time.perf_counter()
    res = solver.check()
    seconds = time.perf_counter() - t0
    if res == z3.unsat:
        return ProofResult(name, statement, "proved", seconds, smt2=smt2)
    if res == z3.sat:
        m = solver.model()
        model, values = {}, {}
        for key, var in variables.items():
            v = m.eval(var, model_completion=True)
            exact = to_fraction(v)
            model[key] = str(exact)
            values[key] = float(exact)
        return ProofResult(name, statement, "counterexample", seconds, model, values, smt2=smt2)
    return ProofResult(name, statement, "unknown", seconds, reason=solver.reason_unknown(), smt2=smt2)


def chain_status(results: Iterable[ProofResult]) -> str:
    """Status of a chained proof: proved if every lemma is; counterexample if any has one; else unknown."""
    results = list(results)
    if all(r.proved for r in results):
        return "proved"
    if any(r.status == "counterexample" for r in results):
        return "counterexample"
    return "unknown"


def obligations_markdown(results: Iterable[ProofResult]) -> str:
    """Markdown table of obligations: name, statement, status, solver seconds (``|`` escaped in statements)."""
    rows = ["| obligation | statement | status | solver s |", "|---|---|---|---|"]
    for r in results:
        stmt = r.statement.replace("|", "\\|")  # absolute values would split the Markdown table cell
        rows.append(f"| `{r.name}` | {stmt} | {r.status} | {r.seconds:.4f} |")
    return "\n".join(rows)
