"""Verdicts of the claims of omniproof.claims.sec3_2_kt (eq. 12, 13, 14, the chain after 13, Sec. 4's k_t)."""

from __future__ import annotations

import math

import pytest

from omniproof.claims import registry
from omniproof.model import gains
from omniproof.proofs.smt import zabs

EXPECTED = {
    "eq12": "verified",
    "eq13-implicit": "verified",
    "eq14": "corrected",
    "sec4-kt": "verified",
    "eq13-chain-1": "verified",
    "eq13-chain-2": "verified",
    "eq13-chain-3": "verified",
    "eq13-chain-4": "verified",
    "eq13-chain-5": "verified",
    "eq13-chain-6": "verified",
    "eq13-B-inside": "verified",
}


def test_claims_registered_with_methods():
    reg = registry()
    for cid in EXPECTED:
        assert cid in reg, cid
        assert reg[cid].section in {"3.2", "4"}
        assert reg[cid].assumptions, cid
    assert reg["eq14"].method == "symbolic identity"
    assert reg["sec4-kt"].method == "text consistency"
    assert all(reg[f"eq13-chain-{n}"].method == "solver proof" for n in range(1, 7))


@pytest.mark.parametrize(("cid", "verdict"), EXPECTED.items())
def test_claim_verdict(claim_result, cid, verdict):
    r = claim_result(cid)
    assert r.error is None, r.error
    assert r.verdict == verdict, r.evidence


@pytest.mark.parametrize("cid", [c for c in EXPECTED if c not in {"sec4-kt"}])
def test_claim_reports_solver_times(claim_result, cid):
    """Each obligation of the claim carries both solvers' answers and seconds (issue 11)."""
    r = claim_result(cid)
    obl = r.data["obligations"]
    assert obl and all({"name", "z3", "cvc5", "hypotheses_sat", "seconds"} <= set(o) for o in obl)
    for o in obl:
        assert {"z3", "cvc5"} <= set(o["seconds"]) and all(t >= 0 for t in o["seconds"].values())
    assert "z3 s" in r.details and "cvc5 s" in r.details


def test_eq14_counterexample_replays(claim_result):
    """The printed closed form does not solve (13): the stored Sec. 4 numbers replay through gains.eq13_residual."""
    ce = claim_result("eq14").counterexample
    kw = {k: ce[k] for k in ("d", "eps", "alpha", "mu")}
    k = gains.kt_closed_form(ce["x_e0"], ce["y_e0"], ce["theta_e0"], **kw)
    assert k == ce["k_t_closed_form"]
    res = gains.eq13_residual(k, ce["x_e0"], ce["y_e0"], ce["theta_e0"], **kw)
    assert res == pytest.approx(ce["eq13_residual"], rel=1e-12)
    assert abs(res) > 1e-5
    assert abs(gains.alpha_inside_residual(k, ce["x_e0"], ce["y_e0"], ce["theta_e0"], **kw)) < 1e-15
    assert "alpha inside the root" in claim_result("eq14").corrected


def test_sec4_kt_numbers(claim_result):
    """paper Sec. 4: k_t = 1.6203e-04 (closed form 1.62033e-04; eq. 13 as printed 1.57017e-04)."""
    d = claim_result("sec4-kt").data
    assert (d["xe0"], d["ye0"], d["theta_e0"]) == ("1/2", "-1/5", "pi/4")
    assert f"{d['kt_closed_form']:.5e}" == "1.62033e-04"
    assert f"{d['kt_eq13']:.5e}" == "1.57017e-04"
    assert d["closed_form_matches"] and not d["eq13_matches"]
    assert d["margin_closed_form"] > 0 and d["margin_eq13"] > 0


def test_eq13_implicit_data(claim_result):
    d = claim_result("eq13-implicit").data
    assert d["numeric"]["max_rel_residual"] < 1e-9
    assert 0 < d["numeric"]["min_k_over_bound"] <= d["numeric"]["max_k_over_bound"] < 1
    assert math.isclose(d["sec4_root"], 1.57017e-04, rel_tol=5e-6)


def test_eq13_chain_2_without_reference_bound(claim_result):
    d = claim_result("eq13-chain-2").data
    assert d["without_vbound"]["status"] == "counterexample"
    rep = d["without_vbound"]["replay"]
    assert rep["sinc_term"] > rep["bound"] and rep["reference_load"] > 1
    assert d["sinc_bound"]["holds"]


def test_eq13_chain_5_with_closed_form(claim_result):
    assert claim_result("eq13-chain-5").data["with_eq14"] == "proved"


def test_eq13_B_inside_sampling(claim_result):
    d = claim_result("eq13-B-inside").data
    assert {s["kt_rule"] for s in d["samples"]} == {"eq13", "eq14"}
    assert all(s["max_load_B"] < 1 and s["max_excess_over_T5"] <= 0 for s in d["samples"])


def test_eq12_printed_eq5_does_not_imply(claim_result):
    assert claim_result("eq12").data["printed_eq5_status"] == "counterexample"


# --------------------------------------------------------------------------------------------------
# mutation tests: the same checks, fed a wrong formula or a step with an assumption dropped, must notice
# --------------------------------------------------------------------------------------------------

import dataclasses  # noqa: E402

from omniproof.proofs import chain  # noqa: E402
from omniproof.proofs.smt import chain_status  # noqa: E402
from omniproof.symbolic import kt_bound  # noqa: E402

#: per step of the chain, an assumption it really needs (dropping it gives a z3 counterexample)
_NEEDED = {1: "kt", 2: "sinc", 3: "kt", 4: "Vdecr", 5: "eq13", 6: "mu"}


def _mutated_chain(n: int):
    """The real chain proof with step n's first lemma re-proved without assumption _NEEDED[n]."""
    P = chain.prove_chain()
    T = chain.chain_terms(chain._LEMMA_VARS)
    concl = (T[n - 1] <= T[n]) if n <= 4 else (T[4] < T[5] if n == 5 else T[5] < 1)
    keys = tuple(k for k in chain.STEP_ASSUMPTIONS[n] if k != _NEEDED[n])
    bad = chain._lemma(f"chain-{n}-without-{_NEEDED[n]}", keys, concl, "mutated", 10_000)
    step = P.steps[n - 1]
    step = dataclasses.replace(step, lemmas=(bad, *step.lemmas[1:]), status=chain_status((bad, *step.lemmas[1:])))
    steps = tuple(step if s.number == n else s for s in P.steps)
    lemmas = [r for s in steps for r in s.lemmas] + [P.conclusion]
    return bad, dataclasses.replace(P, steps=steps, status=chain_status(lemmas))


@pytest.mark.parametrize("n", range(1, 7))
def test_mutation_eq13_chain_step_without_its_assumption_fails(monkeypatch, n):
    bad, P = _mutated_chain(n)
    assert bad.status == "counterexample"
    monkeypatch.setattr(chain, "prove_chain", lambda: P)
    out = registry()[f"eq13-chain-{n}"].check()
    assert out.verdict == "refuted" and out.counterexample["lemma"] == bad.name
    if n == 1:
        assert registry()["eq13-B-inside"].check().verdict != "verified"


def test_mutation_eq12_without_the_cos_bound_fails(monkeypatch):
    P = chain.prove_chain()
    v = chain._LEMMA_VARS
    eq12 = zabs(v.vxr * v.c / v.V) + zabs(v.vyr * v.c / v.V) + zabs(v.wr / (v.V / v.d)) <= 1 - v.eps
    bad = chain._lemma("chain-2a-eq12", ("pos", "eq5"), eq12, "mutated: |c| <= 1 dropped", 10_000)
    assert bad.status == "counterexample"
    step = dataclasses.replace(P.steps[1], lemmas=(bad, *P.steps[1].lemmas[1:]))
    monkeypatch.setattr(chain, "prove_chain", lambda: dataclasses.replace(P, steps=(P.steps[0], step, *P.steps[2:])))
    assert registry()["eq12"].check().verdict != "verified"


def test_mutation_eq13_implicit_wrong_root_is_detected(monkeypatch):
    kt_bound.sec4_kt()  # cached with the real formulas before the mutation
    monkeypatch.setattr(gains, "kt_from_bound", gains.kt_closed_form)
    assert registry()["eq13-implicit"].check().verdict != "verified"


def test_mutation_eq14_wrong_alpha_inside_solver_is_detected(monkeypatch):
    kt_bound.sec4_kt()
    monkeypatch.setattr(gains, "kt_alpha_inside", gains.kt_from_bound)
    assert registry()["eq14"].check().verdict != "corrected"


def test_mutation_sec4_kt_other_printed_value_is_detected(monkeypatch):
    monkeypatch.setattr(kt_bound, "SEC4_PRINTED_KT", "1.6213e-04")
    monkeypatch.setattr(kt_bound, "sec4_kt", kt_bound.sec4_kt.__wrapped__)
    assert registry()["sec4-kt"].check().verdict != "verified"
