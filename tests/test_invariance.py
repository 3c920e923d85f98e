"""The inductive step of the k_t argument (Sec. 3.2, issue 11): on {V <= V(0)} B is strictly inside and Vdot <= 0
under the derived law (15), on the paper's robot (V = 2, d = 0.7, eps = 0.01, alpha = 1, mu = 0.99)."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from omniproof.proofs import invariance
from omniproof.proofs.invariance import PAPER_ROBOT, Robot, level_lemma, level_witness, prove_invariance


@pytest.fixture(scope="module")
def proof():
    return prove_invariance()


def test_every_obligation_of_the_inductive_step_is_proved_and_not_vacuous(proof):
    names = [r.name for r in proof.lemmas]
    assert names == [
        "inv-level[eq13]",
        "inv-level[eq14]",
        "inv-sinc-term",
        "inv-errors",
        "inv-load-B",
        "inv-x-step",
        "inv-y-step",
        "inv-theta-step",
        "inv-Vdot-identity",
        "inv-conclusion",
    ]
    assert proof.status == "proved"
    for r in proof.lemmas:
        assert r.proved and r.hypotheses_sat is True and r.witness, r.name
        assert r.cvc5 in ("proved", "unknown"), r.name  # never a disagreement


def test_the_obligations_are_on_the_papers_robot(proof):
    """Sec. 4: V = 2, d = 0.7, eps = 0.01, alpha = 1, mu = 0.99, as exact rationals in every SMT-LIB text."""
    assert (PAPER_ROBOT.V, PAPER_ROBOT.d, PAPER_ROBOT.eps) == (2, Fraction(7, 10), Fraction(1, 100))
    level = proof.level["eq13"].smt2
    assert "(/ 7.0 10.0)" in level and "(/ 99.0 100.0)" in level and "(/ 1.0 100.0)" in level


def test_a_kt_too_large_breaks_the_level_with_a_counterexample_that_replays():
    """Mutation: k_t three times (13) (or the closed form): some state with V_t <= V(0) has d k_t sqrt(4 V_t) >= eps."""
    R = PAPER_ROBOT.floats()
    for rule in ("eq13", "eq14"):
        r = level_lemma(kt_rule=rule, kt_factor=3)
        assert r.status == "counterexample" and r.cvc5 in ("counterexample", "unknown"), rule
        x = {k: float(Fraction(v)) for k, v in r.model.items()}
        root = math.sqrt(x["V_0"]) if rule == "eq13" else math.sqrt(x["V_0"] + R["alpha"])
        rhs = x["k_t"] * (2 * R["d"] * root + R["alpha"]) if rule == "eq13" else 2 * R["d"] * x["k_t"] * root
        assert rhs == pytest.approx(3 * R["mu"] * R["eps"], rel=1e-12)
        assert 0 <= x["V_t"] <= x["V_0"]
        assert R["d"] * x["k_t"] * math.sqrt(4 * x["V_t"]) >= R["eps"] * (1 - 1e-12)


@pytest.mark.parametrize("rule", ["eq13", "eq14"])
def test_a_kt_too_large_lets_B_leave_the_octahedron_and_the_state_replays(rule):
    """The consequence, on theta_e = 0 (cos = sinc = 1 exactly): B outside through the numpy law, V(e) <= V(0)."""
    w = level_witness(kt_rule=rule, kt_factor=3)
    assert w.status == "counterexample"
    rep = invariance.replay_level_witness(w, kt_rule=rule)
    assert rep["load_B"] > 1 and rep["V_e"] <= rep["V_0"]
    assert rep["reference_load"] <= 1 - PAPER_ROBOT.floats()["eps"] + 1e-12  # the reference satisfies (5)
    assert rep["k_t_over_rule"] == pytest.approx(3, rel=1e-9)


def test_with_the_closed_form_kt_no_state_on_the_slice_lets_B_out():
    assert level_witness(kt_rule="eq14").status == "proved"


def test_the_claim_is_verified_and_a_mutated_kt_refutes_it(claim_result, monkeypatch):
    r = claim_result("eq13-invariance")
    assert r.verdict == "verified", r.evidence
    assert {o["name"] for o in r.data["obligations"]} >= {"inv-level[eq13]", "inv-Vdot-identity"}
    assert "first-exit-time" in r.details and r.data["mutation_kt_x3"]["replay"]["load_B"] > 1
    assert "eq13-invariance" in claim_result("eq13-B-inside").evidence
    real = invariance.prove_invariance
    monkeypatch.setattr(invariance, "prove_invariance", lambda: real(kt_factor=3))
    from omniproof.claims import registry

    out = registry()["eq13-invariance"].check()
    assert out.verdict == "refuted" and out.counterexample["lemma"].startswith("inv-level[eq13 x 3]")
    assert registry()["eq13-B-inside"].check().verdict != "verified"


def test_another_robot_gets_its_own_names():
    other = Robot("kiwi", Fraction(3), Fraction(1, 2), Fraction(1, 20), Fraction(1, 2), Fraction(9, 10))
    r = level_lemma(other)
    assert r.name == "inv-level[eq13]@kiwi" and r.proved
    with pytest.raises(ValueError, match="kt_rule must be one of"):
        level_lemma(kt_rule="eq99")
