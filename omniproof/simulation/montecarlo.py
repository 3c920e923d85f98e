"""Monte Carlo campaigns of the closed loop: eq. (1) robot, eq. (4)/(5) reference, eq. (6) errors, eq. (15) law.

Each trajectory draws (from its own ``numpy.random.SeedSequence(seed, spawn_key=(index,))``, i.e. child
``index`` of ``SeedSequence(seed).spawn(...)``) a random admissible parameter set, a random
sum-of-sinusoids reference satisfying eq. (5) at all times (:func:`omniproof.model.references.random_reference`),
and a random initial pose, and is simulated with fixed-step RK4 by :func:`omniproof.simulation.closed_loop.simulate`.
The gain k_t is the closed form printed after eq. (13) (eq. 14, :func:`omniproof.kt_closed_form`) or
eq. (13) itself (:func:`omniproof.kt_from_bound`), times ``kt_factor`` (1 = the paper's rule).

Sampled ranges (:data:`RANGES`)::

    V      ~ U[0.5, 3] m/s           d     ~ U[0.2, 1] m
    eps    ~ logU[0.01, 0.5]          alpha ~ logU[0.1, 10]        mu ~ U[0.5, 0.99]
    reference: 3 sinusoids per coordinate, 0.05..1 rad/s, eq. (5) load bound = fill (1 - eps), fill ~ U[0.1, 0.99]
    |(x_e(0), y_e(0))| ~ logU[1e-3, 5] m, uniform direction
    theta_e(0) ~ U(-pi, pi), or with probability 0.3 within 0.1 rad of +-pi
    (eta_1, eta_2, eta_3): trajectory ``index`` uses ETA_COMBOS[index % 6] (tanh, rational, exp; equal and cyclic)

Checks per trajectory, at every RK4 step ``t_k = k dt`` (not only at records):

(a) eq. (2)/(3): ``max_i |v_iw| / V = (|v_x| + |v_y| + d|omega|)/V <= 1 + LOAD_TOL``
    (``LOAD_TOL = 1e-12``: the derived law lands on the boundary up to rounding of a few ulp of O(1) sums);
(b) eq. (10): ``V(t_{k+1}) - V(t_k) <= LYAP_TOL V(0)`` (``LYAP_TOL = 1e-8``; V is the Lyapunov function).
    Along exact solutions of the derived law ``Vdot = -k_x x_e^2 - k_y y_e^2 - k_theta theta_e^2/k_t <= 0``;
    the discrete values carry the RK4 local error.  Measured at dt = 1e-2 (seed 2026): the largest step
    increase over 10,000 derived trajectories is 2.5e-10 V(0), and halving dt shrinks such increases by
    about 32 (local error ~ dt^5), while the real increases of the printed law, seen from 1.7e-5 V(0) up
    (2,000 trajectories), only halve (one step of ``Vdot > 0``); 1e-8 lies in the empty gap between.
    :func:`omniproof.simulation.replay.witness` confirms a real increase by ``Vdot > 0`` at a replayed state;
(c) ``k_x, k_y, k_theta >= 0`` exactly (no tolerance: ``fl(fl(a + b) - a)`` keeps the sign of ``b``);
(d) convergence: ``max(|x_e|, |y_e|, |theta_e|) <= CONV_TOL = 1e-3`` from some time on up to the horizon.

Same seed, same output byte for byte; a campaign split into chunks (:func:`run_chunk`) merges
(:func:`merge`, :func:`merge_summaries`) to the unchunked totals, because every trajectory depends only
on ``(seed, index)`` and numpy evaluates it elementwise.  :func:`omniproof.simulation.replay.replay` re-simulates one
trajectory from its JSON case alone and reproduces its numbers; :func:`omniproof.simulation.kt_probe.kt_probe`
multiplies k_t by factors above the bound (13) (:data:`PROBE_FACTORS`) to measure how conservative it is;
the command line is :mod:`omniproof.cli.montecarlo`.  Those modules share this one's batch simulator
(``_simulate_batch``, ``_run_cases``) and validators (``_check_int``, ``_check_dt_horizon``).
"""

from __future__ import annotations

import functools
import json
import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..model.base import OmniBase
from ..model.controller import VARIANTS
from ..model.error_model import tracking_errors_core
from ..model.gains import kt_closed_form, kt_from_bound
from ..model.references import SinusoidReference, random_reference
from ..util import config
from ..util.progress import progress
from ..util.validate import check_choice, check_int, check_positive
from .closed_loop import SimResult, initial_errors, simulate

__all__ = [
    "RANGES",
    "ETA_COMBOS",
    "KT_RULES",
    "LOAD_TOL",
    "LYAP_TOL",
    "GAIN_TOL",
    "CONV_TOL",
    "DT",
    "PROBE_FACTORS",
    "ENGINES",
    "SAMPLES",
    "LAYOUT_SAMPLES",
    "LAYOUT_HORIZON",
    "HORIZON",
    "Case",
    "TrajectoryResult",
    "Campaign",
    "default_samples",
    "default_horizon",
    "draw_case",
    "run_chunk",
    "run_campaign",
    "merge",
    "merge_summaries",
    "summary_lines",
]

#: Sampled parameter ranges (lo, hi, distribution); see the module docstring.
RANGES: dict[str, tuple[float, float, str]] = {
    "V": (0.5, 3.0, "uniform, m/s"),
    "d": (0.2, 1.0, "uniform, m"),
    "eps": (0.01, 0.5, "log-uniform"),
    "alpha": (0.1, 10.0, "log-uniform"),
    "mu": (0.5, 0.99, "uniform"),
    "fill": (0.1, 0.99, "uniform: eq. (5) load bound of the reference = fill (1 - eps)"),
    "position_error": (1e-3, 5.0, "log-uniform |(x_e(0), y_e(0))| in m, uniform direction"),
    "theta_e": (-math.pi, math.pi, "uniform; with probability 0.3 within 0.1 rad of +-pi"),
    "frequency": (0.05, 1.0, "uniform, rad/s, 3 terms per coordinate"),
}
_THETA_NEAR_PI_P = 0.3
_THETA_NEAR_PI_W = 0.1

#: (eta_1, eta_2, eta_3) combinations; trajectory ``index`` uses ``ETA_COMBOS[index % len(ETA_COMBOS)]``.
ETA_COMBOS: tuple[tuple[str, str, str], ...] = (
    ("tanh", "tanh", "tanh"),
    ("rational", "rational", "rational"),
    ("exp", "exp", "exp"),
    ("tanh", "rational", "exp"),
    ("rational", "exp", "tanh"),
    ("exp", "tanh", "rational"),
)

#: k_t rules: the closed form after eq. (13) (eq. 14) and eq. (13) as printed, solved for k_t.
KT_RULES = ("closed-form", "bound")

LOAD_TOL = 1e-12  # (a) rounding of |v_x| + |v_y| + d|omega| on the boundary
LYAP_TOL = 1e-8  # (b) relative to V(0)
GAIN_TOL = 0.0  # (c) exact
CONV_TOL = 1e-3  # (d) m and rad
DT = 1e-2  # RK4 step (s)
PROBE_FACTORS = (1.0, 3.0, 10.0, 30.0, 100.0, 1000.0, 10000.0)
_BATCH = 1024
#: Simulators a campaign can run on: the fast kernel (:func:`omniproof.simulation.fastbatch.simulate_batch`,
#: every eta combination in one call, also on a base) or the plain numpy one
#: (:func:`omniproof.simulation.closed_loop.simulate`).  They agree to rounding (``tests/test_fastbatch.py``).
ENGINES = ("fast", "numpy")


#: Campaign size and horizon in full and fast mode (:func:`default_samples`, :func:`default_horizon`).
SAMPLES = config.Size("{:,} trajectories", 10_000, 300)
HORIZON = config.Size("horizon {:g} s", 60.0, 30.0)
#: The same for a campaign on a wheel layout (``base=``; claims ``layout-<name>-mc-*``): fast mode runs one batch.
LAYOUT_SAMPLES = config.Size("{:,} trajectories", 10_000, 12)
LAYOUT_HORIZON = config.Size("horizon {:g} s", 60.0, 30.0)


def default_samples() -> int:
    """Campaign size: 10,000 trajectories (fast mode: 300)."""
    return SAMPLES.value()


def default_horizon() -> float:
    """Horizon in seconds: 60 (fast mode: 30)."""
    return HORIZON.value()


_check_int = check_int  # the shared validator; replay, kt_probe and montecarlo_cli import it from here


def _check_dt_horizon(dt: Any, horizon: Any) -> tuple[float, float]:
    dt = check_positive("dt", dt)
    horizon = check_positive("horizon", horizon)
    ratio = horizon / dt
    if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
        raise ValueError(f"horizon must be a positive integer multiple of dt; got horizon = {horizon!r}, dt = {dt!r}")
    return dt, horizon


# --------------------------------------------------------------------------------------------- cases


@dataclass(frozen=True)
class TrajectoryResult:
    """What one trajectory measured (over every RK4 step) and the four checks (a)-(d).

    Attributes
    ----------
    max_load, max_load_time : float
        Largest octahedron load ``(|v_x| + |v_y| + d|omega|)/V`` (eq. 3) and its time.
    max_load_B : float
        Largest load of the point B of eq. (11) (bound (13) is meant to keep it below 1).
    lyapunov0 : float
        V(0) of eq. (10).
    max_lyapunov_increase : float
        Largest ``V(t_{k+1}) - V(t_k)``; ``lyapunov_increase_rel`` is it divided by V(0).
    min_kx, min_ky, min_k_theta : float
        Smallest gains over every step.
    final_error : float
        ``max(|x_e|, |y_e|, |theta_e|)`` at the horizon.
    time_to_tol : float or None
        First time after which the errors stay below CONV_TOL (None: not reached by the horizon).
    """

    max_load: float
    max_load_time: float
    max_load_B: float
    lyapunov0: float
    max_lyapunov_increase: float
    lyapunov_increase_rel: float
    min_kx: float
    min_ky: float
    min_k_theta: float
    final_error: float
    time_to_tol: float | None

    @property
    def min_gain(self) -> float:
        """``min(k_x, k_y, k_theta)`` over every step."""
        return min(self.min_kx, self.min_ky, self.min_k_theta)

    @property
    def load_ok(self) -> bool:
        """(a) ``max_load <= 1 + LOAD_TOL``."""
        return self.max_load <= 1.0 + LOAD_TOL

    @property
    def lyapunov_ok(self) -> bool:
        """(b) ``max increase <= LYAP_TOL V(0)``."""
        return self.lyapunov_increase_rel <= LYAP_TOL

    @property
    def gains_ok(self) -> bool:
        """(c) every gain ``>= 0``."""
        return self.min_gain >= -GAIN_TOL

    @property
    def converged(self) -> bool:
        """(d) errors below CONV_TOL by the horizon."""
        return self.time_to_tol is not None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (floats in full precision so a replay can be compared exactly)."""
        return {
            "max_load": self.max_load,
            "max_load_time": self.max_load_time,
            "max_load_B": self.max_load_B,
            "lyapunov0": self.lyapunov0,
            "max_lyapunov_increase": self.max_lyapunov_increase,
            "lyapunov_increase_rel": self.lyapunov_increase_rel,
            "min_kx": self.min_kx,
            "min_ky": self.min_ky,
            "min_k_theta": self.min_k_theta,
            "final_error": self.final_error,
            "time_to_tol": self.time_to_tol,
            "load_ok": self.load_ok,
            "lyapunov_ok": self.lyapunov_ok,
            "gains_ok": self.gains_ok,
            "converged": self.converged,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> TrajectoryResult:
        """Inverse of :meth:`to_dict` (the check flags are recomputed)."""
        names = [f for f in cls.__dataclass_fields__]
        missing = [n for n in names if n not in d]
        if missing:
            raise ValueError(f"result must have the keys {', '.join(names)}; missing {', '.join(missing)}")
        vals = {n: (None if d[n] is None else float(d[n])) for n in names}
        return cls(**vals)


@dataclass(frozen=True)
class Case:
    """Everything that defines one trajectory (replayable alone) and, once run, its result.

    ``reference`` is a one-robot :class:`omniproof.model.references.SinusoidReference`; ``pose0`` the initial
    pose ``(x, y, theta)``; ``errors0`` the eq. (6) errors at t = 0 it gives; ``kt`` the gain used
    (``kt_factor`` times the ``kt_rule`` value).  ``base`` (None: the paper's robot with ``V``, ``d``) is a wheel
    layout; then ``V`` and ``d`` are NaN and k_t uses the base's lever D (:meth:`OmniBase.kt_lever`).
    """

    index: int
    seed: int
    variant: str
    V: float
    d: float
    eps: float
    alpha: float
    mu: float
    eta1: str
    eta2: str
    eta3: str
    kt_rule: str
    kt_factor: float
    kt: float
    pose0: tuple[float, float, float]
    errors0: tuple[float, float, float]
    reference: SinusoidReference
    dt: float
    horizon: float
    result: TrajectoryResult | None = None
    base: OmniBase | None = None
    engine: str = "fast"

    @property
    def etas(self) -> tuple[str, str, str]:
        """``(eta1, eta2, eta3)``."""
        return (self.eta1, self.eta2, self.eta3)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict with everything :func:`omniproof.simulation.replay.replay` needs."""
        ref = self.reference
        return {
            "index": self.index,
            "seed": self.seed,
            "variant": self.variant,
            "V": self.V,
            "d": self.d,
            "eps": self.eps,
            "alpha": self.alpha,
            "mu": self.mu,
            "eta1": self.eta1,
            "eta2": self.eta2,
            "eta3": self.eta3,
            "kt_rule": self.kt_rule,
            "kt_factor": self.kt_factor,
            "kt": self.kt,
            "pose0": list(self.pose0),
            "errors0": list(self.errors0),
            "reference": {
                "amplitude": ref.amplitude[:, 0, :].tolist(),
                "frequency": ref.frequency[:, 0, :].tolist(),
                "phase": ref.phase[:, 0, :].tolist(),
                "offset": ref.offset[:, 0].tolist(),
            },
            "dt": self.dt,
            "horizon": self.horizon,
            "engine": self.engine,
            "result": None if self.result is None else self.result.to_dict(),
        } | ({} if self.base is None else {"V": None, "d": None, "base": self.base.to_dict()})

    @classmethod
    def from_dict(cls, d: Any) -> Case:
        """Build a case from :meth:`to_dict` output; ValueError naming what is wrong."""
        if not isinstance(d, dict):
            raise ValueError(f"replay case must be a JSON object; got {type(d).__name__}")
        keys = ("variant", "V", "d", "eta1", "eta2", "eta3", "kt", "pose0", "reference", "dt", "horizon")
        missing = [k for k in keys if k not in d]
        if missing:
            raise ValueError(f"replay case is missing the key(s) {', '.join(missing)} (needs {', '.join(keys)})")
        variant = check_choice("variant", d["variant"], VARIANTS)
        base = None if d.get("base") is None else OmniBase.from_dict(d["base"])
        for k in ("eta1", "eta2", "eta3"):
            check_choice(k, d[k], ("tanh", "rational", "exp"))
        try:
            r = d["reference"]
            ref = SinusoidReference(
                np.asarray(r["amplitude"], dtype=float)[:, None, :],
                np.asarray(r["frequency"], dtype=float)[:, None, :],
                np.asarray(r["phase"], dtype=float)[:, None, :],
                np.asarray(r["offset"], dtype=float)[:, None],
            )
            pose0 = tuple(float(v) for v in d["pose0"])
        except (KeyError, TypeError, IndexError) as exc:
            raise ValueError(f"replay case has a malformed reference or pose0: {exc!r}") from None
        if len(pose0) != 3:
            raise ValueError(f"pose0 must have 3 entries (x, y, theta); got {d['pose0']!r}")
        dt, horizon = _check_dt_horizon(d["dt"], d["horizon"])
        errors0 = d.get("errors0")
        if errors0 is None:
            e = initial_errors(ref, pose0)  # eq. (6) at t = 0
            errors0 = (float(e.x_e[0]), float(e.y_e[0]), float(e.theta_e[0]))
        res = d.get("result")
        return cls(
            index=int(d.get("index", 0)),
            seed=int(d.get("seed", 0)),
            variant=variant,
            V=check_positive("V", d["V"]) if base is None else math.nan,
            d=check_positive("d", d["d"]) if base is None else math.nan,
            eps=float(d.get("eps", float("nan"))),
            alpha=float(d.get("alpha", float("nan"))),
            mu=float(d.get("mu", float("nan"))),
            eta1=d["eta1"],
            eta2=d["eta2"],
            eta3=d["eta3"],
            kt_rule=str(d.get("kt_rule", "closed-form")),
            kt_factor=float(d.get("kt_factor", 1.0)),
            kt=check_positive("kt", d["kt"]),
            pose0=pose0,
            errors0=tuple(float(v) for v in errors0),
            reference=ref,
            dt=dt,
            horizon=horizon,
            result=None if res is None else TrajectoryResult.from_dict(res),
            base=base,
            engine=check_choice("engine", d.get("engine", "fast"), ENGINES),
        )


def _kt(rule: str, e: tuple[float, float, float], d: float, eps: float, alpha: float, mu: float) -> float:
    fn = kt_closed_form if rule == "closed-form" else kt_from_bound
    return fn(e[0], e[1], e[2], d=d, eps=eps, alpha=alpha, mu=mu)


def draw_case(
    seed: int,
    index: int,
    *,
    variant: str = "derived",
    kt_rule: str = "closed-form",
    kt_factor: float = 1.0,
    dt: float = DT,
    horizon: float = 60.0,
    base: OmniBase | None = None,
    engine: str = "fast",
) -> Case:
    """Draw trajectory ``index`` of the campaign seeded ``seed`` (ranges: :data:`RANGES`).

    With ``base`` (a wheel layout) V and d are not drawn: the reference's all-time bound of
    ``base.reference_load`` is ``fill (1 - eps)`` (:func:`omniproof.model.references.random_reference`) and k_t
    uses the base's lever ``D`` in place of d; the other draws are those below.

    The draws come from ``default_rng(SeedSequence(seed, spawn_key=(index,)))``, the ``index``-th child of
    ``SeedSequence(seed).spawn``: a trajectory does not depend on the campaign size or on chunking.
    The initial pose is set from the drawn errors through eq. (6) at t = 0,
    ``theta(0) = theta_r(0) - theta_e(0)``, ``(x, y)(0) = (x_r, y_r)(0) - R(theta(0)) (x_e(0), y_e(0))``;
    ``errors0`` are the errors the simulator recomputes from it (equal up to rounding), and k_t is
    computed from them.
    """
    seed = _check_int("seed", seed, 0)
    index = _check_int("index", index, 0)
    variant = check_choice("variant", variant, VARIANTS)
    kt_rule = check_choice("kt_rule", kt_rule, KT_RULES)
    kt_factor = check_positive("kt_factor", kt_factor)
    dt, horizon = _check_dt_horizon(dt, horizon)
    engine = check_choice("engine", engine, ENGINES)
    if base is None:  # cached: the derived and printed campaigns and the k_t probe of a seed draw the same set-ups
        return replace(_draw(seed, index, kt_rule, float(kt_factor)), variant=variant, dt=dt, horizon=horizon,
                       engine=engine)  # fmt: skip
    return replace(_draw_any(seed, index, variant, kt_rule, kt_factor, dt, horizon, base), engine=engine)


@functools.lru_cache(maxsize=20_000)
def _draw(seed: int, index: int, kt_rule: str, kt_factor: float) -> Case:
    """:func:`draw_case` for the paper's robot (variant, dt, horizon, engine are only labels of a case)."""
    return _draw_any(seed, index, "derived", kt_rule, kt_factor, DT, 60.0, None)


def _draw_any(seed, index, variant, kt_rule, kt_factor, dt, horizon, base) -> Case:
    """The random part of :func:`draw_case` (arguments validated there)."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))

    def logu(lo: float, hi: float) -> float:
        return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))

    if base is None:
        V = float(rng.uniform(*RANGES["V"][:2]))
        d = float(rng.uniform(*RANGES["d"][:2]))
    else:
        if variant != "derived":
            raise ValueError(f"variant must be 'derived' with a base; got {variant!r}")
        V = d = math.nan
    eps = logu(*RANGES["eps"][:2])
    alpha = logu(*RANGES["alpha"][:2])
    mu = float(rng.uniform(*RANGES["mu"][:2]))
    lo_f, hi_f = RANGES["fill"][:2]
    lo_w, hi_w = RANGES["frequency"][:2]
    if base is None:
        # random_reference(rng, 1, V=V, d=d, eps=eps, n_terms=3, freq_range=(lo_w, hi_w), fill=(lo_f, hi_f))
        # without its validation: the same draws and arithmetic (test_draw_equals_the_public_api_composition)
        f = rng.uniform(lo_f, hi_f, size=1)
        amp = rng.normal(size=(3, 1, 3))
        freq = rng.uniform(lo_w, hi_w, size=(3, 1, 3))
        phase = rng.uniform(0.0, 2.0 * math.pi, size=(3, 1, 3))
        offset = 1.0 * rng.normal(size=(3, 1))
        S = np.sum(np.abs(amp * freq), axis=-1)
        raw = (math.sqrt(2.0) * np.hypot(S[0], S[1]) + np.array([d]) * S[2]) / np.array([V])
        ref = SinusoidReference(amp * (f * (1.0 - np.array([eps])) / raw)[None, :, None], freq, phase, offset)
    else:
        ref = random_reference(rng, 1, base=base, eps=eps, n_terms=3, freq_range=(lo_w, hi_w), fill=(lo_f, hi_f))
    r = logu(*RANGES["position_error"][:2])
    phi = float(rng.uniform(0.0, 2.0 * math.pi))
    xe, ye = r * math.cos(phi), r * math.sin(phi)
    if rng.uniform() < _THETA_NEAR_PI_P:
        te = float((1.0 if rng.uniform() < 0.5 else -1.0) * (math.pi - rng.uniform(0.0, _THETA_NEAR_PI_W)))
    else:
        te = float(rng.uniform(-math.pi, math.pi))
    s0 = ref.evaluate(0.0)
    th = float(s0.theta_r[0]) - te
    c, s = math.cos(th), math.sin(th)
    pose0 = (float(s0.x_r[0]) - (c * xe - s * ye), float(s0.y_r[0]) - (s * xe + c * ye), th)
    e = tracking_errors_core(np.array([pose0[0]]), np.array([pose0[1]]), np.array([th]), s0.x_r, s0.y_r, s0.theta_r)
    errors0 = (float(e.x_e[0]), float(e.y_e[0]), float(e.theta_e[0]))
    lever = d if base is None else float(base.kt_lever())  # kt_lever: cached per base
    kt = kt_factor * _kt(kt_rule, errors0, lever, eps, alpha, mu)
    e1, e2, e3 = ETA_COMBOS[index % len(ETA_COMBOS)]
    return Case(
        index, seed, variant, V, d, eps, alpha, mu, e1, e2, e3, kt_rule, kt_factor, kt, pose0, errors0, ref, dt,
        horizon, base=base,
    )  # fmt: skip


# ---------------------------------------------------------------------------------------- simulation


def _simulate_batch(
    cases: Sequence[Case], record_every: int | None = None, desc: str = "simulate"
) -> tuple[SimResult, list[TrajectoryResult]]:
    """One simulator call for cases sharing (variant, dt, horizon, base, engine); the numpy engine on the paper's
    robot also needs one eta combination (the fast kernel, and numpy on a base, take one per robot)."""
    c0 = cases[0]
    for c in cases:
        if _group(c) != _group(c0):
            raise ValueError(
                "a batch must share eta1, eta2, eta3 (but on a base or the fast engine), variant, dt, horizon, base "
                "and engine"
            )
    if c0.base is None and c0.engine == "numpy":
        etas = {"eta1": c0.eta1, "eta2": c0.eta2, "eta3": c0.eta3}
    else:  # one eta per robot: every eta combination in one simulator call
        etas = {f"eta{i + 1}": [c.etas[i] for c in cases] for i in range(3)}
    ref = SinusoidReference(
        np.concatenate([c.reference.amplitude for c in cases], axis=1),
        np.concatenate([c.reference.frequency for c in cases], axis=1),
        np.concatenate([c.reference.phase for c in cases], axis=1),
        np.concatenate([c.reference.offset for c in cases], axis=1),
    )
    on = {"V": np.array([c.V for c in cases]), "d": np.array([c.d for c in cases])} if c0.base is None else {}
    kw = dict(
        **on,
        base=c0.base,
        kt=np.array([c.kt for c in cases]),
        **etas,
        variant=c0.variant,
        dt=c0.dt,
        T=c0.horizon,
        record_every=record_every,
        tol=CONV_TOL,
        outside="record",  # B outside P is recorded (a load violation), never raised: the k_t probe needs it
    )
    pose0 = np.array([c.pose0 for c in cases], dtype=float)
    if c0.engine == "fast":
        from .fastbatch import simulate_batch

        sim = simulate_batch(ref, pose0, **kw, desc=desc)
    else:
        sim = simulate(ref, pose0, **kw)
    lyap0 = sim.lyapunov[0]
    final = np.abs(sim.final_errors).max(axis=0)
    out = []
    for j in range(len(cases)):
        ttol = float(sim.time_to_tol[j])
        out.append(
            TrajectoryResult(
                max_load=float(sim.max_load[j]),
                max_load_time=float(sim.max_load_time[j]),
                max_load_B=float(sim.max_load_B[j]),
                lyapunov0=float(lyap0[j]),
                max_lyapunov_increase=float(sim.max_lyapunov_increase[j]),
                lyapunov_increase_rel=float(sim.max_lyapunov_increase[j] / lyap0[j]),
                min_kx=float(sim.min_kx[j]),
                min_ky=float(sim.min_ky[j]),
                min_k_theta=float(sim.min_k_theta[j]),
                final_error=float(final[j]),
                time_to_tol=None if math.isnan(ttol) else ttol,
            )
        )
    return sim, out


def _group(c: Case) -> tuple:
    """Cases with the same key share one simulator call (on a base or the fast engine, different etas do too)."""
    return (c.etas if c.base is None and c.engine == "numpy" else None, c.variant, c.dt, c.horizon, c.base, c.engine)


def _run_cases(cases: Sequence[Case], desc: str) -> list[Case]:
    """Simulate cases grouped by eta combination in batches; return them with results, in input order."""
    groups: dict[tuple, list[int]] = {}
    for pos, c in enumerate(cases):
        groups.setdefault(_group(c), []).append(pos)
    size = {key: (len(idx) if key[-1] == "fast" else _BATCH) for key, idx in groups.items()}  # fast: one call
    batches = [idx[i : i + size[key]] for key, idx in groups.items() for i in range(0, len(idx), size[key])]
    done: list[Case | None] = [None] * len(cases)
    for batch in progress(batches, total=len(batches), desc=desc) if len(batches) > 1 else batches:
        _, results = _simulate_batch([cases[p] for p in batch], desc=desc)
        for p, r in zip(batch, results, strict=True):
            done[p] = replace(cases[p], result=r)
    return done  # type: ignore[return-value]


# ----------------------------------------------------------------------------------------- campaigns

_WORST_KINDS = ("load", "lyapunov", "gain", "convergence")


def _key(kind: str, index: int, r: TrajectoryResult) -> tuple:
    """Sort key, larger is worse, for each check; ties go to the smaller index."""
    if kind == "load":
        return (r.max_load, -index)
    if kind == "lyapunov":
        return (r.lyapunov_increase_rel, -index)
    if kind == "gain":
        return (-r.min_gain, -index)
    return (not r.converged, r.final_error, -index)


def _dict_key(kind: str, case: dict[str, Any]) -> tuple:
    return _key(kind, int(case["index"]), TrajectoryResult.from_dict(case["result"]))


@dataclass(frozen=True)
class Campaign:
    """A Monte Carlo campaign (or one chunk of it): the cases with their results.

    Attributes
    ----------
    samples, seed : int
        Size of the whole campaign and its seed.
    variant, kt_rule : str
        Law variant (``"derived"``/``"printed"``) and k_t rule (``"closed-form"`` eq. 14, ``"bound"`` eq. 13).
    kt_factor, horizon, dt : float
        Multiplier of k_t, horizon and RK4 step.
    chunk, chunks : int
        This is chunk ``chunk`` of ``chunks`` (0 of 1: the whole campaign).
    cases : tuple of Case
        The trajectories of this chunk in index order, each with its ``result``.
    seconds : float
        Wall time (not part of the JSON, which stays byte-identical for a seed).
    base : OmniBase or None
        The wheel layout of every trajectory (None: the paper's robot, V and d drawn per trajectory).
    """

    samples: int
    seed: int
    variant: str
    kt_rule: str
    kt_factor: float
    horizon: float
    dt: float
    chunk: int
    chunks: int
    cases: tuple[Case, ...]
    seconds: float = field(default=0.0, compare=False)
    base: OmniBase | None = None

    @property
    def engine(self) -> str:
        """The simulator the trajectories ran on (:data:`ENGINES`)."""
        return self.cases[0].engine if self.cases else "fast"

    def array(self, name: str) -> np.ndarray:
        """Per-trajectory values of a :class:`TrajectoryResult` field or property (``nan`` for None)."""
        vals = [getattr(c.result, name) for c in self.cases]
        return np.array([np.nan if v is None else v for v in vals], dtype=float)

    @property
    def violations(self) -> int:
        """(a) trajectories whose load exceeded ``1 + LOAD_TOL`` at some step."""
        return sum(not c.result.load_ok for c in self.cases)

    @property
    def lyapunov_increases(self) -> int:
        """(b) trajectories whose V increased by more than ``LYAP_TOL V(0)`` over a step."""
        return sum(not c.result.lyapunov_ok for c in self.cases)

    @property
    def negative_gains(self) -> int:
        """(c) trajectories with a negative gain at some step."""
        return sum(not c.result.gains_ok for c in self.cases)

    @property
    def converged(self) -> int:
        """(d) trajectories whose errors stayed below CONV_TOL from some time on up to the horizon."""
        return sum(c.result.converged for c in self.cases)

    def worst(self, kind: str = "load") -> Case:
        """The worst case for ``kind`` in ``("load", "lyapunov", "gain", "convergence")``."""
        kind = check_choice("kind", kind, _WORST_KINDS)
        return max(self.cases, key=lambda c: _key(kind, c.index, c.result))

    def to_dict(self) -> dict[str, Any]:
        """Summary JSON: counts, extremes, tolerances, ranges and the worst cases (replayable)."""
        ttol = self.array("time_to_tol")
        worst = {k: self.worst(k).to_dict() for k in _WORST_KINDS}
        return {
            "samples": self.samples,
            "seed": self.seed,
            "variant": self.variant,
            "chunk": self.chunk,
            "chunks": self.chunks,
            "trajectories": len(self.cases),
            "horizon": self.horizon,
            "dt": self.dt,
            "kt_rule": self.kt_rule,
            "kt_factor": self.kt_factor,
            "engine": self.engine,
            "tolerance": {"load": LOAD_TOL, "lyapunov_relative": LYAP_TOL, "gain": GAIN_TOL, "convergence": CONV_TOL},
            "ranges": {k: list(v) for k, v in RANGES.items()},
            "eta_combos": [list(c) for c in ETA_COMBOS],
            "violations": self.violations,
            "max_load": float(np.max(self.array("max_load"))),
            "max_load_B": float(np.max(self.array("max_load_B"))),
            "lyapunov_increases": self.lyapunov_increases,
            "max_lyapunov_increase_relative": float(np.max(self.array("lyapunov_increase_rel"))),
            "negative_gains": self.negative_gains,
            "min_gain": float(np.min(self.array("min_gain"))),
            "converged": self.converged,
            "max_final_error": float(np.max(self.array("final_error"))),
            "max_time_to_tol": None if np.all(np.isnan(ttol)) else float(np.nanmax(ttol)),
            "worst": worst["load"],
            "worst_cases": worst,
        } | ({} if self.base is None else {"base": self.base.to_dict()})

    def to_json(self) -> str:
        """:meth:`to_dict` as JSON text (deterministic for a seed)."""
        return json.dumps(self.to_dict(), indent=2)

    def size_note(self) -> str:
        """The campaign's size and horizon next to the full-mode ones (:func:`omniproof.util.config.size_note`)."""
        if self.base is not None:
            return config.size_note((LAYOUT_SAMPLES, self.samples), (LAYOUT_HORIZON, self.horizon))
        return config.size_note((SAMPLES, self.samples), (HORIZON, self.horizon))

    def summary_lines(self) -> list[str]:
        """Human-readable summary, rounded."""
        return summary_lines(self.to_dict())


def summary_lines(d: dict[str, Any]) -> list[str]:
    """The rounded summary of a campaign summary dict (:meth:`Campaign.to_dict`, or merged chunk summaries)."""
    part = f" (chunk {d['chunk']} of {d['chunks']}: {d['trajectories']} trajectories)" if d["chunks"] > 1 else ""
    on = "" if d.get("base") is None else f" on the {d['base']['name']} base"
    return [
        f"Monte Carlo{on}, variant {d['variant']}: {d['samples']} trajectories{part}, seed {d['seed']}, "
        f"horizon {d['horizon']:g} s, dt {d['dt']:g} s, k_t = {d['kt_factor']:g} x {d['kt_rule']}",
        f"(a) wheel limit |v_iw| <= V (load <= 1 + {LOAD_TOL:g}): {d['violations']} violations; "
        f"max load {d['max_load']:.6f}",
        f"(b) V(t) non-increasing (increase <= {LYAP_TOL:g} V(0)): {d['lyapunov_increases']} increases; "
        f"max relative increase {d['max_lyapunov_increase_relative']:.3g}",
        f"(c) gains k_x, k_y, k_theta >= 0: {d['negative_gains']} negative; min gain {d['min_gain']:.4g}",
        f"(d) errors <= {CONV_TOL:g} by the horizon: {d['converged']}/{d['trajectories']} converged; "
        f"max final error {d['max_final_error']:.3g}",
    ]


def run_chunk(
    seed: int,
    chunk: int,
    n_chunks: int,
    *,
    samples: int | None = None,
    variant: str = "derived",
    horizon: float | None = None,
    dt: float = DT,
    kt_rule: str = "closed-form",
    kt_factor: float = 1.0,
    base: OmniBase | None = None,
    engine: str = "fast",
) -> Campaign:
    """Run chunk ``chunk`` (0-based) of ``n_chunks`` of the campaign: trajectories
    ``chunk * samples // n_chunks`` to ``(chunk + 1) * samples // n_chunks - 1``.

    Defaults: :func:`default_samples`, :func:`default_horizon` (fast mode aware).  Chunks run in any
    process and :func:`merge` to the unchunked campaign exactly.  ``base``: every trajectory on that wheel
    layout (:func:`draw_case`).
    """
    samples = default_samples() if samples is None else _check_int("samples", samples, 1)
    horizon = default_horizon() if horizon is None else horizon
    n_chunks = _check_int("chunks", n_chunks, 1)
    chunk = _check_int("chunk", chunk, 0)
    if chunk >= n_chunks:
        raise ValueError(f"chunk must satisfy 0 <= chunk < chunks = {n_chunks}; got {chunk!r}")
    if n_chunks > samples:
        raise ValueError(f"chunks must be <= samples = {samples}; got {n_chunks!r}")
    dt, horizon = _check_dt_horizon(dt, horizon)
    seed = _check_int("seed", seed, 0)
    variant = check_choice("variant", variant, VARIANTS)
    kt_rule = check_choice("kt_rule", kt_rule, KT_RULES)
    kt_factor = check_positive("kt_factor", kt_factor)
    if base is not None and not isinstance(base, OmniBase):
        raise ValueError(f"base must be an OmniBase or None; got {base!r}")
    t0 = time.perf_counter()
    lo, hi = chunk * samples // n_chunks, (chunk + 1) * samples // n_chunks
    engine = check_choice("engine", engine, ENGINES)
    kw = dict(variant=variant, kt_rule=kt_rule, kt_factor=kt_factor, dt=dt, horizon=horizon, engine=engine)
    if base is not None:
        kw["base"] = base
    cases = [draw_case(seed, i, **kw) for i in range(lo, hi)]
    done = _run_cases(cases, desc=f"montecarlo {variant}" + ("" if base is None else f" {base.name}"))
    return Campaign(
        samples, seed, variant, kt_rule, kt_factor, horizon, dt, chunk, n_chunks, tuple(done), time.perf_counter() - t0,
        base=base,
    )  # fmt: skip


def run_campaign(
    samples: int | None = None,
    seed: int = 0,
    *,
    variant: str = "derived",
    horizon: float | None = None,
    dt: float = DT,
    kt_rule: str = "closed-form",
    kt_factor: float = 1.0,
    base: OmniBase | None = None,
    engine: str = "fast",
) -> Campaign:
    """The whole campaign (chunk 0 of 1); see :func:`run_chunk`."""
    return run_chunk(
        seed, 0, 1, samples=samples, variant=variant, horizon=horizon, dt=dt, kt_rule=kt_rule, kt_factor=kt_factor,
        base=base, engine=engine,
    )  # fmt: skip


def merge(parts: Iterable[Campaign]) -> Campaign:
    """Merge the chunks of one campaign (all of them, any order) into the unchunked campaign."""
    parts = sorted(parts, key=lambda p: p.chunk)
    if not parts:
        raise ValueError("parts must contain at least one chunk")
    p0 = parts[0]
    key = (p0.samples, p0.seed, p0.variant, p0.kt_rule, p0.kt_factor, p0.horizon, p0.dt, p0.chunks, p0.base)
    for p in parts:
        if (p.samples, p.seed, p.variant, p.kt_rule, p.kt_factor, p.horizon, p.dt, p.chunks, p.base) != key:
            raise ValueError(
                "parts must come from one campaign (same samples, seed, variant, k_t, horizon, dt, chunks)"
            )
    if [p.chunk for p in parts] != list(range(p0.chunks)):
        raise ValueError(f"parts must be chunks 0..{p0.chunks - 1} once each; got {[p.chunk for p in parts]}")
    cases = tuple(c for p in parts for c in p.cases)
    return replace(p0, chunk=0, chunks=1, cases=cases, seconds=sum(p.seconds for p in parts))


_SUM_KEYS = ("trajectories", "violations", "lyapunov_increases", "negative_gains", "converged")
_MAX_KEYS = ("max_load", "max_load_B", "max_lyapunov_increase_relative", "max_final_error", "max_time_to_tol")


def merge_summaries(parts: Iterable[dict[str, Any]]) -> dict[str, Any]:
    """Merge the JSON summaries (:meth:`Campaign.to_dict`) of all chunks into the unchunked summary."""
    parts = list(parts)
    if not parts:
        raise ValueError("parts must contain at least one chunk summary")
    need = ("chunk", "chunks", *_SUM_KEYS, *_MAX_KEYS, "min_gain", "worst_cases")
    for i, p in enumerate(parts):
        if not isinstance(p, dict):
            raise ValueError(f"parts[{i}] must be a chunk summary (JSON object); got {type(p).__name__}")
        missing = [k for k in need if k not in p]
        if missing:
            raise ValueError(f"parts[{i}] is not a chunk summary (montecarlo --json): missing {', '.join(missing)}")
    parts = sorted(parts, key=lambda p: p["chunk"])
    if [p["chunk"] for p in parts] != list(range(parts[0]["chunks"])):
        raise ValueError(f"parts must be chunks 0..{parts[0]['chunks'] - 1} once each")
    out = dict(parts[0])
    out["chunk"], out["chunks"] = 0, 1
    for k in _SUM_KEYS:
        out[k] = sum(p[k] for p in parts)
    for k in _MAX_KEYS:
        vals = [p[k] for p in parts if p[k] is not None]
        out[k] = max(vals) if vals else None
    out["min_gain"] = min(p["min_gain"] for p in parts)
    worst = {}
    for kind in _WORST_KINDS:
        worst[kind] = max((p["worst_cases"][kind] for p in parts), key=lambda c: _dict_key(kind, c))
    out["worst"] = worst["load"]
    out["worst_cases"] = worst
    return out
