"""Symbolic derivation of the k_t bound of Sec. 3.2: eq. (13), its closed form (called eq. 14 here), and
the value of Sec. 4.

Eq. (13) as printed, with V(0) of eq. (10) at t = 0::

    k_t = mu eps / (2 d sqrt(V(0)) + alpha),   V(0) = (x_e(0)^2 + y_e(0)^2 + theta_e(0)^2 / k_t) / 2

is implicit (V(0) contains k_t).  With ``a = x_e(0)^2 + y_e(0)^2`` and ``b = theta_e(0)^2``:

* ``f(k) = k (2 d sqrt(V(0)) + alpha) = 2 d sqrt((a k^2 + b k)/2) + alpha k`` is strictly increasing on
  k > 0 from 0 to infinity, so (13) has exactly one root, and it lies in ``(0, mu eps / alpha]``
  (in the open interval when the initial errors are not all zero);
* on ``0 < k <= mu eps / alpha`` (13) is equivalent to the quadratic
  ``(2 d^2 a - alpha^2) k^2 + (2 d^2 b + 2 alpha mu eps) k - mu^2 eps^2 = 0``.

The closed form printed after (13)::

    k_t = (-theta_e(0)^2 d + sqrt(theta_e(0)^4 d^2 + 2 (a + 2 alpha) mu^2 eps^2)) / (2 (a + 2 alpha) d)

is the positive root of ``2 d^2 (a + 2 alpha) k^2 + 2 d^2 b k - mu^2 eps^2 = 0``, i.e. of
``k_t = mu eps / (2 d sqrt(V(0) + alpha))`` (alpha inside the root), not of (13).  Both choices keep
``2 d k_t sqrt(V(0)) < mu eps``, the step of the chain of Sec. 3.2 that uses (13).

Sec. 4: reference ``x_r = 0.75 sin(2 pi t/45)``, ``y_r = sin(4 pi t/45)``, ``theta_r = pi cos(pi t/16)/4``,
initial pose ``(-0.5, 0.2, 0)``; ``V = 2, d = 0.7, eps = 0.01, alpha = 1, mu = 0.99``; printed
``k_t = 1.6203e-04``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..model import gains
from ..model.paper import SEC4, sec4_initial_errors
from ..util.validate import check_int
from .identity import numeric_zero

__all__ = [
    "KtSymbols",
    "KtDerivation",
    "Sec4Kt",
    "SEC4_PARAMS",
    "SEC4_PRINTED_KT",
    "kt_symbols",
    "lyapunov0",
    "derive_kt",
    "sec4_initial_errors",
    "sec4_kt",
    "round_sig",
    "random_kt_points",
]

#: Parameters of Sec. 4 (V = 2 m/s is the wheel-speed limit; not used by k_t).
SEC4_PARAMS: dict[str, float] = SEC4.kt_params
#: The value printed in Sec. 4, as a string with its printed precision.
SEC4_PRINTED_KT = SEC4.kt_printed


@dataclass(frozen=True)
class KtSymbols:
    """sympy symbols of the k_t derivation: initial errors (real), parameters and k (positive)."""

    xe0: sp.Symbol
    ye0: sp.Symbol
    theta_e0: sp.Symbol
    d: sp.Symbol
    eps: sp.Symbol
    alpha: sp.Symbol
    mu: sp.Symbol
    k: sp.Symbol

    @property
    def a(self) -> sp.Expr:
        """``a = x_e(0)^2 + y_e(0)^2``."""
        return self.xe0**2 + self.ye0**2

    @property
    def b(self) -> sp.Expr:
        """``b = theta_e(0)^2``."""
        return self.theta_e0**2


@functools.cache
def kt_symbols() -> KtSymbols:
    """The symbols used throughout (cached so every expression shares them)."""
    xe0, ye0, te0 = sp.symbols("x_e0 y_e0 theta_e0", real=True)
    d, eps, alpha, mu, k = sp.symbols("d varepsilon alpha mu k_t", positive=True)
    return KtSymbols(xe0, ye0, te0, d, eps, alpha, mu, k)


def lyapunov0(S: KtSymbols, k: sp.Expr | None = None) -> sp.Expr:
    """V(0) of eq. (10): ``(x_e(0)^2 + y_e(0)^2 + theta_e(0)^2 / k_t) / 2`` (k_t = ``k`` if given)."""
    k = S.k if k is None else k
    return (S.xe0**2 + S.ye0**2 + S.theta_e0**2 / k) / 2


@dataclass(frozen=True)
class KtDerivation:
    """Results of the symbolic derivation (each ``*_ok`` is computed by sympy simplification).

    Attributes
    ----------
    eq13 : sympy.Eq
        Eq. (13) as printed, ``k_t = mu eps / (2 d sqrt(V(0)) + alpha)``.
    quadratic13 : sympy.Expr
        ``(2 d^2 a - alpha^2) k^2 + (2 d^2 b + 2 alpha mu eps) k - mu^2 eps^2`` (eq. 13 squared).
    quadratic13_ok : bool
        ``4 d^2 k^2 V(0) - (mu eps - alpha k)^2 - quadratic13`` simplifies to 0.
    root13 : sympy.Expr
        ``2 C / (B + sqrt(B^2 + 4 A C))``, the root of quadratic13 in ``(0, mu eps / alpha]``.
    root13_ok : bool
        root13 annuls quadratic13 (checked with ``sqrt(D)^2 = D``) and equals ``(-B + sqrt(D)) / (2A)``.
    g_at_bound : sympy.Expr
        quadratic13 at ``k = mu eps / alpha``: ``2 d^2 mu eps (a mu eps + b alpha) / alpha^2 >= 0``.
    g_at_bound_ok : bool
        That simplification holds (with g(0) = -mu^2 eps^2 < 0 it brackets a root).
    f_derivative : sympy.Expr
        ``d/dk [k (2 d sqrt(V(0)) + alpha)]``, positive on k > 0 (monotonicity, uniqueness).
    f_derivative_positive : bool
        sympy finds the derivative positive on k > 0 in each case a > 0 / a = 0, b > 0 / b = 0 (the z3
        lemma ``eq13-monotone`` proves the same without cases).
    closed_form : sympy.Expr
        The printed closed form (eq. 14).
    quadratic14 : sympy.Expr
        ``2 d^2 (a + 2 alpha) k^2 + 2 d^2 b k - mu^2 eps^2 = 4 d^2 k^2 (V(0) + alpha) - mu^2 eps^2``.
    quadratic14_ok : bool
        That identity simplifies to 0.
    closed_form_solves_alpha_inside : bool
        quadratic14 at the closed form simplifies to 0 (with ``sqrt(D)^2 = D``).
    closed_form_solves_eq13_symbolically : bool
        quadratic13 at the closed form simplifies to 0 (expected False).
    """

    eq13: sp.Eq
    quadratic13: sp.Expr
    quadratic13_ok: bool
    root13: sp.Expr
    root13_ok: bool
    g_at_bound: sp.Expr
    g_at_bound_ok: bool
    f_derivative: sp.Expr
    f_derivative_positive: bool
    closed_form: sp.Expr
    quadratic14: sp.Expr
    quadratic14_ok: bool
    closed_form_solves_alpha_inside: bool
    closed_form_solves_eq13_symbolically: bool


def _root_annuls(A: sp.Expr, B: sp.Expr, C: sp.Expr, num_sign: int = 1) -> bool:
    """True if ``(-B + sqrt(D)) / (2A)`` annuls ``A k^2 + B k - C`` with ``D = B^2 + 4AC`` (sqrt(D) as a symbol t)."""
    t = sp.Symbol("t_sqrtD", positive=True)
    r = (-B + num_sign * t) / (2 * A)
    val = sp.expand(sp.together(A * r**2 + B * r - C) * 4 * A)
    val = sp.expand(val.subs(t**2, B**2 + 4 * A * C))
    return sp.simplify(val) == 0


@functools.cache
def derive_kt() -> KtDerivation:
    """Run the symbolic derivation of eq. (13) -> quadratic -> root, and of the closed form (eq. 14).

    Returns
    -------
    KtDerivation
    """
    S = kt_symbols()
    a, b, d, k, alpha, me = S.a, S.b, S.d, S.k, S.alpha, S.mu * S.eps
    V0 = lyapunov0(S)
    eq13 = sp.Eq(k, me / (2 * d * sp.sqrt(V0) + alpha))
    # k (2 d sqrt(V0) + alpha) = mu eps  <=>  2 d k sqrt(V0) = mu eps - alpha k; square (valid for k <= mu eps/alpha).
    A13 = 2 * d**2 * a - alpha**2
    B13 = 2 * d**2 * b + 2 * alpha * me
    C13 = me**2
    quadratic13 = A13 * k**2 + B13 * k - C13
    q13_diff = sp.expand(4 * d**2 * k**2 * V0 - (me - alpha * k) ** 2) - quadratic13
    quadratic13_ok = sp.simplify(q13_diff) == 0 and numeric_zero(q13_diff, seed=1301)
    D13 = B13**2 + 4 * A13 * C13
    root13 = 2 * C13 / (B13 + sp.sqrt(D13))
    root_std = (-B13 + sp.sqrt(D13)) / (2 * A13)
    # (-B + sqrt D)(B + sqrt D) = D - B^2 = 4AC, so the two forms agree wherever A != 0.
    root13_ok = (
        _root_annuls(A13, B13, C13)
        and sp.simplify(sp.expand((root_std - root13) * 2 * A13 * (B13 + sp.sqrt(D13)))) == 0
        and numeric_zero(quadratic13.subs(k, root13), seed=1302)
    )
    g_at_bound = sp.factor(sp.expand(quadratic13.subs(k, me / alpha)))
    g_expected = 2 * d**2 * me * (a * me + b * alpha) / alpha**2
    g_at_bound_ok = sp.simplify(g_at_bound - g_expected) == 0 and numeric_zero(g_at_bound - g_expected, seed=1303)
    f = 2 * d * sp.sqrt((a * k**2 + b * k) / 2) + alpha * k
    f_diff = sp.expand(f**2) - sp.expand((k * (2 * d * sp.sqrt(V0) + alpha)) ** 2)
    f_check = sp.simplify(f_diff) == 0 and numeric_zero(f_diff, seed=1304)
    f_derivative = sp.simplify(sp.diff(f, k))
    # Positivity of f' on k > 0 in the four cases a > 0 or a = 0, b > 0 or b = 0 (a, b as fresh symbols).
    ap, bp = sp.symbols("a_p b_p", positive=True)
    cases = [(ap, bp), (ap, 0), (0, bp), (0, 0)]
    fp = [sp.simplify(sp.diff(2 * d * sp.sqrt((ca * k**2 + cb * k) / 2) + alpha * k, k)) for ca, cb in cases]
    f_derivative_positive = bool(f_check and all(e.is_positive for e in fp))
    A14 = 2 * d**2 * (a + 2 * alpha)
    B14 = 2 * d**2 * b
    closed_form = (-(S.theta_e0**2) * d + sp.sqrt(S.theta_e0**4 * d**2 + 2 * (a + 2 * alpha) * me**2)) / (
        2 * (a + 2 * alpha) * d
    )
    quadratic14 = A14 * k**2 + B14 * k - C13
    q14_diff = sp.expand(4 * d**2 * k**2 * (V0 + alpha) - C13) - quadratic14
    quadratic14_ok = sp.simplify(q14_diff) == 0 and numeric_zero(q14_diff, seed=1401)
    # The printed closed form is (-B14 + sqrt(D14)) / (2 A14): same sqrt after pulling out 2d.
    D14 = B14**2 + 4 * A14 * C13
    cf_diff = closed_form - (-B14 + sp.sqrt(D14)) / (2 * A14)
    same_form = sp.simplify(cf_diff) == 0 and numeric_zero(cf_diff, seed=1402)
    closed_form_solves_alpha_inside = bool(
        same_form and _root_annuls(A14, B14, C13) and numeric_zero(quadratic14.subs(k, closed_form), seed=1403)
    )
    q13_at_cf = sp.simplify(quadratic13.subs(k, closed_form))
    closed_form_solves_eq13_symbolically = q13_at_cf == 0
    return KtDerivation(
        eq13,
        quadratic13,
        bool(quadratic13_ok),
        root13,
        bool(root13_ok),
        g_at_bound,
        bool(g_at_bound_ok),
        f_derivative,
        f_derivative_positive,
        closed_form,
        quadratic14,
        bool(quadratic14_ok),
        closed_form_solves_alpha_inside,
        bool(closed_form_solves_eq13_symbolically),
    )


def round_sig(x: float, sig: int) -> float:
    """``x`` rounded to ``sig`` significant digits (``sig`` an integer >= 1)."""
    sig = check_int("sig", sig, 1)
    if x == 0 or not math.isfinite(x):
        return x
    return float(f"{x:.{sig - 1}e}")


@dataclass(frozen=True)
class Sec4Kt:
    """k_t of Sec. 4 by both formulas, compared with the printed value to its printed precision.

    Attributes
    ----------
    xe0, ye0, theta_e0 : str
        Exact initial errors by eq. (6) (sympy strings).
    closed_form : float
        The closed form (eq. 14) at the Sec. 4 data, 30-digit sympy evaluation.
    eq13_root : float
        The root of eq. (13) as printed, 30-digit sympy evaluation.
    closed_form_numpy, eq13_root_numpy : float
        The same from :mod:`omniproof.model.gains` (float route).
    printed : str
        ``"1.6203e-04"``.
    sig_digits : int
        Significant digits of the printed value (5).
    closed_form_matches, eq13_matches : bool
        Whether each value rounded to ``sig_digits`` equals the printed value.
    eq13_residual_of_closed_form : float
        ``k (2 d sqrt(V(0)) + alpha) - mu eps`` at the closed-form value (non-zero: it does not solve 13).
    alpha_inside_residual_of_closed_form : float
        ``2 d k sqrt(V(0) + alpha) - mu eps`` at the closed-form value (zero to rounding).
    margin_closed_form, margin_eq13 : float
        ``mu eps - 2 d k sqrt(V(0))`` for each value (> 0: the chain's step (13) holds for both).
    """

    xe0: str
    ye0: str
    theta_e0: str
    closed_form: float
    eq13_root: float
    closed_form_numpy: float
    eq13_root_numpy: float
    printed: str
    sig_digits: int
    closed_form_matches: bool
    eq13_matches: bool
    eq13_residual_of_closed_form: float
    alpha_inside_residual_of_closed_form: float
    margin_closed_form: float
    margin_eq13: float


@functools.cache
def sec4_kt() -> Sec4Kt:
    """Reproduce Sec. 4's ``k_t = 1.6203e-04`` from its initial pose and parameters (both formulas)."""
    S = kt_symbols()
    der = derive_kt()
    xe0, ye0, te0 = sec4_initial_errors()
    P = {k: sp.nsimplify(v) for k, v in SEC4_PARAMS.items()}
    subs = {S.xe0: xe0, S.ye0: ye0, S.theta_e0: te0, S.d: P["d"], S.eps: P["eps"], S.alpha: P["alpha"], S.mu: P["mu"]}
    cf = der.closed_form.subs(subs)
    r13 = der.root13.subs(subs)
    V0 = lyapunov0(S)
    me = P["mu"] * P["eps"]

    def num(e: sp.Expr) -> float:
        return float(sp.N(e, 30))

    res13 = (S.k * (2 * S.d * sp.sqrt(V0) + S.alpha) - S.mu * S.eps).subs(subs)
    resin = (2 * S.d * S.k * sp.sqrt(V0 + S.alpha) - S.mu * S.eps).subs(subs)
    margin = (me - 2 * S.d * S.k * sp.sqrt(V0)).subs(subs)
    mant = SEC4_PRINTED_KT.split("e")[0].replace("-", "").replace(".", "").lstrip("0")
    sig = len(mant)
    printed = float(SEC4_PRINTED_KT)
    cf_v, r13_v = num(cf), num(r13)
    fargs = (float(xe0), float(ye0), float(te0))
    return Sec4Kt(
        str(xe0),
        str(ye0),
        str(te0),
        cf_v,
        r13_v,
        gains.kt_closed_form(*fargs, **SEC4_PARAMS),
        gains.kt_from_bound(*fargs, **SEC4_PARAMS),
        SEC4_PRINTED_KT,
        sig,
        round_sig(cf_v, sig) == printed,
        round_sig(r13_v, sig) == printed,
        num(res13.subs(S.k, cf)),
        num(resin.subs(S.k, cf)),
        num(margin.subs(S.k, cf)),
        num(margin.subs(S.k, r13)),
    )


def random_kt_points(n: int, seed: int) -> np.ndarray:
    """Seeded random (x_e0, y_e0, theta_e0, d, eps, alpha, mu) rows inside the allowed ranges."""
    n = check_int("n", n, 1)
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [
            rng.uniform(-2, 2, n),
            rng.uniform(-2, 2, n),
            rng.uniform(-np.pi, np.pi, n),
            rng.uniform(0.1, 2, n),
            rng.uniform(0.01, 0.99, n),
            rng.uniform(0.05, 3, n),
            rng.uniform(0.01, 0.99, n),
        ]
    )
