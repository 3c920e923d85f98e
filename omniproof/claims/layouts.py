"""Claims per wheel layout: which of the paper's statements (eq. 3, 5, 12, 13, 15, Sec. 3.1-4) carry over to bases
other than the paper's robot.

For each preset of :data:`omniproof.model.base.PRESETS` (``mecanum``: the paper's robot; ``kiwi``: three omni
wheels at 120 degrees; ``x-drive``: four omni wheels in an X; ``irregular``: five omni wheels with unequal limits)
the ids are ``layout-<name>-...``:

* ``-polytope``  (eq. 3)   P's facets and vertices, exact (sympy), cross-checked by scipy's convex hull;
* ``-law-inside`` (eq. 15) the construction by ray casting keeps every input in P (z3, exact numbers);
* ``-gains-positive``      gains >= 0, and > 0 for 0 < eta < 1 (the paper's eta properties alone: a gain can be 0);
* ``-reference-condition`` (eq. 5, 12) does (5) put OA in (1 - eps) P for every theta_e?  If not: a counterexample
  that replays, and the condition that does (proved);
* ``-kt-bound`` (eq. 13)   the chain of Sec. 3.2 on P: (13) and its closed form with d replaced by the base's D;
* ``-invariance``          the inductive step: on {V <= Vbar}, Vbar > V(0), B is strictly inside P and Vdot <= 0;
* ``-mc-inputs-inside``, ``-mc-lyapunov``, ``-mc-gains-nonnegative``, ``-mc-converge``: Monte Carlo on the base.

Why the irregular base: five wheels (ten wheel half-spaces, a 10-facet P that is neither an octahedron nor a
parallelepiped), unequal limits (a fifth, weaker motor), no symmetry under omega -> -omega (so it tests whether (5)
is enough), and rational entries (a 3-4-5 geometry) so that its z3 obligations stay in rational arithmetic.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..model.base import PRESETS, OmniBase
from ..model.controller import control
from ..model.eta import check_eta, eta_clip
from ..proofs.base_chain import base_chain, invariance, reference_condition, replay_reference_witness
from ..proofs.base_law import gain_witness, law_lemmas, replay_gain_witness
from ..proofs.chain import sinc_bound_check
from ..proofs.smt import ProofResult, chain_status, obligations_markdown
from ..simulation.montecarlo import (
    CONV_TOL,
    ETA_COMBOS,
    LAYOUT_HORIZON,
    LAYOUT_SAMPLES,
    LOAD_TOL,
    LYAP_TOL,
    RANGES,
    Campaign,
    run_campaign,
)
from ..simulation.replay import replay, witness
from ..symbolic.polytope import polytope_check
from ..util import config
from ..util.markdown import Tabular, md_table
from . import Outcome, claim, decide, run_claim

__all__ = [
    "LAYOUTS",
    "SEED",
    "campaign",
    "campaigns",
    "layout_samples",
    "layout_horizon",
    "layout_ids",
    "LayoutFindings",
    "layout_findings",
]

#: The layouts of the claims, in order.
LAYOUTS: tuple[str, ...] = ("mecanum", "kiwi", "x-drive", "irregular")
#: Seed of the layout campaigns (trajectory i is child i of SeedSequence(SEED), as in the paper's campaigns).
SEED = 2026
_DESCRIPTION = {
    "mecanum": "the paper's robot: mecanum rows of eq. (2), L_x = 0.4, L_y = 0.3 (d = 0.7), V = 2",
    "kiwi": "three omni wheels at 90, 210, 330 degrees on R = 0.2, tangential, V = 1",
    "x-drive": "four omni wheels at 45, 135, 225, 315 degrees on R = 0.25, tangential, V = 1.5",
    "irregular": "four tangential omni wheels at (+-0.2, +-0.15) with V = 1, a fifth at (0.25, 0) driving sideways "
    "with V_5 = 0.5",
}


def layout_samples() -> int:
    """Trajectories per layout campaign: 10,000 (fast mode: 12, two per eta combination; :data:`LAYOUT_SAMPLES`)."""
    return LAYOUT_SAMPLES.value()


def layout_horizon() -> float:
    """Horizon of the layout campaigns: 60 s (fast mode 30 s; its 12 trajectories converge by 24.1 s)."""
    return LAYOUT_HORIZON.value()


@functools.cache
def _campaign(name: str, fast: bool) -> Campaign:
    return run_campaign(layout_samples(), SEED, horizon=layout_horizon(), base=PRESETS[name])


def campaign(name: str) -> Campaign:
    """The claims' Monte Carlo campaign on preset ``name`` at the current sizes (cached per process)."""
    return _campaign(name, config.fast_mode())


def campaigns() -> tuple[Campaign, ...]:
    """The campaigns of every layout, in :data:`LAYOUTS` order."""
    return tuple(campaign(n) for n in LAYOUTS)


def layout_ids(kind: str) -> tuple[str, ...]:
    """The ids ``layout-<name>-<kind>`` of every layout (``kind`` as in the module docstring)."""
    if kind not in _CHECKS:
        raise ValueError(f"kind must be one of {', '.join(_CHECKS)}; got {kind!r}")
    return tuple(f"layout-{n}-{kind}" for n in LAYOUTS)


def _base_text(name: str) -> str:
    b = PRESETS[name]
    return f"{name} base ({_DESCRIPTION[name]}); rows a_i and limits V_i exact: {b.exact_matrix.tolist()}, " + str(
        list(b.exact_limits)
    )


def _truth(status: str) -> bool | None:
    return {"proved": True, "counterexample": False}.get(status)


def _secs(results) -> float:
    return sum(r.seconds for r in results)


# ------------------------------------------------------------------------------------------------ polytope


def _polytope(name: str) -> Outcome:
    p = polytope_check(PRESETS[name])
    ev = (
        f"{name}: {len(p.vertices)} vertices, {len(p.facets)} facets ({p.shape}), exact; every vertex at load 1: "
        f"{p.vertices_on_boundary}; scipy hull agrees: {p.hull_agrees} (max plane error {p.max_hull_error:.1e})"
    )
    details = (
        p.markdown()
        + f"\n\nRedundant wheel half-spaces: {', '.join(p.redundant) or 'none'}. Euler V - E + F = 2: {p.euler}. "
        "Vertices: every triple of wheel planes solved exactly (sympy), kept when inside P; facets: the half-spaces "
        "whose plane holds an affinely 2-dimensional set of vertices. Cross-check: scipy.spatial.ConvexHull of the "
        "float vertices (numeric)."
    )
    data = {"vertices": list(p.vertices), "facets": list(p.facets), "shape": p.shape, "redundant": list(p.redundant)}
    return decide(p.holds, ev, details=details, data=data)


# ------------------------------------------------------------------------------------------------ the law


def _sample_inside(base: OmniBase, n: int, seed: int) -> dict[str, float]:
    """Random states with B inside P through omniproof.control (evidence, not proof); on mecanum also the derived
    law (15) of the paper's robot for comparison."""
    rng = np.random.default_rng(seed)
    xe, ye = rng.normal(size=(2, n)) * rng.choice([0.01, 1.0, 5.0], size=(2, n))
    te = rng.uniform(-math.pi, math.pi, n)
    xe[: n // 10] = 0.0
    vr = rng.normal(size=(3, n))
    vr *= rng.uniform(0.0, 0.95, n) / base.reference_load(*vr)
    kt = rng.uniform(1e-5, 1e-3, n)
    r = control(xe, ye, te, *vr, base=base, kt=kt, eta="tanh")
    out = {
        "n": n,
        "seed": seed,
        "max_load": float(base.load(r.vx, r.vy, r.omega).max()),
        "max_load_B": float(r.load_B.max()),
        "min_gain": float(min(r.kx.min(), r.ky.min(), r.k_theta.min())),
    }
    if base.name == "mecanum":
        d = float(base.matrix[1, 2])
        p = control(xe, ye, te, *vr, V=float(base.limits[0]), d=d, kt=kt, eta="tanh", variant="derived")
        out["max_abs_diff_to_derived_15"] = float(
            max(np.max(np.abs(getattr(r, f) - getattr(p, f))) for f in ("vx", "vy", "omega", "kx", "ky", "k_theta"))
        )
    return out


def _law_inside(name: str) -> Outcome:
    base = PRESETS[name]
    L = law_lemmas(base)
    s = _sample_inside(base, config.pick(100_000, 10_000), 815)
    holds = _truth(L.inside)
    if holds and s["max_load"] > 1 + LOAD_TOL:
        holds = None  # a sample outside would contradict the proof: the model, not the law, is then in doubt
    lemmas = [*L.rows, *L.mins]
    ev = (
        f"{name}: B strictly inside => C, D, E in P: {L.inside} ({len(lemmas)} z3 lemmas, {_secs(lemmas):.2f} s; "
        f"{L.numbers}); {s['n']} sampled states: max load {s['max_load']:.9f}"
    )
    if "max_abs_diff_to_derived_15" in s:
        ev += f"; equals the derived (15) to {s['max_abs_diff_to_derived_15']:.1e}"
    details = (
        "Each step of the construction moves a point Q of P along one axis by f t, 0 <= f <= 1, with t the ray length "
        "to the boundary (the code's min over the wheels). Lemmas row[k, j, s]: wheel j stays within its limit, for "
        "every Q in P and every 0 <= t <= t_j; min[k]: the code's min is <= every t_j (and >= 0 for Q in P, so its "
        "clamp is a no-op). Chained: B strictly inside => C in P => D in P => E in P.\n\n"
        + obligations_markdown(lemmas)
        + f"\n\nSampling (evidence): {s}"
    )
    return decide(holds, ev, details=details, data={"sampling": s, "numbers": L.numbers}, obligations=lemmas)


def _gains_positive(name: str) -> Outcome:
    base = PRESETS[name]
    L = law_lemmas(base)
    w = gain_witness(base)
    rep = replay_gain_witness(w) if w.inputs is not None else None
    strict = [*L.rows, *L.rows_strict, *L.mins, L.gain_nonneg, L.gain_pos]
    corr = all(r.proved for r in strict)
    printed_holds = False if (rep is not None and rep["violated"]) else (True if w.result.proved else None)
    cex = None
    if rep is not None and rep["violated"]:
        cex = {k: (round(v, 12) if isinstance(v, float) else v) for k, v in rep.items()} | {"z3_model": w.result.model}
    clip = check_eta(eta_clip)
    ev = (
        f"{name}: eta = min(x, 1) (paper-admissible: {clip.paper}) puts a point on the boundary of P: "
        + (f"replay {w.gain} = {rep['gain']:.3g} with its error nonzero" if rep else "no witness found")
        + f"; with 0 < eta < 1 every gain > 0: {'proved' if corr else 'not proved'} ({_secs(strict):.2f} s)"
    )
    return decide(
        printed_holds,
        ev,
        corrected_holds=corr,
        corrected="k_x, k_y, k_theta >= 0 always, and > 0 whenever their error is nonzero, if 0 < eta(x) < 1 for "
        "0 < x < inf (then B, C, D are strictly inside P and every ray has positive length)",
        counterexample=cex,
        details=obligations_markdown([w.result, *strict]) + f"\n\nWitness replayed through omniproof.control: {rep}",
        data={"witness": rep},
        obligations=[w.result, *strict],
    )


# ------------------------------------------------------------------------------------------------ (5), (12)


def _reference_condition(name: str) -> Outcome:
    base = PRESETS[name]
    R = reference_condition(base)
    holds = _truth(R.eq5_status)
    cex = None
    rep = replay_reference_witness(R) if holds is False else None
    if holds is False:
        if rep is None or not rep["replays"]:
            return decide(
                None, f"{name}: (5) => (12) fails for some wheel, but no witness replays", obligations=R.results
            )
        cex = {k: (round(v, 12) if isinstance(v, float) else v) for k, v in rep.items()}
        cex["z3_model"] = R.witness.model
    corr = _truth(R.sym_status)
    ev = (
        f"{name}: eq. (5) => OA in (1 - eps) P for every theta_e: {R.eq5_status}"
        + (
            f" (replay: reference load {rep['reference_load']:.4f} <= 1 - eps = {1 - rep['eps']:.4f}, theta_e = "
            f"{rep['theta_e']:.4f}, x_e = y_e = 0: load_B = {rep['load_B']:.4f}, control() refuses it)"
            if rep
            else ""
        )
        + f"; (5) for (v_xr, v_yr, +-omega_r) => (12): {R.sym_status}"
        + f"; P symmetric under omega -> -omega: {base.omega_symmetric}"
    )
    return decide(
        holds,
        ev,
        corrected_holds=corr,
        corrected="the reference condition on this base: max(load(v_xr, v_yr, omega_r), load(v_xr, v_yr, -omega_r)) "
        "<= 1 - eps (OmniBase.reference_load); then OA is in (1 - eps) P for every theta_e (eq. 12), and B is "
        "strictly inside P under (13) (claim layout-" + name + "-kt-bound)",
        counterexample=cex,
        details=obligations_markdown(R.results) + (f"\n\nReplay of the witness: {rep}" if rep else ""),
        data={"omega_symmetric": base.omega_symmetric, "replay": rep},
        obligations=R.results,
    )


# ------------------------------------------------------------------------------------------------ (13)


def _kt_bound(name: str) -> Outcome:
    base = PRESETS[name]
    C = base_chain(base)
    sc = sinc_bound_check()
    res = list(C.results)
    holds = _truth(C.status)
    if holds and not sc.holds:
        holds = None
    closed = C.steps["5-closed"][0]
    from ..model.gains import kt_closed_form, kt_from_bound

    D = float(C.D)
    k13 = kt_from_bound(0.5, -0.2, math.pi / 4, d=D, eps=0.01, alpha=1.0, mu=0.99)
    k14 = kt_closed_form(0.5, -0.2, math.pi / 4, d=D, eps=0.01, alpha=1.0, mu=0.99)
    cond = "eq. (5)" if base.omega_symmetric else "eq. (5) for (v_xr, v_yr, +-omega_r) (claim -reference-condition)"
    ev = (
        f"{name}: D = rho_w max(h_x, h_y) = {C.D} = {D:.6g} (rho_w = {C.rho_w}, h = {C.h[0]}, {C.h[1]}); "
        f"chain on P {C.status} ({len(res)} z3 lemmas, {_secs(res):.2f} s), closed form step 5 {closed.status}; "
        f"k_t for Sec. 4's errors: (13) {k13:.5e}, closed form {k14:.5e}"
    )
    details = (
        f"The chain of Sec. 3.2 redone on P with {cond}: per wheel j, |a_j.B|/V_j <= |a_j.OA|/V_j + "
        "rho_w k_t |W sigma| <= 1 - eps + D k_t (|x_e| + |y_e|) <= 1 - eps + D k_t sqrt(4 V(t)) <= 1 - eps + "
        "2 D k_t sqrt(V(0)) < 1 - eps "
        "+ mu eps < 1. Hence (13) on P: k_t = mu eps / (2 D sqrt(V(0)) + alpha), and its closed form "
        "k_t = (-theta_e(0)^2 D + sqrt(theta_e(0)^4 D^2 + 2 (a + 2 alpha) mu^2 eps^2)) / (2 (a + 2 alpha) D), "
        "a = x_e(0)^2 + y_e(0)^2. |sin x / x| <= 1 is checked separately (sympy and a grid: "
        f"{sc.holds}).\n\n" + obligations_markdown(res)
    )
    data = {"D": str(C.D), "D_float": D, "rho_w": str(C.rho_w), "h": [str(h) for h in C.h]}
    data |= {"kt_eq13_sec4_errors": k13, "kt_closed_form_sec4_errors": k14}
    return decide(holds, ev, details=details, data=data, obligations=res)


def _invariance(name: str) -> Outcome:
    base = PRESETS[name]
    C, L, Inv = base_chain(base), law_lemmas(base), invariance(base)
    R = reference_condition(base)
    parts = {
        "chain (steps 1-3, 6, conclusion)": [r for k in ("1", "2a", "2b", "2c", "2d", "3", "6") for r in C.steps[k]]
        + list(C.steps["conclusion"]),
        "steps 4-5 on {V <= Vbar}": list(Inv.enlarged),
        "reference condition": list(R.sym_rows),
        "gains >= 0 (law lemmas)": [*L.rows, *L.mins, L.gain_nonneg],
        "Vdot <= 0": [Inv.vdot],
    }
    allr: list[ProofResult] = [r for rs in parts.values() for r in rs]
    status = chain_status(allr)
    ev = (
        f"{name}: on {{V <= Vbar}}, Vbar > V(0), B strictly inside P and Vdot <= 0: {status} "
        f"({len(allr)} z3 obligations, {_secs(allr):.2f} s); {{V <= V(0)}} is forward invariant (first-exit argument)"
    )
    details = (
        "Obligations: "
        + "; ".join(f"{k}: {chain_status(v)}" for k, v in parts.items())
        + ". Vbar = (sqrt(V(0)) + alpha/(4D))^2 for (13), V(0) + alpha/2 for the closed form. Invariance of {V <= "
        "V(0)}: if V(t_2) > V(0), take t_1 = sup{t <= t_2 : V(t) <= V(0)}; V(t_1) = V(0) < Vbar, so V <= Vbar on some "
        "[t_1, t_1 + tau], where Vdot <= 0 keeps V <= V(0): a contradiction. (A sublevel set on which Vdot <= 0, with "
        "a margin, is forward invariant; solutions read as absolutely continuous, Vdot almost everywhere.)\n\n"
        + obligations_markdown([*Inv.enlarged, Inv.vdot])
    )
    data = {"parts": {k: chain_status(v) for k, v in parts.items()}}
    return decide(_truth(status), ev, details=details, data=data, obligations=allr)


# ------------------------------------------------------------------------------------------------ Monte Carlo


def _sizes() -> str:
    fast = " (fast mode)" if config.fast_mode() else ""
    return f"N = {layout_samples()} trajectories, seed {SEED}, horizon {layout_horizon():g} s, RK4 dt 0.01 s{fast}"


def _mc_assumptions(name: str, check: str) -> tuple[str, ...]:
    ranges = "; ".join(f"{k} in [{lo:g}, {hi:g}] ({how})" for k, (lo, hi, how) in RANGES.items() if k not in "Vd")
    return (
        _base_text(name),
        "law: the construction of Sec. 3.2 on P by ray casting (omniproof.control(base=...))",
        "sizes: " + _sizes(),
        "random references: 3 sinusoids per coordinate; the all-time bound of base.reference_load is fill (1 - eps)",
        "sampled: " + ranges,
        "(eta_1, eta_2, eta_3) cycle through " + ", ".join("/".join(c) for c in ETA_COMBOS),
        "k_t by the closed form after eq. (13) with d replaced by the base's D (claim -kt-bound)",
        "checked at every RK4 step: " + check,
    )


def _mc_data(c: Campaign) -> dict:
    d = c.to_dict()
    keep = (
        "samples seed horizon dt violations max_load max_load_B lyapunov_increases max_lyapunov_increase_relative "
        "negative_gains min_gain converged max_final_error max_time_to_tol"
    ).split()
    return {k: d[k] for k in keep}


def _mc_inside(name: str) -> Outcome:
    c = campaign(name)
    worst = c.worst("load")
    w = witness(worst, "load")
    # the campaign runs on the fast kernel, the witness through omniproof.control (numpy): equal to rounding
    gap = abs(w.load - worst.result.max_load)
    reproduces = gap <= 1e-12 * max(1.0, abs(worst.result.max_load))
    ok = c.violations == 0
    ev = (
        f"{name}: {c.samples} trajectories, every RK4 step: {c.violations} with load > 1 + {LOAD_TOL:g}; max load "
        f"{worst.result.max_load:.9f}; the worst case replays (through omniproof.control at t = {w.t:.2f} s: load "
        f"{w.load:.9f}, equal to rounding, |difference| {gap:.1e} <= 1e-12: {reproduces})"
    )
    cex = None
    if not ok:
        cex = {"case": worst.to_dict(), "witness": w.to_dict()}
        if not (reproduces and w.load > 1 + LOAD_TOL):
            return decide(None, ev + "; the violation did not replay", data=_mc_data(c))
    data = _mc_data(c) | {"worst_case": worst.to_dict(), "worst_replay": w.to_dict(), "replay_reproduces": reproduces}
    return decide(ok if reproduces else None, ev, counterexample=cex, data=data)


def _mc_worst(name: str, kind: str) -> Outcome:
    """(b) ``kind="lyapunov"`` or (c) ``kind="gain"``: counts, worst value, and a replayed witness on a violation."""
    c = campaign(name)
    d = _mc_data(c)
    if kind == "lyapunov":
        bad = c.lyapunov_increases
        ev = f"{name}: {c.samples} trajectories: {bad} with a step increase of V > {LYAP_TOL:g} V(0); "
        ev += f"largest {d['max_lyapunov_increase_relative']:.2g} V(0)"
    else:
        bad = c.negative_gains
        ev = f"{name}: {c.samples} trajectories, every RK4 step: {bad} with a negative gain; "
        ev += f"min(k_x, k_y, k_theta) = {d['min_gain']:.4g}"
    cex = None
    if bad:
        case = c.worst(kind)
        w = witness(case, kind)
        again = replay(case.to_dict())
        cex = {"case": case.to_dict(), "witness": w.to_dict(), "replay_reproduces": again == case.result}
        real = w.vdot > 0 if kind == "lyapunov" else w.value < 0
        if not (cex["replay_reproduces"] and real):
            return decide(None, ev + "; the violation did not replay", data=d)
    return decide(bad == 0, ev, counterexample=cex, data=d)


def _mc_lyapunov(name: str) -> Outcome:
    return _mc_worst(name, "lyapunov")


def _mc_gains(name: str) -> Outcome:
    return _mc_worst(name, "gain")


def _mc_converge(name: str) -> Outcome:
    c = campaign(name)
    d = _mc_data(c)
    ok = c.converged == c.samples
    ev = (
        f"{name}: {c.samples} trajectories: {c.converged} with all errors <= {CONV_TOL:g} by T = {c.horizon:g} s; "
        f"max final error {d['max_final_error']:.2g}"
        + ("" if d["max_time_to_tol"] is None else f", latest time to tolerance {d['max_time_to_tol']:.1f} s")
    )
    return decide(True if ok else None, ev, data=d)


# ------------------------------------------------------------------------------------------------ registry

_STATEMENTS = {
    "polytope": ("2.2", "symbolic identity", "The input limits can be described as an octahedron in three-dimensional "
                 "space (3) [on this base: the polytope P = {|a_i . u| <= V_i}, its facets and vertices]"),
    "law-inside": ("3.2", "solver proof", "we come up with a geometric method ... BC = eta_1(|x_e|) BM, CD = "
                   "eta_2(|y_e|) CN, DE = eta_3(|theta_e|) DP [on P by ray casting]: the control inputs are always "
                   "in the area of input constraints"),
    "gains-positive": ("3.2", "solver proof", "k_x, k_y, k_theta are positive time-varying parameters, designed by "
                       "the construction for eta with the three stated features [on P]"),
    "reference-condition": ("3.2", "solver proof", "According to the equation (5), (12): OA is in the input area "
                            "[on P, for every theta_e]"),
    "kt-bound": ("3.2", "solver proof", "If the condition (13) holds, OB is in the octahedron [on P, with d replaced "
                 "by the base's lever D; also for the closed form]"),
    "invariance": ("3.1", "solver proof", "we can infer Vdot <= 0 and V(t) <= V(0) [the inductive step of the k_t "
                   "argument on P: on {V <= V(0)} B is strictly inside P and Vdot <= 0]"),
    "mc-inputs-inside": ("4", "simulation", "the control inputs are always in the area of input constraints [on P]"),
    "mc-lyapunov": ("3.1", "simulation", "When the conditions k_x, k_y, k_theta, k_t > 0 are satisfied, we can infer "
                    "Vdot <= 0 and V(t) <= V(0) [on P]"),
    "mc-gains-nonnegative": ("3.2", "simulation", "k_x, k_y, k_theta are positive time-varying parameters [on P]"),
    "mc-converge": ("4", "simulation", "the tracking errors will converge to zero with the control law (15) [on P]"),
}  # fmt: skip

_CHECKS = {
    "polytope": _polytope,
    "law-inside": _law_inside,
    "gains-positive": _gains_positive,
    "reference-condition": _reference_condition,
    "kt-bound": _kt_bound,
    "invariance": _invariance,
    "mc-inputs-inside": _mc_inside,
    "mc-lyapunov": _mc_lyapunov,
    "mc-gains-nonnegative": _mc_gains,
    "mc-converge": _mc_converge,
}
_MC_CHECK_TEXT = {
    "mc-inputs-inside": f"(a) max_i |a_i . u| / V_i <= 1 + {LOAD_TOL:g} (rounding)",
    "mc-lyapunov": f"(b) V(t_(k+1)) - V(t_k) <= {LYAP_TOL:g} V(0) (integration error)",
    "mc-gains-nonnegative": "(c) k_x, k_y, k_theta >= 0 exactly",
    "mc-converge": f"(d) max(|x_e|, |y_e|, |theta_e|) <= {CONV_TOL:g} from some time on up to the horizon",
}


def _assumptions(name: str, kind: str) -> tuple[str, ...]:
    if kind.startswith("mc-"):
        return _mc_assumptions(name, _MC_CHECK_TEXT[kind])
    extra = {
        "polytope": ("exact sympy arithmetic over the entries (rationals, square roots)",),
        "law-inside": ("B strictly inside P (claim -kt-bound)", "eta values in [0, 1]"),
        "gains-positive": ("B strictly inside P", "errors nonzero"),
        "reference-condition": ("0 < eps < 1", "|cos(theta_e)| <= 1"),
        "kt-bound": ("the reference condition of this base (claim -reference-condition)", "k_t > 0, alpha > 0, "
                     "0 < mu < 1, 0 < eps < 1", "V(t) <= V(0) (Sec. 3.1)", "|sin(theta_e)/theta_e| <= 1"),
        "invariance": ("the reference condition of this base", "k_t by (13) on P or its closed form",
                       "|sin(theta_e)/theta_e| <= 1"),
    }[kind]  # fmt: skip
    return (_base_text(name), *extra)


def _register(name: str, kind: str) -> None:
    section, method, statement = _STATEMENTS[kind]
    cid = f"layout-{name}-{kind}"
    fn = _CHECKS[kind]

    @claim(cid, section=section, statement=statement, method=method, assumptions=_assumptions(name, kind))
    def check() -> Outcome:
        return fn(name)

    check.__name__ = "check_" + cid.replace("-", "_")


for _name in LAYOUTS:
    for _kind in _CHECKS:
        _register(_name, _kind)


_FINDINGS = ("layout", "P", "(5) enough for (12)", "D", "k_t (Sec. 4 errors)", "law in P", "gains > 0", "induction")
_FINDINGS_MC = ("MC violations", "MC max load", "MC V increases", "MC converged")


@dataclass(frozen=True, repr=False)
class LayoutFindings(Tabular):
    """What carries over to each layout: one row per preset, from the verdicts and data of its claims (rounded; no
    timings), with the Monte Carlo sizes under the table."""

    rows: tuple[tuple[str, ...], ...]
    note: str
    header: tuple[str, ...] = _FINDINGS + _FINDINGS_MC

    def table(self) -> str:
        """Plain text."""
        return "\n".join("  ".join(r) for r in ((self.header,) + self.rows)) + ("\n" + self.note).rstrip()

    def markdown(self) -> str:
        """Markdown table and the size note."""
        return md_table(self.header, self.rows) + (f"\n\n{self.note}" if self.note else "")


def layout_findings(*, monte_carlo: bool = True) -> LayoutFindings:
    """Run the layout claims (the proofs and campaigns are cached) and tabulate what they found.

    ``monte_carlo=False`` leaves out the Monte Carlo claims (and their columns): the proofs only.
    """
    rows = []
    kinds = [k for k in _CHECKS if monte_carlo or not k.startswith("mc-")]
    for n in LAYOUTS:
        r = {k: run_claim(f"layout-{n}-{k}") for k in kinds}
        poly, kt = r["polytope"].data, r["kt-bound"].data
        ref = r["reference-condition"]
        enough = {"verified": "yes", "corrected": "no: corrected"}.get(ref.verdict, ref.verdict)
        row = (
            n,
            f"{len(poly['vertices'])} vertices, {len(poly['facets'])} facets ({poly['shape']})",
            enough,
            f"{kt['D']} = {kt['D_float']:.4f}",
            f"{kt['kt_closed_form_sec4_errors']:.4e}",
            r["law-inside"].verdict,
            r["gains-positive"].verdict,
            r["invariance"].verdict,
        )
        if monte_carlo:
            mc = r["mc-inputs-inside"].data
            row += (
                f"{mc['violations']} of {mc['samples']:,}",
                f"{mc['max_load']:.6f}",
                str(r["mc-lyapunov"].data["lyapunov_increases"]),
                f"{r['mc-converge'].data['converged']} of {mc['samples']:,}",
            )
        rows.append(row)
    if not monte_carlo:
        return LayoutFindings(tuple(rows), "", _FINDINGS)
    return LayoutFindings(tuple(rows), campaign(LAYOUTS[0]).size_note())
