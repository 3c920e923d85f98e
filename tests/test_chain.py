"""Tests of omniproof.proofs.chain: the chain of inequalities of Sec. 3.2 (after eq. 13), step by step."""

from __future__ import annotations

import math

import numpy as np
import pytest
import z3

from omniproof.model.controller import sinc
from omniproof.proofs import chain
from omniproof.proofs.smt import prove


@pytest.fixture(scope="module")
def proof():
    return chain.prove_chain()


@pytest.mark.parametrize("n", range(1, 7))
def test_eq13_chain_step_proved(proof, n):
    step = proof.steps[n - 1]
    assert step.number == n and step.claim_id == f"eq13-chain-{n}"
    assert step.status == "proved"
    assert all(r.proved for r in step.lemmas)
    assert step.assumptions == chain.STEP_ASSUMPTIONS[n]
    assert set(step.assumptions) <= set(chain.ASSUMPTIONS)


def test_eq13_chain_conclusion_and_eq14_variant(proof):
    assert proof.conclusion.proved
    assert proof.step5_eq14.proved
    assert proof.status == "proved"


def test_eq13_chain_2_needs_reference_bound(proof):
    """Without |v_xr|, |v_yr| <= V the sinc-term lemma of step 2 fails; the model replays in the controller."""
    w = proof.step2_without_vbound
    assert w.status == "counterexample"
    rep = chain.replay_step2_counterexample(w.values)
    assert rep["sinc_term"] > rep["bound"]
    assert rep["reference_load"] > 1  # the model violates eq. (5): the bound is what (5) provides


def _z3_value(term, values):
    """Evaluate a z3 term at float values (substituting exact rationals)."""
    from fractions import Fraction

    subs = [(var, z3.RealVal(str(Fraction(values[name]).limit_denominator(10**12)))) for name, var in _VARS.items()]
    val = z3.simplify(z3.substitute(term, *subs))
    return float(val.as_fraction())


_V = chain.chain_variables()
_VARS = _V.as_dict()


def test_chain_terms_match_numpy_at_random_points():
    """The z3 terms T0..T5 equal the same expressions evaluated in numpy (seeded random points)."""
    rng = np.random.default_rng(21)
    T = chain.chain_terms(_V)
    for _ in range(5):
        th = float(rng.uniform(-3, 3))
        vals = {
            "v_xr": rng.uniform(-1, 1),
            "v_yr": rng.uniform(-1, 1),
            "omega_r": rng.uniform(-1, 1),
            "c": math.cos(th),
            "sigma": float(sinc(th)),
            "x_e": rng.uniform(-2, 2),
            "y_e": rng.uniform(-2, 2),
            "theta_e": th,
            "k_t": rng.uniform(0.01, 1),
            "V": rng.uniform(0.5, 3),
            "d": rng.uniform(0.2, 1.5),
            "eps": rng.uniform(0.01, 0.5),
            "alpha": 1.0,
            "mu": rng.uniform(0.1, 0.9),
            "V_t": 0.0,
            "V_0": 0.0,
            "r": rng.uniform(0, 3),
            "s0": rng.uniform(0, 3),
            "w": 0.0,
        }
        vals = {k: float(v) for k, v in vals.items()}
        v = vals
        W = v["v_xr"] * v["y_e"] - v["v_yr"] * v["x_e"]
        head = abs(v["v_xr"] * v["c"] / v["V"]) + abs(v["v_yr"] * v["c"] / v["V"])
        expected = [
            head + abs((v["omega_r"] + v["k_t"] * W * v["sigma"]) / (v["V"] / v["d"])),
            head + abs(v["omega_r"] / (v["V"] / v["d"])) + v["k_t"] * abs(W * v["sigma"] / (v["V"] / v["d"])),
            1 - v["eps"] + v["d"] * v["k_t"] * (abs(v["x_e"]) + abs(v["y_e"])),
            1 - v["eps"] + v["d"] * v["k_t"] * v["r"],
            1 - v["eps"] + 2 * v["d"] * v["k_t"] * v["s0"],
            1 - v["eps"] + v["mu"] * v["eps"],
        ]
        for term, e in zip(T, expected, strict=True):
            assert _z3_value(term, vals) == pytest.approx(e, rel=1e-9, abs=1e-12)


def test_eq13_chain_5_fails_without_alpha_positive():
    """Step 5 uses alpha > 0: with alpha = 0 allowed, z3 finds a counterexample (the proof is not vacuous)."""
    v = _V
    T = chain.chain_terms(v)
    hyps = [v.V > 0, v.d > 0, v.kt > 0, v.s0 >= 0, v.s0 * v.s0 == v.V0, v.alpha >= 0]
    hyps.append(v.kt * (2 * v.d * v.s0 + v.alpha) == v.mu * v.eps)
    r = prove("chain-5-alpha0", hypotheses=hyps, conclusion=T[4] < T[5], variables=_VARS, timeout_ms=10_000)
    assert r.status == "counterexample"
    assert r.values["alpha"] == 0


def test_eq13_chain_6_fails_for_mu_one():
    v = _V
    T = chain.chain_terms(v)
    hyps = [v.eps > 0, v.eps < 1, v.mu == 1]
    r = prove("chain-6-mu1", hypotheses=hyps, conclusion=T[5] < 1, variables=_VARS, timeout_ms=10_000)
    assert r.status == "counterexample"
    assert 1 - r.values["eps"] + r.values["mu"] * r.values["eps"] >= 1


def test_eq13_chain_4_fails_if_V_increases():
    v = _V
    T = chain.chain_terms(v)
    hyps = [v.V > 0, v.d > 0, v.kt > 0, v.r >= 0, v.r * v.r == 4 * v.Vt, v.s0 >= 0, v.s0 * v.s0 == v.V0]
    hyps.append(v.Vt > v.V0)
    r = prove("chain-4-Vup", hypotheses=hyps, conclusion=T[3] <= T[4], variables=_VARS, timeout_ms=10_000)
    assert r.status == "counterexample"


def test_sinc_bound_check():
    """|sin x / x| <= 1: the assumption z3 cannot state, checked by sympy and on a grid."""
    sc = chain.sinc_bound_check()
    assert sc.even and sc.at_zero and sc.upper_monotone and sc.lower_monotone
    assert sc.numeric_max == 1.0 and sc.holds
    rng = np.random.default_rng(5)
    x = rng.uniform(-1e3, 1e3, 10_000)
    assert np.all(np.abs(sinc(x)) <= 1.0)


@pytest.mark.parametrize("rule", ["eq13", "eq14"])
def test_sample_load_B_inside(rule):
    s = chain.sample_load_B(500, seed=3, kt_rule=rule)
    assert s.all_inside and s.max_load_B < 1 and s.max_excess_over_T5 <= 0


def test_sample_load_B_rejects_rule():
    with pytest.raises(ValueError, match="kt_rule must be one of 'eq13', 'eq14'; got 'x'"):
        chain.sample_load_B(10, seed=0, kt_rule="x")
