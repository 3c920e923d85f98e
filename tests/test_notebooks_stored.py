"""The stored notebooks are what strict nbval can check: every code cell executed with stored
outputs, no errors, no logic defined in cells, inline figures, one notebook per part in reading order."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))


def _code_cells(path: Path) -> list[dict]:
    return [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]


def test_notebooks_are_numbered_in_reading_order():
    names = [p.name for p in NOTEBOOKS]
    assert len(names) >= 8
    assert [n[:3] for n in names] == [f"{i:02d}_" for i in range(1, len(names) + 1)]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_code_cell_was_executed_and_has_output(path: Path):
    cells = _code_cells(path)
    assert cells, "no code cells"
    counts = [c["execution_count"] for c in cells]
    assert None not in counts, "a code cell was never executed: strict nbval would not compare it"
    assert counts == list(range(1, len(cells) + 1)), "cells were not executed top to bottom in one run"
    silent = [i for i, c in enumerate(cells) if not c["outputs"]]
    assert len(silent) <= len(cells) // 3, f"too many code cells without output: {silent}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_errors_and_no_logic_in_cells(path: Path):
    for c in _code_cells(path):
        src = "".join(c["source"])
        assert not re.search(r"^\s*(def|class|lambda)\b", src, re.M), src[:80]
        assert "NBVAL_IGNORE_OUTPUT" not in src
        assert all(o["output_type"] != "error" for o in c["outputs"])


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_first_cell_makes_figures_inline_and_verdicts_are_asserted(path: Path):
    cells = _code_cells(path)
    assert "".join(cells[0]["source"]).lstrip().startswith("%matplotlib inline")
    assert any("assert " in "".join(c["source"]) for c in cells), "the notebook asserts no verdict"
