"""How far apart are the roots of eq. (13) and of the equation the closed form solves (eq. 14)?

With ``V(0) = (x_e(0)^2 + y_e(0)^2 + theta_e(0)^2 / k_t) / 2`` (eq. 10)::

    (13)      r13(k) = k (2 d sqrt(V(0)) + alpha) - mu eps = 0
    (eq. 14)  r14(k) = 2 d k sqrt(V(0) + alpha) - mu eps   = 0

:func:`kt_root_gap` evaluates both residuals on a linear grid of k_t around the two roots for the data of
Sec. 4 (roots 1.5702e-04 and 1.6203e-04, 3.2 % apart), and the relative gap ``(k14 - k13) / k13`` of
the roots as alpha varies (the other parameters and the initial errors as in Sec. 4): at ``alpha -> 0``
both equations are ``k = mu eps / (2 d sqrt(V(0)))`` and the gap closes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..model import gains
from ..model.paper import SEC4, sec4_initial_errors
from ..util.markdown import Tabular, md_table
from ..util.validate import check_int, check_open_interval

__all__ = ["KtRootGap", "kt_root_gap", "TABLE_ALPHAS"]

#: The alphas of :meth:`KtRootGap.table`.
TABLE_ALPHAS = (0.01, 0.1, 1.0, 10.0, 100.0)


def _roots(e0: tuple[float, float, float], params: dict[str, float], alpha: float) -> tuple[float, float]:
    p = dict(params, alpha=float(alpha))
    return gains.kt_from_bound(*e0, **p), gains.kt_closed_form(*e0, **p)


@dataclass(frozen=True, repr=False)
class KtRootGap(Tabular):
    """Both k_t equations on Sec. 4's data: residuals near the roots, and the roots' gap against alpha.

    Attributes
    ----------
    ks : numpy.ndarray
        Linear grid of k_t around both roots.
    residual13, residual14 : numpy.ndarray
        ``r13(k)`` and ``r14(k)`` on ``ks`` (see the module docstring).
    root13, root14 : float
        The roots at Sec. 4's alpha: eq. (13) (:func:`omniproof.model.gains.kt_from_bound`) and the closed
        form (:func:`omniproof.model.gains.kt_closed_form`).
    alphas, roots13, roots14 : numpy.ndarray
        The alpha sweep and both roots at each alpha.
    alpha : float
        Sec. 4's alpha (1).
    initial_errors : tuple of float
        ``(x_e(0), y_e(0), theta_e(0))`` of Sec. 4.
    """

    ks: np.ndarray
    residual13: np.ndarray
    residual14: np.ndarray
    root13: float
    root14: float
    alphas: np.ndarray
    roots13: np.ndarray
    roots14: np.ndarray
    alpha: float
    initial_errors: tuple[float, float, float]

    @property
    def relative_gap(self) -> float:
        """``(k14 - k13) / k13`` at Sec. 4's alpha."""
        return (self.root14 - self.root13) / self.root13

    @property
    def relative_gaps(self) -> np.ndarray:
        """``(k14 - k13) / k13`` at each alpha of the sweep."""
        return (self.roots14 - self.roots13) / self.roots13

    def table_rows(self) -> list[tuple[float, float, float, float]]:
        """``(alpha, k13, k14, gap in %)`` at :data:`TABLE_ALPHAS` (computed, not read off the sweep)."""
        params = {k: v for k, v in SEC4.kt_params.items() if k != "alpha"}
        rows = []
        for a in TABLE_ALPHAS:
            k13, k14 = _roots(self.initial_errors, params, a)
            rows.append((a, k13, k14, 100.0 * (k14 - k13) / k13))
        return rows

    def table(self) -> str:
        """Plain text: the roots at Sec. 4 and at a few alphas, with the gap in percent."""
        lines = [
            f"Sec. 4 (alpha = {self.alpha:g}): k_t by (13) {self.root13:.5e}, by the closed form {self.root14:.5e}; "
            f"gap {100 * self.relative_gap:.2f} %",
            f"{'alpha':>7}  {'k_t (13)':>11}  {'k_t (eq. 14)':>12}  {'gap [%]':>7}",
        ]
        lines += [f"{a:>7g}  {k13:>11.5e}  {k14:>12.5e}  {g:>7.2f}" for a, k13, k14, g in self.table_rows()]
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown table of the roots and their gap at a few alphas (Sec. 4's row in bold)."""
        rows = []
        for a, k13, k14, g in self.table_rows():
            cells = [f"{a:g}", f"{k13:.5e}", f"{k14:.5e}", f"{g:.2f} %"]
            rows.append([f"**{c}**" for c in cells] if a == self.alpha else cells)
        return md_table(["alpha", "k_t by (13)", "k_t by the closed form (eq. 14)", "(k14 - k13)/k13"], rows)


def kt_root_gap(
    *, n: int = 401, margin: float = 0.1, alphas: Sequence[float] | None = None, n_alpha: int = 81
) -> KtRootGap:
    """Evaluate both k_t equations on Sec. 4's data (see the module docstring).

    Parameters
    ----------
    n : int
        Points of the linear k_t grid, from ``(1 - margin) k13`` to ``(1 + margin) k14``.
    margin : float
        Relative margin of that grid around the two roots, ``0 < margin < 1``.
    alphas : sequence of float, optional
        The alpha sweep; default ``n_alpha`` log-spaced values in ``[1e-2, 1e2]``.
    n_alpha : int
        Size of the default sweep.
    """
    n = check_int("n", n, 2)
    margin = check_open_interval("margin", margin, 0.0, 1.0)
    e0 = tuple(float(v) for v in sec4_initial_errors())
    params = {k: v for k, v in SEC4.kt_params.items() if k != "alpha"}
    alpha = float(SEC4.kt_params["alpha"])
    k13, k14 = _roots(e0, params, alpha)
    lo, hi = min(k13, k14) * (1 - margin), max(k13, k14) * (1 + margin)
    ks = np.linspace(lo, hi, n)
    full = dict(params, alpha=alpha)
    r13 = np.array([gains.eq13_residual(k, *e0, **full) for k in ks])
    r14 = np.array([gains.alpha_inside_residual(k, *e0, **full) for k in ks])
    a = np.geomspace(1e-2, 1e2, check_int("n_alpha", n_alpha, 2)) if alphas is None else np.asarray(alphas, float)
    if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise ValueError(f"alphas must be a non-empty sequence of finite values > 0; got {alphas!r}")
    both = np.array([_roots(e0, params, x) for x in a])
    return KtRootGap(ks, r13, r14, k13, k14, a, both[:, 0], both[:, 1], alpha, e0)
