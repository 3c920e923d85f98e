"""Verdicts of the Sec. 3.2 construction claims (eq. 11, eq. 15, gains, eta), with their
counterexamples replayed through the numpy implementation."""

from __future__ import annotations

import numpy as np
import pytest

from omniproof.model.controller import control, control_eq9
from omniproof.model.eta import eta_step

EXPECTED = {
    "eq11-OE": "corrected",
    "eq11-controller-ref": "corrected",
    "sec3.2-MNP": "verified",
    "eq15-vx": "corrected",
    "eq15-vy": "corrected",
    "eq15-omega": "corrected",
    "eq15-kx": "corrected",
    "eq15-ky": "corrected",
    "eq15-ktheta": "corrected",
    "eq15-inside": "verified",
    "eq15-inside-sampling": "verified",
    "eq15-printed-inside": "refuted",
    "sec3.2-gains-positive": "corrected",
    "sec3.2-eta-properties": "corrected",
}


def _load(r, V, d):
    return (abs(float(r.vx)) + abs(float(r.vy)) + d * abs(float(r.omega))) / V


def _replay(cex, variant):
    return control(
        cex["x_e"],
        cex["y_e"],
        cex["theta_e"],
        cex["v_xr"],
        cex["v_yr"],
        cex["omega_r"],
        V=cex["V"],
        d=cex["d"],
        kt=cex["k_t"],
        eta=cex["eta"],
        variant=variant,
    )


@pytest.mark.parametrize("cid", sorted(EXPECTED))
def test_verdict(claim_result, cid):
    r = claim_result(cid)
    assert r.error is None, r.details
    assert r.verdict == EXPECTED[cid], (r.verdict, r.evidence)
    assert any(ch.isdigit() for ch in r.evidence)
    if r.verdict == "corrected":
        assert r.corrected
    if r.verdict == "refuted":
        assert r.counterexample


def test_eq11_OE_counterexample_replays(claim_result):
    c = claim_result("eq11-OE").counterexample
    r = control_eq9(
        c["xe"],
        c["ye"],
        c["theta_e"],
        c["vxr"],
        c["vyr"],
        c["wr"],
        kx=c["k_x"],
        ky=c["k_y"],
        k_theta=c["k_theta"],
        kt=c["k_t"],
    )
    assert abs(float(r.omega) - c["omega_r_printed"]) > 0.1


@pytest.mark.parametrize(("cid", "point"), [("eq15-vx", "C"), ("eq15-vy", "D"), ("eq15-kx", "C"), ("eq15-ky", "D")])
def test_eq15_printed_terms_leave_the_octahedron_on_replay(claim_result, cid, point):
    c = claim_result(cid).counterexample
    r = _replay(c, "printed")
    ay = c["v_yr"] * np.cos(c["theta_e"])
    pt = {"C": (float(r.vx), ay, float(r.omega_B)), "D": (float(r.vx), float(r.vy), float(r.omega_B))}[point]
    load = (abs(pt[0]) + abs(pt[1]) + c["d"] * abs(pt[2])) / c["V"]
    assert load > 1 + 1e-9 and float(r.load_B) < 1
    assert _load(_replay(c, "derived"), c["V"], c["d"]) <= 1 + 1e-12


def test_eq15_omega_counterexample_replays(claim_result):
    c = claim_result("eq15-omega").counterexample
    kw = {"V": c["V"], "d": c["d"], "kt": c["kt"], "eta1": c["eta1"], "eta2": c["eta2"], "eta3": c["eta3"]}
    args = (c["xe"], c["ye"], c["theta_e"], c["vxr"], c["vyr"], c["wr"])
    p, q = control(*args, **kw, variant="printed"), control(*args, **kw, variant="derived")
    assert abs(float(p.omega) - float(q.omega)) > 0.1
    assert float(p.vx) == float(q.vx) and float(p.vy) == float(q.vy)


def test_eq15_ktheta_printed_is_negative_on_replay(claim_result):
    c = claim_result("eq15-ktheta").counterexample
    p = _replay(c, "printed")
    assert c["theta_e"] < 0 and float(p.k_theta) < 0
    assert float(_replay(c, "derived").k_theta) > 0


def test_eq15_printed_inside_counterexample_replays(claim_result):
    c = claim_result("eq15-printed-inside").counterexample
    p = _replay(c, "printed")
    assert _load(p, c["V"], c["d"]) > 1 + 1e-9 and float(p.load_B) < 1
    assert _load(_replay(c, "derived"), c["V"], c["d"]) <= 1


def test_gains_positive_counterexample_replays(claim_result):
    c = claim_result("sec3.2-gains-positive").counterexample
    assert c["eta"] == "clip"
    r = _replay(c, "derived")
    assert c["y_e"] != 0 and float(r.ky) == 0.0


def test_eta_properties_counterexample_replays(claim_result):
    c = claim_result("sec3.2-eta-properties").counterexample
    r = control(
        c["x_e"], c["y_e"], c["theta_e"], c["vxr"], c["vyr"], c["wr"], V=c["V"], d=c["d"], kt=c["kt"], eta=eta_step
    )
    assert float(r.kx) == 0.0 and float(r.ky) == 0.0 and float(r.k_theta) == 0.0
    assert c["V(0)"] > 0


def test_inside_sampling_uses_at_least_1e4_samples(claim_result):
    d = claim_result("eq15-inside-sampling").data
    assert d["n"] >= 10_000 and d["n_outside"] == 0 and d["n_negative_gain"] == 0
    assert d["printed_n_outside"] > 0


def test_solver_claims_carry_their_obligations(claim_result):
    for cid in ("eq15-inside", "eq15-ktheta", "eq15-printed-inside", "sec3.2-gains-positive"):
        obl = claim_result(cid).data["obligations"]
        assert obl and all({"name", "z3", "cvc5", "hypotheses_sat", "seconds"} <= set(o) for o in obl)
        assert "cvc5 s" in claim_result(cid).details


# --------------------------------------------------------------------------------------------------
# mutation tests: the same checks, fed a deliberately wrong (or the derived) form, must change verdict
# --------------------------------------------------------------------------------------------------

from omniproof.claims import registry  # noqa: E402
from omniproof.claims import sec3_2_construction as C  # noqa: E402
from omniproof.symbolic import construction  # noqa: E402


def _run(cid):
    return registry()[cid].check()


def test_mutation_eq11_OE_printed_as_the_sum_would_verify(monkeypatch):
    monkeypatch.setattr(construction, "_printed_oe", lambda s, eq9: eq9)
    assert _run("eq11-OE").verdict == "verified"


def test_mutation_eq11_reference_to_a_controller_would_verify(monkeypatch):
    import sympy as sp

    from omniproof.model import error_model

    def seven_is_nine(s=None):  # pretend "(7)" were the controller (9)
        s = s or error_model.error_symbols()
        kx, ky, kth = sp.symbols("k_x k_y k_theta", real=True)
        kt = construction.eq15_symbols().k_t
        c = sp.cos(s.theta_e)
        fb = kt * (s.v_xr * s.y_e - s.v_yr * s.x_e) * sp.sinc(s.theta_e)
        return sp.Matrix([s.v_xr * c + kx * s.x_e, s.v_yr * c + ky * s.y_e, s.omega_r + fb + kth * s.theta_e])

    monkeypatch.setattr(error_model, "printed_error_dynamics", seven_is_nine)
    assert _run("eq11-controller-ref").verdict == "verified"


def test_mutation_MNP_wrong_boundary_is_detected(monkeypatch):
    monkeypatch.setattr(construction, "_abs_load", lambda p, d: abs(p[0]) + abs(p[1]) + 2 * d * abs(p[2]))
    assert _run("sec3.2-MNP").verdict != "verified"


@pytest.mark.parametrize("cid", ["eq15-vx", "eq15-omega", "eq15-ky"])
def test_mutation_eq15_printed_equal_to_the_derivation_would_verify(monkeypatch, cid):
    def printed_is_derived(s=None):
        s = s or construction.eq15_symbols()
        con = construction.derive_construction(s)
        return construction.PrintedEq15(con.vx, con.vy, con.omega, con.kx, con.ky, con.k_theta, con.vx)

    monkeypatch.setattr(construction, "printed_eq15", printed_is_derived)
    monkeypatch.setattr(C, "_comparisons", C._comparisons.__wrapped__)
    assert _run(cid).verdict == "verified"


def test_mutation_eq15_ktheta_with_the_derived_lemmas_would_verify(monkeypatch):
    real = C._lemmas
    monkeypatch.setattr(C, "_lemmas", lambda variant: real("derived"))
    monkeypatch.setattr(C, "_replayed", lambda name, variant="printed", **kw: (C.witness(name, "derived"), None))
    assert _run("eq15-ktheta").verdict == "verified"


def test_mutation_eq15_inside_with_the_printed_law_is_not_verified(monkeypatch):
    real, real_w = C._lemmas, C.witness_chain
    monkeypatch.setattr(C, "_lemmas", lambda variant: real("printed"))
    monkeypatch.setattr(C, "witness_chain", lambda variant: real_w("printed"))
    assert _run("eq15-inside").verdict != "verified"


def test_mutation_eq15_inside_sampling_with_the_printed_law_is_not_verified(monkeypatch):
    from omniproof.simulation import eq15_sampling

    real = eq15_sampling._control_arrays
    monkeypatch.setattr(
        eq15_sampling, "_control_arrays", lambda a, V, d, kt, etas, variant: real(a, V, d, kt, etas, "printed")
    )
    assert _run("eq15-inside-sampling").verdict != "verified"


def test_mutation_eq15_printed_inside_with_the_derived_law_would_verify(monkeypatch):
    real_w = C.witness_chain
    monkeypatch.setattr(C, "witness_chain", lambda variant: real_w("derived"))
    assert _run("eq15-printed-inside").verdict == "verified"


def test_mutation_gains_positive_with_a_strict_eta_is_not_refuted(monkeypatch):
    real = C._replayed
    monkeypatch.setattr(C, "_replayed", lambda name, variant="printed", **kw: real(name, variant, eta="tanh"))
    out = _run("sec3.2-gains-positive")
    assert out.verdict not in ("refuted", "corrected") and out.counterexample is None


def test_mutation_eta_properties_with_a_strict_eta_are_not_refuted(monkeypatch):
    from omniproof.model.eta import get_eta

    monkeypatch.setattr(C, "eta_step", get_eta("tanh"))
    assert _run("sec3.2-eta-properties").verdict not in ("refuted", "corrected")
