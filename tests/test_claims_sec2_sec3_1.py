"""Claims of Sec. 2 and Sec. 3.1: computed verdicts, replayed counterexamples, and the CLI around them."""

from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pytest

from omniproof.claims import registry
from omniproof.cli import main
from omniproof.constraints import octahedron_load

SEC2 = ("eq1", "eq2-eq3", "eq3-octahedron", "eq4", "eq5", "sec2.3-desired-values", "eq6")
SEC3_1 = (
    "eq7",
    "eq8",
    "sec3.1-sinc",
    "eq10",
    "sec3.1-conditions",
    "sec3.1-convergence",
    "sec3.1-convergence-time-varying",
)

EXPECTED = {
    "eq1": "verified",
    "eq2-eq3": "verified",
    "eq3-octahedron": "verified",
    "eq4": "verified",
    "eq5": "corrected",
    "sec2.3-desired-values": "corrected",
    "eq6": "verified",
    "eq7": "verified",
    "eq8": "corrected",
    "sec3.1-sinc": "verified",
    "eq10": "verified",
    "sec3.1-conditions": "verified",
    "sec3.1-convergence": "verified",
    "sec3.1-convergence-time-varying": "refuted",
}


def test_claims_registered_in_reading_order():
    ids = list(registry())
    mine = [i for i in ids if i in EXPECTED]
    assert mine == list(SEC2 + SEC3_1)


@pytest.mark.parametrize("cid", list(EXPECTED))
def test_claim_verdict(claim_result, cid):
    res = claim_result(cid)
    assert res.error is None, res.details
    assert res.verdict == EXPECTED[cid], res.evidence
    assert res.evidence and "\n" not in res.evidence
    assert res.details
    assert res.statement


@pytest.mark.parametrize("cid", [c for c, v in EXPECTED.items() if v == "corrected"])
def test_corrected_claims_name_the_derived_form(claim_result, cid):
    assert claim_result(cid).corrected


def test_eq2_eq3_both_directions_proved(claim_result):
    obl = claim_result("eq2-eq3").data["obligations"]
    assert {k: v["status"] for k, v in obl.items()} == {"eq2=>eq3": "proved", "eq3=>eq2": "proved"}
    assert claim_result("eq2-eq3").data["identity_ok"] is True


def test_eq3_octahedron_vertices_have_load_one(claim_result):
    data = claim_result("eq3-octahedron").data
    assert len(data["vertices"]) == 6 and np.allclose(data["vertex_loads"], 1.0)


def test_eq5_counterexample_replays_independently(claim_result):
    res = claim_result("eq5")
    cex = res.counterexample
    m = {k: float(Fraction(v)) for k, v in cex["model"].items()}
    c = m["cos_theta_e"]
    robot = float(octahedron_load(m["v_x"], m["v_y"], m["omega"], V=m["V"], d=m["d"]))
    eq12 = float(octahedron_load(m["v_xr"] * c, m["v_yr"] * c, m["omega_r"], V=m["V"], d=m["d"]))
    assert robot <= 1 - m["eps"] < eq12
    assert res.data["obligations"]["eq5ref=>eq12"]["status"] == "proved"


def test_sec23_desired_values_mismatch(claim_result):
    data = claim_result("sec2.3-desired-values").data
    assert data["missing"] == ["theta_r"] and data["duplicated"] == ["omega_r"]


def test_eq8_initial_error_from_sec4(claim_result):
    e0 = claim_result("eq8").data["e0"]
    assert e0 == pytest.approx([0.5, -0.2, math.pi / 4])


def test_sec31_conditions_table(claim_result):
    conds = {c["id"]: c for c in claim_result("sec3.1-conditions").data["conditions"]}
    assert conds["gains-bounded-below"]["stated"] is False
    assert conds["gains-bounded-below"]["time_varying_gains"] is False
    assert conds["kt-constant-positive"]["stated"] and conds["kt-constant-positive"]["quote"]


def test_sec31_time_varying_counterexample(claim_result):
    res = claim_result("sec3.1-convergence-time-varying")
    cex = res.counterexample
    xe0, T = cex["xe0"], cex["T"]
    assert cex["xe_T"] == pytest.approx(xe0 * math.exp(-(1 - math.exp(-T))), rel=1e-8)
    assert abs(cex["xe_T"]) > 0.9 * xe0 / math.e  # far from converging to 0


def test_sec31_time_varying_replay_through_numpy():
    from omniproof.controller import control_eq9
    from omniproof.error_model import integrate_errors

    def law(t, xe, ye, te):
        z = np.zeros_like(xe)
        u = control_eq9(xe, ye, te, z, z, z, kx=math.exp(-t), ky=2.0, k_theta=3.0, kt=0.1)
        return z, z, z, u.vx, u.vy, u.omega

    traj = integrate_errors(law, np.array([1.0, -2.0]), 0.0, 0.0, t_end=12.0, dt=0.02)
    assert np.allclose(traj.x_e[-1], np.array([1.0, -2.0]) / math.e, rtol=1e-4)
    assert np.all(traj.y_e == 0) and np.all(traj.theta_e == 0)


def test_cli_verify_json_for_these_ids(capsys):
    ids = ["eq2-eq3", "eq5", "sec2.3-desired-values", "eq8"]
    code = main(["verify", "--json", "--fast", "--only", *ids])
    out = capsys.readouterr()
    assert code == 0
    rows = json.loads(out.out)
    assert [r["id"] for r in rows] == ids
    assert {r["id"]: r["verdict"] for r in rows} == {i: EXPECTED[i] for i in ids}
    assert all(r["error"] is None and r["method"] for r in rows)


def test_cli_verify_table_for_one_id(capsys):
    assert main(["verify", "--only", "sec3.1-sinc"]) == 0
    out = capsys.readouterr().out
    assert "sec3.1-sinc" in out and "verified" in out and "1 verified" in out


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["verify", "--only", "eq99"], "unknown claim id(s) eq99"),
        (["verify", "--bogus"], "unrecognized arguments: --bogus"),
        (["verify", "--only"], "expected at least one argument"),
        (["frobnicate"], "invalid choice"),
        ([], "required"),
    ],
)
def test_cli_bad_input_exit_2_one_line(capsys, argv, needle):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and needle in err
