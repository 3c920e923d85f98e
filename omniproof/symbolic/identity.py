"""Symbolic identities checked two ways: sympy simplification to zero AND seeded random numeric evaluation.

The project standard for a "symbolic identity" (any equation number) is that ``simplify(lhs - rhs) == 0``
*and* ``lhs - rhs`` evaluates to (numerically) zero at random points drawn with
``numpy.random.default_rng(seed)``.  :func:`identity_holds` does both; :func:`numeric_zero` is the numeric
half alone (for identities whose symbolic half is established differently, e.g. by substitution).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import sympy as sp

from ..util.validate import check_int

__all__ = ["numeric_zero", "identity_holds"]


def _sample(sym: sp.Symbol, rng: np.random.Generator, n: int) -> np.ndarray:
    """Random values respecting the symbol's assumptions (positive / nonnegative / real)."""
    if sym.is_positive:
        return rng.uniform(0.05, 3.0, n)
    if sym.is_nonnegative:
        return rng.uniform(0.0, 3.0, n)
    return rng.uniform(-3.0, 3.0, n)


def numeric_zero(
    expr: sp.Expr | sp.Matrix, *, seed: int, n: int = 50, tol: float = 1e-9, values: dict | None = None
) -> bool:
    """True if ``expr`` evaluates to zero (``|expr| <= tol``, finite) at ``n`` seeded random points.

    Parameters
    ----------
    expr : sympy expression or matrix
        The difference ``lhs - rhs`` of an identity; its free symbols are sampled according to their
        assumptions (positive in (0.05, 3), nonnegative in [0, 3), otherwise real in (-3, 3)).
    seed : int
        Seed of ``numpy.random.default_rng``.
    n : int
        Number of points (>= 1).
    tol : float
        Absolute tolerance (> 0).
    values : dict, optional
        Fixed values for some symbols (not sampled).

    Raises
    ------
    ValueError
        For ``n < 1`` or ``tol <= 0`` (naming the parameter, value and allowed range).
    """
    n = check_int("n", n, 1)
    if not (isinstance(tol, (int, float)) and np.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be finite and > 0 (allowed range: 0 < tol < inf); got {tol!r}")
    rng = np.random.default_rng(seed)
    fixed = dict(values or {})
    syms: Sequence[sp.Symbol] = sorted((s for s in expr.free_symbols if s not in fixed), key=lambda s: s.name)
    exprs = list(expr) if isinstance(expr, sp.MatrixBase) else [expr]
    args = [_sample(s, rng, n) for s in syms]
    for e in exprs:
        e = e.subs(fixed)
        f = sp.lambdify(list(syms), e, modules="numpy")
        val = np.broadcast_to(np.asarray(f(*args), dtype=complex), (n,))
        if not np.all(np.isfinite(val)) or float(np.max(np.abs(val))) > tol:
            return False
    return True


def identity_holds(lhs: sp.Expr | sp.Matrix, rhs: sp.Expr | sp.Matrix, *, seed: int, n: int = 50) -> bool:
    """``simplify(lhs - rhs) == 0`` and :func:`numeric_zero` of ``lhs - rhs`` (both are required)."""
    diff = lhs - rhs
    if isinstance(diff, sp.MatrixBase):
        symbolic = all(sp.simplify(e) == 0 for e in diff)
    else:
        symbolic = sp.simplify(diff) == 0
    return bool(symbolic and numeric_zero(diff, seed=seed, n=n))
