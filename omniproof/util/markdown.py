"""Markdown helpers for the tables that results show in notebooks (``_repr_markdown_``).

A result that a notebook shows as a table derives from :class:`Tabular` (declared
``@dataclass(frozen=True, repr=False)`` so that the dataclass keeps Tabular's ``__repr__``): its
``repr`` is the plain table, its ``_repr_markdown_`` the rendered one.  :func:`md_table` builds the
Markdown with every cell escaped (:func:`md_cell`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

__all__ = ["md_cell", "md_table", "Tabular"]


def md_cell(text: object) -> str:
    """``text`` made safe for one Markdown table cell: ``|`` escaped (absolute values would split the cell),
    newlines as spaces."""
    return str(text).replace("|", "\\|").replace("\n", " ")


def md_table(header: Sequence[object], rows: Iterable[Sequence[object]]) -> str:
    """A Markdown table: the header, the separator, one line per row; every cell through :func:`md_cell`.

    Raises ValueError when a row has another number of cells than the header.
    """
    head = list(header)
    lines = ["| " + " | ".join(md_cell(h) for h in head) + " |", "|" + "---|" * len(head)]
    for i, row in enumerate(rows):
        cells = list(row)
        if len(cells) != len(head):
            raise ValueError(f"row {i} must have {len(head)} cells like the header; got {len(cells)}")
        lines.append("| " + " | ".join(md_cell(c) for c in cells) + " |")
    return "\n".join(lines)


class Tabular:
    """Mixin of results shown as tables: ``repr`` is :meth:`table`, ``_repr_markdown_`` is :meth:`markdown`."""

    def table(self) -> str:
        """Plain-text table (rounded numbers, no timings)."""
        raise NotImplementedError

    def markdown(self) -> str:
        """Markdown table (rounded numbers, no timings)."""
        raise NotImplementedError

    def _repr_markdown_(self) -> str:
        return self.markdown()

    def __repr__(self) -> str:
        return self.table()
