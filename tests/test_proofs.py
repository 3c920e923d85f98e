"""z3 lemmas of the construction (eq. 15): derived proved, printed refuted with replayed witnesses."""

from __future__ import annotations

import pytest

from omniproof.proofs.construction import (
    LEMMA_NAMES,
    all_lemmas,
    chain_inside,
    lemma,
    replay_witness,
    witness,
    witness_chain,
)

PRINTED_FAILS = {"C-closed", "C-strict", "D-closed", "D-strict", "k_theta-nonneg", "k_theta-pos"}
POS_CLOSED = {"k_x-pos-closed", "k_y-pos-closed", "k_theta-pos-closed"}


@pytest.fixture(scope="module")
def derived():
    return all_lemmas("derived")


@pytest.fixture(scope="module")
def printed():
    return all_lemmas("printed")


def test_derived_lemmas_are_proved_except_positivity_from_the_boundary(derived):
    assert set(derived) == set(LEMMA_NAMES) and len(LEMMA_NAMES) == 15
    for name, r in derived.items():
        expected = "counterexample" if name in POS_CLOSED else "proved"
        assert r.status == expected, (name, r.status)
        assert r.seconds < 20


def test_derived_chain_is_proved(derived):
    ch = chain_inside(derived, "derived")
    assert (ch.status, ch.strict_status, ch.gains_status) == ("proved", "proved", "proved")
    assert witness_chain("derived").result.status == "proved"
    assert witness_chain("derived", eta="clip").result.status == "proved"


def test_printed_lemmas_fail_exactly_where_expected(printed):
    for name, r in printed.items():
        if name in PRINTED_FAILS or name in POS_CLOSED:
            assert r.status == "counterexample", name
        else:
            assert r.status == "proved", name
    assert chain_inside(printed, "printed").status == "counterexample"


@pytest.mark.parametrize("name", sorted(PRINTED_FAILS))
def test_printed_counterexamples_replay_through_numpy(name):
    w = witness(name, "printed")
    assert w.result.status == "counterexample" and w.inputs is not None
    rep = replay_witness(w)
    assert rep.violated, rep.measured


def test_printed_chain_counterexample_replays():
    rep = replay_witness(witness_chain("printed"))
    assert rep.violated and rep.measured["load_E"] > 1 and rep.measured["load_B"] < 1


def test_positivity_fails_when_eta_reaches_one():
    w = witness("k_y-pos-closed", "derived", eta="clip", extra="omega_r=0")
    rep = replay_witness(w)
    assert rep.violated and rep.measured["k_y"] == 0.0 and rep.inputs["y_e"] != 0.0
    assert w.fractions["eta_1"] == 1.0 and w.fractions["eta_2"] > 0


def test_a_counterexample_that_does_not_replay_is_reported_as_such():
    # a derived lemma that holds has no witness on the chain
    w = witness("C-closed", "derived")
    assert w.result.status == "proved" and w.inputs is None
    with pytest.raises(ValueError, match="no counterexample to replay"):
        replay_witness(w)


def test_bad_lemma_names_and_variants_are_rejected():
    with pytest.raises(ValueError, match="lemma name must be one of"):
        lemma("F-closed")
    with pytest.raises(ValueError, match="variant must be one of 'derived', 'printed'; got 'paper'"):
        lemma("C-closed", "paper")
    with pytest.raises(ValueError, match="eta must be one of 'tanh', 'clip'"):
        witness("C-closed", eta="exp")


def test_obligations_markdown_escapes_absolute_values():
    from omniproof.proofs.smt import ProofResult, obligations_markdown

    r = ProofResult("lemma", "|v_x| + |v_y| <= V", "proved", 0.00123, hypotheses_sat=True, cvc5="proved")
    row = obligations_markdown([r]).splitlines()[2]
    assert row == "| `lemma` | \\|v_x\\| + \\|v_y\\| <= V | proved | proved | sat | 0.0012 | 0.0000 |"
    assert row.replace("\\|", "").count("|") == 8


def test_prove_takes_hypotheses_and_conclusion():
    """An obligation stated as hypotheses => conclusion is proved or refuted like its violation formula."""
    import z3

    from omniproof.proofs.smt import prove

    x = z3.Real("x")
    assert prove("pos-square", hypotheses=[x > 1], conclusion=x * x > 1, variables={"x": x}).proved
    res = prove("not-monotone", hypotheses=[x > -2], conclusion=x * x > 1, variables={"x": x})
    assert res.status == "counterexample" and -2 < res.values["x"] and res.values["x"] ** 2 <= 1
    with pytest.raises(TypeError):
        prove("positional", x > 0, {"x": x})  # the single-violation form is gone: hypotheses are always known
