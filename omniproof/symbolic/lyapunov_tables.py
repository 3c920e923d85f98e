"""Sec. 3.1 for readers: the conditions of the Lyapunov argument (eq. 9, 10) as a table tied to the paper's
words, and the decaying-gain example that "positive time-varying" gains are not enough.

:func:`condition_table` joins :data:`omniproof.symbolic.lyapunov.CONDITIONS` (each stated, with the paper's
words, or implicit) with :func:`omniproof.symbolic.lyapunov.check_conditions` (whether the stated
assumptions guarantee it for constant and for positive time-varying gains).

:func:`decaying_gain_demo` integrates eq. (7) under the law (9) with ``k_x(t) = exp(-t)`` and with
``k_x = 1`` (stationary reference, ``y_e = theta_e = 0``): the exact solution of the first is
``x_e(t) = x_e(0) exp(-(1 - e^{-t})) -> x_e(0)/e``, so V decreases forever while the error stays away from 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.error_model import ErrorTrajectory
from ..util.markdown import Tabular, md_table
from .lyapunov import CONDITIONS, ConditionCheck, check_conditions, decaying_gain, simulate_eq9

__all__ = ["ConditionRow", "ConditionTable", "condition_table", "DecayingGainDemo", "decaying_gain_demo"]


@dataclass(frozen=True)
class ConditionRow:
    """One condition of the argument: its text, the paper's words (or "" when implicit), and the check."""

    id: str
    text: str
    needed_for: str
    quote: str
    check: ConditionCheck


@dataclass(frozen=True, repr=False)
class ConditionTable(Tabular):
    """The conditions of the Sec. 3.1 argument with what the stated assumptions guarantee."""

    rows: tuple[ConditionRow, ...]

    @property
    def missing_for_time_varying(self) -> tuple[str, ...]:
        """Ids of the conditions that positive time-varying gains do not guarantee."""
        return tuple(r.id for r in self.rows if not r.check.time_varying_gains)

    @property
    def missing_for_constant(self) -> tuple[str, ...]:
        """Ids of the conditions that positive constant gains do not guarantee (none, by the checks)."""
        return tuple(r.id for r in self.rows if not r.check.constant_gains)

    def table(self) -> str:
        """Plain text: id, stated or implicit, guaranteed for constant / time-varying gains."""
        w = max(len(r.id) for r in self.rows)
        lines = [f"{'condition':<{w}}  {'paper':<8}  {'constant':<8}  time-varying"]
        for r in self.rows:
            paper = "stated" if r.check.stated else "implicit"
            lines.append(f"{r.id:<{w}}  {paper:<8}  {r.check.constant_gains!s:<8}  {r.check.time_varying_gains}")
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown: condition, the paper's words (or "implicit"), what uses it, and both guarantees."""
        head = ["condition", "the paper says", "needed for", "constant gains", "positive time-varying gains"]
        rows = [
            [r.text, f'"{r.quote}"' if r.check.stated else "*implicit*", r.needed_for, r.check.constant_gains,
             r.check.time_varying_gains]
            for r in self.rows
        ]  # fmt: skip
        return md_table(head, rows)


def condition_table() -> ConditionTable:
    """:data:`CONDITIONS` joined with :func:`check_conditions`, in the order of :data:`CONDITIONS`."""
    checks = {c.id: c for c in check_conditions()}
    return ConditionTable(tuple(ConditionRow(c.id, c.text, c.needed_for, c.quote, checks[c.id]) for c in CONDITIONS))


@dataclass(frozen=True)
class DecayingGainDemo:
    """Law (9) with ``k_x(t) = exp(-t)`` and with ``k_x = 1`` (``k_y = k_theta = k_t = 1``), stationary reference.

    Attributes
    ----------
    decaying, constant : ErrorTrajectory
        RK4 runs of eq. (7) under (9) from ``(x_e(0), 0, 0)``.
    xe0, T, dt : float
        Initial error, horizon and RK4 step.
    """

    decaying: ErrorTrajectory
    constant: ErrorTrajectory
    xe0: float
    T: float
    dt: float

    @property
    def limit(self) -> float:
        """``x_e(0)/e``, the limit of the exact solution with ``k_x = exp(-t)``."""
        return self.xe0 / math.e

    @property
    def exact_decaying_T(self) -> float:
        """The exact ``x_e(T) = x_e(0) exp(-(1 - e^{-T}))`` with ``k_x = exp(-t)``."""
        return self.xe0 * math.exp(-(1.0 - math.exp(-self.T)))

    @property
    def xe_T(self) -> tuple[float, float]:
        """RK4 ``x_e(T)`` with the decaying and with the constant gain."""
        return float(self.decaying.x_e[-1, 0]), float(self.constant.x_e[-1, 0])

    @property
    def lyapunov_ratio(self) -> tuple[float, float]:
        """``V(T)/V(0)`` of eq. (10) (here ``x_e(T)^2 / x_e(0)^2``) with the decaying and the constant gain."""
        a, b = self.xe_T
        return (a / self.xe0) ** 2, (b / self.xe0) ** 2

    @property
    def lyapunov_decreasing(self) -> bool:
        """V decreases at every step of the decaying-gain run."""
        return bool(np.all(np.diff(self.decaying.x_e[:, 0] ** 2) < 0))

    def table(self) -> str:
        """Plain text: gain, x_e(T), V(T)/V(0) (rounded), and the limit x_e(0)/e."""
        (a, b), (ra, rb) = self.xe_T, self.lyapunov_ratio
        return "\n".join(
            [
                f"law (9), stationary reference, x_e(0) = {self.xe0:g}, RK4 dt = {self.dt:g} s, T = {self.T:g} s",
                "gain            x_e(T)    V(T)/V(0)",
                f"k_x = exp(-t)   {a:.4f}    {ra:.4f}",
                f"k_x = 1         {b:.2g}   {rb:.2g}",
                f"x_e(0)/e = {self.limit:.4f}; exact x_e(T) with exp(-t): {self.exact_decaying_T:.4f}; "
                f"V decreasing at every step: {self.lyapunov_decreasing}",
            ]
        )

    def __repr__(self) -> str:
        return self.table()


def decaying_gain_demo(xe0: float = 0.5, *, T: float = 10.0, dt: float = 0.01) -> DecayingGainDemo:
    """Run law (9) with ``k_x = exp(-t)`` and with ``k_x = 1`` from ``(x_e(0), 0, 0)`` (RK4, ``simulate_eq9``)."""
    from ..util.validate import check_positive

    xe0 = check_positive("xe0", xe0)
    kw = dict(ky=1.0, k_theta=1.0, kt=1.0, t_end=T, dt=dt)
    dec = simulate_eq9(np.array([xe0]), 0.0, 0.0, kx=decaying_gain, **kw)
    const = simulate_eq9(np.array([xe0]), 0.0, 0.0, kx=1.0, **kw)
    return DecayingGainDemo(dec, const, float(xe0), float(T), float(dt))
