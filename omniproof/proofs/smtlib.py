"""Standard SMT-LIB 2.6 text for a z3 obligation: declared logic, no z3-only syntax, ends with ``(check-sat)``.

z3's own ``to_smt2()`` declares no logic and prints ``x**2`` as ``(^ x 2)``, which is not standard SMT-LIB
(cvc5 refuses it).  :func:`to_smtlib` walks the z3 term itself and prints only the core and real-arithmetic
symbols of SMT-LIB 2.6 (``+ - * / <= < >= > = distinct and or not => ite``), with every power expanded into
a product and every shared subterm named once by ``define-fun``.  The logic is ``QF_LRA`` when every product
and quotient has a constant factor or divisor and ``QF_NRA`` otherwise.

The obligation itself is that of :func:`omniproof.proofs.smt.prove`: the hypotheses H_1 .. H_n and
NOT(conclusion) are asserted, so ``unsat`` proves ``H_1 and ... and H_n => conclusion``.  This text is what
the second solver (:mod:`omniproof.proofs.second_solver`) checks and what ``verify --report`` writes.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from fractions import Fraction

import z3

__all__ = ["to_smtlib", "logic_of", "free_constants", "evaluate", "SMTLIB_SYMBOLS"]

_OPS = {
    z3.Z3_OP_ADD: "+",
    z3.Z3_OP_SUB: "-",
    z3.Z3_OP_UMINUS: "-",
    z3.Z3_OP_MUL: "*",
    z3.Z3_OP_DIV: "/",
    z3.Z3_OP_LE: "<=",
    z3.Z3_OP_LT: "<",
    z3.Z3_OP_GE: ">=",
    z3.Z3_OP_GT: ">",
    z3.Z3_OP_EQ: "=",
    z3.Z3_OP_DISTINCT: "distinct",
    z3.Z3_OP_AND: "and",
    z3.Z3_OP_OR: "or",
    z3.Z3_OP_NOT: "not",
    z3.Z3_OP_IMPLIES: "=>",
    z3.Z3_OP_ITE: "ite",
    z3.Z3_OP_XOR: "xor",
}
_CONSTS = {z3.Z3_OP_TRUE: "true", z3.Z3_OP_FALSE: "false"}
#: Every function symbol a file may use (besides declared constants and its own definitions).
SMTLIB_SYMBOLS = frozenset(_OPS.values()) | frozenset(_CONSTS.values())

_SIMPLE = re.compile(r"^[A-Za-z~!@$%^&*_+=<>.?/\-][A-Za-z0-9~!@$%^&*_+=<>.?/\-]*$")
_RESERVED = {"par", "NUMERAL", "DECIMAL", "STRING", "_", "!", "as", "let", "exists", "forall", "match"}
_RESERVED |= SMTLIB_SYMBOLS | {"Real", "Bool", "Int"}
_DEF_PREFIX = "_t"


def _symbol(name: str) -> str:
    if _SIMPLE.match(name) and name not in _RESERVED and not name.startswith(("@", ".")) and "^" not in name:
        return name
    if "|" in name or "\\" in name:
        raise ValueError(f"variable name {name!r} cannot be written as an SMT-LIB symbol (contains | or \\)")
    return f"|{name}|"


def _numeral(e: z3.ExprRef) -> str:
    if not z3.is_rational_value(e):
        raise TypeError(f"only rational numerals can be exported to SMT-LIB; got {e} (sort {e.sort()})")
    q = Fraction(e.numerator_as_long(), e.denominator_as_long())
    num = f"{abs(q.numerator)}.0" if q.denominator == 1 else f"(/ {abs(q.numerator)}.0 {q.denominator}.0)"
    return f"(- {num})" if q < 0 else num


def _sort(e: z3.ExprRef) -> str:
    if z3.is_bool(e):
        return "Bool"
    if e.sort() == z3.RealSort():
        return "Real"
    raise TypeError(f"only Real and Bool terms can be exported; {e} has sort {e.sort()}")


def _is_const_term(e: z3.ExprRef) -> bool:
    """A term without variables (a numeral or arithmetic of numerals)."""
    if z3.is_rational_value(e):
        return True
    if z3.is_app(e) and e.decl().kind() in (z3.Z3_OP_ADD, z3.Z3_OP_SUB, z3.Z3_OP_UMINUS, z3.Z3_OP_MUL, z3.Z3_OP_DIV):
        return all(_is_const_term(c) for c in e.children())
    return False


def _power_exponent(e: z3.ExprRef) -> int:
    base, exp = e.children()
    if not z3.is_rational_value(exp) or exp.denominator_as_long() != 1 or exp.numerator_as_long() < 0:
        raise TypeError(f"only powers with a constant integer exponent >= 0 can be expanded; got {e}")
    return exp.numerator_as_long()


_NUMERAL, _CONSTANT, _COMPOUND = 0, 1, 2  # what a distinct term is, for _walk


def _walk(roots: Sequence[z3.ExprRef]) -> tuple[list[z3.ExprRef], dict[int, int], dict[str, z3.ExprRef]]:
    """Post-order of the distinct compound subterms, their reference counts, and the free constants by name.

    Each distinct term (by z3's id) is classified once; a repeated visit of a shared subterm only counts it.
    """
    order: list[z3.ExprRef] = []
    refs: dict[int, int] = {}
    consts: dict[str, z3.ExprRef] = {}
    kind_of: dict[int, int] = {}
    stack: list[tuple[z3.ExprRef, bool]] = [(r, False) for r in reversed(roots)]
    while stack:
        e, done = stack.pop()
        if done:
            order.append(e)
            continue
        key = e.get_id()
        cls = kind_of.get(key)
        if cls is None:
            cls = kind_of[key] = _classify(e, consts)
            if cls == _COMPOUND:
                refs[key] = 1
                stack.append((e, True))
                for c in reversed(e.children()):
                    stack.append((c, False))
        elif cls == _COMPOUND:
            refs[key] += 1
    return order, refs, consts


def _classify(e: z3.ExprRef, consts: dict[str, z3.ExprRef]) -> int:
    """A numeral or true/false, a free constant (recorded in ``consts``), or a compound term of the fragment."""
    if not z3.is_app(e):
        raise TypeError(f"quantifiers and bound variables cannot be exported; got {e}")
    if z3.is_rational_value(e):
        return _NUMERAL
    kind = e.decl().kind()
    if kind in _CONSTS:
        return _NUMERAL
    if kind == z3.Z3_OP_UNINTERPRETED:
        if e.num_args() != 0:
            raise TypeError(f"only constants (no uninterpreted functions) can be exported; got {e}")
        name = e.decl().name()
        if name in consts and not consts[name].eq(e):
            raise ValueError(f"two different constants are both named {name!r}")
        consts[name] = e
        _sort(e)
        return _CONSTANT
    if kind not in _OPS and kind != z3.Z3_OP_POWER:
        raise TypeError(f"operator {e.decl().name()!r} has no standard SMT-LIB real-arithmetic form (in {e})")
    return _COMPOUND


def free_constants(*formulas: z3.ExprRef) -> dict[str, z3.ExprRef]:
    """The free constants (variables) of the formulas, by name, sorted by name."""
    _, _, consts = _walk(list(formulas))
    return dict(sorted(consts.items()))


def logic_of(*formulas: z3.ExprRef) -> str:
    """``"QF_LRA"`` if every product has at most one non-constant factor and every divisor is constant,
    else ``"QF_NRA"``."""
    order, _, _ = _walk(list(formulas))
    for e in order:
        kind = e.decl().kind()
        ch = e.children()
        if kind == z3.Z3_OP_MUL and sum(not _is_const_term(c) for c in ch) > 1:
            return "QF_NRA"
        if kind == z3.Z3_OP_DIV and not _is_const_term(ch[1]):
            return "QF_NRA"
        if kind == z3.Z3_OP_POWER and not _is_const_term(ch[0]) and _power_exponent(e) > 1:
            return "QF_NRA"
    return "QF_LRA"


def _comment(text: str) -> str:
    """One line; ``^`` written ``**`` so that no file contains z3's power symbol, not even in a comment."""
    return " ".join(text.split()).replace("^", "**")


def to_smtlib(
    hypotheses: Sequence[z3.BoolRef],
    conclusion: z3.BoolRef,
    *,
    name: str = "",
    statement: str = "",
    logic: str | None = None,
) -> str:
    """The obligation ``hypotheses => conclusion`` as a standard SMT-LIB 2.6 script (unsat proves it).

    Parameters
    ----------
    hypotheses : sequence of z3.BoolRef
        Each is asserted on its own.
    conclusion : z3.BoolRef
        Asserted negated, last.
    name, statement : str
        Written as comments at the top.
    logic : str, optional
        Overrides :func:`logic_of` (for example ``"QF_NRA"``).

    Returns
    -------
    str
        ``set-logic``, ``declare-fun`` for every variable, ``define-fun`` for every shared subterm, one
        ``assert`` per hypothesis and ``(assert (not conclusion))``, then ``(check-sat)`` as the last line.
    """
    goal = z3.Not(conclusion)
    roots = [*hypotheses, goal]
    order, refs, consts = _walk(roots)
    names = {_symbol(n) for n in consts}
    if any(n.startswith(_DEF_PREFIX) for n in names):
        raise ValueError(f"variable names must not start with {_DEF_PREFIX!r} (reserved for shared subterms)")
    for e in order:  # an expanded power repeats its base: name a compound base once
        if e.decl().kind() == z3.Z3_OP_POWER and _power_exponent(e) > 1:
            base = e.children()[0]
            if base.get_id() in refs:
                refs[base.get_id()] += 1
    text: dict[int, str] = {}
    defs: list[str] = []
    root_ids = {r.get_id() for r in roots}

    leaf: dict[int, str] = {}  # numerals, true/false and constants, printed once each

    def show(e: z3.ExprRef) -> str:
        key = e.get_id()
        if key in text:
            return text[key]
        if key not in leaf:
            if z3.is_rational_value(e):
                leaf[key] = _numeral(e)
            else:
                kind = e.decl().kind()
                leaf[key] = _CONSTS[kind] if kind in _CONSTS else _symbol(e.decl().name())
        return leaf[key]

    for e in order:
        kind = e.decl().kind()
        args = [show(c) for c in e.children()]
        if kind == z3.Z3_OP_POWER:
            n = _power_exponent(e)
            body = "1.0" if n == 0 else args[0] if n == 1 else "(* " + " ".join([args[0]] * n) + ")"
        else:
            body = f"({_OPS[kind]} {' '.join(args)})"
        key = e.get_id()
        if refs.get(key, 0) > 1 and key not in root_ids:
            sym = f"{_DEF_PREFIX}{len(defs)}"
            defs.append(f"(define-fun {sym} () {_sort(e)} {body})")
            text[key] = sym
        else:
            text[key] = body
    lines = [f"; omniproof obligation: {_comment(name)}"] if name else []
    if statement:
        lines.append(f"; statement: {_comment(statement)}")
    lines += [
        "; hypotheses and the negated conclusion are asserted: unsat proves the obligation, sat refutes it",
        "(set-info :smt-lib-version 2.6)",
        f"(set-logic {logic or logic_of(*roots)})",
    ]
    lines += [f"(declare-fun {_symbol(n)} () {_sort(c)})" for n, c in sorted(consts.items())]
    lines += defs
    lines += [f"(assert {show(h)})" for h in hypotheses]
    lines += [f"(assert {show(goal)})", "(check-sat)"]
    return "\n".join(lines) + "\n"


def evaluate(term: z3.ExprRef, env: dict) -> object:
    """Evaluate a z3 term of the exported fragment in floating point, vectorised: ``env`` maps each variable
    name to a number or a numpy array (broadcast together).  The very term the solvers get, read by the same
    walk as :func:`to_smtlib` (used to compare the z3 form of a law with the numpy form at many points).

    Division follows IEEE (x/0 is inf or nan), where SMT-LIB leaves it unspecified: compare only where the
    divisor is nonzero.
    """
    import numpy as np

    order, _, consts = _walk([term])
    missing = sorted(set(consts) - set(env))
    if missing:
        raise ValueError(f"evaluate: no value for the variable(s) {', '.join(missing)}")
    val: dict[int, object] = {}

    def get(e: z3.ExprRef) -> object:
        if z3.is_rational_value(e):
            return e.numerator_as_long() / e.denominator_as_long()
        kind = e.decl().kind()
        if kind == z3.Z3_OP_TRUE:
            return True
        if kind == z3.Z3_OP_FALSE:
            return False
        if kind == z3.Z3_OP_UNINTERPRETED:
            return np.asarray(env[e.decl().name()], dtype=float)
        return val[e.get_id()]

    with np.errstate(divide="ignore", invalid="ignore"):
        for e in order:
            kind = e.decl().kind()
            a = [get(c) for c in e.children()]
            if kind == z3.Z3_OP_ADD:
                out = sum(a[1:], a[0])
            elif kind == z3.Z3_OP_SUB:
                out = a[0] - sum(a[1:], 0.0) if len(a) > 1 else a[0]
            elif kind == z3.Z3_OP_UMINUS:
                out = -a[0]
            elif kind == z3.Z3_OP_MUL:
                out = a[0]
                for x in a[1:]:
                    out = out * x
            elif kind == z3.Z3_OP_DIV:
                out = np.divide(a[0], a[1])
            elif kind == z3.Z3_OP_POWER:
                out = a[0] ** _power_exponent(e)
            elif kind == z3.Z3_OP_ITE:
                out = np.where(a[0], a[1], a[2])
            elif kind in (z3.Z3_OP_LE, z3.Z3_OP_LT, z3.Z3_OP_GE, z3.Z3_OP_GT, z3.Z3_OP_EQ, z3.Z3_OP_DISTINCT):
                op = {
                    z3.Z3_OP_LE: np.less_equal,
                    z3.Z3_OP_LT: np.less,
                    z3.Z3_OP_GE: np.greater_equal,
                    z3.Z3_OP_GT: np.greater,
                    z3.Z3_OP_EQ: np.equal,
                    z3.Z3_OP_DISTINCT: np.not_equal,
                }[kind]
                out = op(a[0], a[1])
            elif kind == z3.Z3_OP_AND:
                out = np.logical_and.reduce(np.broadcast_arrays(*a))
            elif kind == z3.Z3_OP_OR:
                out = np.logical_or.reduce(np.broadcast_arrays(*a))
            elif kind == z3.Z3_OP_NOT:
                out = np.logical_not(a[0])
            elif kind == z3.Z3_OP_IMPLIES:
                out = np.logical_or(np.logical_not(a[0]), a[1])
            elif kind == z3.Z3_OP_XOR:
                out = np.logical_xor(a[0], a[1])
            else:  # pragma: no cover - _walk rejects every other operator
                raise TypeError(f"cannot evaluate operator {e.decl().name()!r}")
            val[e.get_id()] = out
    return get(term)
