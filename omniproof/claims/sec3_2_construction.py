"""Claims of Sec. 3.2 after eq. (13): the spatial vectors (11), the construction of M, N, P, the law (15),
the printed gains k_x, k_y, k_theta and the properties of eta.

Ids: ``eq11-OE``, ``eq11-controller-ref``, ``sec3.2-MNP``, ``eq15-vx``, ``eq15-vy``, ``eq15-omega``,
``eq15-kx``, ``eq15-ky``, ``eq15-ktheta``, ``eq15-inside``, ``eq15-inside-sampling``,
``eq15-printed-inside``, ``sec3.2-gains-positive``, ``sec3.2-eta-properties``.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import sympy as sp

from ..model.controller import control, control_eq9
from ..model.eta import check_eta, eta_clip, eta_step
from ..proofs.construction import all_lemmas, chain_inside, replay_witness, witness, witness_chain
from ..proofs.law_forms import OUTPUTS
from ..proofs.smt import ProofResult, obligations_markdown
from ..simulation.eq15_sampling import LOAD_TOL, inside_sampling
from ..simulation.eq15_sampling import SAMPLES as INSIDE_SAMPLES
from ..symbolic.construction import (
    boundary_residuals,
    compare_eq15,
    eq11_check,
    numpy_agreement,
    reading_b_endpoint_load,
)
from ..util.config import pick
from . import claim, decide

__all__: list[str] = []

_SEC = "3.2"


def _lemmas(variant: str) -> dict[str, ProofResult]:
    # not cached here: smt.prove answers a repeated obligation from memory, and each claim's check then asks
    # (and records) every obligation it rests on
    return all_lemmas(variant)


@functools.cache
def _comparisons() -> dict:
    return {c.term: c for c in compare_eq15()}


@functools.cache
def _agreement(variant: str) -> dict[str, float]:
    return numpy_agreement(variant)


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _replayed(name: str, variant: str = "printed", *, eta: str = "tanh", extra: str = "") -> tuple:
    w = witness(name, variant, eta=eta, extra=extra)
    if w.inputs is None:
        return w, None
    return w, replay_witness(w)


def _cex(w, rep) -> dict:
    out = dict(rep.inputs)
    out |= {"eta": w.eta, "eta_values": w.fractions, "variant": w.variant}
    out |= {k: round(v, 12) for k, v in rep.measured.items()}
    out["z3_model"] = w.result.model
    return out


def _term_md(c) -> str:
    return (
        f"- derived: $${sp.latex(c.derived)}$$\n- printed: $${sp.latex(c.printed)}$$\n"
        f"- derived - printed = $${sp.latex(c.difference)}$$ (simplify(derived - printed) == 0: {c.identical})\n"
        f"- max |derived - printed| at {c.n_points} random points (seed {c.seed}): {_fmt(c.max_abs_difference)}"
    )


# --------------------------------------------------------------------------------------------------
# eq. (11)
# --------------------------------------------------------------------------------------------------


@claim(
    "eq11-OE",
    section=_SEC,
    statement="Define the space vectors OE = (v_x v_y omega_r)^T, "
    "OA = (v_xr cos theta_e, v_yr cos theta_e, omega_r)^T, "
    "AB = (0, 0, k_t (v_xr y_e - v_yr x_e) sin theta_e/theta_e)^T, BC = (k_x x_e, 0, 0)^T, CD = (0, k_y y_e, 0)^T, "
    "DE = (0, 0, k_theta theta_e)^T (11) ... OE = OA + AB + BC + CD + DE",
    method="symbolic identity",
    assumptions=("v_x, v_y, omega are the inputs of (9)",),
)
def check_eq11_oe():
    e = eq11_check()
    printed_ok = e.diff_printed == sp.zeros(3, 1) and e.numeric["printed_OE"] < 1e-9
    corr_ok = e.diff_eq9 == sp.zeros(3, 1) and e.numeric["eq9"] < 1e-12
    # replay through numpy: OE's third component is omega of (9), not omega_r
    pt = {"xe": 0.5, "ye": -0.2, "theta_e": math.pi / 4, "vxr": 0.3, "vyr": 0.1, "wr": 0.2}
    r = control_eq9(*pt.values(), kx=1.0, ky=1.0, k_theta=1.0, kt=0.5)
    cex = pt | {
        "k_x": 1.0,
        "k_y": 1.0,
        "k_theta": 1.0,
        "k_t": 0.5,
        "omega_of_sum": float(r.omega),
        "omega_r_printed": pt["wr"],
    }
    return decide(
        printed_ok,
        f"sum minus printed OE = (0, 0, {e.diff_printed[2]}); max |.| {_fmt(e.numeric['printed_OE'])} at 500 points; "
        f"sum minus (9) = 0 (max {_fmt(e.numeric['eq9'])})",
        corrected_holds=corr_ok,
        corrected="OE = (v_x, v_y, omega)^T: the third component is omega of (9), "
        "omega_r + k_t (v_xr y_e - v_yr x_e) sin(theta_e)/theta_e + k_theta theta_e",
        counterexample=cex,
        details=(
            f"OA + AB + BC + CD + DE = $${sp.latex(e.total)}$$\n\n"
            f"minus the printed OE: $${sp.latex(e.diff_printed)}$$\n\n"
            f"minus the inputs of (9): $${sp.latex(e.diff_eq9)}$$\n\nNumeric (numpy `control_eq9`): at {cex} the sum's "
            f"third component is {_fmt(cex['omega_of_sum'])}, the printed OE says omega_r = {pt['wr']}."
        ),
        data={"numeric": e.numeric, "diff_printed_3": str(e.diff_printed[2])},
    )


@claim(
    "eq11-controller-ref",
    section=_SEC,
    statement="The controller (7) can be expressed as a space vector OE = OA + AB + BC + CD + DE.",
    method="text consistency",
)
def check_eq11_controller_ref():
    e = eq11_check()
    matches_7 = e.numeric["eq7"] < 1e-9
    matches_9 = e.diff_eq9 == sp.zeros(3, 1) and e.numeric["eq9"] < 1e-12
    return decide(
        matches_7,
        f"vector sum vs (9): difference 0 (max {_fmt(e.numeric['eq9'])}); vs RHS of (7): max |diff| "
        f"{_fmt(e.numeric['eq7'])}; gains k_x, k_y, k_theta, k_t occurring in (7): {list(e.gains_in_eq7) or 'none'}",
        corrected_holds=matches_9,
        corrected="The controller (9) can be expressed as OE = OA + AB + BC + CD + DE",
        details=(
            "(7) is the error model (xdot_e, ydot_e, thetadot_e); it contains none of the gains the vectors BC, CD, DE "
            f"and AB carry (gains found in (7): {list(e.gains_in_eq7) or 'none'}). With the inputs of (9) substituted, "
            f"(7)'s right-hand side is $${sp.latex(sp.simplify(e.eq7_rhs))}$$, not the vector sum "
            f"(max difference {_fmt(e.numeric['eq7'])} at 500 random points). The sum equals (9) identically."
        ),
        data={"numeric": e.numeric, "gains_in_eq7": list(e.gains_in_eq7)},
    )


# --------------------------------------------------------------------------------------------------
# M, N, P and eq. (15)
# --------------------------------------------------------------------------------------------------


@claim(
    "sec3.2-MNP",
    section=_SEC,
    statement="we can make a line through B and in parallel with v_x, which goes through the constrained boundary "
    "with a point of intersection M ... another intersection N in the constrained boundary ... "
    "We can use the same thought to define P",
    method="symbolic identity",
    assumptions=("B, C, D in the closed octahedron", "M, N, P taken on the side sign(x_e), sign(y_e), sign(theta_e)"),
)
def check_mnp():
    b = boundary_residuals(n_points=pick(2000, 500))
    sym_ok = all(v == 0 for v in b["symbolic"].values())
    num_ok = all(v < 1e-12 for v in b["numeric"].values())
    return decide(
        sym_ok and num_ok,
        "load(M), load(N), load(P) - V simplify to 0 on both sides; numeric max |load - V|: "
        + ", ".join(f"{k} {_fmt(v)}" for k, v in b["numeric"].items()),
        details="Solving |p_x| + |p_y| + d|p_w| = V for the free coordinate sign(e) r, r >= 0, gives "
        "M_x = sign(x_e)(V - |A_y| - d|omega_B|), N_y = sign(y_e)(V - |v_x| - d|omega_B|), "
        "P_w = sign(theta_e)(V - |v_x| - |v_y|)/d. Residuals: "
        + ", ".join(f"{k}: {v}" for k, v in b["symbolic"].items())
        + f". Numeric check at {b['n_points']} random points (seed {b['seed']}).",
        data={"numeric": b["numeric"], "symbolic": {k: str(v) for k, v in b["symbolic"].items()}},
    )


def _eq15_term_claim(term: str, witness_name: str | None, extra_md: str = "", extra_data=None):
    c = _comparisons()[term]
    agree = _agreement("derived")
    agree_p = _agreement("printed")
    key = term
    impl_ok = agree[key] < 1e-12 and agree_p[key] < 1e-12
    cex = {k: round(v, 12) for k, v in c.witness.items()}
    md = _term_md(c)
    data = {
        "max_abs_difference": c.max_abs_difference,
        "numpy_vs_sympy_derived": agree[key],
        "numpy_vs_sympy_printed": agree_p[key],
        "difference": str(c.difference),
    }
    if witness_name:
        w, rep = _replayed(witness_name)
        if rep is not None and rep.violated:
            cex = _cex(w, rep)
            md += (
                f"\n\nConsequence (z3 witness `{w.result.name}`, {w.result.seconds:.3f} s, replayed through "
                f"`omniproof.control(variant='printed')`): {cex}"
            )
    data |= dict(extra_data or {})
    obl = [w.result] if witness_name else []
    return c, impl_ok, cex, md + extra_md, data, obl


@claim(
    "eq15-vx",
    section=_SEC,
    statement="v_x = v_xr cos theta_e + eta_1(|x_e|)[sign(x_e)(V - |v_yr cos theta_e| - d[omega_r + "
    "k_t(v_xr y_e - v_yr x_e) sin theta_e/theta_e] - v_xr cos theta_e]  (15)",
    method="symbolic identity",
    assumptions=(
        "unbalanced parenthesis read as [sign(x_e)(V - |v_yr c| - d[omega_B]) - v_xr c]",
        "d[.] is a bracket, not an absolute value",
    ),
)
def check_eq15_vx():
    rb = reading_b_endpoint_load()
    extra = (
        "\n\nReading of the unbalanced parenthesis: (a) `[sign(x_e)(V - |A_y| - d[omega_B]) - A_x]` = M_x - B_x "
        f"(BC = eta_1 BM); (b) `sign(x_e)(V - |A_y| - d[omega_B] - A_x)`. At x_e < 0, eta_1 = 1, {rb}: the end point "
        f"has load {_fmt(rb['reading_a'])} under (a) and {_fmt(rb['reading_b'])} under (b): only (a) ends on the "
        "boundary, as the text's construction requires, so (a) is used."
    )
    brief = control(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, V=2.0, d=0.7, kt=1.6203e-4, variant="printed")
    brief_load = (abs(float(brief.vx)) + 0.7 * abs(float(brief.omega))) / 2.0
    c, impl_ok, cex, md, data, obl = _eq15_term_claim(
        "v_x", "C-closed", extra, {"reading_b": rb, "example_load_printed": brief_load}
    )
    return decide(
        c.agrees,
        f"derived - printed = {c.difference}; max |diff| {_fmt(c.max_abs_difference)}; printed C leaves eq. (3): load "
        f"{_fmt(cex.get('load_C', float('nan')))} (and {_fmt(brief_load)} at V=2, d=0.7, omega_r=-1, x_e=1, tanh)",
        corrected_holds=impl_ok and not c.identical,
        corrected="v_x = v_xr cos theta_e + eta_1(|x_e|)[sign(x_e)(V - |v_yr cos theta_e| - d|omega_B|) "
        "- v_xr cos theta_e]",
        counterexample=cex,
        details=md,
        data=data,
        obligations=obl,
    )


@claim(
    "eq15-vy",
    section=_SEC,
    statement="v_y = v_yr cos theta_e + eta_2(|y_e|)[sign(y_e)(V - |v_x| - d[omega_r + k_t(v_xr y_e - v_yr x_e) "
    "sin theta_e/theta_e] - v_yr cos theta_e]  (15)",
    method="symbolic identity",
    assumptions=("d[.] is a bracket, not an absolute value",),
)
def check_eq15_vy():
    c, impl_ok, cex, md, data, obl = _eq15_term_claim("v_y", "D-closed")
    return decide(
        c.agrees,
        f"derived - printed = {c.difference}; max |diff| {_fmt(c.max_abs_difference)}; printed D leaves eq. (3): "
        f"load {_fmt(cex.get('load_D', float('nan')))}",
        corrected_holds=impl_ok and not c.identical,
        corrected="v_y = v_yr cos theta_e + eta_2(|y_e|)[sign(y_e)(V - |v_x| - d|omega_B|) - v_yr cos theta_e]",
        counterexample=cex,
        details=md,
        data=data,
        obligations=obl,
    )


@claim(
    "eq15-omega",
    section=_SEC,
    statement="omega = omega_r + k_t(v_xr y_e - v_yr x_e) sin theta_e/theta_e + eta_2(|theta_e|)[sign(theta_e)"
    "(V - |v_x| - |v_y|)/d - omega_r - k_t(v_xr y_e - v_yr x_e) sin theta_e/theta_e]  (15), "
    "with DE = eta_3(|theta_e|) DP",
    method="symbolic identity",
)
def check_eq15_omega():
    c, impl_ok, cex, md, data, _ = _eq15_term_claim("omega", None)
    # numeric replay: omega_B >= 0 (so d[omega_B] = d|omega_B|), eta_2 = tanh != eta_3 = rational
    st = {"xe": 0.4, "ye": -0.3, "theta_e": -0.6, "vxr": 0.5, "vyr": 0.2, "wr": 0.6}
    kw = {"V": 2.0, "d": 0.7, "kt": 1.6203e-4, "eta1": "tanh", "eta2": "tanh", "eta3": "rational"}
    rp = control(*st.values(), **kw, variant="printed")
    rd = control(*st.values(), **kw, variant="derived")
    same_xy = abs(float(rp.vx) - float(rd.vx)) < 1e-15 and abs(float(rp.vy) - float(rd.vy)) < 1e-15
    cex = (
        st
        | {k: v for k, v in kw.items()}
        | {
            "omega_printed": float(rp.omega),
            "omega_derived": float(rd.omega),
            "omega_B": float(rd.omega_B),
            "v_x": float(rd.vx),
            "v_y": float(rd.vy),
        }
    )
    md += (
        f"\n\nReplay (omega_B = {_fmt(float(rd.omega_B))} >= 0, so v_x, v_y agree: {same_xy}): eta_2 = tanh, "
        f"eta_3 = x/(1+x): printed omega {_fmt(float(rp.omega))}, construction DE = eta_3 DP gives "
        f"{_fmt(float(rd.omega))}."
    )
    return decide(
        c.agrees,
        f"derived - printed = {c.difference}; at a replayed state omega printed {_fmt(float(rp.omega))} vs "
        f"DE = eta_3 DP {_fmt(float(rd.omega))}",
        corrected_holds=impl_ok and not c.identical and same_xy,
        corrected="omega = omega_B + eta_3(|theta_e|)[sign(theta_e)(V - |v_x| - |v_y|)/d - omega_B]",
        counterexample=cex,
        details=md,
        data=data,
    )


def _printed_verdict(res: ProofResult, replay_ok: bool) -> bool | None:
    """True if z3 proved the printed form; False only when its counterexample replays numerically."""
    if res.proved:
        return True
    if res.refuted and replay_ok:
        return False
    return None


def _gain_claim(term: str, witness_name: str, lemma_prefix: str):
    c, impl_ok, cex, md, data, wobl = _eq15_term_claim(term, witness_name)
    pl = _lemmas("printed")
    dl = _lemmas("derived")
    obl = [
        pl[f"{lemma_prefix}-nonneg"],
        pl[f"{lemma_prefix}-pos"],
        dl[f"{lemma_prefix}-nonneg"],
        dl[f"{lemma_prefix}-pos"],
        pl[f"{lemma_prefix}-pos-closed"],
    ]
    md += "\n\nSign of the gain (z3):\n\n" + obligations_markdown(obl)
    derived_ok = all(r.proved for r in obl[2:4])
    return c, impl_ok and derived_ok, cex, md, data, obl + wobl


@claim(
    "eq15-kx",
    section=_SEC,
    statement="k_x = eta_1(|x_e|)[sign(x_e)(V - |v_yr cos theta_e| - d[omega_r + k_t(v_xr y_e - v_yr x_e) "
    "sin theta_e/theta_e] - v_xr cos theta_e]/x_e",
    method="symbolic identity",
    assumptions=("unbalanced parenthesis read as in eq15-vx",),
)
def check_eq15_kx():
    c, ok, cex, md, data, obl = _gain_claim("k_x", "C-closed", "k_x")
    return decide(
        c.agrees,
        f"derived - printed = {c.difference}; printed k_x still >= 0 (z3 {obl[0].status}, {obl[0].seconds:.3f} s) "
        f"but its C leaves eq. (3) (load {_fmt(cex.get('load_C', float('nan')))})",
        corrected_holds=ok and not c.identical,
        corrected="k_x = eta_1(|x_e|)[sign(x_e)(V - |v_yr cos theta_e| - d|omega_B|) - v_xr cos theta_e]/x_e",
        counterexample=cex,
        details=md,
        data=data,
        obligations=obl,
    )


@claim(
    "eq15-ky",
    section=_SEC,
    statement="k_y = eta_2(|y_e|)[sign(y_e)(V - |v_x| - d[omega_r + k_t(v_xr y_e - v_yr x_e) sin theta_e/theta_e] "
    "- v_yr cos theta_e]/y_e",
    method="symbolic identity",
)
def check_eq15_ky():
    c, ok, cex, md, data, obl = _gain_claim("k_y", "D-closed", "k_y")
    return decide(
        c.agrees,
        f"derived - printed = {c.difference}; printed k_y >= 0 given C inside (z3 {obl[0].status}) but its D leaves "
        f"eq. (3) (load {_fmt(cex.get('load_D', float('nan')))})",
        corrected_holds=ok and not c.identical,
        corrected="k_y = eta_2(|y_e|)[sign(y_e)(V - |v_x| - d|omega_B|) - v_yr cos theta_e]/y_e",
        counterexample=cex,
        details=md,
        data=data,
        obligations=obl,
    )


@claim(
    "eq15-ktheta",
    section=_SEC,
    statement="k_theta = eta_3(|theta_e|)[sign(theta_e)(V - |v_x| - |v_y|)/d - omega_r - k_t(v_xr y_e - v_yr x_e) "
    "sin theta_e/theta_e]; k_x, k_y, k_theta are positive time-varying parameters",
    method="solver proof",
)
def check_eq15_ktheta():
    pl, dl = _lemmas("printed"), _lemmas("derived")
    obl = [pl["k_theta-nonneg"], pl["k_theta-pos"], dl["k_theta-nonneg"], dl["k_theta-pos"], pl["k_theta-pos-closed"]]
    # positivity needs D strictly inside: from B strictly inside (eq. 13) when eta_1, eta_2 < 1
    strict = [dl["C-strict"], dl["D-strict"]]
    w, rep = _replayed("k_theta-nonneg")
    replay_ok = rep is not None and rep.violated
    c = _comparisons()["k_theta"]
    cex = _cex(w, rep) if replay_ok else None
    md = (
        obligations_markdown(obl)
        + "\n\n"
        + _term_md(c)
        + "\n\nThe printed k_theta is DP_omega scaled by eta_3, without "
        "the division by theta_e that k_x (/x_e) and k_y (/y_e) have; with it, omega = omega_B + k_theta theta_e "
        "is the third line of (15) (DE = k_theta theta_e, eq. 11).\n\n"
        "Conditions of the derived k_theta (z3): >= 0 whenever D is in the octahedron and eta_3 in [0, 1] "
        "(`k_theta-nonneg`); > 0 for theta_e != 0 when D is strictly inside and eta_3 > 0 (`k_theta-pos`); D is "
        "strictly inside when B is (eq. 13) and eta_1, eta_2 < 1 (`C-strict`, `D-strict`):\n\n"
        + obligations_markdown(strict)
    )
    if cex:
        md += f"\n\nCounterexample (z3 witness {w.result.seconds:.3f} s, replayed): {cex}"
    return decide(
        _printed_verdict(obl[0], replay_ok),
        f"printed k_theta >= 0: z3 {obl[0].status} ({obl[0].seconds:.3f} s), replay k_theta = "
        f"{_fmt(cex['k_theta']) if cex else 'n/a'} at theta_e = {_fmt(cex['theta_e']) if cex else 'n/a'}; "
        f"derived (/theta_e) >= 0 and > 0: {obl[2].status}, {obl[3].status} ({obl[2].seconds + obl[3].seconds:.3f} s)",
        corrected_holds=obl[2].proved
        and obl[3].proved
        and all(r.proved for r in strict)
        and _agreement("derived")["k_theta"] < 1e-12,
        corrected="k_theta = eta_3(|theta_e|)[sign(theta_e)(V - |v_x| - |v_y|)/d - omega_B]/theta_e; it is >= 0, "
        "and > 0 for theta_e != 0 when eta_1(|x_e|) < 1, eta_2(|y_e|) < 1 and eta_3(|theta_e|) > 0 "
        "(with B strictly inside, eq. 13: then D is strictly inside)",
        counterexample=cex,
        details=md,
        obligations=[*obl, *strict, w.result],
    )


# --------------------------------------------------------------------------------------------------
# inside the octahedron
# --------------------------------------------------------------------------------------------------


def _forms(variant: str, witnesses=None):
    """The z3, numpy and sympy forms of the law compared (:func:`omniproof.proofs.law_forms.law_agreement`)."""
    from ..proofs.law_forms import law_agreement

    return law_agreement(variant, n_random=pick(2000, 400), witnesses=witnesses)


def _forms_line(forms) -> str:
    worst = max((v for d in forms.max_diff.values() for v in d.values()), default=0.0)
    return (
        f"the {', '.join(forms.forms)} forms of the law {'agree' if forms.agree else 'DISAGREE'} at "
        f"{forms.n_witness} solver witnesses and {forms.n_random} random states (max rel. diff {worst:.1e})"
    )


def _forms_md(forms) -> str:
    rows = ["| form | " + " | ".join(OUTPUTS) + " |", "|---|" + "---|" * len(OUTPUTS)]
    for f, d in forms.max_diff.items():
        rows.append(f"| {f} vs {forms.forms[0]} | " + " | ".join(f"{d[k]:.1e}" for k in OUTPUTS) + " |")
    return (
        f"One law, three forms (`omniproof.proofs.law_forms`): the z3 terms the lemmas are about, the numpy law "
        f"the simulations run and the sympy derivation, {forms.variant}, compared at every solver witness "
        f"({forms.n_witness}) and {forms.n_random} random states (seed {forms.seed}); largest relative "
        f"differences (tolerance {forms.tol:g}):\n\n" + "\n".join(rows)
    )


def _forms_data(forms) -> dict:
    return {
        "forms": list(forms.forms),
        "agree": forms.agree,
        "n_witness": forms.n_witness,
        "n_random": forms.n_random,
        "seed": forms.seed,
        "max_diff": forms.max_diff,
    }


@claim(
    "eq15-inside",
    section=_SEC,
    statement="Take BC = eta_1(|x_e|) BM ... CD = eta_2(|y_e|) CN ... DE = eta_3(|theta_e|) DP. "
    "In the end, we can get the controller (15) [whose inputs lie in the octahedron (3)]",
    method="solver proof",
    assumptions=(
        "B = OA + AB strictly inside the octahedron (eq. 13, claim of Sec. 3.2 k_t bound)",
        "eta values in [0, 1]",
        "the construction as the text describes it (derived form of (15))",
    ),
)
def check_eq15_inside():
    dl = _lemmas("derived")
    ch = chain_inside(dl, "derived")
    w = witness_chain("derived")
    names = ("C-closed", "D-closed", "E-closed", "C-strict", "D-strict", "E-strict")
    obl = [dl[n] for n in names] + [w.result]
    holds = {"proved": True, "counterexample": False}.get(ch.status)
    forms = _forms("derived")
    if holds and not forms.agree:
        holds = None  # the proved z3 law is then not the simulated numpy law
    total = sum(r.seconds for r in obl)
    return decide(
        holds,
        f"chain B strictly inside => C, D, E in eq. (3): {ch.status}; strictly inside if every eta < 1: "
        f"{ch.strict_status}; 7 obligations, {total:.3f} s z3 in all; {_forms_line(forms)}",
        details=obligations_markdown(obl) + "\n\nEach lemma quantifies over every point Q of the octahedron, so they "
        "chain: B strictly inside (eq. 13) => C closed => D closed => E closed. The last row is a monolithic "
        "cross-check on the chain with v_xr = v_yr = 0.\n\n" + _forms_md(forms),
        data={"chain": ch.status, "strict_chain": ch.strict_status, "law_forms": _forms_data(forms)},
        obligations=obl,
    )


@claim(
    "eq15-inside-sampling",
    section=_SEC,
    statement="[the inputs of (15) satisfy the input constraints (3)]",
    method="sampling",
    assumptions=(
        "reference satisfies eq. (5) with eps > 0",
        "k_t such that B is strictly inside",
        "eta_1, eta_2, eta_3 among tanh, x/(1+x), 1 - exp(-x)",
    ),
)
def check_eq15_inside_sampling():
    r = inside_sampling(INSIDE_SAMPLES.value())
    ok = r.n_outside == 0 and r.n_negative_gain == 0 and r.max_load_B < 1 and r.public_max_diff < 1e-12
    return decide(
        ok,
        f"{r.n} admissible samples (seed {r.seed}): derived max load {r.max_load:.15f} (tol {LOAD_TOL:g}), "
        f"{r.n_outside} outside, {r.n_negative_gain} negative gains; printed: {r.printed_n_outside} outside "
        f"(max load {r.printed_max_load:.4f}), {r.printed_n_negative_k_theta} with k_theta < 0",
        details=f"Samples from `omniproof.simulation.eq15_sampling.sample_admissible` (seed {r.seed}); "
        f"eta groups {r.eta_groups}; "
        f"max load of B {r.max_load_B:.6f}; first {r.n_public_checked} samples re-run through `omniproof.control` "
        f"(max load difference {r.public_max_diff:.3g}). Worst printed sample: {r.worst_printed}.",
        data={
            "n": r.n,
            "seed": r.seed,
            "max_load": r.max_load,
            "n_outside": r.n_outside,
            "n_negative_gain": r.n_negative_gain,
            "max_load_B": r.max_load_B,
            "printed_n_outside": r.printed_n_outside,
            "printed_max_load": r.printed_max_load,
            "printed_n_negative_k_theta": r.printed_n_negative_k_theta,
            "worst_printed": r.worst_printed,
        },
    )


@claim(
    "eq15-printed-inside",
    section=_SEC,
    statement="In the end, we can get the controller (15) [as printed; its inputs lie in the octahedron (3)]",
    method="solver proof",
    assumptions=("B strictly inside (eq. 13)", "eta = tanh in every slot"),
)
def check_eq15_printed_inside():
    pl = _lemmas("printed")
    ch = chain_inside(pl, "printed")
    w = witness_chain("printed")
    rep = replay_witness(w) if w.inputs is not None else None
    obl = [pl[n] for n in ("C-closed", "D-closed", "E-closed", "C-strict", "D-strict", "E-strict")] + [w.result]
    if w.result.proved:
        holds = True
    elif rep is not None and rep.violated:
        holds = False
    else:
        holds = None
    cex = _cex(w, rep) if rep is not None and rep.violated else None
    forms = _forms("printed", [*pl.values(), w.result])
    if not forms.agree:
        holds = None  # the z3 witness would then not be about the law the replay runs
    return decide(
        holds,
        f"printed chain: {ch.status}; witness (z3 {w.result.seconds:.3f} s) replayed: load of E "
        f"{_fmt(cex['load_E']) if cex else 'n/a'} > 1 with B load {_fmt(cex['load_B']) if cex else 'n/a'}; "
        + _forms_line(forms),
        counterexample=cex,
        details=obligations_markdown(obl)
        + f"\n\nCounterexample replayed through `omniproof.control(variant='printed')`: {cex}\n\n"
        + _forms_md(forms),
        data={"chain": ch.status, "law_forms": _forms_data(forms)},
        obligations=obl,
    )


# --------------------------------------------------------------------------------------------------
# gains positive, eta properties
# --------------------------------------------------------------------------------------------------


@claim(
    "sec3.2-gains-positive",
    section=_SEC,
    statement="Where k_x, k_y, k_theta are positive time-varying parameters (Sec. 3.1) ... the time-varying feedback "
    "parameters can be expressed as k_x = ..., k_y = ..., k_theta = ... (Sec. 3.2), for eta with the three stated "
    "features",
    method="solver proof",
    assumptions=("B strictly inside (eq. 13)", "errors nonzero"),
)
def check_gains_positive():
    dl = _lemmas("derived")
    w, rep = _replayed("k_y-pos-closed", "derived", eta="clip", extra="omega_r=0")
    pos_closed = [dl["k_y-pos-closed"], dl["k_theta-pos-closed"], dl["k_x-pos-closed"]]
    strict = [
        dl[n]
        for n in (
            "k_x-nonneg",
            "k_y-nonneg",
            "k_theta-nonneg",
            "C-strict",
            "D-strict",
            "k_x-pos",
            "k_y-pos",
            "k_theta-pos",
        )
    ]
    # False only when the witness replays through the numpy law (a z3 model alone does not refute)
    # the general lemma k_y-pos-closed (all closed points) would prove the printed claim
    printed_holds = False if (rep is not None and rep.violated) else (True if pos_closed[0].proved else None)
    cex = _cex(w, rep) if rep is not None and rep.violated else None
    corr = all(r.proved for r in strict)
    clip = check_eta(eta_clip)
    return decide(
        printed_holds,
        f"eta = min(x, 1) (paper-admissible: {clip.paper}) puts C on the boundary: replay k_y = "
        f"{_fmt(cex['k_y']) if cex else 'n/a'} with eta_2 = {cex['eta_values']['eta_2'] if cex else 'n/a'}, y_e != 0; "
        f"with 0 < eta < 1 all gains > 0: {'proved' if corr else 'not proved'} "
        f"({sum(r.seconds for r in strict):.3f} s)",
        corrected_holds=corr,
        corrected="k_x, k_y, k_theta >= 0 always, and > 0 whenever their error is nonzero, if 0 < eta(x) < 1 for "
        "0 < x < inf (then B, C, D are strictly inside and each step has a positive length)",
        counterexample=cex,
        details=obligations_markdown(pos_closed + strict)
        + f"\n\nCounterexample (z3 witness {w.result.seconds:.3f} s on the chain, eta = min(x,1), replayed): {cex}. "
        "The printed k_theta is also negative for theta_e < 0 (claim eq15-ktheta).",
        data={"clip_paper_admissible": clip.paper, "clip_strict": clip.strict},
        obligations=[*pos_closed, *strict, w.result],
    )


@claim(
    "sec3.2-eta-properties",
    section=_SEC,
    statement="Define a function eta(x) which has three features: eta(x) in [0, 1] for x in [0, inf), eta(x) is "
    "non-decreasing and eta(0) = 0, eta(inf) = 1 [sufficient to design k_x, k_y, k_theta positive, so that "
    "Vdot < 0 and the errors converge]",
    method="solver proof",
)
def check_eta_properties():
    chk = check_eta(eta_step)
    rng = np.random.default_rng(32)
    n = pick(20_000, 5_000)
    xe, ye, te = (rng.uniform(-1, 1, n) for _ in range(3))
    st = {"vxr": 0.3, "vyr": -0.2, "wr": 0.4, "V": 2.0, "d": 0.7, "kt": 1.6203e-4}
    r = control(xe, ye, te, st["vxr"], st["vyr"], st["wr"], V=st["V"], d=st["d"], kt=st["kt"], eta=eta_step)
    n_nonzero = int(np.count_nonzero((r.kx != 0) | (r.ky != 0) | (r.k_theta != 0)))
    vdot = -r.kx * xe**2 - r.ky * ye**2 - r.k_theta * te**2 / st["kt"]
    # invariance: V(0) = (0.3^2 + 0.3^2)/2 = 0.09 keeps |x_e|, |y_e| <= sqrt(0.18) < 1
    # and |theta_e| <= sqrt(0.18 k_t) < 1
    x0 = {"x_e": 0.3, "y_e": 0.3, "theta_e": 0.0}
    r0 = control(
        x0["x_e"],
        x0["y_e"],
        x0["theta_e"],
        st["vxr"],
        st["vyr"],
        st["wr"],
        V=st["V"],
        d=st["d"],
        kt=st["kt"],
        eta=eta_step,
    )
    V0 = 0.5 * (x0["x_e"] ** 2 + x0["y_e"] ** 2 + x0["theta_e"] ** 2 / st["kt"])
    in_box = math.sqrt(2 * V0) <= 1 and math.sqrt(2 * V0 * st["kt"]) <= 1
    fails = chk.paper and n_nonzero == 0 and float(np.max(np.abs(vdot))) == 0.0 and in_box
    dl = _lemmas("derived")
    strict = [dl[k] for k in ("k_x-pos", "k_y-pos", "k_theta-pos", "C-strict", "D-strict")]
    corr = all(x.proved for x in strict)
    cex = (
        x0
        | st
        | {
            "eta": "max(0, tanh(x - 1))",
            "k_x": float(r0.kx),
            "k_y": float(r0.ky),
            "k_theta": float(r0.k_theta),
            "V(0)": V0,
            "Vdot": 0.0,
        }
    )
    return decide(
        False if fails else None,
        f"eta = max(0, tanh(x-1)) has the 3 features ({chk.paper}); all gains 0 at {n - n_nonzero}/{n} states in "
        f"[-1,1]^3, Vdot = 0; V(0) = {V0:.3g} keeps the errors in the box: no convergence. Strict eta: gains > 0 "
        f"({'proved' if corr else 'not proved'})",
        corrected_holds=corr,
        corrected="add eta(x) > 0 for x > 0 and eta(x) < 1 for finite x: then k_x, k_y, k_theta > 0 for nonzero "
        "errors and Vdot = -k_x x_e^2 - k_y y_e^2 - (k_theta/k_t) theta_e^2 < 0 off the origin",
        counterexample=cex,
        details=(
            f"With eta = max(0, tanh(x - 1)) (check_eta: paper {chk.paper}, strict {chk.strict}), every step of the "
            "construction has length 0 for errors in [-1, 1]^3, so k_x = k_y = k_theta = 0 there and Vdot = 0 "
            f"(sampled at {n} states, seed 32: {n_nonzero} with a nonzero gain, max |Vdot| "
            f"{float(np.max(np.abs(vdot))):.3g}). From x_e = y_e = 0.3, theta_e = 0, V stays V(0) = {V0:.3g}: the set "
            "V <= V(0) lies in the box (|x_e|, |y_e| <= sqrt(2 V(0)) < 1, |theta_e| <= sqrt(2 V(0) k_t) < 1), so the "
            "gains stay 0 and (8) fails.\n\n" + obligations_markdown(strict)
        ),
        data={"n": n, "n_nonzero_gain": n_nonzero, "V0": V0},
        obligations=strict,
    )
