"""expected-verdicts.json (repository root) pins the verdict of every registered claim, and
omniproof.claims.expected compares computed verdicts with such a file in both directions."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from omniproof.claims import registry
from omniproof.claims.expected import compare_expected, dump_expected, load_expected, parse_expected

ROOT = Path(__file__).resolve().parents[1]
FILE = ROOT / "expected-verdicts.json"
HOW_TO_UPDATE = (
    "If the new verdicts are right (a claim was added, renamed or its check changed), regenerate the file "
    "and commit it: python3 tasks.py verify --fast --write-expected expected-verdicts.json (or just your "
    "ids: add --only ID ...), then python tools/claims_table.py for the README table."
)


def test_expected_verdicts_file_matches_every_computed_verdict(claim_result):
    """The session's fast-mode results (each claim run once, tests/conftest.py) against the file."""
    expected = load_expected(FILE)
    cmp = compare_expected([claim_result(cid) for cid in registry()], expected)
    assert cmp.ok, "expected-verdicts.json differs from the computed verdicts:\n  " + "\n  ".join(
        cmp.lines(FILE.name)[:-1] + [HOW_TO_UPDATE]
    )
    assert list(cmp.compared) == list(registry())


def test_expected_verdicts_file_is_in_its_written_form():
    """Registry order, 2-space indent, final newline: what --write-expected writes, so diffs stay small."""
    text = FILE.read_text()
    assert text == dump_expected(parse_expected(text)), HOW_TO_UPDATE


def test_expected_verdicts_file_agrees_with_the_readme_table():
    rows = dict(re.findall(r"^\| `([^`]+)` \| [^|]+ \| \*\*(\w+)\*\* \|", (ROOT / "README.md").read_text(), re.M))
    assert load_expected(FILE) == rows


VERDICTS = {"eq5": "corrected", "eq7": "verified", "eq15-printed-inside": "refuted"}


def test_compare_matching_verdicts_is_ok():
    cmp = compare_expected(VERDICTS, dict(VERDICTS))
    assert cmp.ok and cmp.lines() == [] and cmp.compared == ("eq5", "eq7", "eq15-printed-inside")


def test_compare_names_a_changed_verdict_old_to_new():
    cmp = compare_expected(VERDICTS | {"eq7": "refuted"}, VERDICTS)
    assert not cmp.ok and cmp.changed == (("eq7", "verified", "refuted"),)
    assert cmp.lines("f.json")[0] == "eq7: verified -> refuted"
    assert cmp.lines("f.json")[-1] == "if the new verdicts are right, update the file: " + (
        "omniproof verify --fast --write-expected f.json"
    )


def test_compare_both_directions_new_and_gone():
    """A computed claim the file lacks is new; a claim of the file that was not computed is gone."""
    computed = {"eq5": "corrected", "layout-x": "verified"}
    expected = {"eq5": "corrected", "eq7": "verified"}
    cmp = compare_expected(computed, expected)
    assert (cmp.new, cmp.gone, cmp.changed) == (("layout-x",), ("eq7",), ())
    lines = cmp.lines("f.json")
    assert "layout-x: new claim, not in f.json" in lines
    assert "eq7: in f.json but not computed (claim removed or renamed?)" in lines


def test_compare_with_only_ignores_the_other_entries():
    cmp = compare_expected({"eq5": "corrected"}, VERDICTS | {"gone-claim": "verified"}, only=["eq5"])
    assert cmp.ok and cmp.compared == ("eq5",)
    cmp = compare_expected({"eq5": "corrected"}, {"eq7": "verified"}, only=["eq5"])
    assert cmp.new == ("eq5",) and cmp.gone == ()


def test_compare_accepts_claim_results(claim_result):
    r = claim_result("eq8")
    assert compare_expected([r], {"eq8": r.verdict}).ok


def test_dump_is_registry_order_with_unregistered_ids_last():
    text = dump_expected({"zz": "verified", "eq7": "verified", "eq1": "verified"})
    assert list(parse_expected(text)) == ["eq1", "eq7", "zz"] and text.endswith("}\n")


@pytest.mark.parametrize(
    ("text", "needle"),
    [("[]", "must hold a JSON object"), ('{"a": 1}', "must be one of"), ("{", "is not valid JSON")],
)
def test_parse_rejects_what_is_not_an_expected_file(text, needle):
    with pytest.raises(ValueError, match=needle):
        parse_expected(text, "f")
