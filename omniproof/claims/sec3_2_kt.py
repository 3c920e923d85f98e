"""Claims of Sec. 3.2, first part: eq. (12), the k_t bound (13), its closed form (eq. 14 here), the chain of
inequalities after (13) (one claim per printed relation, plus its conclusion), and the k_t value of Sec. 4.

Derivations live in :mod:`omniproof.symbolic.kt_bound` (sympy), :mod:`omniproof.proofs.kt_bound` and
:mod:`omniproof.proofs.chain` (z3 lemmas); this module turns their computed results into verdicts with
:func:`omniproof.claims.decide`.
"""

from __future__ import annotations

import z3

from ..model import gains
from ..proofs import chain, invariance
from ..proofs import kt_bound as kt_proofs
from ..proofs.smt import ProofResult, chain_status, obligations_markdown, prove, solver_status, zabs
from ..symbolic import kt_bound
from ..util.config import pick
from . import Outcome, claim, decide

__all__: list[str] = []

_SEC = "3.2"


def _truth(status: str) -> bool | None:
    """A :func:`omniproof.proofs.smt.solver_status`: proved -> True, counterexample -> False, else None."""
    return {"proved": True, "counterexample": False}.get(status)


# --------------------------------------------------------------------------------------------- eq. (12)


@claim(
    "eq12",
    section=_SEC,
    statement="According to the equation (5), |v_xr cos(theta_e)/V| + |v_yr cos(theta_e)/V| + |omega_r/(V/d)| "
    "<= 1 - eps (12); OA is in the input area.",
    method="solver proof",
    assumptions=(
        chain.ASSUMPTIONS["eq5"] + " (claim eq5: the printed (5) uses the robot's symbols)",
        chain.ASSUMPTIONS["cos"],
        chain.ASSUMPTIONS["pos"],
    ),
)
def _check_eq12() -> Outcome:
    P = chain.prove_chain()
    lemma = P.steps[1].lemmas[0]
    assert lemma.name == "chain-2a-eq12"
    # With (5) read as printed (robot inputs v_x, v_y, omega) nothing bounds the reference inputs.
    vx, vy, w, vxr, vyr, wr, c, V, d, eps = z3.Reals("v_x v_y omega v_xr v_yr omega_r c V d eps")
    printed5 = zabs(vx) / V + zabs(vy) / V + zabs(w) / (V / d) <= 1 - eps
    eq12 = zabs(vxr * c / V) + zabs(vyr * c / V) + zabs(wr / (V / d)) <= 1 - eps
    as_printed = prove(
        "eq12-from-printed-eq5",
        hypotheses=[V > 0, d > 0, eps > 0, eps < 1, c >= -1, c <= 1, printed5],
        conclusion=eq12,
        variables={
            "v_x": vx,
            "v_y": vy,
            "omega": w,
            "v_xr": vxr,
            "v_yr": vyr,
            "omega_r": wr,
            "c": c,
            "V": V,
            "d": d,
            "eps": eps,
        },  # fmt: skip
        statement="(5) on robot inputs => (12) on reference inputs (expected: not implied)",
    )
    details = (
        "z3, exact rationals, cos(theta_e) as a variable c in [-1, 1]:\n\n"
        + obligations_markdown([lemma, as_printed])
        + "\n\nWith (5) on the reference inputs, (12) follows since |v c| <= |v|; since 1 - eps < 1, OA is strictly "
        "inside the octahedron. With (5) read literally (robot symbols) the reference inputs are unconstrained: "
        f"model {as_printed.model}."
    )
    return decide(
        _truth(lemma.outcome),
        f"z3 proves (12) from the reference form of (5) and |cos| <= 1 ({lemma.seconds:.3f} s); "
        f"from (5) as printed: {as_printed.status}",
        details=details,
        data={"printed_eq5_status": as_printed.status},
        obligations=[lemma, as_printed],
    )


# --------------------------------------------------------------------------------------------- eq. (13)


def _random_root_checks() -> dict[str, float]:
    """kt_from_bound at seeded random points: residual of (13), position in (0, mu eps/alpha)."""
    n = pick(400, 100)
    pts = kt_bound.random_kt_points(n, seed=1302)
    res, ratio = [], []
    for x, y, t, d, e, a, m in pts:
        k = gains.kt_from_bound(x, y, t, d=d, eps=e, alpha=a, mu=m)
        res.append(abs(gains.eq13_residual(k, x, y, t, d=d, eps=e, alpha=a, mu=m)) / (m * e))
        ratio.append(k / (m * e / a))
    return {
        "n": n,
        "seed": 1302,
        "max_rel_residual": float(max(res)),
        "max_k_over_bound": float(max(ratio)),
        "min_k_over_bound": float(min(ratio)),
    }


@claim(
    "eq13-implicit",
    section=_SEC,
    statement="If the condition k_t = mu eps / (2 d sqrt(V(0)) + alpha) (alpha > 0, 0 < mu < 1) (13) holds, ... "
    "We can obtain the value of k_t from equation (13).",
    method="solver proof",
    assumptions=(
        "V(0) = (x_e(0)^2 + y_e(0)^2 + theta_e(0)^2/k_t)/2 (eq. 10 at t = 0; it contains k_t)",
        "d > 0, alpha > 0, 0 < eps < 1, 0 < mu < 1",
    ),
)
def _check_eq13_implicit() -> Outcome:
    der = kt_bound.derive_kt()
    proofs = list(kt_proofs.eq13_uniqueness_proofs())
    status = chain_status(proofs)
    sym_ok = der.quadratic13_ok and der.root13_ok and der.g_at_bound_ok and der.f_derivative_positive
    num = _random_root_checks()
    num_ok = num["max_rel_residual"] < 1e-9 and 0 < num["min_k_over_bound"] and num["max_k_over_bound"] < 1
    s4 = kt_bound.sec4_kt()
    holds = _truth(status)
    if holds:
        holds = bool(sym_ok and num_ok)
    details = (
        "Eq. (13) contains k_t on both sides: V(0) = (a + b/k_t)/2 with a = x_e(0)^2 + y_e(0)^2, b = theta_e(0)^2.\n\n"
        f"* squaring `2 d k sqrt(V(0)) = mu eps - alpha k` gives `{der.quadratic13} = 0` "
        f"(sympy: {der.quadratic13_ok});\n"
        f"* root in (0, mu eps/alpha]: `{der.root13}` (sympy: annuls the quadratic: {der.root13_ok});\n"
        f"* quadratic at k = mu eps/alpha: `{der.g_at_bound}` >= 0 (sympy: {der.g_at_bound_ok}), "
        "at 0: -mu^2 eps^2 < 0;\n"
        "* f(k) = k (2 d sqrt(V(0)) + alpha) has f' > 0 "
        f"(sympy, four cases of a, b = 0: {der.f_derivative_positive}).\n\n"
        "z3 lemmas (monotonicity => at most one root; squaring is an equivalence on (0, mu eps/alpha]; the explicit "
        "root lies there => exactly one root):\n\n"
        + obligations_markdown(proofs)
        + f"\n\nNumeric: kt_from_bound at {num['n']} seeded points (seed {num['seed']}): max relative residual of (13) "
        f"{num['max_rel_residual']:.2e}; k_t/(mu eps/alpha) in "
        f"[{num['min_k_over_bound']:.4f}, {num['max_k_over_bound']:.4f}].\n"
        "The root is < mu eps/alpha when the initial errors are not all zero and equals mu eps/alpha when they are.\n"
        f"Sec. 4 data: root of (13) = {s4.eq13_root:.6e}."
    )
    return decide(
        holds,
        f"(13) is implicit in k_t (V(0) has theta_e(0)^2/k_t); unique root in (0, mu eps/alpha]: z3 {status} "
        f"({sum(r.seconds for r in proofs):.3f} s), quadratic by sympy; Sec. 4 root {s4.eq13_root:.5e}",
        details=details,
        data={
            "quadratic": str(der.quadratic13),
            "root": str(der.root13),
            "numeric": num,
            "sec4_root": s4.eq13_root,
        },
        obligations=proofs,
    )


# --------------------------------------------------------------------------------------------- the chain


_STEP_SHORT = {
    1: "triangle inequality, k_t > 0",
    2: "(12) plus |W sigma| <= V (|x_e| + |y_e|), using |v_xr|, |v_yr| <= V (implicit; from (5)) and |sigma| <= 1",
    3: "(|x_e| + |y_e|)^2 <= 2 (x_e^2 + y_e^2) <= 4 V(t), k_t > 0",
    4: "sqrt is increasing and V(t) <= V(0) (Vdot <= 0, gains >= 0 up to t)",
    5: "(13) with alpha > 0 gives 2 d k_t sqrt(V(0)) = mu eps - alpha k_t < mu eps (also holds for the closed form)",
    6: "mu < 1, eps > 0",
}

_STEP_NOTES = {
    1: "Triangle inequality; k_t > 0 lets k_t leave the absolute value.",
    2: "Uses (12) (lemma 2a) and k_t |W sigma| d/V <= d k_t (|x_e| + |y_e|), which needs |v_xr|, |v_yr| <= V "
    "(left implicit in the text; lemma 2b derives it from (5) on the reference inputs) and |sigma| <= 1.",
    3: "(|x_e| + |y_e|)^2 <= 2 (x_e^2 + y_e^2) <= 4 V(t) because theta_e^2/k_t >= 0 (k_t > 0).",
    4: "Needs V(t) <= V(0), i.e. Vdot <= 0 up to time t: the gains k_x, k_y, k_theta must be >= 0 until t "
    "(Sec. 3.1); with the construction (15) this holds while B is inside, so the argument is by continuity in t.",
    5: "By (13): 2 d k_t sqrt(V(0)) = mu eps - alpha k_t < mu eps (alpha > 0, k_t > 0).",
    6: "mu eps < eps because mu < 1 and eps > 0.",
}


def _step_check(n: int):
    def check() -> Outcome:
        P = chain.prove_chain()
        step = P.steps[n - 1]
        assert step.number == n
        lemmas = list(step.lemmas)
        extra: list[ProofResult] = []
        holds = _truth(step.status)
        notes = _STEP_NOTES[n]
        data: dict = {"lemmas": [r.name for r in lemmas], "assumptions": list(step.assumptions)}
        ce = next(({"lemma": r.name, **r.values} for r in lemmas if r.values), None)
        if n == 2:
            sc = chain.sinc_bound_check()
            w = P.step2_without_vbound
            extra.append(w)
            rep = chain.replay_step2_counterexample(w.values) if w.values else None
            keys = ("v_xr", "v_yr", "x_e", "y_e", "theta_e", "k_t", "V", "d")
            shown = {k: w.model[k] for k in keys} if w.model else None
            data["sinc_bound"] = {"holds": sc.holds, "numeric_max": sc.numeric_max, "n_points": sc.n_points}
            data["without_vbound"] = {"status": w.status, "model": w.model, "replay": rep}
            notes += (
                f" Without |v_xr|, |v_yr| <= V the lemma fails (z3: {w.status}; model {shown}; replay through the "
                f"controller's omega_B: term {rep['sinc_term']:.4g} > bound {rep['bound']:.4g}, reference load "
                f"{rep['reference_load']:.4g} > 1, so (5) is violated)."
                if rep
                else f" Without |v_xr|, |v_yr| <= V: z3 {w.status}."
            )
            notes += (
                " |sin x/x| <= 1 is an assumption of the z3 proof (z3 has no sine); checked separately by sympy "
                "(x -+ sin x monotone, sinc even, limit 1 at 0) and on "
                f"{sc.n_points} grid points (max {sc.numeric_max:.6f}): "
                f"{sc.holds}."
            )
            if holds:
                holds = sc.holds
        if n == 5:
            extra.append(P.step5_eq14)
            data["with_eq14"] = P.step5_eq14.status
            notes += (
                " With k_t from the closed form (alpha inside the root) the step holds as well: "
                f"z3 {P.step5_eq14.status}."
            )
        details = f"Printed: `{step.printed}`\n\n{notes}\n\n" + obligations_markdown(lemmas + extra)
        return decide(
            holds,
            f"z3 {step.status} ({step.seconds:.3f} s, {len(lemmas)} lemma{'s' if len(lemmas) > 1 else ''}): "
            + _STEP_SHORT[n],
            counterexample=ce,
            details=details,
            data=data,
            obligations=lemmas + extra,
        )

    check.__name__ = f"_check_eq13_chain_{n}"
    return check


for _n in range(1, 7):
    claim(
        f"eq13-chain-{_n}",
        section=_SEC,
        statement=chain.STEP_TEXT[_n] + " (chain after (13); c = cos(theta_e), sigma = sin(theta_e)/theta_e, "
        "W = v_xr y_e - v_yr x_e)",
        method="solver proof",
        assumptions=tuple(chain.ASSUMPTIONS[k] for k in chain.STEP_ASSUMPTIONS[_n]),
    )(_step_check(_n))


# --------------------------------------------------------------------------------------------- the invariance


_INV_ASSUMPTIONS = (
    "the robot of Sec. 4: V = 2, d = 0.7, eps = 0.01, alpha = 1, mu = 0.99; any V(0) >= 0",
    "k_t by (13), or by its closed form (claim eq14), for that V(0)",
    chain.ASSUMPTIONS["eq5"],
    "the derived law (15) (claim eq15-inside); eta values in [0, 1], eta = 0 at a zero error",
    chain.ASSUMPTIONS["cos"],
    chain.ASSUMPTIONS["sinc"] + "; sin(theta_e) = theta_e sin(theta_e)/theta_e",
    "eta_1, eta_2, eta_3 continuous with eta(0) = 0, so the closed loop (7), (15) has continuous solutions on [0, inf)",
)


def _invariance() -> tuple[invariance.InvarianceProof, list[ProofResult], dict | None]:
    """The inductive step on the paper's robot, and the mutation that shows its margin is needed."""
    proof = invariance.prove_invariance()
    too_large = invariance.level_lemma(kt_factor=3)
    w = invariance.level_witness(kt_factor=3)
    replay = invariance.replay_level_witness(w) if w.values else None
    return proof, [too_large, w], replay


@claim(
    "eq13-invariance",
    section="3.1-3.2",
    statement="When the conditions k_x, k_y, k_theta, k_t > 0 are satisfied, we can infer Vdot <= 0 and V(t) <= V(0) "
    "(Sec. 3.1) [used after (13) with the gains of (15): ... <= 1 - eps + d k_t sqrt(4V(t)) <= 1 - eps + 2 d k_t "
    "sqrt(V(0)); the gains are >= 0 only while B is inside, which the chain is proving]",
    method="solver proof",
    assumptions=_INV_ASSUMPTIONS,
)
def _check_invariance() -> Outcome:
    proof, side, replay = _invariance()
    sc = chain.sinc_bound_check()
    holds = _truth(proof.status)
    if holds:
        holds = sc.holds
    too_large, w = side
    teeth = (
        f"With k_t three times the rule, `{too_large.name}` fails (z3 {too_large.status}, model {too_large.model}); "
        f"on theta_e = 0 the state {w.model} has V(e) = {replay['V_e']:.4g} <= V(0) = {replay['V_0']:.4g} and, "
        f"through the numpy law, load of B {replay['load_B']:.6f} > 1."
        if replay
        else f"With k_t three times the rule: `{too_large.name}` z3 {too_large.status}, witness z3 {w.status}."
    )
    details = (
        "The inductive step, as obligations on the robot of Sec. 4 (for every V(0) >= 0):\n\n"
        "* A: with k_t by (13) or its closed form, {V <= V(0)} lies in S_eps = {d k_t sqrt(4V) < eps}, and B is "
        "strictly inside on S_eps;\n"
        "* B: wherever B is in the closed octahedron, the derived law (15) has every step pointing the way of its "
        "error, so Vdot = -(x_e BC + y_e CD + theta_e DE / k_t) <= 0.\n\n"
        + obligations_markdown(proof.lemmas)
        + "\n\n"
        + invariance.INVARIANCE_ARGUMENT
        + "\n\n"
        + f"|sin x / x| <= 1 (z3 has no sine) is checked separately: {sc.holds}. "
        + teeth
        + "\n\n"
        + obligations_markdown(side)
    )
    ce = next(({"lemma": r.name, **r.values} for r in proof.lemmas if r.refuted and r.values), None)
    return decide(
        holds,
        f"inductive step on the Sec. 4 robot: B strictly inside on {{V <= V(0)}} and Vdot <= 0 there under (15): "
        f"{len(proof.lemmas)} obligations {proof.status} ({proof.seconds:.3f} s z3), for k_t by (13) and by the "
        "closed form; forward invariance by the first-exit-time argument"
        + (f"; k_t x 3 breaks it (replayed load of B {replay['load_B']:.4f})" if replay else ""),
        counterexample=ce,
        details=details,
        obligations=[*proof.lemmas, *side],
        data={
            "robot": {k: str(getattr(invariance.PAPER_ROBOT, k)) for k in ("V", "d", "eps", "alpha", "mu")},
            "argument": "forward invariance of {V <= V(0)}: first exit time, with the margin of (13)",
            "mutation_kt_x3": {"level": too_large.status, "witness": w.status, "replay": replay},
            "sinc_bound_holds": sc.holds,
        },
    )


@claim(
    "eq13-B-inside",
    section=_SEC,
    statement="If the condition (13) holds, OB is in the octahedron. We can prove this result as follows: ... < 1",
    method="solver proof",
    assumptions=tuple(chain.ASSUMPTIONS[k] for k in ("pos", "kt", "eq5", "eps", "cos", "sinc", "lyap", "eq13", "mu"))
    + (
        "V(t) <= V(0) along the closed loop: discharged by claim eq13-invariance (forward invariance of "
        "{V <= V(0)} under (15), with the obligations of the inductive step)",
    ),
)
def _check_B_inside() -> Outcome:
    P = chain.prove_chain()
    inv, _, _ = _invariance()
    sc = chain.sinc_bound_check()
    n = pick(20_000, 2_000)
    samples = [chain.sample_load_B(n, seed=1313, kt_rule="eq13"), chain.sample_load_B(n, seed=1414, kt_rule="eq14")]
    all_lemmas = [r for s in P.steps for r in s.lemmas] + [P.conclusion]
    holds = _truth(solver_status([*all_lemmas, *inv.lemmas]))
    if holds:
        holds = sc.holds
    if holds and not all(s.all_inside for s in samples):
        holds = None  # a sample outside would contradict the proof: the model, not the paper, is then in doubt
    details = (
        "Chaining the six steps (claims eq13-chain-1 .. eq13-chain-6): T0 <= T1 <= T2 <= T3 <= T4 < T5 < 1, so the "
        "load of B = OA + AB is < 1 (in fact <= 1 - eps + mu eps): B is strictly inside the octahedron. "
        f"Step 5 also holds with k_t from the closed form (z3 {P.step5_eq14.status}), "
        "so B is inside for either k_t. Step 4 uses V(t) <= V(0), which needs the gains of (15) >= 0, which "
        "needs B inside: the circle is closed by the inductive step of claim eq13-invariance (on {V <= V(0)}, B is "
        f"strictly inside and Vdot <= 0 under (15); z3 {inv.status}) and the forward invariance of {{V <= V(0)}}."
        "\n\n"
        + obligations_markdown(all_lemmas)
        + "\n\nThe inductive step (claim eq13-invariance):\n\n"
        + obligations_markdown(inv.lemmas)
        + "\n\nSampling cross-check through the numpy controller (evidence, not proof): "
        + "; ".join(
            f"k_t by {s.kt_rule}: {s.n} states (seed {s.seed}), max load of B {s.max_load_B:.4f}, "
            f"max load - (1 - eps + mu eps) {s.max_excess_over_T5:.2e}"
            for s in samples
        )
    )
    return decide(
        holds,
        f"six steps proved by z3 and chained ({sum(r.seconds for r in all_lemmas):.3f} s); "
        "also with the closed-form k_t; V(t) <= V(0) by the invariance of {V <= V(0)} (eq13-invariance); "
        f"sampling max load of B {max(s.max_load_B for s in samples):.3f} < 1",
        details=details,
        obligations=[*all_lemmas, P.step5_eq14, *inv.lemmas],
        data={
            "samples": [
                {
                    "kt_rule": s.kt_rule,
                    "n": s.n,
                    "seed": s.seed,
                    "max_load_B": s.max_load_B,
                    "max_excess_over_T5": s.max_excess_over_T5,
                }
                for s in samples
            ],
            "sinc_bound_holds": sc.holds,
        },
    )


# --------------------------------------------------------------------------------------------- eq. (14)


def _random_closed_form_checks() -> dict[str, float]:
    n = pick(400, 100)
    pts = kt_bound.random_kt_points(n, seed=1402)
    diff, res_in, res13 = [], [], []
    for x, y, t, d, e, a, m in pts:
        kw = {"d": d, "eps": e, "alpha": a, "mu": m}
        k = gains.kt_closed_form(x, y, t, **kw)
        diff.append(abs(k - gains.kt_alpha_inside(x, y, t, **kw)) / k)
        res_in.append(abs(gains.alpha_inside_residual(k, x, y, t, **kw)) / (m * e))
        res13.append(abs(gains.eq13_residual(k, x, y, t, **kw)) / (m * e))
    return {
        "n": n,
        "seed": 1402,
        "max_rel_diff_alpha_inside": float(max(diff)),
        "max_rel_residual_alpha_inside": float(max(res_in)),
        "min_rel_residual_eq13": float(min(res13)),
    }


@claim(
    "eq14",
    section=_SEC,
    statement="We can obtain the value of k_t from equation (13): k_t = (-theta_e^2(0) d + sqrt(theta_e^4(0) d^2 + "
    "2[x_e^2(0) + y_e^2(0) + 2 alpha] mu^2 eps^2)) / (2[x_e^2(0) + y_e^2(0) + 2 alpha] d)",
    method="symbolic identity",
    assumptions=("V(0) by eq. (10) at t = 0", "d > 0, alpha > 0, 0 < eps < 1, 0 < mu < 1"),
)
def _check_eq14() -> Outcome:
    der = kt_bound.derive_kt()
    s4 = kt_bound.sec4_kt()
    num = _random_closed_form_checks()
    guarantee = kt_proofs.alpha_inside_guarantee_proof()
    tol = 1e-12
    x0, y0, t0 = (float(v) for v in kt_bound.sec4_initial_errors())
    replay = gains.eq13_residual(s4.closed_form_numpy, x0, y0, t0, **kt_bound.SEC4_PARAMS)
    printed_holds = der.closed_form_solves_eq13_symbolically and abs(s4.eq13_residual_of_closed_form) < tol
    corrected_holds = bool(
        der.closed_form_solves_alpha_inside
        and der.quadratic14_ok
        and abs(s4.alpha_inside_residual_of_closed_form) < tol
        and num["max_rel_diff_alpha_inside"] < 1e-9
        and num["max_rel_residual_alpha_inside"] < 1e-9
        and guarantee.proved
    )
    corrected = (
        "The printed closed form solves k_t = mu eps / (2 d sqrt(V(0) + alpha)) (alpha inside the root), i.e. "
        "2 d^2 (a + 2 alpha) k_t^2 + 2 d^2 b k_t - mu^2 eps^2 = 0; it still gives 2 d k_t sqrt(V(0)) < mu eps. "
        "The solution of (13) as printed is k_t = 2 mu^2 eps^2 / (B + sqrt(B^2 + 4 A mu^2 eps^2)) with "
        "A = 2 d^2 a - alpha^2, B = 2 d^2 b + 2 alpha mu eps (a = x_e(0)^2 + y_e(0)^2, b = theta_e(0)^2)."
    )
    details = (
        f"* closed form = positive root of `{der.quadratic14}` = 0, which is 4 d^2 k^2 (V(0) + alpha) - mu^2 eps^2 "
        f"(sympy: {der.quadratic14_ok}; root annuls it: {der.closed_form_solves_alpha_inside}); "
        "both sides positive, so "
        "it solves k_t = mu eps/(2 d sqrt(V(0) + alpha)).\n"
        f"* (13) squared at the closed form simplifies to 0: {der.closed_form_solves_eq13_symbolically}.\n"
        f"* Sec. 4 data (x_e(0), y_e(0), theta_e(0)) = ({s4.xe0}, {s4.ye0}, {s4.theta_e0}): closed form "
        f"{s4.closed_form:.6e}; residual of (13) there {s4.eq13_residual_of_closed_form:.6e} (numpy replay "
        f"{replay:.6e}); residual of the alpha-inside equation {s4.alpha_inside_residual_of_closed_form:.1e}; "
        f"root of (13) {s4.eq13_root:.6e}.\n"
        f"* {num['n']} seeded points (seed {num['seed']}): kt_closed_form vs kt_alpha_inside max rel. diff "
        f"{num['max_rel_diff_alpha_inside']:.1e}; alpha-inside residual {num['max_rel_residual_alpha_inside']:.1e}; "
        f"smallest relative residual of (13) {num['min_rel_residual_eq13']:.3e}.\n\n"
        + obligations_markdown([guarantee])
    )
    return decide(
        printed_holds,
        f"closed form does not solve (13) (residual {s4.eq13_residual_of_closed_form:.3e} at Sec. 4 data); it solves "
        "k_t = mu eps/(2 d sqrt(V(0)+alpha)) (sympy), which keeps 2 d k_t sqrt(V(0)) < mu eps "
        f"(z3 {guarantee.seconds:.3f} s)",
        corrected_holds=corrected_holds,
        corrected=corrected,
        counterexample={
            "x_e0": x0,
            "y_e0": y0,
            "theta_e0": t0,
            **kt_bound.SEC4_PARAMS,
            "k_t_closed_form": s4.closed_form_numpy,
            "eq13_residual": replay,
        },
        details=details,
        data={
            "alpha_inside_quadratic": str(der.quadratic14),
            "sec4_closed_form": s4.closed_form,
            "sec4_eq13_root": s4.eq13_root,
            "sec4_eq13_residual_of_closed_form": s4.eq13_residual_of_closed_form,
            "numeric": num,
        },
        obligations=[guarantee],
    )


# --------------------------------------------------------------------------------------------- Sec. 4 k_t


@claim(
    "sec4-kt",
    section="4",
    statement="the initial robot pose is (x(0), y(0), theta(0)) = (-0.5m, 0.2m, 0). Let V = 2m/s, d = 0.7m, "
    "eps = 0.01, alpha = 1, mu = 0.99. Thus k_t = 1.6203e-04.",
    method="text consistency",
    assumptions=(
        "x_r = 0.75 sin(2 pi t/45), y_r = sin(4 pi t/45), theta_r = pi cos(pi t/16)/4 at t = 0; errors by eq. (6)",
        "compared with the printed value to its printed precision (5 significant digits)",
    ),
)
def _check_sec4_kt() -> Outcome:
    s4 = kt_bound.sec4_kt()
    agree = (
        abs(s4.closed_form - s4.closed_form_numpy) <= 1e-12 * s4.closed_form
        and abs(s4.eq13_root - s4.eq13_root_numpy) <= 1e-12 * s4.eq13_root
    )
    holds = bool(s4.closed_form_matches and agree)
    details = (
        f"Eq. (6) at t = 0: (x_e(0), y_e(0), theta_e(0)) = ({s4.xe0}, {s4.ye0}, {s4.theta_e0}).\n\n"
        "| formula | k_t (30-digit sympy) | float route | "
        f"rounded to {s4.sig_digits} digits | = printed {s4.printed} |\n"
        "|---|---|---|---|---|\n"
        f"| closed form (eq. 14) | {s4.closed_form:.9e} | {s4.closed_form_numpy:.9e} | "
        f"{kt_bound.round_sig(s4.closed_form, s4.sig_digits):.{s4.sig_digits - 1}e} | {s4.closed_form_matches} |\n"
        f"| eq. (13) as printed | {s4.eq13_root:.9e} | {s4.eq13_root_numpy:.9e} | "
        f"{kt_bound.round_sig(s4.eq13_root, s4.sig_digits):.{s4.sig_digits - 1}e} | {s4.eq13_matches} |\n\n"
        f"Margins mu eps - 2 d k_t sqrt(V(0)): closed form {s4.margin_closed_form:.3e}, eq. (13) {s4.margin_eq13:.3e} "
        "(both > 0: the chain's step 5 holds for either value)."
    )
    return decide(
        holds,
        f"closed form gives {s4.closed_form:.5e} (matches {s4.printed}); eq. (13) as printed gives {s4.eq13_root:.5e}",
        details=details,
        data={
            "xe0": s4.xe0,
            "ye0": s4.ye0,
            "theta_e0": s4.theta_e0,
            "kt_closed_form": s4.closed_form,
            "kt_eq13": s4.eq13_root,
            "printed": s4.printed,
            "closed_form_matches": s4.closed_form_matches,
            "eq13_matches": s4.eq13_matches,
            "margin_closed_form": s4.margin_closed_form,
            "margin_eq13": s4.margin_eq13,
        },
    )
