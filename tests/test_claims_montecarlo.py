"""Verdicts of the Monte Carlo claims (omniproof.claims.montecarlo): law (15) derived and as printed, eq. (13)."""

from __future__ import annotations

import numpy as np
import pytest

from omniproof.claims import registry
from omniproof.model.controller import control
from omniproof.simulation import montecarlo as mc
from omniproof.simulation.replay import replay

EXPECTED = {
    "mc-derived-inputs-inside": "verified",
    "mc-derived-lyapunov": "verified",
    "mc-derived-gains-nonnegative": "verified",
    "mc-derived-converge": "verified",
    "mc-printed-inputs-inside": "refuted",
    "mc-printed-lyapunov": "refuted",
    "mc-printed-gains-nonnegative": "refuted",
    "mc-printed-converge": "verified",
    "mc-kt-conservativeness": "verified",
}


def _control_at(case: dict, w: dict):
    return control(
        w["x_e"], w["y_e"], w["theta_e"], w["v_xr"], w["v_yr"], w["omega_r"],
        V=case["V"], d=case["d"], kt=case["kt"], eta1=case["eta1"], eta2=case["eta2"], eta3=case["eta3"],
        variant=case["variant"],
    )  # fmt: skip


def test_claims_registered_as_simulation():
    reg = registry()
    for cid in EXPECTED:
        assert cid in reg, cid
        assert reg[cid].method == "simulation"
        text = " ".join(reg[cid].assumptions)
        assert "seed" in text and ("N = " in text), cid
    assert "0.001" in reg["mc-derived-converge"].assumptions[-1]
    assert "1e-12" in reg["mc-derived-inputs-inside"].assumptions[-1]
    assert "1e-08 V(0)" in reg["mc-derived-lyapunov"].assumptions[-1]


@pytest.mark.parametrize(("cid", "verdict"), EXPECTED.items())
def test_claim_verdict(claim_result, cid, verdict):
    r = claim_result(cid)
    assert r.error is None, r.error
    assert r.verdict == verdict, r.evidence


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_claim_data_counts(claim_result, variant):
    d = claim_result(f"mc-{variant}-inputs-inside").data
    assert d["samples"] == mc.default_samples() and d["seed"] == 2026 and d["variant"] == variant
    assert (d["violations"] == 0) == (d["max_load"] <= 1 + mc.LOAD_TOL)
    assert d["converged"] == d["samples"]


def test_printed_load_counterexample_replays(claim_result):
    """The worst printed trajectory replays alone, and its worst state leaves the octahedron through control()."""
    cex = claim_result("mc-printed-inputs-inside").counterexample
    case, w = cex["case"], cex["witness"]
    assert replay(case).to_dict() == case["result"]
    u = _control_at(case, w)
    load = (abs(float(u.vx)) + abs(float(u.vy)) + case["d"] * abs(float(u.omega))) / case["V"]
    assert load > 1 + mc.LOAD_TOL
    assert load == pytest.approx(case["result"]["max_load"], rel=1e-12)


def test_printed_lyapunov_counterexample_has_positive_vdot(claim_result):
    """At the witness state the exact dV/dt (eq. 7 into eq. 10) is positive: not integration error."""
    r = claim_result("mc-printed-lyapunov")
    case, w = r.counterexample["case"], r.counterexample["witness"]
    u = _control_at(case, w)
    xe, ye, te, vxr, vyr, wr = (w[k] for k in ("x_e", "y_e", "theta_e", "v_xr", "v_yr", "omega_r"))
    vx, vy, om = float(u.vx), float(u.vy), float(u.omega)
    xd = vxr * np.cos(te) - vyr * np.sin(te) + om * ye - vx
    yd = vxr * np.sin(te) + vyr * np.cos(te) - om * xe - vy
    vdot = xe * xd + ye * yd + te * (wr - om) / case["kt"]
    assert vdot > 0
    assert r.counterexample["increase_at_half_dt"] > mc.LYAP_TOL


def test_printed_gain_counterexample_replays(claim_result):
    cex = claim_result("mc-printed-gains-nonnegative").counterexample
    u = _control_at(cex["case"], cex["witness"])
    assert min(float(u.kx), float(u.ky), float(u.k_theta)) < 0


def test_derived_lyapunov_increase_is_integration_error(claim_result):
    """Halving dt shrinks the largest increase of V by far more than 2 (RK4 error ~ dt^5), and Vdot <= 0."""
    d = claim_result("mc-derived-lyapunov").data
    assert d["max_lyapunov_increase_relative"] <= mc.LYAP_TOL
    assert d["worst_increase_at_half_dt"] <= d["max_lyapunov_increase_relative"] / 4
    assert d["worst_replay_max_vdot"] <= 1e-12


def test_kt_conservativeness_reports_factor(claim_result):
    d = claim_result("mc-kt-conservativeness").data
    assert d["factors"][0] == 1.0 and d["violations"][0] == 0 and d["b_outside"][0] == 0
    safe = d["largest_safe_factor"]
    assert safe is not None and safe >= 1.0
    i = d["factors"].index(safe)
    assert all(v == 0 for v in d["violations"][: i + 1])
    if d["first_violating_factor"] is not None:
        assert d["violations"][i + 1] > 0 and d["first_violating_factor"] == d["factors"][i + 1]


def test_mc_checks_turn_on_their_evidence(monkeypatch):
    """A campaign too short to converge gives inconclusive (never refuted) for (d); the printed law's
    violations give refuted for (a) only when they replay through omniproof.control."""
    from omniproof.claims import montecarlo as cm

    short = mc.run_campaign(6, 3, variant="printed", horizon=0.5)
    assert short.converged < short.samples
    monkeypatch.setattr(cm, "campaign", lambda variant: short)
    out = cm._converge("printed")
    assert out.verdict == "inconclusive"
    assert cm._inside("printed").verdict == "verified" and short.violations == 0


def test_mc_violation_that_does_not_replay_is_not_refuted(monkeypatch, claim_result):
    """The printed campaign's load violations refute only because the witness state leaves the octahedron
    through omniproof.control; with a witness inside, the same campaign gives inconclusive."""
    from dataclasses import replace

    from omniproof.claims import montecarlo as cm

    assert claim_result("mc-printed-inputs-inside").verdict == "refuted"
    real = cm.witness
    monkeypatch.setattr(cm, "witness", lambda case, kind: replace(real(case, kind), load=0.5))
    out = cm._inside("printed")
    assert out.verdict == "inconclusive" and "did not replay" in out.evidence
