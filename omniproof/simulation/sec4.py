"""``omniproof reproduce``: the simulation of Sec. 4 (Figs. 3-4) with the law of eq. (15).

Setup as printed: reference ``x_r = 0.75 sin(2 pi t/45)``, ``y_r = sin(4 pi t/45)``,
``theta_r = pi cos(pi t/16)/4``; initial pose ``(-0.5, 0.2, 0)``; ``V = 2``, ``d = 0.7``, ``eps = 0.01``,
``alpha = 1``, ``mu = 0.99``; k_t by the closed form (eq. 14), 1.6203e-04.  The paper does not say
which eta it used nor the horizon or the integrator: omniproof's default is eta = tanh, a 60 s
horizon, fixed-step RK4 with dt = 2e-3 s (1e-2 s in fast mode; :func:`omniproof.simulation.casadi_ref.accuracy_study`
measures what the step costs).  :func:`eta_sensitivity` shows how the results depend on eta.
The runs use the fast kernel (:func:`omniproof.simulation.engine.simulate`, the same closed loop and
statistics as the numpy simulator to rounding).

Options: ``--out DIR`` (figures, default ``omniproof-sec4``), ``--json``, ``--eta NAME``,
``--variant derived|printed``, ``--fast``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from ..model.controller import VARIANTS
from ..model.eta import ETAS
from ..model.paper import SEC4, Sec4Setup
from ..model.references import sec4_reference
from ..util import config
from ..util.validate import check_choice, check_positive
from .closed_loop import SimResult, kt_sec4
from .engine import simulate

__all__ = [
    "Sec4Setup",
    "SEC4",
    "Sec4Summary",
    "run_sec4",
    "summarize",
    "EtaSensitivity",
    "eta_sensitivity",
    "CONVERGENCE_TOL",
    "LYAPUNOV_RTOL",
    "STEP",
]

#: ``max(|x_e|, |y_e|, |theta_e|)`` at T below this counts as converged (well above the RK4 error floor).
CONVERGENCE_TOL = 1e-6
#: V(t) counts as non-increasing when no step increases it by more than this times V(0) (rounding of V).
LYAPUNOV_RTOL = 1e-12


#: RK4 step of the Sec. 4 run in full and fast mode (:func:`default_dt`).
STEP = config.Size("RK4 dt = {:g} s", 2e-3, 1e-2)


def default_dt() -> float:
    """RK4 step of the Sec. 4 run: 2e-3 s (1e-2 s in fast mode)."""
    return STEP.value()


@functools.cache
def _run_cached(eta: str, variant: str, dt: float, T: float, record_dt: float) -> SimResult:
    ref = sec4_reference()
    kt = kt_sec4(ref, SEC4.pose0, d=SEC4.d, eps=SEC4.eps, alpha=SEC4.alpha, mu=SEC4.mu)
    every = max(1, int(round(record_dt / dt)))
    return simulate(
        ref, SEC4.pose0, V=SEC4.V, d=SEC4.d, kt=kt, eta=eta, variant=variant, dt=dt, T=T,
        record_every=every, tol=1e-3, eps=SEC4.eps,
    )  # fmt: skip


def run_sec4(
    *, eta: str = "tanh", variant: str = "derived", dt: float | None = None, T: float | None = None,
    record_dt: float = 0.02,
) -> SimResult:  # fmt: skip
    """Simulate Sec. 4 (cached per arguments).  ``dt`` defaults to :func:`default_dt`, ``T`` to 60 s;
    records every ``record_dt`` seconds (the per-step maxima cover every step)."""
    eta = check_choice("eta", eta, tuple(ETAS))
    variant = check_choice("variant", variant, VARIANTS)
    dt = default_dt() if dt is None else check_positive("dt", dt)
    T = SEC4.T if T is None else check_positive("T", T)
    record_dt = check_positive("record_dt", record_dt)
    return _run_cached(eta, variant, float(dt), float(T), float(record_dt))


@dataclass(frozen=True)
class Sec4Summary:
    """Numbers of one Sec. 4 run (robot 0).

    ``final_error`` is ``(x_e, y_e, theta_e)`` at T; ``converged`` means
    ``max |final_error| <= CONVERGENCE_TOL``; ``lyapunov_nonincreasing`` means every step changes V by at
    most ``LYAPUNOV_RTOL * V(0)`` upward; ``time_to_tol`` is the first time after which all errors stay
    below ``tol`` (1e-3); ``inside`` means the load of eq. (3) is <= 1 at every step.
    """

    eta: str
    variant: str
    dt: float
    T: float
    kt: float
    initial_errors: tuple[float, float, float]
    max_load: float
    max_load_time: float
    max_wheel_speed: float
    inside: bool
    final_error: tuple[float, float, float]
    converged: bool
    time_to_tol: float
    tol: float
    lyapunov_0: float
    lyapunov_T: float
    lyapunov_max_increase: float
    lyapunov_nonincreasing: bool
    min_gains: tuple[float, float, float]
    max_load_B: float

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        out = {}
        for k, v in self.__dict__.items():
            out[k] = list(v) if isinstance(v, tuple) else v
        return out

    def size_note(self) -> str:
        """The run's RK4 step next to the full-mode one (:func:`omniproof.util.config.size_note`)."""
        return config.size_note((STEP, self.dt))

    def summary_lines(self) -> list[str]:
        """The run in rounded numbers: steps, load of eq. (3), wheel speeds of eq. (2), convergence, V of eq. (10)."""
        return [
            f"law (15) {self.variant}, eta = {self.eta}: RK4 dt = {self.dt:g} s, T = {self.T:g} s, "
            f"{int(round(self.T / self.dt))} steps",
            f"max octahedron load (every step) = {self.max_load:.4f} at t = {self.max_load_time:.2f} s; "
            f"inside eq. (3): {self.inside}",
            f"max wheel speed = {self.max_wheel_speed:.4f} m/s <= V = {SEC4.V:g}: {self.max_wheel_speed <= SEC4.V}",
            f"errors below {self.tol:g} from t = {self.time_to_tol:.2f} s; max |error| at T <= "
            f"{CONVERGENCE_TOL:g}: {self.converged}",
            f"V(0) = {self.lyapunov_0:.2f}; V(t) non-increasing at every step: {self.lyapunov_nonincreasing}",
            "min gains k_x, k_y, k_theta = " + ", ".join(f"{g:.3f}" for g in self.min_gains),
        ]


def summarize(result: SimResult, robot: int = 0) -> Sec4Summary:
    """Reduce a run to :class:`Sec4Summary` (from the per-step maxima, not only the records)."""
    j = robot
    fe = tuple(float(v) for v in result.final_errors[:, j])
    lyap0 = float(result.lyapunov[0, j])
    e0 = (float(result.x_e[0, j]), float(result.y_e[0, j]), float(result.theta_e[0, j]))
    return Sec4Summary(
        eta=result.eta,
        variant=result.variant,
        dt=result.dt,
        T=result.T,
        kt=float(result.kt[j]),
        initial_errors=e0,
        max_load=float(result.max_load[j]),
        max_load_time=float(result.max_load_time[j]),
        max_wheel_speed=float(result.max_wheel_speed[j]),
        inside=bool(result.max_load[j] <= 1.0),
        final_error=fe,
        converged=bool(max(abs(v) for v in fe) <= CONVERGENCE_TOL),
        time_to_tol=float(result.time_to_tol[j]),
        tol=result.tol,
        lyapunov_0=lyap0,
        lyapunov_T=float(result.lyapunov[-1, j]),
        lyapunov_max_increase=float(result.max_lyapunov_increase[j]),
        lyapunov_nonincreasing=bool(result.max_lyapunov_increase[j] <= LYAPUNOV_RTOL * lyap0),
        min_gains=(float(result.min_kx[j]), float(result.min_ky[j]), float(result.min_k_theta[j])),
        max_load_B=float(result.max_load_B[j]),
    )


@dataclass(frozen=True)
class EtaSensitivity:
    """Sec. 4 results for each eta (the paper does not say which it used)."""

    variant: str
    dt: float
    rows: tuple[Sec4Summary, ...]

    def size_note(self) -> str:
        """The runs' RK4 step next to the full-mode one (:func:`omniproof.util.config.size_note`)."""
        return config.size_note((STEP, self.dt))

    def table(self) -> str:
        """Rounded table: eta, max load, max wheel speed, time to tolerance, max final error."""
        lines = [f"{'eta':<9} {'max load':>9} {'max |v_iw|':>11} {'t to 1e-3 [s]':>14} {'max |final err|':>16}"]
        for r in self.rows:
            fe = max(abs(v) for v in r.final_error)
            lines.append(f"{r.eta:<9} {r.max_load:>9.4f} {r.max_wheel_speed:>11.4f} {r.time_to_tol:>14.2f} {fe:>16.0e}")
        return "\n".join(lines)


def eta_sensitivity(
    *, variant: str = "derived", etas: tuple[str, ...] = tuple(ETAS), dt: float | None = None, T: float | None = None
) -> EtaSensitivity:
    """Run Sec. 4 with each eta in ``etas`` and summarise (max load, convergence time, final error)."""
    rows = tuple(summarize(run_sec4(eta=e, variant=variant, dt=dt, T=T)) for e in etas)
    return EtaSensitivity(variant, rows[0].dt, rows)
