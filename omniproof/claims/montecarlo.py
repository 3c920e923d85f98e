"""Monte Carlo claims: random admissible setups simulated under the law (15), derived and as printed.

Ids: ``mc-derived-inputs-inside``, ``mc-derived-lyapunov``, ``mc-derived-gains-nonnegative``,
``mc-derived-converge``, the same with ``mc-printed-`` (eq. (15) exactly as printed), and
``mc-kt-conservativeness`` (k_t above the bound (13)).  Method: simulation (fixed-step RK4 over random
references satisfying eq. (5), random initial poses, random V, d, eps, alpha, mu, three etas;
:mod:`omniproof.simulation.montecarlo`).  Evidence, not proof; a violation found is a refutation whose worst case
replays alone (:func:`omniproof.simulation.replay.replay`) and whose worst state replays through
:func:`omniproof.control` (:func:`omniproof.simulation.replay.witness`).
"""

from __future__ import annotations

import functools
from dataclasses import replace

from ..simulation.kt_probe import PROBE_HORIZON, PROBE_SAMPLES, KtProbe, kt_probe
from ..simulation.montecarlo import (
    CONV_TOL,
    ETA_COMBOS,
    GAIN_TOL,
    LOAD_TOL,
    LYAP_TOL,
    PROBE_FACTORS,
    RANGES,
    Campaign,
    default_horizon,
    default_samples,
    run_campaign,
)
from ..simulation.replay import replay, witness
from ..util import config
from . import Outcome, claim, decide

__all__ = ["SEED", "campaign", "probe"]

#: Seed of the claims' campaigns (every trajectory is child ``index`` of ``SeedSequence(SEED)``).
SEED = 2026


@functools.cache
def _campaign(variant: str, fast: bool) -> Campaign:
    return run_campaign(default_samples(), SEED, variant=variant, horizon=default_horizon())


def campaign(variant: str) -> Campaign:
    """The claims' campaign for ``variant`` at the current sizes (cached per process)."""
    return _campaign(variant, config.fast_mode())


@functools.cache
def _probe(fast: bool) -> KtProbe:
    return kt_probe(PROBE_SAMPLES.value(), SEED, variant="derived", horizon=PROBE_HORIZON.value())


def probe() -> KtProbe:
    """The claims' k_t probe (derived law) at the current sizes (cached per process)."""
    return _probe(config.fast_mode())


def _sizes() -> str:
    n, t = default_samples(), default_horizon()
    return f"N = {n} trajectories, seed {SEED}, horizon {t:g} s, RK4 dt 0.01 s" + (
        " (fast mode)" if config.fast_mode() else ""
    )


def _ranges() -> str:
    return "; ".join(f"{k} in [{lo:g}, {hi:g}] ({how})" for k, (lo, hi, how) in RANGES.items())


def _assumptions(variant: str, check: str) -> tuple[str, ...]:
    law = "law (15) as derived (d|omega_B|, eta_3)" if variant == "derived" else "law (15) exactly as printed"
    return (
        law,
        "sizes: " + _sizes(),
        "random references: 3 sinusoids per coordinate, eq. (5) holds at all t by a provable bound",
        "sampled: " + _ranges(),
        "(eta_1, eta_2, eta_3) cycle through " + ", ".join("/".join(c) for c in ETA_COMBOS),
        "k_t by the closed form after eq. (13) (eq. 14) from the initial errors",
        "checked at every RK4 step: " + check,
    )


_A = f"(a) load (|v_x| + |v_y| + d|omega|)/V <= 1 + {LOAD_TOL:g} (rounding), i.e. every |v_iw| <= V"
_B = f"(b) V(t_(k+1)) - V(t_k) <= {LYAP_TOL:g} V(0) (integration error; justified by halving dt on the worst case)"
_C = f"(c) k_x, k_y, k_theta >= {-GAIN_TOL:g} exactly"
_D = f"(d) max(|x_e|, |y_e|, |theta_e|) <= {CONV_TOL:g} from some time on up to the horizon"


def _data(c: Campaign) -> dict:
    d = c.to_dict()
    keep = (
        "samples seed variant horizon dt kt_rule kt_factor tolerance violations max_load max_load_B lyapunov_increases "
        "max_lyapunov_increase_relative negative_gains min_gain converged max_final_error max_time_to_tol"
    ).split()
    return {k: d[k] for k in keep}


def _cex(c: Campaign, kind: str) -> tuple[dict, bool, dict]:
    """Worst case, whether its lone replay reproduces it exactly, and the witness state."""
    worst = c.worst(kind)
    again = replay(worst.to_dict())
    w = witness(worst, kind)
    return worst.to_dict(), again == worst.result, w.to_dict()


def _inside(variant: str) -> Outcome:
    c = campaign(variant)
    ok = c.violations == 0
    worst, reproduces, w = _cex(c, "load")
    ev = (
        f"{variant} law, {c.samples} random trajectories (seed {c.seed}), every RK4 step: {c.violations} with load > "
        f"1 + {LOAD_TOL:g}; max load {worst['result']['max_load']:.9f}"
    )
    details = (
        f"Octahedron load of eq. (3) at every step of {c.samples} trajectories ({_sizes()}).\n\n"
        f"- violations: {c.violations}; max load {worst['result']['max_load']:.9f} (trajectory {worst['index']}, "
        f"t = {worst['result']['max_load_time']:.2f} s); max load of B {_data(c)['max_load_B']:.6f}\n"
        f"- worst case replayed alone reproduces it exactly: {reproduces}\n"
        f"- worst state through omniproof.control: load {w['load']:.9f} at t = {w['t']:.2f} s "
        f"(x_e {w['x_e']:.4g}, y_e {w['y_e']:.4g}, theta_e {w['theta_e']:.4g})"
    )
    cex = None
    if not ok:
        ok_replay = reproduces and w["load"] > 1.0 + LOAD_TOL
        cex = {"case": worst, "witness": w, "replay_reproduces": reproduces, "witness_violates": ok_replay}
        if not ok_replay:
            return decide(None, ev + "; the violation did not replay", details=details, data=_data(c))
    return decide(ok, ev, counterexample=cex, details=details, data=_data(c))


def _lyapunov(variant: str) -> Outcome:
    c = campaign(variant)
    ok = c.lyapunov_increases == 0
    worst, reproduces, w = _cex(c, "lyapunov")
    case = c.worst("lyapunov")
    half = replay(replace(case, dt=case.dt / 2, result=None))
    inc, inc_half = worst["result"]["lyapunov_increase_rel"], half.lyapunov_increase_rel
    ev = (
        f"{variant} law, {c.samples} random trajectories (seed {c.seed}): {c.lyapunov_increases} with a step increase "
        f"of V > {LYAP_TOL:g} V(0); largest {inc:.2g} V(0) (at dt/2: {inc_half:.2g}); max exact Vdot on the worst "
        f"replay {w['vdot']:.2g}"
    )
    details = (
        f"V(t) of eq. (10) at every step of {c.samples} trajectories ({_sizes()}).\n\n"
        f"- trajectories with an increase above {LYAP_TOL:g} V(0): {c.lyapunov_increases}\n"
        f"- worst relative increase {inc:.3g} (trajectory {worst['index']}); the same trajectory at dt/2: "
        f"{inc_half:.3g} (RK4 integration error shrinks like dt^5, by about 32; a real increase, one step of "
        "Vdot > 0, only like dt, by about 2)\n"
        f"- largest exact Vdot = x_e xdot_e + y_e ydot_e + theta_e thetadot_e/k_t (eq. 7, inputs by "
        f"omniproof.control) over the states of that replay: {w['vdot']:.3g} at t = {w['t']:.2f} s\n"
        f"- worst case replayed alone reproduces it exactly: {reproduces}"
    )
    cex = None
    if not ok:
        real = reproduces and w["vdot"] > 0 and inc_half > LYAP_TOL
        cex = {"case": worst, "witness": w, "replay_reproduces": reproduces, "increase_at_half_dt": inc_half}
        if not real:
            return decide(None, ev + "; the increase did not replay as Vdot > 0", details=details, data=_data(c))
    data = _data(c) | {"worst_increase_at_half_dt": inc_half, "worst_replay_max_vdot": w["vdot"]}
    return decide(ok, ev, counterexample=cex, details=details, data=data)


def _gains(variant: str) -> Outcome:
    c = campaign(variant)
    ok = c.negative_gains == 0
    worst, reproduces, w = _cex(c, "gain")
    ev = (
        f"{variant} law, {c.samples} random trajectories (seed {c.seed}), every RK4 step: {c.negative_gains} with a "
        f"negative gain; min(k_x, k_y, k_theta) = {_data(c)['min_gain']:.4g}"
    )
    details = (
        f"Gains k_x, k_y, k_theta as the law defines them (printed variant: the printed k_theta, without the "
        f"division by theta_e) at every step of {c.samples} trajectories ({_sizes()}).\n\n"
        f"- trajectories with a negative gain: {c.negative_gains}\n"
        f"- smallest gain {_data(c)['min_gain']:.6g} (trajectory {worst['index']}); through omniproof.control at "
        f"t = {w['t']:.2f} s: k_x {w['kx']:.4g}, k_y {w['ky']:.4g}, k_theta {w['k_theta']:.4g} "
        f"(theta_e {w['theta_e']:.4g})\n"
        f"- worst case replayed alone reproduces it exactly: {reproduces}"
    )
    cex = None
    if not ok:
        cex = {"case": worst, "witness": w, "replay_reproduces": reproduces}
        if not (reproduces and w["value"] < -GAIN_TOL):
            return decide(None, ev + "; the negative gain did not replay", details=details, data=_data(c))
    return decide(ok, ev, counterexample=cex, details=details, data=_data(c))


def _converge(variant: str) -> Outcome:
    c = campaign(variant)
    d = _data(c)
    ok = c.converged == c.samples
    ev = (
        f"{variant} law, {c.samples} random trajectories (seed {c.seed}): {c.converged} with all errors <= "
        f"{CONV_TOL:g} by T = {c.horizon:g} s; max final error {d['max_final_error']:.2g}"
        + ("" if d["max_time_to_tol"] is None else f", latest time to tolerance {d['max_time_to_tol']:.1f} s")
    )
    worst = c.worst("convergence").to_dict()
    details = (
        f"Convergence of the errors (6) at the horizon over {c.samples} trajectories ({_sizes()}).\n\n"
        f"- converged: {c.converged} of {c.samples}; max final error {d['max_final_error']:.3g} "
        f"(trajectory {worst['index']})\n"
        "- a finite horizon cannot refute an asymptotic statement: a trajectory still above the tolerance at T "
        "makes the check inconclusive, not refuted"
    )
    return decide(True if ok else None, ev, details=details, data=d)


def _claim(variant: str, kind: str, statement: str, section: str, check_text: str, fn):
    cid = f"mc-{variant}-{kind}"

    @claim(
        cid, section=section, statement=statement, method="simulation", assumptions=_assumptions(variant, check_text)
    )
    def check() -> Outcome:
        return fn(variant)

    check.__name__ = f"check_{cid.replace('-', '_')}"
    return check


_INSIDE = (
    "the control inputs are always in the area of input constraints (Sec. 4); "
    "the inputs will be located in the restricted area (Sec. 5)"
)
_LYAP = "When the conditions k_x, k_y, k_theta, k_t > 0 are satisfied, we can infer Vdot <= 0 and V(t) <= V(0)."
_GAINS = "Where k_x, k_y, k_theta are positive time-varying parameters and k_t is positive constants."
_CONV = "the tracking errors will converge to zero with the control law (15)"

for _v in ("derived", "printed"):
    _claim(_v, "inputs-inside", _INSIDE, "4", _A, _inside)
    _claim(_v, "lyapunov", _LYAP, "3.1", _B, _lyapunov)
    _claim(_v, "gains-nonnegative", _GAINS, "3.2", _C, _gains)
    _claim(_v, "converge", _CONV, "4", _D, _converge)


@claim(
    "mc-kt-conservativeness",
    section="3.2",
    statement="If the condition (13) holds, OB is in the octahedron.",
    method="simulation",
    assumptions=(
        "law (15) as derived",
        "k_t = factor x (closed form after eq. (13), eq. 14), factors " + ", ".join(f"{f:g}" for f in PROBE_FACTORS),
        f"sizes: N = {PROBE_SAMPLES.full} trajectories (fast mode {PROBE_SAMPLES.fast}), seed {SEED}, "
        f"horizon {PROBE_HORIZON.full:g} s (fast mode {PROBE_HORIZON.fast:g} s), RK4 dt 0.01 s",
        "the same random setups as the mc-derived-* claims (first N of them)",
        f"violation: wheel limit (a), load > 1 + {LOAD_TOL:g}, at some RK4 step; B outside: load_B >= 1",
    ),
)
def check_mc_kt_conservativeness() -> Outcome:
    p = probe()
    i1 = p.factors.index(1.0)
    ok = p.violations[i1] == 0 and p.b_outside[i1] == 0
    safe = "none" if p.largest_safe_factor is None else f"{p.largest_safe_factor:g}"
    first = "none seen" if p.first_violating_factor is None else f"{p.first_violating_factor:g}"
    ev = (
        f"derived law, {p.samples} trajectories: no wheel-limit violation and B inside at factor 1; "
        f"largest factor without violation {safe}, first violating factor {first}"
        if ok
        else f"derived law, {p.samples} trajectories: {p.violations[i1]} violations, {p.b_outside[i1]} with B outside "
        "at factor 1 (k_t as the bound prescribes)"
    )
    details = (
        "k_t multiplied by factors above the bound (13) on the same trajectories.\n\n```\n"
        + "\n".join(p.table_lines())
        + "\n```"
    )
    cex = None
    if not ok:
        again = replay(p.worst)
        cex = {"case": p.worst, "replay_reproduces": again.to_dict() == p.worst["result"]}
    return decide(ok, ev, counterexample=cex, details=details, data=p.to_dict())
