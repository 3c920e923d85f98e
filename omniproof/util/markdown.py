"""Markdown helpers for the tables that results show in notebooks (``_repr_markdown_``)."""

from __future__ import annotations

__all__ = ["md_cell"]


def md_cell(text: object) -> str:
    """``text`` made safe for one Markdown table cell: ``|`` escaped (absolute values would split the cell),
    newlines as spaces."""
    return str(text).replace("|", "\\|").replace("\n", " ")
