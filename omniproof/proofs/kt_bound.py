"""z3 proofs of the k_t bound of Sec. 3.2: eq. (13) has exactly one root, and the closed form
(called eq. 14 here) keeps ``2 d k_t sqrt(V(0)) < mu eps``, the step of the chain that uses (13).

The symbolic derivation of both formulas is :mod:`omniproof.symbolic.kt_bound`; this module states the
same facts as z3 obligations over exact reals (:func:`omniproof.proofs.smt.prove`: hypotheses => conclusion,
re-checked by cvc5).  With ``a = x_e(0)^2 + y_e(0)^2``, ``b = theta_e(0)^2`` and
``V(0) = (a + b / k_t) / 2`` (eq. 10)::

    (13)   k_t (2 d sqrt(V(0)) + alpha) = mu eps
    (14)   2 d k_t sqrt(V(0) + alpha) = mu eps
"""

from __future__ import annotations

import z3

from .smt import ProofResult, prove

__all__ = ["eq13_uniqueness_proofs", "alpha_inside_guarantee_proof"]


def _z3_params() -> dict[str, z3.ArithRef]:
    names = ("a", "b", "d", "eps", "alpha", "mu")
    return {n: z3.Real(n) for n in names}


def _z3_param_assumptions(p: dict[str, z3.ArithRef]) -> list[z3.BoolRef]:
    return [
        p["a"] >= 0,
        p["b"] >= 0,
        p["d"] > 0,
        p["eps"] > 0,
        p["eps"] < 1,
        p["alpha"] > 0,
        p["mu"] > 0,
        p["mu"] < 1,
    ]


def eq13_uniqueness_proofs(timeout_ms: int = 20_000) -> tuple[ProofResult, ...]:
    """z3 lemmas: eq. (13) has exactly one root, it lies in ``(0, mu eps/alpha]``, and it solves the quadratic.

    With ``a = x_e(0)^2 + y_e(0)^2 >= 0``, ``b = theta_e(0)^2 >= 0`` and ``s = sqrt(V(0))`` given by
    ``s >= 0, 2 k s^2 = a k + b`` (eq. 10 times 2k):

    1. ``eq13-monotone``: with ``u_i = k_i s_i`` (``u_i >= 0``, ``2 u_i^2 = a k_i^2 + b k_i``),
       ``0 < k_1 < k_2`` implies ``2 d u_1 + alpha k_1 < 2 d u_2 + alpha k_2``: f is strictly increasing,
       so (13) has at most one root.
    2. ``eq13-u-is-ks``: ``u = k s`` satisfies ``2 u^2 = a k^2 + b k`` (the substitution used in 1).
    3. ``eq13-root-bound``: a root ``k > 0`` of (13) satisfies ``k <= mu eps/alpha``, and ``k < mu eps/alpha``
       when ``a + b > 0``.
    4. ``eq13-squaring``: for ``0 < k <= mu eps/alpha`` the quadratic ``(2d^2 a - alpha^2) k^2 +
       (2 d^2 b + 2 alpha mu eps) k - mu^2 eps^2 = 0`` implies (13) (the converse is the squaring itself).
    5. ``eq13-root-in-interval``: ``r = 2C/(B + t)``, ``t = sqrt(B^2 + 4AC)`` lies in ``(0, mu eps/alpha]`` and
       annuls the quadratic; with 4 it solves (13) (existence).

    Returns
    -------
    tuple of ProofResult
    """
    p = _z3_params()
    a, b, d, eps, alpha, mu = (p[n] for n in ("a", "b", "d", "eps", "alpha", "mu"))
    base = _z3_param_assumptions(p)
    me = mu * eps
    out = []
    k1, k2, u1, u2 = z3.Reals("k1 k2 u1 u2")
    hyps = [
        *base,
        k1 > 0,
        k2 > k1,
        u1 >= 0,
        u2 >= 0,
        2 * u1 * u1 == a * k1 * k1 + b * k1,
        2 * u2 * u2 == a * k2 * k2 + b * k2,
    ]
    out.append(
        prove(
            "eq13-monotone",
            hypotheses=hyps,
            conclusion=2 * d * u1 + alpha * k1 < 2 * d * u2 + alpha * k2,
            variables={**p, "k1": k1, "k2": k2, "u1": u1, "u2": u2},
            statement="0 < k1 < k2 => f(k1) < f(k2), f(k) = k (2 d sqrt(V(0)) + alpha)",
            timeout_ms=timeout_ms,
        )
    )
    k, s, u = z3.Reals("k s u")
    out.append(
        prove(
            "eq13-u-is-ks",
            hypotheses=[*base, k > 0, s >= 0, 2 * k * s * s == a * k + b, u == k * s],
            conclusion=2 * u * u == a * k * k + b * k,
            variables={**p, "k": k, "s": s},
            statement="u = k sqrt(V(0)) satisfies 2 u^2 = a k^2 + b k",
            timeout_ms=timeout_ms,
        )
    )
    eq13 = k * (2 * d * s + alpha) == me
    out.append(
        prove(
            "eq13-root-bound",
            hypotheses=[*base, k > 0, s >= 0, 2 * k * s * s == a * k + b, eq13],
            conclusion=z3.And(k <= me / alpha, z3.Implies(a + b > 0, k < me / alpha)),
            variables={**p, "k": k, "s": s},
            statement="root k > 0 of (13) => k <= mu eps/alpha, and k < mu eps/alpha when a + b > 0",
            timeout_ms=timeout_ms,
        )
    )
    A = 2 * d * d * a - alpha * alpha
    B = 2 * d * d * b + 2 * alpha * me
    C = me * me
    out.append(
        prove(
            "eq13-squaring",
            hypotheses=[*base, k > 0, k <= me / alpha, s >= 0, 2 * k * s * s == a * k + b, A * k * k + B * k - C == 0],
            conclusion=eq13,
            variables={**p, "k": k, "s": s},
            statement="0 < k <= mu eps/alpha and quadratic(k) = 0 => (13)",
            timeout_ms=timeout_ms,
        )
    )
    r, t = z3.Reals("r t")
    out.append(
        prove(
            "eq13-root-in-interval",
            hypotheses=[*base, t >= 0, t * t == B * B + 4 * A * C, r * (B + t) == 2 * C],
            conclusion=z3.And(r > 0, r <= me / alpha, A * r * r + B * r - C == 0),
            variables={**p, "r": r, "t": t},
            statement="r = 2C/(B + sqrt(B^2 + 4AC)) is in (0, mu eps/alpha] and annuls the quadratic",
            timeout_ms=timeout_ms,
        )
    )
    return tuple(out)


def alpha_inside_guarantee_proof(timeout_ms: int = 20_000) -> ProofResult:
    """z3: ``k_t = mu eps / (2 d sqrt(V(0) + alpha))`` with alpha > 0 implies ``2 d k_t sqrt(V(0)) < mu eps``.

    ``s = sqrt(V(0))``, ``w = sqrt(V(0) + alpha)`` are given by ``s, w >= 0``, ``s^2 = V0``, ``w^2 = V0 + alpha``
    with ``V0 >= 0``; the hypothesis is ``2 d k w = mu eps``.
    """
    p = _z3_params()
    d, eps, alpha, mu = (p[n] for n in ("d", "eps", "alpha", "mu"))
    k, s, w, V0 = z3.Reals("k s w V0")
    hyps = [
        *_z3_param_assumptions(p),
        k > 0,
        V0 >= 0,
        s >= 0,
        w >= 0,
        s * s == V0,
        w * w == V0 + alpha,
        2 * d * k * w == mu * eps,
    ]
    return prove(
        "eq14-guarantee",
        hypotheses=hyps,
        conclusion=2 * d * k * s < mu * eps,
        variables={"d": d, "eps": eps, "alpha": alpha, "mu": mu, "k": k, "V0": V0},
        statement="2 d k_t sqrt(V(0) + alpha) = mu eps, alpha > 0 => 2 d k_t sqrt(V(0)) < mu eps",
        timeout_ms=timeout_ms,
    )
