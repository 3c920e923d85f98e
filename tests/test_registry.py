"""The claim registry: verdicts follow the computed evidence; every claim is well-formed."""

from __future__ import annotations

import pytest

from omniproof.claims import METHODS, VERDICTS, Outcome, decide, registry


def test_decide_verified_when_printed_holds():
    assert decide(True, "ok").verdict == "verified"


def test_decide_corrected_needs_the_derived_form():
    out = decide(False, "printed fails", corrected_holds=True, corrected="the derived form")
    assert out.verdict == "corrected" and out.corrected == "the derived form"
    with pytest.raises(ValueError, match="corrected must name"):
        decide(False, "printed fails", corrected_holds=True)


def test_decide_refuted_needs_a_counterexample():
    assert decide(False, "fails", counterexample={"x": 1.0}).verdict == "refuted"
    with pytest.raises(ValueError, match="counterexample"):
        decide(False, "fails", corrected_holds=False)


def test_decide_inconclusive_when_undecided():
    assert decide(None, "timeout").verdict == "inconclusive"
    assert decide(False, "no derived form, no counterexample").verdict == "inconclusive"


def test_outcome_rejects_unknown_verdicts():
    with pytest.raises(ValueError, match="verdict must be one of"):
        Outcome("proved-ish", "x")


def test_every_registered_claim_is_well_formed():
    reg = registry()
    assert len(reg) >= 20
    for cid, c in reg.items():
        assert cid == c.id and c.statement.strip(), cid
        assert c.method in METHODS, cid
        assert c.section.strip(), cid
    assert set(VERDICTS) == {"verified", "corrected", "refuted", "inconclusive"}


def test_claim_ids_carry_the_paper_numbering():
    for cid in registry():
        assert cid.startswith(("eq", "sec", "mc-", "layout-")), cid  # layout-<name>-...: issue 8


def test_registry_order_follows_the_paper_not_the_import_order():
    import omniproof.claims.sec4  # noqa: F401 - imported first on purpose

    ids = list(registry())
    assert ids[0] == "eq1"
    assert ids.index("eq7") < ids.index("eq10") < ids.index("eq14") < ids.index("eq15-inside")
    assert ids.index("eq15-inside") < ids.index("sec4-errors-converge") < ids.index("mc-derived-inputs-inside")


def test_a_crashing_check_is_reported_and_verify_exits_1(monkeypatch, capsys):
    """A check that raises gives verdict inconclusive with the error kept, and `verify` exits non-zero."""
    import omniproof.claims as claims
    from omniproof.cli import main

    def boom():
        raise RuntimeError("deliberate")

    reg = dict(claims._REGISTRY)
    reg["eq-crash"] = claims.Claim("eq-crash", "0", "a check that crashes", "sampling", (), boom)
    monkeypatch.setattr(claims, "_REGISTRY", reg)
    r = claims.run_claim("eq-crash")
    assert r.verdict == "inconclusive" and r.error == "RuntimeError: deliberate"
    assert main(["verify", "--only", "eq-crash"]) == 1
    err = capsys.readouterr().err
    assert "crashed: eq-crash" in err


def test_verify_json_and_report(tmp_path, capsys):
    """`verify --json --only` prints the documented keys; `--report` writes report.md and the figures."""
    import json

    from omniproof.cli import main

    assert main(["verify", "--only", "eq3-octahedron", "eq15-printed-inside", "--json", "--report", str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["id"] for r in out] == ["eq3-octahedron", "eq15-printed-inside"]
    for r in out:
        assert {"id", "verdict", "method", "statement", "evidence", "seconds"} <= set(r)
    assert out[1]["verdict"] == "refuted" and out[1]["counterexample"]
    text = (tmp_path / "report.md").read_text()
    assert "| [eq15-printed-inside]" in text and "**Counterexample**" in text
    assert (tmp_path / "fig2_octahedron.png").stat().st_size > 1000
    assert (tmp_path / "fig3_trajectory_errors.png").stat().st_size > 1000
    index = json.loads((tmp_path / "smt" / "index.json").read_text())
    # obligations the check asked but other claims (not run here) rest on are listed with claim None
    assert {e["claim"] for e in index} == {"eq15-printed-inside", None}
    assert all(e["asked_by"] == ["eq15-printed-inside"] for e in index)
    assert all((tmp_path / "smt" / e["file"]).exists() for e in index)
