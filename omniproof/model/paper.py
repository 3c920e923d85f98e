"""The paper's Sec. 4 set-up in one place: parameters, reference path, initial pose, printed k_t.

Sec. 4: ``x_r = 0.75 sin(2 pi t / 45)``, ``y_r = sin(4 pi t / 45)``, ``theta_r = pi cos(pi t / 16) / 4``,
initial pose ``(x(0), y(0), theta(0)) = (-0.5 m, 0.2 m, 0)``, ``V = 2 m/s``, ``d = 0.7 m``,
``eps = 0.01``, ``alpha = 1``, ``mu = 0.99``; "Thus k_t = 1.6203e-04".  The horizon (60 s) is ours:
the paper does not state it.  The numeric reference is :func:`omniproof.model.references.sec4_reference`.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .kinematics import rotation

__all__ = ["Sec4Setup", "SEC4", "sec4_reference_sympy", "sec4_initial_errors"]


@dataclass(frozen=True)
class Sec4Setup:
    """The parameters of Sec. 4 (plus the horizon ``T``, which the paper does not state)."""

    V: float = 2.0
    d: float = 0.7
    eps: float = 0.01
    alpha: float = 1.0
    mu: float = 0.99
    pose0: tuple[float, float, float] = (-0.5, 0.2, 0.0)
    T: float = 60.0
    kt_printed: str = "1.6203e-04"

    @property
    def kt_params(self) -> dict[str, float]:
        """``d``, ``eps``, ``alpha``, ``mu``: the keyword arguments of the k_t formulas."""
        return {"d": self.d, "eps": self.eps, "alpha": self.alpha, "mu": self.mu}


SEC4 = Sec4Setup()


def sec4_reference_sympy(t: sp.Symbol) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The Sec. 4 reference path ``(x_r, y_r, theta_r)`` as sympy expressions of ``t`` (exact)."""
    return (
        sp.Rational(3, 4) * sp.sin(2 * sp.pi * t / 45),
        sp.sin(4 * sp.pi * t / 45),
        sp.pi * sp.cos(sp.pi * t / 16) / 4,
    )


def sec4_initial_errors() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Exact ``(x_e(0), y_e(0), theta_e(0))`` of Sec. 4 by eq. (6): ``(1/2, -1/5, pi/4)``.

    Reference at t = 0: ``(0, 0, pi/4)``; pose ``(-1/2, 1/5, 0)``;
    ``(x_e, y_e, theta_e) = R(theta)^T (x_r - x, y_r - y, theta_r - theta)``.
    """
    t = sp.Symbol("t", real=True)
    x, y, th = (sp.nsimplify(v) for v in SEC4.pose0)
    ref = sec4_reference_sympy(t)
    diff = sp.Matrix([ref[0] - x, ref[1] - y, ref[2] - th]).subs(t, 0)
    return tuple(sp.simplify(v) for v in rotation(th).T * diff)
