"""omniproof.claims.table: verdicts of a few claims as one table (plain and Markdown), no seconds in it."""

from __future__ import annotations

import pytest

from omniproof.claims.table import verdict_table


@pytest.fixture(scope="module")
def table():
    return verdict_table({"eq1": "verified", "eq8": "corrected"}, evidence=True)


def test_verdicts_are_the_claims_verdicts_in_the_order_asked(table, claim_result):
    """eq1 is verified and eq8 corrected (README claims table); the table keeps the mapping's order."""
    assert table.verdicts == {"eq1": "verified", "eq8": "corrected"}
    assert list(table.verdicts) == ["eq1", "eq8"]
    assert table["eq8"].verdict == claim_result("eq8").verdict
    assert not table.errors


def test_plain_table_has_one_line_per_claim_with_verdict_and_method(table):
    lines = repr(table).splitlines()
    assert lines[0].split()[:3] == ["claim", "verdict", "method"]
    assert lines[1].split()[:4] == ["eq1", "verified", "symbolic", "identity"]
    assert lines[2].split()[:4] == ["eq8", "corrected", "text", "consistency"]
    assert "s (wall)" not in repr(table) and "seconds" not in repr(table)


def test_markdown_rows_bold_the_verdict_and_escape_bars(table):
    md = table._repr_markdown_()
    rows = md.splitlines()
    assert rows[0] == "| claim | Sec. | verdict | method | statement | evidence |"
    assert rows[2].startswith("| `eq1` | 2.1 | **verified** | symbolic identity |")
    assert rows[3].startswith("| `eq8` | 2.3 | **corrected** | text consistency |")
    for row in rows[2:]:  # an unescaped | in a statement or evidence would add a cell
        assert row.replace("\\|", "").count("|") == 7


def test_unknown_id_fails_before_anything_runs():
    with pytest.raises(ValueError, match="unknown claim id 'eq3'"):
        verdict_table(["eq1", "eq3"])
    with pytest.raises(ValueError, match="at least one claim"):
        verdict_table([])


def test_lookup_of_a_claim_not_in_the_table_names_the_ones_it_holds(table):
    with pytest.raises(KeyError, match="holds eq1, eq8"):
        table["eq7"]
