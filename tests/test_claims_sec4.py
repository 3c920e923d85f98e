"""Verdicts of the Sec. 4 simulation claims (omniproof.claims.sec4), computed in fast mode."""

from __future__ import annotations

import pytest

from omniproof.claims import registry
from omniproof.claims.sec4 import replay_state

EXPECTED = {
    "sec4-errors-converge": "verified",
    "sec4-inputs-inside": "verified",
    "sec4-printed-errors-converge": "verified",
    "sec4-printed-inputs-inside": "verified",
    "sec4-lyapunov": "verified",
}


def test_sec4_claims_registered():
    reg = registry()
    for cid in EXPECTED:
        c = reg[cid]
        assert c.method == "simulation" and c.section == "4"
        text = " ".join(c.assumptions)
        for word in ("eta", "dt", "horizon", "Sec. 4 setup"):
            assert word in text, (cid, word)
    assert any("load <= 1 at every step" in a for a in reg["sec4-inputs-inside"].assumptions)
    assert any("V(0)" in a for a in reg["sec4-lyapunov"].assumptions)


@pytest.mark.parametrize(("cid", "verdict"), EXPECTED.items())
def test_sec4_verdict(claim_result, cid, verdict):
    r = claim_result(cid)
    assert r.error is None, r.error
    assert r.verdict == verdict, r.evidence


def test_sec4_inputs_inside_evidence(claim_result):
    for cid in ("sec4-inputs-inside", "sec4-printed-inputs-inside"):
        r = claim_result(cid)
        runs = r.data["runs"]
        assert set(runs) == {"tanh", "rational", "exp"}
        assert all(0 < v["max_load"] <= 1.0 for v in runs.values())
        assert "max load" in r.evidence


def test_sec4_converge_evidence(claim_result):
    for cid in ("sec4-errors-converge", "sec4-printed-errors-converge"):
        runs = claim_result(cid).data["runs"]
        for v in runs.values():
            assert max(abs(e) for e in v["final_error"]) <= 1e-6
            assert 0 < v["time_to_tol"] < 10


def test_sec4_lyapunov_evidence(claim_result):
    for v in claim_result("sec4-lyapunov").data["runs"].values():
        assert v["lyapunov_max_increase"] <= 1e-12 * v["lyapunov_0"]
        assert v["lyapunov_T"] < 1e-9 * v["lyapunov_0"]
        assert min(v["min_gains"]) > 0


def test_replay_state_through_public_control(claim_result):
    # the counterexample machinery: the state at a step time replays through omniproof.control
    runs = claim_result("sec4-inputs-inside").data["runs"]
    st = replay_state("derived", "tanh", 0.0)
    assert abs(st["load"] - runs["tanh"]["max_load"]) < 1e-12  # the peak is at t = 0
    st2 = replay_state("printed", "tanh", 0.5)
    assert 0 < st2["load"] <= 1.0


def test_sec4_figure_labels_corrected(claim_result):
    """paper Sec. 4: both captions read 'Fig. 4.' while the text cites Fig.3 and Fig.4."""
    r = claim_result("sec4-figure-labels")
    assert r.verdict == "corrected"
    assert r.data == {"caption_numbers": [4, 4], "cited": [3, 4]}
    assert r.corrected.startswith("Fig. 3. Tracking trajectory and tracking errors.")


def test_sec4_checks_can_fail(monkeypatch):
    """Each Sec. 4 check turns on its evidence: failing summaries give a non-verified verdict.

    Convergence over a finite horizon can only be verified or inconclusive; a load or V increase that does
    not replay (through omniproof.control, or at dt/2) gives inconclusive, not a typed-in refutation.
    """
    from dataclasses import replace

    from omniproof.claims import sec4
    from omniproof.simulation.sec4 import run_sec4, summarize

    good = [summarize(run_sec4(eta=e)) for e in ("tanh", "rational", "exp")]
    monkeypatch.setattr(sec4, "_runs", lambda variant: [replace(good[0], converged=False), *good[1:]])
    out = sec4.check_sec4_errors_converge()
    assert out.verdict == "inconclusive" and out.data["not_converged"]["eta"] == "tanh"
    # a load "violation" at t = 0 where the replayed state is inside: no counterexample, inconclusive
    fake = replace(good[0], inside=False, max_load=1.5, max_load_time=0.0)
    monkeypatch.setattr(sec4, "_runs", lambda variant: [fake, *good[1:]])
    out = sec4.check_sec4_inputs_inside()
    assert out.verdict == "inconclusive" and "did not replay" in out.evidence
    # a V increase that vanishes at dt/2 is integration error: inconclusive
    fake = replace(good[0], lyapunov_nonincreasing=False, lyapunov_max_increase=1e-9)
    monkeypatch.setattr(sec4, "_runs", lambda variant: [fake, *good[1:]])
    out = sec4.check_sec4_lyapunov()
    assert out.verdict == "inconclusive" and "gone at dt/2" in out.evidence
