"""Claims of Sec. 2 and Sec. 3.1: computed verdicts, replayed counterexamples, and the CLI around them."""

from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pytest

from omniproof.claims import registry
from omniproof.cli import main
from omniproof.model.constraints import octahedron_load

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
    assert {o["name"]: o["z3"] for o in obl} == {"eq2=>eq3": "proved", "eq3=>eq2": "proved"}
    assert all(o["hypotheses_sat"] is True and o["cvc5"] in ("proved", "unknown") for o in obl)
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
    assert {o["name"]: o["z3"] for o in res.data["obligations"]}["eq5ref=>eq12"] == "proved"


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
    from omniproof.model.controller import control_eq9
    from omniproof.model.error_model import integrate_errors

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


# --------------------------------------------------------------------------------------------------
# mutation tests: the same check, fed a deliberately wrong printed form, must notice
# --------------------------------------------------------------------------------------------------


def _run(cid):
    return registry()[cid].check()


def _bad_rotation(th):
    import sympy as sp

    return sp.Matrix([[sp.cos(th), sp.sin(th), 0], [sp.sin(th), sp.cos(th), 0], [0, 0, 1]])  # a sign dropped


@pytest.mark.parametrize("cid", ["eq1", "eq4"])
def test_mutation_eq1_eq4_wrong_rotation_is_detected(monkeypatch, cid):
    from omniproof.claims import sec2

    monkeypatch.setattr(sec2, "rotation", _bad_rotation)
    assert _run(cid).verdict != "verified"


def test_mutation_eq2_eq3_wrong_wheel_matrix_is_refuted(monkeypatch):
    import sympy as sp

    from omniproof.claims import sec2
    from omniproof.model.kinematics import wheel_matrix

    monkeypatch.setattr(sec2, "wheel_speed_exprs", lambda vx, vy, w, d: wheel_matrix(2 * d) * sp.Matrix([vx, vy, w]))
    out = _run("eq2-eq3")
    assert out.verdict == "refuted" and out.counterexample


def test_mutation_eq3_octahedron_wrong_facets_are_detected(monkeypatch):
    import itertools

    import sympy as sp

    from omniproof.claims import sec2

    def facets(V, d):
        return [(s, sp.Matrix([s[0] / V, s[1] / V, 2 * s[2] * d / V])) for s in itertools.product((1, -1), repeat=3)]

    monkeypatch.setattr(sec2, "octahedron_facets", facets)
    assert _run("eq3-octahedron").verdict == "refuted"


def test_mutation_eq5_without_absolute_values_the_corrected_form_fails(monkeypatch):
    from omniproof.claims import sec2

    monkeypatch.setattr(sec2, "zabs", lambda x: x)
    assert _run("eq5").verdict != "corrected"


def test_mutation_sec23_corrected_lists_are_verified(monkeypatch):
    from omniproof.claims import sec2

    monkeypatch.setattr(sec2, "PRINTED_DESIRED", ("x_r", "y_r", "theta_r", "v_xr", "v_yr", "omega_r"))
    monkeypatch.setattr(sec2, "PRINTED_ACTUAL", ("x", "y", "theta", "v_x", "v_y", "omega"))
    assert _run("sec2.3-desired-values").verdict == "verified"


def test_mutation_eq6_untransposed_matrix_is_detected(monkeypatch):
    from omniproof.claims import sec2
    from omniproof.model.kinematics import rotation

    monkeypatch.setattr(sec2, "eq6_matrix", rotation)
    assert _run("eq6").verdict != "verified"


def test_mutation_eq7_wrong_printed_sign_is_detected(monkeypatch):
    from omniproof.model import error_model

    orig = error_model.printed_error_dynamics

    def wrong(s=None):
        m = orig(s)
        s = s or error_model.error_symbols()
        return m + __import__("sympy").Matrix([2 * s.omega * s.y_e, 0, 0])  # +omega y_e printed as -omega y_e

    monkeypatch.setattr(error_model, "printed_error_dynamics", wrong)
    assert _run("eq7").verdict != "verified"


def test_mutation_eq8_zero_initial_error_would_verify(monkeypatch):
    from omniproof.claims import sec3_1

    monkeypatch.setattr(sec3_1, "SEC4_POSE0", (0.0, 0.0, math.pi / 4))  # robot starts on the reference
    assert _run("eq8").verdict == "verified"


def test_mutation_sinc_undefined_at_zero_is_detected(monkeypatch):
    from omniproof.claims import sec3_1

    def sinc0(x):
        x = np.asarray(x, dtype=float)
        return np.where(x == 0, 0.0, np.sin(x) / np.where(x == 0, 1.0, x))

    monkeypatch.setattr(sec3_1, "sinc", sinc0)
    assert _run("sec3.1-sinc").verdict != "verified"


def test_mutation_eq10_law_without_the_sinc_term_is_detected(monkeypatch):
    import sympy as sp

    from omniproof.claims import sec3_1
    from omniproof.symbolic import lyapunov

    lyapunov.derive_vdot_time_varying_kt()  # warm the caches the check also reads, before the mutation
    orig = lyapunov.law_eq9
    monkeypatch.setattr(lyapunov, "law_eq9", lambda s, g, sinc=None: orig(s, g, sinc=sp.Integer(0)))
    monkeypatch.setattr(sec3_1, "derive_vdot", lyapunov.derive_vdot.__wrapped__)  # bypass the cache
    assert _run("eq10").verdict != "verified"


def test_mutation_conditions_unstated_kt_is_detected(monkeypatch):
    import dataclasses

    from omniproof.claims import sec3_1
    from omniproof.symbolic import lyapunov

    conds = tuple(
        dataclasses.replace(c, stated=False, quote="") if c.id == "kt-constant-positive" else c
        for c in lyapunov.CONDITIONS
    )
    monkeypatch.setattr(lyapunov, "CONDITIONS", conds)
    monkeypatch.setattr(sec3_1, "CONDITIONS", conds)
    monkeypatch.setattr(sec3_1, "check_conditions", lyapunov.check_conditions.__wrapped__)
    assert _run("sec3.1-conditions").verdict != "verified"


def test_mutation_convergence_wrong_lyapunov_scale_is_detected(monkeypatch):
    from omniproof.claims import sec3_1
    from omniproof.model.gains import lyapunov

    monkeypatch.setattr(sec3_1, "lyapunov", lambda *a, kt: 2.0 * lyapunov(*a, kt=kt))
    assert _run("sec3.1-convergence").verdict != "verified"


def test_mutation_time_varying_with_a_bounded_below_gain_is_not_refuted(monkeypatch):
    from omniproof.claims import sec3_1

    monkeypatch.setattr(sec3_1, "decaying_gain", lambda t: 1.0)
    assert _run("sec3.1-convergence-time-varying").verdict != "refuted"
