"""Trust in the solver proofs (issue 11): hypotheses checked satisfiable, a second solver (cvc5) on the standard
SMT-LIB text, one verdict rule, and the SMT-LIB files that `verify --report` writes."""

from __future__ import annotations

import itertools
import json
from fractions import Fraction

import pytest
import z3

from omniproof.claims import Claim, decide
from omniproof.proofs import smt
from omniproof.proofs.second_solver import CVC5_CONFIGS, cvc5_budgets, cvc5_check
from omniproof.proofs.smt import ProofResult, prove, solver_status, solver_summary
from omniproof.proofs.smtlib import logic_of, to_smtlib

Z3 = ("proved", "counterexample", "unknown")
CVC5 = ("proved", "counterexample", "unknown", "unavailable")
HYP = (True, False, None)


def _z3_answer(text: str) -> str:
    """z3's answer to an SMT-LIB script, re-read by z3's own parser."""
    s = z3.Solver()
    s.set("timeout", 20_000)
    s.add(z3.parse_smt2_string(text))
    res = s.check()
    return "proved" if res == z3.unsat else "counterexample" if res == z3.sat else "unknown"


def _stub(name="ob", z3_status="proved", cvc5="proved", hyp=True) -> ProofResult:
    return ProofResult(name, "stub", z3_status, 0.01, cvc5=cvc5, hypotheses_sat=hyp, cvc5_seconds=0.02)


# --------------------------------------------------------------------------------------------------
# the verdict rule, on stub results
# --------------------------------------------------------------------------------------------------

#: The rule of issue 11 for ONE obligation, written out case by case (not computed the way smt does it).
_ONE = {
    # z3 proved: needs satisfiable hypotheses, and cvc5 not saying sat
    ("proved", "proved", True): "proved",
    ("proved", "unknown", True): "proved",  # cvc5 undecided: rests on z3 alone
    ("proved", "unavailable", True): "proved",
    ("proved", "counterexample", True): "inconclusive",  # disagreement
    # z3 counterexample: its model satisfies the hypotheses; cvc5 unsat would contradict it
    ("counterexample", "counterexample", True): "counterexample",
    ("counterexample", "unknown", True): "counterexample",
    ("counterexample", "unavailable", True): "counterexample",
    ("counterexample", "proved", True): "inconclusive",
    # z3 undecided: nothing is proved, whatever cvc5 says
    ("unknown", "proved", True): "unknown",
    ("unknown", "counterexample", True): "unknown",
    ("unknown", "unknown", True): "unknown",
    ("unknown", "unavailable", True): "unknown",
}


@pytest.mark.parametrize(("z3s", "cv", "hyp"), list(itertools.product(Z3, CVC5, HYP)))
def test_solver_status_of_one_obligation_every_combination(z3s, cv, hyp):
    """Issue 11: both solvers must agree; a disagreement or a vacuous (or unshown non-vacuous) proof is
    inconclusive; an undecided cvc5 leaves z3's answer standing."""
    if hyp is True:
        expected = _ONE[(z3s, cv, True)]
    elif z3s == "proved":
        expected = "inconclusive"  # hypotheses unsatisfiable (vacuous) or not shown satisfiable
    else:
        expected = _ONE[(z3s, cv, True)]
    r = _stub(z3_status=z3s, cvc5=cv, hyp=hyp)
    assert solver_status([r]) == expected == r.outcome
    assert r.proved == (expected == "proved") and r.refuted == (expected == "counterexample")


def test_solver_status_of_several_obligations():
    ok, cex, unk = _stub("a"), _stub("b", "counterexample", "counterexample"), _stub("c", "unknown", "unknown")
    assert solver_status([ok, ok]) == "proved"
    assert solver_status([ok, cex]) == "counterexample"
    assert solver_status([ok, unk]) == "unknown"
    assert solver_status([cex, unk]) == "counterexample"
    assert solver_status([ok, cex, _stub("d", "proved", "counterexample")]) == "inconclusive"
    assert solver_status([cex, _stub("e", "proved", "proved", hyp=False)]) == "inconclusive"
    assert solver_status([]) == "proved"  # an empty chain proves its (trivial) conclusion


def test_solver_summary_counts_and_names():
    rs = [
        _stub("a"),
        _stub("b", cvc5="unknown"),
        _stub("c", "counterexample", "counterexample"),
        _stub("d", "proved", "counterexample"),
        _stub("e", hyp=False),
        _stub("a"),  # the same obligation twice counts once
    ]
    s = solver_summary(rs)
    assert (s.n, s.both, s.z3_only) == (5, 3, 1)
    assert s.disagreements == ("d",) and s.vacuous == ("e",) and s.cvc5_undecided == ("b",)
    assert s.status == "inconclusive" and s.note.startswith("INCONCLUSIVE: z3 and cvc5 disagree on d")
    s2 = solver_summary([_stub("a"), _stub("b", cvc5="unknown")])
    assert s2.status == "proved" and s2.note == (
        "z3 and cvc5 agree on 1/2; cvc5 undecided on b: z3 alone there; hypotheses satisfiable"
    )


def test_decide_with_a_disagreement_is_inconclusive_and_says_so():
    out = decide(True, "looks fine", obligations=[_stub("a"), _stub("d", "proved", "counterexample")])
    assert out.verdict == "inconclusive" and out.evidence.startswith("INCONCLUSIVE: z3 and cvc5 disagree on d")
    out = decide(False, "refuted", counterexample={"x": 1}, obligations=[_stub("v", hyp=False)])
    assert out.verdict == "inconclusive" and "vacuous" in out.evidence


def test_decide_with_cvc5_undecided_keeps_the_verdict_and_says_it_rests_on_z3():
    out = decide(True, "proved", obligations=[_stub("a"), _stub("b", cvc5="unknown")])
    assert out.verdict == "verified" and "cvc5 undecided on b: z3 alone there" in out.evidence
    assert [o["name"] for o in out.data["obligations"]] == ["a", "b"]
    o = out.data["obligations"][1]
    assert {"name", "z3", "cvc5", "hypotheses_sat", "seconds"} <= set(o)
    assert (o["z3"], o["cvc5"], o["hypotheses_sat"], o["seconds"]["cvc5"]) == ("proved", "unknown", True, 0.02)
    assert out.data["solvers"]["z3_only"] == 1
    with pytest.raises(ValueError, match="must not hold 'obligations'"):
        decide(True, "x", data={"obligations": []}, obligations=[_stub()])


def test_verify_prints_a_disagreement_on_stderr(monkeypatch, capsys):
    import omniproof.claims as claims
    from omniproof.cli import main

    def check():
        return decide(True, "both asked", obligations=[_stub("lemma-x", "proved", "counterexample")])

    reg = dict(claims.registry())  # loaded first: the claim modules register into the real registry
    reg["eq-disagree"] = Claim("eq-disagree", "0", "a claim the solvers disagree on", "solver proof", (), check)
    monkeypatch.setattr(claims, "_REGISTRY", reg)
    assert main(["verify", "--only", "eq-disagree"]) == 0
    cap = capsys.readouterr()
    assert "eq-disagree  inconclusive" in cap.out and "INCONCLUSIVE: z3 and cvc5 disagree on lemma-x" in cap.out
    assert "omniproof: eq-disagree: z3 and cvc5 disagree on lemma-x: the claim is inconclusive" in cap.err
    assert "1 solver obligations: 0 decided by z3 and cvc5 alike, 0 by z3 alone (cvc5 undecided), 1 disagreements" in (
        cap.err
    )


# --------------------------------------------------------------------------------------------------
# prove: hypotheses alone, witness, cvc5, collector
# --------------------------------------------------------------------------------------------------


def test_prove_records_satisfiable_hypotheses_with_an_exact_witness():
    x, y = z3.Reals("x y")
    r = prove("square", hypotheses=[x > 1, y == x / 3], conclusion=x * x > 1, variables={"x": x})
    assert r.status == "proved" and r.hypotheses_sat is True and r.witness_checked is True
    wx, wy = Fraction(r.witness["x"]), Fraction(r.witness["y"])
    assert wx > 1 and wy == wx / 3  # the witness satisfies the hypotheses exactly
    assert r.cvc5 in ("proved", "unknown") and r.cvc5_seconds > 0 and r.proved


def test_a_vacuous_obligation_is_not_a_proof():
    """Contradictory hypotheses 'prove' anything: recorded as vacuous, outcome inconclusive."""
    x = z3.Real("x")
    r = prove("vacuous", hypotheses=[x > 1, x < 0], conclusion=x == 42, variables={"x": x})
    assert r.status == "proved" and r.hypotheses_sat is False and r.witness is None
    assert r.vacuous and not r.proved and r.outcome == "inconclusive"
    assert decide(True, "x = 42", obligations=[r]).verdict == "inconclusive"


def test_a_counterexample_is_its_own_witness_and_cvc5_agrees():
    x = z3.Real("x")
    r = prove("not-monotone", hypotheses=[x > -2], conclusion=x * x > 1, variables={"x": x})
    assert r.status == "counterexample" and r.hypotheses_sat is True and r.witness == r.model
    assert r.cvc5 == "counterexample" and r.cvc5_config == CVC5_CONFIGS[0][0] and r.refuted


def test_collect_records_every_prove_call_even_when_answered_from_memory():
    x = z3.Real("x")
    with smt.collect() as log:
        a = prove("memo", hypotheses=[x > 2], conclusion=x > 1)
        b = prove("memo", hypotheses=[x > 2], conclusion=x > 1)
    assert a is b and [r.name for _, r in log] == ["memo", "memo"]
    assert log[0][0].hypotheses[0].eq(x > 2) and log[0][0].conclusion.eq(x > 1)


# --------------------------------------------------------------------------------------------------
# SMT-LIB text
# --------------------------------------------------------------------------------------------------


def test_smtlib_text_is_standard():
    """Declared logic, no z3-only `^` (powers expanded into products), shared subterms named, `(check-sat)` last."""
    x, y = z3.Reals("x y")
    text = to_smtlib([(x + y) ** 2 >= 0, x != y], x**3 > z3.RealVal("-1/3"), name="p", statement="a | b")
    assert "^" not in text and "(* x x x)" in text and "(/ 1.0 3.0)" in text
    assert "(set-logic QF_NRA)" in text and text.rstrip().endswith("(check-sat)")
    assert "(define-fun _t0 () Real (+ x y))" in text and "(* _t0 _t0)" in text
    assert logic_of(2 * x + y / 3 > 1, z3.If(x > 0, x, -x) < 1) == "QF_LRA"
    assert logic_of(x * y > 1) == logic_of(x / y > 1) == "QF_NRA"
    odd = z3.Real("eta_3(|theta_e|)")
    with pytest.raises(ValueError, match="cannot be written as an SMT-LIB symbol"):
        to_smtlib([odd > 0], odd > -1)
    assert "(declare-fun |eta 3| () Real)" in to_smtlib([z3.Real("eta 3") > 0], z3.BoolVal(True))


def test_smtlib_text_means_the_same_to_z3_and_cvc5():
    x, y = z3.Reals("x y")
    for hyps, concl, status in (
        ([x > 1], x * x > 1, "proved"),
        ([x > -2], x * x > 1, "counterexample"),
        ([x >= 0, y == z3.If(x > 1, x, 1 - x)], y >= 0, "proved"),
    ):
        text = to_smtlib(hyps, concl)
        assert _z3_answer(text) == cvc5_check(text).status == status


def test_cvc5_budget_is_deterministic():
    """The same text spends the same cvc5 resources twice (so stored outputs do not depend on machine load)."""
    x, y = z3.Reals("x y")
    text = to_smtlib([x > 0, y > 0], x * y + x > 0)
    a, b = cvc5_check(text), cvc5_check(text)
    assert a.status == b.status == "proved" and a.resources == b.resources > 0
    starved = cvc5_check(text, budgets=(1,))
    assert starved.status == "unknown" and "budget 1" in starved.reason
    assert len(cvc5_budgets()) == len(CVC5_CONFIGS)


# --------------------------------------------------------------------------------------------------
# verify --report DIR: the SMT-LIB files and their index
# --------------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def smt_report(tmp_path_factory, claim_result):
    from omniproof.claims.obligations import solver_claim_ids
    from omniproof.report.writer import write_smt

    results = [claim_result(cid) for cid in solver_claim_ids()]
    out = tmp_path_factory.mktemp("report") / "smt"
    index = write_smt(results, out)
    return results, out, json.loads(index.read_text())


def test_report_writes_every_obligation_once_with_an_index(smt_report):
    results, out, index = smt_report
    files = sorted(p.name for p in out.glob("*.smt2"))
    assert len(files) == len({e["file"] for e in index}) >= 59
    assert {(e["claim"], e["obligation"]) for e in index} == {(r.id, p.name) for r in results for p in r.proofs}
    for e in index:
        assert {"obligation", "claim", "file", "z3", "cvc5", "hypotheses_sat", "seconds"} <= set(e)
        assert e["hypotheses_sat"] is True and {"z3", "cvc5"} <= set(e["seconds"])
    shared = [e for e in index if e["obligation"] == "chain-2a-eq12"]  # three claims rest on it
    assert {e["claim"] for e in shared} == {"eq12", "eq13-chain-2", "eq13-B-inside"}
    assert len({e["file"] for e in shared}) == 1
    assert any(e["file"] == "eq2_implies_eq3.smt2" for e in index)


def test_report_file_names_are_unique_for_different_obligations_with_one_name(tmp_path):
    from dataclasses import replace

    from omniproof.claims import ClaimResult
    from omniproof.report.writer import write_smt

    a = ProofResult("same[name]", "s", "proved", 0.0, smt2="(set-logic QF_LRA)\n(check-sat)\n", hypotheses_sat=True)
    b = replace(a, smt2="(set-logic QF_NRA)\n(check-sat)\n")
    cr = ClaimResult("eq0", "0", "s", "solver proof", (), "verified", "e", "", None, None, {}, 0.0, proofs=(a, b))
    index = json.loads(write_smt([cr, replace(cr, id="eq00")], tmp_path).read_text())
    assert [e["file"] for e in index] == ["same_name.smt2", "same_name.smt2", "same_name-2.smt2", "same_name-2.smt2"]
    assert len(index) == 4 and (tmp_path / "same_name-2.smt2").read_text() == b.smt2


def test_every_smt_file_is_standard_and_cvc5_rereads_it_with_the_recorded_answer(smt_report):
    """Issue 11: each file declares its logic, has no `^`, ends with (check-sat); cvc5's own parser re-reads it
    and (same deterministic budget) gives the answer recorded in the index; z3 re-reads it and gives its own."""
    _, out, index = smt_report
    seen = set()
    for e in index:
        if e["file"] in seen:
            continue
        seen.add(e["file"])
        text = (out / e["file"]).read_text()
        assert "^" not in text and "(set-logic QF_" in text, e["file"]
        assert text.rstrip().splitlines()[-1] == "(check-sat)", e["file"]
        assert cvc5_check(text).status == e["cvc5"], e["file"]
        assert _z3_answer(text) == e["z3"], e["file"]


def test_a_check_that_names_no_obligations_is_still_held_to_the_rule(monkeypatch):
    """A claim whose check calls prove() but passes nothing to decide() gets the rule from run_claim: here cvc5
    (stubbed) contradicts z3, so the claim is inconclusive and the obligation is in data.obligations."""
    import omniproof.claims as claims
    from omniproof.proofs import second_solver

    sat = second_solver.SecondSolverResult("counterexample", 0.0)
    monkeypatch.setattr(smt, "cvc5_check", lambda text, budgets: sat)
    x = z3.Real("x_forgotten")

    def check():
        r = prove("forgotten", hypotheses=[x > 3], conclusion=x > 2)
        return decide(r.status == "proved", "z3 says so")

    reg = dict(claims.registry())
    reg["eq-forgot"] = Claim("eq-forgot", "0", "a check that forgets its obligations", "solver proof", (), check)
    monkeypatch.setattr(claims, "_REGISTRY", reg)
    r = claims.run_claim("eq-forgot")
    assert r.verdict == "inconclusive" and r.evidence.startswith("INCONCLUSIVE: z3 and cvc5 disagree on forgotten")
    assert [o["name"] for o in r.data["obligations"]] == ["forgotten"] and r.proofs[0].cvc5 == "counterexample"
