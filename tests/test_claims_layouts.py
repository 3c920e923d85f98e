"""Claims per wheel layout (layout-<name>-*): verdicts, counterexamples replayed through omniproof.control, the k_t
lever D per base, and mutations that the proofs must catch."""

from __future__ import annotations

import math

import pytest
import sympy as sp

import omniproof as op
from omniproof.claims.layouts import LAYOUTS
from omniproof.model.base import PRESETS
from omniproof.model.raycast import point_B
from omniproof.proofs import base_chain as bc
from omniproof.proofs import base_law as bl

_KINDS = (
    "polytope law-inside gains-positive reference-condition kt-bound invariance mc-inputs-inside mc-lyapunov "
    "mc-gains-nonnegative mc-converge"
).split()
#: gains-positive: corrected everywhere (as on the paper's robot); the reference condition (5) is enough only on
#: the bases symmetric under omega -> -omega (mecanum, X).
EXPECTED = {
    f"layout-{n}-{k}": (
        "corrected"
        if k == "gains-positive" or (k == "reference-condition" and n in ("kiwi", "irregular"))
        else "verified"
    )
    for n in LAYOUTS
    for k in _KINDS
}


@pytest.mark.parametrize("cid", sorted(EXPECTED))
def test_verdict(claim_result, cid):
    r = claim_result(cid)
    assert r.error is None, r.details
    assert r.verdict == EXPECTED[cid], (r.verdict, r.evidence)
    assert any(ch.isdigit() for ch in r.evidence)
    if r.verdict == "corrected":
        assert r.corrected and r.counterexample


@pytest.mark.parametrize("name", ["kiwi", "irregular"])
def test_reference_counterexample_replays(claim_result, name):
    """(5) holds for the reference inputs, yet at theta_e = arccos(c) with x_e = y_e = 0 the point B = OA is outside
    P: control() refuses the state (it would otherwise command an input outside P)."""
    c = claim_result(f"layout-{name}-reference-condition").counterexample
    base = PRESETS[name]
    assert float(base.load(c["v_xr"], c["v_yr"], c["omega_r"])) <= 1 - c["eps"] + 1e-12
    B = point_B(0.0, 0.0, c["theta_e"], c["v_xr"], c["v_yr"], c["omega_r"], 1e-3)
    assert float(base.load(*B)) >= 1.0
    with pytest.raises(ValueError, match=r"lies outside the admissible set at sample 0: load_B"):
        op.control(0.0, 0.0, c["theta_e"], c["v_xr"], c["v_yr"], c["omega_r"], base=base, kt=1e-3)
    assert float(base.reference_load(c["v_xr"], c["v_yr"], c["omega_r"])) > 1 - c["eps"]  # the corrected condition


@pytest.mark.parametrize("name", LAYOUTS)
def test_gain_witness_replays(claim_result, name):
    """eta = min(x, 1) has the paper's three properties; with |x_e| >= 1 it puts C on the boundary of P and the
    next gain is 0 although its error is not."""
    c = claim_result(f"layout-{name}-gains-positive").counterexample
    r = op.control(c["x_e"], c["y_e"], c["theta_e"], c["v_xr"], c["v_yr"], c["omega_r"], base=PRESETS[name],
                   kt=c["k_t"], eta="clip")  # fmt: skip
    assert float(r.load_B) < 1 and c["y_e"] != 0
    assert float(r.ky) <= 0.0


def test_kt_lever_per_base():
    """D = rho_w max(h_x, h_y): d on the paper's robot, 4R/3 on the kiwi base, sqrt(2) R on the X base."""
    assert PRESETS["mecanum"].kt_lever() == sp.Rational(7, 10)
    assert PRESETS["kiwi"].kt_lever() == sp.Rational(4, 3) * sp.Rational(1, 5)
    assert PRESETS["x-drive"].kt_lever() == sp.sqrt(2) * sp.Rational(1, 4)
    assert PRESETS["irregular"].kt_lever() == sp.Rational(5, 6)


def test_kt_bound_on_mecanum_is_the_paper_value(claim_result):
    """Paper Sec. 4: k_t = 1.6203e-04 (the closed form; eq. (13) itself gives 1.57017e-04, claim eq14)."""
    d = claim_result("layout-mecanum-kt-bound").data
    assert f"{d['kt_closed_form_sec4_errors']:.4e}" == "1.6203e-04"
    assert f"{d['kt_eq13_sec4_errors']:.5e}" == "1.57017e-04"


def test_mc_worst_case_replays(claim_result):
    d = claim_result("layout-kiwi-mc-inputs-inside").data
    assert d["replay_reproduces"] and d["worst_replay"]["load"] == d["worst_case"]["result"]["max_load"]


def test_mutation_a_ray_too_long_is_caught(monkeypatch):
    """A law whose ray is twice the distance to the boundary leaves P: the row lemmas find it."""
    real = bl._ray_term
    monkeypatch.setattr(bl, "_ray_term", lambda *a: 2 * real(*a))
    res = bl.law_lemmas.__wrapped__(PRESETS["kiwi"])
    assert res.inside == "counterexample"


def test_mutation_a_too_small_lever_is_caught(monkeypatch):
    """With D halved the sinc-term step of the chain (2c) fails: D = rho_w max(h_x, h_y) is needed."""
    base = PRESETS["x-drive"]
    monkeypatch.setattr(type(base), "kt_lever", lambda self: sp.sqrt(2) / 8)
    res = bc.base_chain.__wrapped__(base)
    assert res.steps["2c"][0].status == "counterexample"
    assert res.status == "counterexample"


def test_mutation_eq5_alone_is_not_enough_on_kiwi():
    """The reference condition of the chain on the kiwi base needs (v_xr, v_yr, -omega_r) too: z3 finds (5) alone
    violated for some wheel (the finding), and the symmetrised condition proved."""
    R = bc.reference_condition(PRESETS["kiwi"])
    assert R.eq5_status == "counterexample" and R.sym_status == "proved"
    assert math.isfinite(R.witness.values["c"])
