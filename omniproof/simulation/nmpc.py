"""Nonlinear MPC of the error model (7) under hard wheel limits, with casadi Opti and IPOPT (a baseline).

At each control sample the NMPC solves, for every robot, over ``N`` intervals (the first of length ``h``,
the control period, so that it models the hold exactly; the other ``N - 1`` of length ``delta``)::

    min  sum_{k<N} dt_k (e_k' Q e_k + (u_k - u_r,k)' R (u_k - u_r,k)) + e_N' P e_N
    s.t. e_0 = measured errors (eq. 6),
         e_{k+1} = RK4 step of eq. (7) over interval k with u_k held and the reference inputs
                   (v_xr, v_yr, omega_r) at its start, midpoint and end,
         -V_i <= a_i . u_k <= V_i  for every wheel i (two linear inequalities each: exact and smooth),

where ``u_r,k`` is the interval's mean reference input by Simpson's rule, ``(r_start + 4 r_mid + r_end)/6``
(about the held input that keeps zero error).  Multiple shooting: the
errors ``e_k`` are decision variables tied by the RK4 constraints.  The solver is IPOPT through
``casadi.Opti`` (``expand=True``, ``print_time=False``, ``ipopt.print_level=0``, ``ipopt.sb='yes'``),
compiled once into a ``casadi.Function`` whose inputs are the parameters and the initial guess; every
solve is warm-started from the previous solution shifted by one interval (primal variables only).

Defaults (:data:`DEFAULTS`): ``N = 20`` intervals, ``delta = max(h, 0.05 s)`` (a lookahead of
``h + 19 delta``, about 1 s at ``h <= 50 ms``), re-solved every control period ``h`` and the first input
held over ``h``;
``Q = diag(1, 1, 1)``, ``R = diag(0.01, 0.01, 0.01)``, ``P = diag(10, 10, 10)``.

IPOPT meets the wheel inequalities to its tolerance, not exactly; the first input is divided by
``max(1, max_i |a_i . u| / V_i)`` before it is sent (the largest such correction is recorded as
``max_overshoot``).  A solve that does not end in ``Solve_Succeeded`` or ``Solved_To_Acceptable_Level`` is a
failure: it is recorded (time, robot, IPOPT status, seconds, fallback) and the robot gets instead the
next input of its previous successful plan (``"previous plan"``) or, with none, the reference inputs
scaled into the limit (``"reference inputs"``).

casadi is imported when an :class:`NMPCLaw` is built, not with :mod:`omniproof`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..model.baselines import LawOutput, WheelLimit, scale_wheels
from ..model.references import SinusoidReference
from ..util.validate import check_finite_array, check_int, check_positive

__all__ = ["NMPCLaw", "NMPCFailure", "NMPCSettings", "DEFAULTS", "build_solver"]


@dataclass(frozen=True)
class NMPCSettings:
    """Horizon, prediction step and weights of the NMPC (see the module docstring).

    ``step=None`` means ``delta = max(h, min_step)``; ``ipopt`` holds extra IPOPT options as
    ``(name, value)`` pairs (none by default; the tests use ``max_iter`` to force failures).
    """

    horizon: int = 20
    step: float | None = None
    min_step: float = 0.05
    Q: tuple[float, float, float] = (1.0, 1.0, 1.0)
    R: tuple[float, float, float] = (0.01, 0.01, 0.01)
    P: tuple[float, float, float] = (10.0, 10.0, 10.0)
    ipopt: tuple[tuple[str, Any], ...] = ()

    def delta(self, h: float) -> float:
        """Prediction step after the first interval, for control period ``h``."""
        return float(self.step) if self.step is not None else max(float(h), self.min_step)

    def intervals(self, h: float) -> np.ndarray:
        """Interval lengths ``(h, delta, ..., delta)``, shape ``(N,)``."""
        return np.array([float(h)] + [self.delta(h)] * (self.horizon - 1))

    def describe(self, h: float) -> str:
        """One line: horizon, steps, lookahead and weights."""
        d = self.delta(h)
        look = float(self.intervals(h).sum())
        return (
            f"NMPC: N = {self.horizon} intervals (the first {h * 1e3:g} ms, then {d * 1e3:g} ms; {look:.2f} s "
            f"lookahead), re-solved every {h * 1e3:g} ms; Q = diag{self.Q}, R = diag{self.R}, P = diag{self.P}; "
            "multiple shooting, RK4, IPOPT, hard wheel limits |A u| <= V, warm start"
        )

    def to_dict(self, h: float) -> dict[str, Any]:
        """JSON-ready settings at control period ``h``."""
        return {
            "horizon": self.horizon,
            "first_step": h,
            "step": self.delta(h),
            "period": h,
            "Q": list(self.Q),
            "R": list(self.R),
            "P": list(self.P),
        }


DEFAULTS = NMPCSettings()


@dataclass(frozen=True)
class NMPCFailure:
    """One failed solve: sample time, robot, IPOPT status, solve seconds and what was applied instead."""

    t: float
    robot: int
    status: str
    seconds: float
    fallback: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return dict(self.__dict__)


_OK = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def build_solver(n_wheels: int, settings: NMPCSettings = DEFAULTS):
    """The NMPC as a ``casadi.Function`` ``(e0, ref, A, V, dts, X0, U0) -> (u0, X, U)``.

    ``ref`` holds the reference inputs at the start, midpoint and end of each interval, shape
    ``(3, 2N + 1)``; ``A`` is ``n x 3``, ``V`` has ``n`` entries; ``dts`` the ``N`` interval lengths;
    ``X0``, ``U0`` the initial guess ``(3, N + 1)``, ``(3, N)``.
    """
    import casadi as ca

    N = check_int("horizon", settings.horizon, 1)
    opti = ca.Opti()
    X = opti.variable(3, N + 1)
    U = opti.variable(3, N)
    e0 = opti.parameter(3)
    ref = opti.parameter(3, 2 * N + 1)
    A = opti.parameter(n_wheels, 3)
    Vl = opti.parameter(n_wheels)
    dts = opti.parameter(N)

    def f(e, u, r):  # eq. (7)
        c, s = ca.cos(e[2]), ca.sin(e[2])
        return ca.vertcat(
            r[0] * c - r[1] * s + u[2] * e[1] - u[0],
            r[0] * s + r[1] * c - u[2] * e[0] - u[1],
            r[2] - u[2],
        )

    Q, R, P = (ca.diag(ca.DM(list(w))) for w in (settings.Q, settings.R, settings.P))
    J = 0
    opti.subject_to(X[:, 0] == e0)
    for k in range(N):
        x, u, dl = X[:, k], U[:, k], dts[k]
        r0, r1, r2 = ref[:, 2 * k], ref[:, 2 * k + 1], ref[:, 2 * k + 2]
        k1 = f(x, u, r0)
        k2 = f(x + dl / 2 * k1, u, r1)
        k3 = f(x + dl / 2 * k2, u, r1)
        k4 = f(x + dl * k3, u, r2)
        opti.subject_to(X[:, k + 1] == x + dl / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
        opti.subject_to(opti.bounded(-Vl, ca.mtimes(A, u), Vl))
        du = u - (r0 + 4 * r1 + r2) / 6  # deviation from the interval's mean reference input (Simpson)
        J += dl * (ca.mtimes([x.T, Q, x]) + ca.mtimes([du.T, R, du]))
    J += ca.mtimes([X[:, N].T, P, X[:, N]])
    opti.minimize(J)
    ipopt = {"print_level": 0, "sb": "yes", **dict(settings.ipopt)}
    opti.solver("ipopt", {"print_time": False, "error_on_fail": False, "expand": True}, ipopt)
    return opti.to_function("omniproof_nmpc", [e0, ref, A, Vl, dts, X, U], [U[:, 0], X, U])


class NMPCLaw:
    """The NMPC as a law for :func:`omniproof.simulation.sampled.simulate_sampled` (one solve per robot and sample).

    Parameters
    ----------
    reference : SinusoidReference
        The robots' references (``N`` or one shared): the NMPC previews them over its horizon.
    limit : WheelLimit
        The wheel limit (hard constraints).
    period : float
        The control period ``h`` at which it is called (fixes ``delta``, see :class:`NMPCSettings`).
    settings : NMPCSettings
        Horizon and weights.

    Attributes
    ----------
    failures : list of NMPCFailure
    solve_seconds : list of float
        Wall time of every solve (the casadi Function call, IPOPT included).
    max_overshoot : float
        Largest ``max_i |a_i . u| / V_i - 1`` of a solved first input before it was scaled into the limit.
    """

    name = "nmpc"

    def __init__(
        self, reference: SinusoidReference, limit: WheelLimit, *, period: float, settings: NMPCSettings = DEFAULTS
    ) -> None:
        if not isinstance(reference, SinusoidReference):
            raise ValueError(f"reference must be a SinusoidReference; got {type(reference).__name__}")
        if not isinstance(limit, WheelLimit):
            raise ValueError(f"limit must be a WheelLimit; got {type(limit).__name__}")
        self.reference = reference
        self.limit = limit
        self.h = check_positive("period", period)
        self.settings = settings
        self.delta = settings.delta(self.h)
        self.params = settings.to_dict(self.h)
        self._F = build_solver(limit.n_wheels, settings)
        self._N = settings.horizon
        self._dts = settings.intervals(self.h)
        ends = np.concatenate([[0.0], np.cumsum(self._dts)])
        mids = ends[:-1] + 0.5 * self._dts
        self._offsets = np.empty(2 * self._N + 1)
        self._offsets[0::2], self._offsets[1::2] = ends, mids
        self._plans: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self.failures: list[NMPCFailure] = []
        self.solve_seconds: list[float] = []
        self.max_overshoot = 0.0

    def _guess(self, j: int, e0: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        plan = self._plans.get(j)
        if plan is None:
            return np.repeat(e0[:, None], self._N + 1, axis=1), ref[:, 0 : 2 * self._N : 2].copy()
        X, U = plan  # shifted by one interval: the old X[:, 1] is the prediction of the new e0
        Xs = np.concatenate([X[:, 1:], X[:, -1:]], axis=1)
        Us = np.concatenate([U[:, 1:], U[:, -1:]], axis=1)
        Xs[:, 0] = e0
        return Xs, Us

    def __call__(self, t, xe, ye, te, vxr, vyr, wr) -> LawOutput:
        xe, ye, te = (check_finite_array(k, v) for k, v in (("xe", xe), ("ye", ye), ("theta_e", te)))
        n = xe.size
        r = self.reference.evaluate(t + self._offsets)  # fields (2N + 1, N_ref)
        refs = np.stack([r.v_xr, r.v_yr, r.omega_r])  # (3, 2N + 1, N_ref)
        u = np.empty((3, n))
        for j in range(n):
            jr = j if refs.shape[2] > 1 else 0
            jl = j if self.limit.n_robots > 1 else 0
            ref = refs[:, :, jr]
            e0 = np.array([xe[j], ye[j], te[j]])
            X0, U0 = self._guess(j, e0, ref)
            A = self.limit.matrix[jl]
            V = self.limit.limits[jl]
            t0 = time.perf_counter()
            u0, X, U = self._F(e0, ref, A, V, self._dts, X0, U0)
            sec = time.perf_counter() - t0
            self.solve_seconds.append(sec)
            status = str(self._F.stats().get("return_status", "unknown"))
            if status in _OK:
                u0 = np.asarray(u0, dtype=float).ravel()
                self._plans[j] = (np.asarray(X, dtype=float), np.asarray(U, dtype=float))
            else:
                plan = self._plans.get(j)
                if plan is not None:
                    u0, fallback = plan[1][:, 1].copy(), "previous plan"
                    self._plans[j] = (X0, U0)  # the shifted plan, for the next fallback or warm start
                else:
                    u0, fallback = ref[:, 0].copy(), "reference inputs"
                self.failures.append(NMPCFailure(float(t), j, status, sec, fallback))
            load = float(np.max(np.abs(A @ u0) / V))
            if load > 1.0:
                self.max_overshoot = max(self.max_overshoot, load - 1.0)
                u0 = u0 / load
            u[:, j] = u0
        out = scale_wheels(u, self.limit)  # a no-op after the scaling above; gives the wheel speeds
        return LawOutput(u, out.wheels, out.twist, out.residual)

    def solve_time_percentiles(self) -> dict[str, float | None]:
        """Median and 95th percentile of the solve times (s); None before any solve."""
        if not self.solve_seconds:
            return {"solve_median": None, "solve_p95": None}
        a = np.asarray(self.solve_seconds)
        return {"solve_median": float(np.median(a)), "solve_p95": float(np.percentile(a, 95))}
