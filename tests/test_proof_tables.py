"""Tables of z3 obligations for notebooks (omniproof.proofs.tables, ChainProof.markdown) and the construction's
lemmas tied to the sentences of Sec. 3.2 with the witnesses of (15) as printed next to their replays
(omniproof.proofs.construction_tables)."""

from __future__ import annotations

import math

import pytest

from omniproof.proofs import chain
from omniproof.proofs.construction import LEMMA_NAMES, all_lemmas
from omniproof.proofs.construction_tables import (
    LEMMA_SENTENCES,
    SENTENCES,
    WITNESS_SENTENCE,
    chain_witness_report,
    lemma_table,
    witness_report,
)
from omniproof.proofs.kt_bound import eq13_uniqueness_proofs
from omniproof.proofs.tables import proof_table


@pytest.fixture(scope="module")
def lemmas():
    return lemma_table(all_lemmas("derived"), all_lemmas("printed"))


def test_proof_table_lists_each_obligation_with_its_status_and_no_seconds():
    """The five uniqueness lemmas of eq. (13) are proved (omniproof.proofs.kt_bound)."""
    t = proof_table(eq13_uniqueness_proofs(), title="eq. (13)")
    assert t.all_proved and t.status == "proved"
    lines = repr(t).splitlines()
    assert lines[0] == "eq. (13)" and len(lines) == 2 + 5
    assert [ln.split()[:2] for ln in lines[2:]] == [[r.name, "proved"] for r in t.results]
    md = t._repr_markdown_()
    assert md.count("| proved |") == 5 and "solver s" not in md


def test_proof_table_needs_proof_results():
    with pytest.raises(ValueError, match="at least one"):
        proof_table([])
    with pytest.raises(ValueError, match="ProofResult"):
        proof_table(["chain-1"])


def test_chain_table_shows_the_six_printed_steps_and_the_conclusion():
    """Sec. 3.2's chain T0 <= ... < 1: six steps, each proved, the chained conclusion and step 5 by eq. (14)."""
    p = chain.prove_chain()
    md = p._repr_markdown_()
    rows = [r for r in md.splitlines() if r.startswith("| ") and not r.startswith("| step")]
    assert [r.split(" | ")[0] for r in rows] == ["| 1", "| 2", "| 3", "| 4", "| 5", "| 6", "| chained", "| 5, eq. 14"]
    assert all(r.endswith("| **proved** |") for r in rows)
    assert "`chain-2c-sinc-term`: proved" in md and "- `vbound`: |v_xr| <= V" in md
    for r in rows:  # absolute values in the printed relations are escaped
        assert r.replace("\\|", "").count("|") == 6
    text = p.table()
    assert "step 2 (proved)" in text and "conclusion: chain-conclusion proved" in text


def test_every_lemma_checks_a_quoted_sentence(lemmas):
    """C, D, E steps check the sentences of M, N, P (Sec. 3.2); gains lemmas also the positivity of Sec. 3.1."""
    assert set(LEMMA_SENTENCES) == set(LEMMA_NAMES)
    assert all(set(keys) <= set(SENTENCES) for keys in LEMMA_SENTENCES.values())
    assert LEMMA_SENTENCES["C-closed"] == ("M",)
    assert LEMMA_SENTENCES["D-strict"] == ("N", "eta")
    assert LEMMA_SENTENCES["k_theta-nonneg"] == ("P", "gains")
    assert LEMMA_SENTENCES["k_y-pos-closed"] == ("eta", "gains")
    assert "Take BC = eta_1(|x_e|) BM" in SENTENCES["M"][1] and SENTENCES["gains"][0] == "3.1"


def test_lemma_table_statuses_are_the_lemmas_statuses(lemmas):
    """Derived: every step and gain lemma proved except pos-closed; printed: C, D, k_theta fail (notebook 06)."""
    rows = {r[0]: r for r in lemmas.rows()}
    failing_derived = [n for n, r in rows.items() if r[3] != "proved"]
    assert failing_derived == ["k_x-pos-closed", "k_y-pos-closed", "k_theta-pos-closed"]
    failing_printed = [n for n, r in rows.items() if r[4] != "proved"]
    assert failing_printed == [
        "C-closed", "C-strict", "k_x-pos-closed", "D-closed", "D-strict", "k_y-pos-closed",
        "k_theta-nonneg", "k_theta-pos", "k_theta-pos-closed",
    ]  # fmt: skip
    md = lemmas._repr_markdown_()
    assert '- **[M]** Sec. 3.2: "we can make a line through B' in md
    row = "| `C-closed` | [M] | B in the closed octahedron, eta_1 in [0,1] => C in the closed octahedron |"
    assert row + " proved | counterexample |" in md
    assert md.count("\n| `") == len(LEMMA_NAMES)


def test_lemma_table_needs_every_lemma():
    d = all_lemmas("derived")
    with pytest.raises(ValueError, match="missing C-closed"):
        lemma_table({k: v for k, v in d.items() if k != "C-closed"}, d)


def test_witness_shows_z3_value_and_replayed_value_side_by_side():
    """C-closed of the printed law: z3 says x_e = -1, eta_1 = 1/2; the replay uses -artanh(1/2) = -0.549306."""
    r = witness_report("C-closed")
    rows = {q: (m, rep, why) for q, m, rep, why in r.side_by_side()}
    assert rows["x_e"][:2] == ("-1", "-0.549306")
    assert f"{-math.atanh(0.5):.6g}" == "-0.549306"
    assert "artanh(1/2)" in rows["x_e"][2]
    assert rows["eta_1 = eta(|x_e|)"][:2] == ("1/2", "0.5")
    assert rows["omega_r"][:2] == ("-1", "-1")
    assert r.violated and r.replay.measured["load_C"] > 1 > r.replay.measured["load_B"]
    md = r._repr_markdown_()
    assert WITNESS_SENTENCE in md and "| x_e | -1 | -0.549306 |" in md
    assert "loads B 0.3500, C 1.0250" in r.measured_line()


def test_clip_witness_replays_the_model_values_unchanged():
    """eta = min(x, 1): z3 states |error| = eta itself, so model and replay agree (k_y = 0 on the boundary)."""
    r = witness_report("k_y-pos-closed", "derived", eta="clip", extra="omega_r=0")
    assert all(float(eval_frac(m)) == float(rep) for q, m, rep, _ in r.side_by_side() if q in ("x_e", "y_e", "theta_e"))
    assert r.violated and r.replay.measured["k_y"] == 0.0
    assert "eta = min(x, 1)" in r._repr_markdown_()


def test_chain_witness_leaves_the_octahedron_from_inside():
    r = chain_witness_report("printed")
    assert r.witness.lemma == "E-chain" and r.violated
    assert r.replay.measured["load_B"] < 1 < r.replay.measured["load_E"]


def eval_frac(s: str) -> float:
    from fractions import Fraction

    return float(Fraction(s))
