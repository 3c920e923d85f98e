"""omniproof.util.markdown: Markdown tables whose cells cannot split, and the Tabular mixin of result tables."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from omniproof.util.markdown import Tabular, md_cell, md_table


def test_cells_escape_bars_and_newlines():
    """|v_x| + |v_y| (eq. 3) in a cell must not open new cells."""
    assert md_cell("|v_x| + |v_y|\nnext") == "\\|v_x\\| + \\|v_y\\| next"


def test_table_has_header_separator_and_one_line_per_row():
    t = md_table(["a", "load |v|"], [[1, "x|y"], [True, 0.5]])
    assert t.splitlines() == ["| a | load \\|v\\| |", "|---|---|", "| 1 | x\\|y |", "| True | 0.5 |"]


def test_row_of_the_wrong_width_is_named():
    with pytest.raises(ValueError, match="row 1 must have 2 cells"):
        md_table(["a", "b"], [[1, 2], [3]])


@dataclass(frozen=True, repr=False)
class _T(Tabular):
    n: int

    def table(self) -> str:
        return f"n = {self.n}"

    def markdown(self) -> str:
        return md_table(["n"], [[self.n]])


def test_tabular_results_show_their_table_as_repr_and_markdown():
    t = _T(3)
    assert repr(t) == "n = 3" and t._repr_markdown_() == "| n |\n|---|\n| 3 |"
