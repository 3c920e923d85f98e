"""The comparison's scenarios as replayable cases: Sec. 4, the Monte Carlo draws, and hard cases.

Each scenario is a list of :class:`omniproof.simulation.montecarlo.Case` (parameters V, d, eps, alpha, mu,
the eta choice, k_t by the paper's closed form eq. 14, the initial pose, a reference satisfying eq. 5,
the horizon), rebuilt from ``(scenario, seed, index, horizon)`` alone:

``sec4``
    The set-up of Sec. 4 (:data:`omniproof.model.paper.SEC4`): one case, eta = tanh, k_t = 1.6203e-04.
``montecarlo``
    ``draw_case(seed, index)``: the same draws as ``omniproof montecarlo`` (ranges
    :data:`omniproof.simulation.montecarlo.RANGES`).
``hard``
    :func:`hard_case`: the reference near the limit, large initial errors, and theta_e(0) near +-pi, in
    turn (:data:`HARD_KINDS`, ``index % 3``).  The other parameters are drawn as in the Monte Carlo
    campaign, from ``SeedSequence(seed, spawn_key=(HARD_KEY, index))`` (a stream the campaign never uses).
    Near the limit: eps small, and the position amplitudes of a random reference are scaled (bisection)
    so that the *actual* largest load ``(|v_xr| + |v_yr| + d|omega_r|)/V`` on a 1 ms grid over the horizon
    is ``fill (1 - eps)``, fill in [0.99, 0.999]; eq. (5) is then checked on a 0.25 ms grid (the
    Monte Carlo's all-time bound would leave the actual load far below the limit).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.gains import kt_closed_form
from ..model.paper import SEC4
from ..model.references import random_reference, sec4_reference
from ..util import config
from ..util.validate import check_choice, check_int, check_positive
from .closed_loop import initial_errors
from .montecarlo import ETA_COMBOS, RANGES, Case, default_horizon, draw_case

__all__ = [
    "SCENARIOS",
    "HARD_KINDS",
    "HARD_KEY",
    "HARD_RANGES",
    "CASE_DT",
    "sec4_case",
    "hard_case",
    "scenario_cases",
    "rebuild_case",
    "default_scenario_samples",
    "default_scenario_horizon",
]

SCENARIOS = ("sec4", "montecarlo", "hard")
#: Hard-case kinds; case ``index`` is of kind ``HARD_KINDS[index % 3]``.
HARD_KINDS = ("near-limit", "large-error", "theta-pi")
#: First spawn-key entry of the hard cases' random streams.
HARD_KEY = 9
#: What each hard kind changes from the Monte Carlo ranges (lo, hi, distribution).
HARD_RANGES = {
    "near-limit": {"eps": (1e-3, 1e-2, "log-uniform"), "fill": (0.99, 0.999, "uniform"),
                   "position_error": (1e-2, 1.0, "log-uniform, m")},
    "large-error": {"position_error": (5.0, 20.0, "log-uniform, m")},
    "theta-pi": {"pi_minus_abs_theta_e": (1e-6, 1e-2, "log-uniform, rad; sign +-1 equally likely")},
}  # fmt: skip
#: The ``dt`` recorded in the cases (the continuous-time Monte Carlo step; the comparison uses its own period).
CASE_DT = 1e-2


def default_scenario_samples(scenario: str) -> int:
    """Runs per scenario: sec4 1; montecarlo 1,000 (fast 4); hard 30 (fast 3)."""
    scenario = check_choice("scenario", scenario, SCENARIOS)
    return {"sec4": 1, "montecarlo": config.pick(1000, 4), "hard": config.pick(30, 3)}[scenario]


def default_scenario_horizon(scenario: str) -> float:
    """Horizon in s: sec4 60 (fast 4); montecarlo and hard as the campaign, 60 (fast 30)."""
    scenario = check_choice("scenario", scenario, SCENARIOS)
    return config.pick(SEC4.T, 4.0) if scenario == "sec4" else default_horizon()


def _case(index, seed, V, d, eps, alpha, mu, etas, ref, errors, horizon) -> Case:
    """A Case whose initial pose realises ``errors`` through eq. (6) at t = 0 (as ``draw_case`` does)."""
    s0 = ref.evaluate(0.0)
    xe, ye, te = errors
    th = float(s0.theta_r[0]) - te
    c, s = math.cos(th), math.sin(th)
    pose0 = (float(s0.x_r[0]) - (c * xe - s * ye), float(s0.y_r[0]) - (s * xe + c * ye), th)
    e = initial_errors(ref, pose0)
    errors0 = (float(e.x_e[0]), float(e.y_e[0]), float(e.theta_e[0]))
    kt = kt_closed_form(*errors0, d=d, eps=eps, alpha=alpha, mu=mu)
    return Case(
        index, seed, "derived", V, d, eps, alpha, mu, *etas, "closed-form", 1.0, kt, pose0, errors0, ref, CASE_DT,
        horizon,
    )  # fmt: skip


def sec4_case(horizon: float | None = None) -> Case:
    """The Sec. 4 set-up as a case (eta = tanh; k_t by eq. 14 from the initial errors: 1.6203e-04)."""
    horizon = default_scenario_horizon("sec4") if horizon is None else check_positive("horizon", horizon)
    ref = sec4_reference()
    e = initial_errors(ref, SEC4.pose0)
    errors0 = (float(e.x_e[0]), float(e.y_e[0]), float(e.theta_e[0]))
    kt = kt_closed_form(*errors0, **SEC4.kt_params)
    return Case(
        0, 0, "derived", SEC4.V, SEC4.d, SEC4.eps, SEC4.alpha, SEC4.mu, "tanh", "tanh", "tanh", "closed-form", 1.0,
        kt, tuple(SEC4.pose0), errors0, ref, CASE_DT, horizon,
    )  # fmt: skip


def _loads(ref, V: float, d: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Translational ``(|v_xr| + |v_yr|)/V`` and rotational ``d|omega_r|/V`` parts of the load at ``t``."""
    r = ref.evaluate(t)
    return (np.abs(r.v_xr[:, 0]) + np.abs(r.v_yr[:, 0])) / V, d * np.abs(r.omega_r[:, 0]) / V


def _near_limit(ref, V: float, d: float, eps: float, fill: float, horizon: float):
    """Scale the x, y amplitudes of ``ref`` so that its largest load on a 1 ms grid is ``fill (1 - eps)``.

    theta_r (hence omega_r and the rotation of eq. 4) is unchanged, so the translational load scales
    linearly with the factor and the maximum is monotone in it: bisection finds it.  Eq. (5) is then
    checked on a 0.25 ms grid; ValueError if it fails there (it has not been seen to).
    """
    t = np.arange(0.0, horizon + 1e-12, 1e-3)
    tr, rot = _loads(ref, V, d, t)
    target = fill * (1.0 - eps)
    if rot.max() >= target:
        raise ValueError(f"near-limit reference: the rotational load alone ({rot.max():.4g}) reaches the target")
    lo, hi = 0.0, 1.0
    while (hi * tr + rot).max() < target:
        hi *= 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if (mid * tr + rot).max() < target else (lo, mid)
    amp = ref.amplitude.copy()
    amp[:2] *= lo
    out = type(ref)(amp, ref.frequency, ref.phase, ref.offset)
    fine = np.arange(0.0, horizon + 1e-12, 2.5e-4)
    tr_f, rot_f = _loads(out, V, d, fine)
    if (tr_f + rot_f).max() > 1.0 - eps:
        raise ValueError("near-limit reference breaks eq. (5) between the 1 ms grid points")
    return out


def hard_case(seed: int, index: int, *, horizon: float | None = None) -> Case:
    """Hard case ``index`` (kind ``HARD_KINDS[index % 3]``, ranges :data:`HARD_RANGES`) of seed ``seed``."""
    seed = check_int("seed", seed, 0)
    index = check_int("index", index, 0)
    horizon = default_scenario_horizon("hard") if horizon is None else check_positive("horizon", horizon)
    kind = HARD_KINDS[index % len(HARD_KINDS)]
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(HARD_KEY, index)))

    def logu(lo: float, hi: float) -> float:
        return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))

    V = float(rng.uniform(*RANGES["V"][:2]))
    d = float(rng.uniform(*RANGES["d"][:2]))
    alpha = logu(*RANGES["alpha"][:2])
    mu = float(rng.uniform(*RANGES["mu"][:2]))
    ranges = HARD_RANGES.get(kind, {})
    eps = logu(*ranges.get("eps", RANGES["eps"])[:2])
    fill = ranges.get("fill", RANGES["fill"])[:2]
    ref = random_reference(rng, 1, V=V, d=d, eps=eps, n_terms=3, freq_range=RANGES["frequency"][:2], fill=fill)
    if kind == "near-limit":
        ref = _near_limit(ref, V, d, eps, float(rng.uniform(*fill)), horizon)
    r = logu(*ranges.get("position_error", RANGES["position_error"])[:2])
    phi = float(rng.uniform(0.0, 2.0 * math.pi))
    if kind == "theta-pi":
        gap = logu(*HARD_RANGES["theta-pi"]["pi_minus_abs_theta_e"][:2])
        te = (1.0 if rng.uniform() < 0.5 else -1.0) * (math.pi - gap)
    else:
        te = float(rng.uniform(-math.pi, math.pi))
    errors = (r * math.cos(phi), r * math.sin(phi), te)
    return _case(index, seed, V, d, eps, alpha, mu, ETA_COMBOS[index % len(ETA_COMBOS)], ref, errors, horizon)


def rebuild_case(scenario: str, seed: int, index: int, horizon: float) -> Case:
    """Case ``index`` of ``scenario`` (what a row's worst case names), rebuilt from the seed alone."""
    scenario = check_choice("scenario", scenario, SCENARIOS)
    if scenario == "sec4":
        if index != 0:
            raise ValueError(f"index must be 0 for the sec4 scenario (one case); got {index!r}")
        return sec4_case(horizon)
    if scenario == "montecarlo":
        return draw_case(seed, index, horizon=_horizon_for_case(horizon))
    return hard_case(seed, index, horizon=horizon)


def _horizon_for_case(horizon: float) -> float:
    """A horizon that is a whole number of Case.dt steps (Case requires it)."""
    horizon = check_positive("horizon", horizon)
    n = round(horizon / CASE_DT)
    if n < 1 or abs(horizon / CASE_DT - n) > 1e-9 * n:
        raise ValueError(f"horizon must be a positive multiple of {CASE_DT:g} s; got {horizon!r}")
    return horizon


def scenario_cases(scenario: str, *, samples: int | None = None, seed: int = 0, horizon: float | None = None):
    """The cases of ``scenario``: ``samples`` of them (default :func:`default_scenario_samples`), indices 0.."""
    scenario = check_choice("scenario", scenario, SCENARIOS)
    samples = default_scenario_samples(scenario) if samples is None else check_int("samples", samples, 1)
    horizon = default_scenario_horizon(scenario) if horizon is None else _horizon_for_case(horizon)
    seed = check_int("seed", seed, 0)
    if scenario == "sec4" and samples != 1:
        raise ValueError(f"samples must be 1 for the sec4 scenario (one set-up); got {samples!r}")
    return [rebuild_case(scenario, seed, i, horizon) for i in range(samples)]
