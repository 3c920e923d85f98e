"""The gain k_t: the bound of eq. (13), its closed form (the unnumbered formula after (13), called
eq. 14 here), and the Lyapunov value V(0) of eq. (10) they use.

Eq. (13) as printed::

    k_t = mu eps / (2 d sqrt(V(0)) + alpha),   alpha > 0, 0 < mu < 1,
    V(0) = (x_e(0)^2 + y_e(0)^2 + theta_e(0)^2 / k_t) / 2         (eq. 10 at t = 0)

is implicit in k_t.  Squaring gives ``(2 d^2 a - alpha^2) k^2 + (2 d^2 b + 2 alpha mu eps) k - mu^2 eps^2 = 0``
with ``a = x_e(0)^2 + y_e(0)^2``, ``b = theta_e(0)^2``; its root in ``(0, mu eps / alpha)`` is the unique
solution.  The closed form (eq. 14) as printed::

    k_t = (-b d + sqrt(b^2 d^2 + 2 (a + 2 alpha) mu^2 eps^2)) / (2 (a + 2 alpha) d)

solves instead ``k_t = mu eps / (2 d sqrt(V(0) + alpha))`` (claim ``eq14``).
"""

from __future__ import annotations

import math

import numpy as np

from ..util.validate import check_arrays, check_open_interval, check_positive

__all__ = [
    "lyapunov",
    "kt_closed_form",
    "kt_from_bound",
    "kt_alpha_inside",
    "eq13_residual",
    "alpha_inside_residual",
    "validate_kt_params",
]


def lyapunov(xe: np.ndarray, ye: np.ndarray, theta_e: np.ndarray, *, kt: float) -> np.ndarray:
    """Lyapunov function of eq. (10): ``V = (x_e^2 + y_e^2 + theta_e^2 / k_t) / 2``."""
    kt = check_positive("kt", kt)
    xe, ye, te = check_arrays(xe=xe, ye=ye, theta_e=theta_e)
    return 0.5 * (xe * xe + ye * ye + te * te / kt)


def _positive_root(A: float, B: float, C: float) -> float:
    """Positive root of ``A k^2 + B k - C = 0`` (``B > 0``, ``C > 0``) without cancellation.

    ``(-B + sqrt(B^2 + 4AC)) / (2A) == 2C / (B + sqrt(B^2 + 4AC))``; the right form also holds for ``A <= 0``.
    """
    return 2.0 * C / (B + math.sqrt(B * B + 4.0 * A * C))


def validate_kt_params(
    xe0: float, ye0: float, theta_e0: float, d: float, eps: float, alpha: float, mu: float
) -> tuple[float, ...]:
    """Validate the arguments of the k_t formulas (eq. 13, 14); return them as floats.

    Raises
    ------
    ValueError
        Naming the parameter, its value and the allowed range: x_e0, y_e0, theta_e0 finite; d > 0;
        0 < eps < 1; alpha > 0; 0 < mu < 1 (the conditions stated with eq. 5 and eq. 13).
    """
    vals = []
    for name, v in (("xe0", xe0), ("ye0", ye0), ("theta_e0", theta_e0)):
        try:
            f = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a real number; got {v!r}") from None
        if not math.isfinite(f):
            raise ValueError(f"{name} must be finite (allowed range: -inf < {name} < inf); got {v!r}")
        vals.append(f)
    vals.append(check_positive("d", d))
    vals.append(check_open_interval("eps", eps, 0.0, 1.0))
    vals.append(check_positive("alpha", alpha))
    vals.append(check_open_interval("mu", mu, 0.0, 1.0))
    return tuple(vals)


def kt_closed_form(xe0: float, ye0: float, theta_e0: float, *, d: float, eps: float, alpha: float, mu: float) -> float:
    """k_t by the closed form printed after eq. (13) (eq. 14 here).

    ``k_t = (-theta_e0^2 d + sqrt(theta_e0^4 d^2 + 2 (x_e0^2 + y_e0^2 + 2 alpha) mu^2 eps^2))
    / (2 (x_e0^2 + y_e0^2 + 2 alpha) d)``, evaluated in a cancellation-free form.
    Paper Sec. 4: 1.6203e-04 at x_e0 = 0.5, y_e0 = -0.2, theta_e0 = pi/4, d = 0.7, eps = 0.01,
    alpha = 1, mu = 0.99.
    """
    xe0, ye0, te0, d, eps, alpha, mu = validate_kt_params(xe0, ye0, theta_e0, d, eps, alpha, mu)
    A = (xe0 * xe0 + ye0 * ye0 + 2.0 * alpha) * d
    B = te0 * te0 * d
    C = (mu * eps) ** 2 / (2.0 * d)
    return _positive_root(A, B, C)


def kt_from_bound(xe0: float, ye0: float, theta_e0: float, *, d: float, eps: float, alpha: float, mu: float) -> float:
    """k_t solving eq. (13) as printed, ``k_t (2 d sqrt(V(0)) + alpha) = mu eps`` with V(0) of eq. (10).

    The left side is strictly increasing in k_t > 0 (from 0 to infinity), so the solution is unique;
    it is the root of ``(2 d^2 a - alpha^2) k^2 + (2 d^2 b + 2 alpha mu eps) k - mu^2 eps^2 = 0`` that lies in
    ``(0, mu eps / alpha)``.
    """
    xe0, ye0, te0, d, eps, alpha, mu = validate_kt_params(xe0, ye0, theta_e0, d, eps, alpha, mu)
    a, b, me = xe0 * xe0 + ye0 * ye0, te0 * te0, mu * eps
    A = 2.0 * d * d * a - alpha * alpha
    B = 2.0 * d * d * b + 2.0 * alpha * me
    C = me * me
    return _positive_root(A, B, C)


def kt_alpha_inside(xe0: float, ye0: float, theta_e0: float, *, d: float, eps: float, alpha: float, mu: float) -> float:
    """k_t solving ``k_t = mu eps / (2 d sqrt(V(0) + alpha))``: the equation the closed form solves.

    Equal to :func:`kt_closed_form` (claim ``eq14``); solved here by the same quadratic, written from
    this equation, as an independent route.
    """
    xe0, ye0, te0, d, eps, alpha, mu = validate_kt_params(xe0, ye0, theta_e0, d, eps, alpha, mu)
    # 4 d^2 k^2 ((a + b/k)/2 + alpha) = (mu eps)^2  <=>  2 d^2 (a + 2 alpha) k^2 + 2 d^2 b k - (mu eps)^2 = 0
    a, b, me = xe0 * xe0 + ye0 * ye0, te0 * te0, mu * eps
    A = 2.0 * d * d * (a + 2.0 * alpha)
    B = 2.0 * d * d * b
    C = me * me
    return _positive_root(A, B, C)


def eq13_residual(
    kt: float, xe0: float, ye0: float, theta_e0: float, *, d: float, eps: float, alpha: float, mu: float
) -> float:
    """Residual of eq. (13) as printed: ``k_t (2 d sqrt(V(0)) + alpha) - mu eps``, V(0) by eq. (10).

    Zero exactly when ``kt`` solves eq. (13); :func:`kt_from_bound` returns that root.
    """
    kt = check_positive("kt", kt)
    xe0, ye0, te0, d, eps, alpha, mu = validate_kt_params(xe0, ye0, theta_e0, d, eps, alpha, mu)
    V0 = 0.5 * (xe0 * xe0 + ye0 * ye0 + te0 * te0 / kt)
    return kt * (2.0 * d * math.sqrt(V0) + alpha) - mu * eps


def alpha_inside_residual(
    kt: float, xe0: float, ye0: float, theta_e0: float, *, d: float, eps: float, alpha: float, mu: float
) -> float:
    """Residual of ``k_t = mu eps / (2 d sqrt(V(0) + alpha))``: ``2 d k_t sqrt(V(0) + alpha) - mu eps``.

    Zero exactly when ``kt`` solves the equation the closed form (eq. 14) solves (claim ``eq14``).
    """
    kt = check_positive("kt", kt)
    xe0, ye0, te0, d, eps, alpha, mu = validate_kt_params(xe0, ye0, theta_e0, d, eps, alpha, mu)
    V0 = 0.5 * (xe0 * xe0 + ye0 * ye0 + te0 * te0 / kt)
    return 2.0 * d * kt * math.sqrt(V0 + alpha) - mu * eps
