"""The stored notebooks are what strict nbval can check: every code cell executed with stored
outputs, no errors, inline figures, one notebook per part in reading order, a numbered title first.

Notebooks narrate and call the library; they hold no logic.  The rules a test can check:

* no cell defines a function or class, and no cell loops (no ``for``/``while``, no comprehension):
  computations, loops and tables belong in the library (results with ``.table()``/``_repr_markdown_``);
* no cell draws by hand: ``plt.`` only as ``plt.show()``, and no Axes/Figure drawing or styling calls
  (``.plot(``, ``.hist(``, ``.set_xlabel(``, ``.add_subplot(`` ...): figures come from
  :mod:`omniproof.report.plotting`;
* no cell formats a table by hand: f-string fields may round (``{x:.4f}``) but not pad or align
  (``{name:15s}``, ``{n:>8}``), and no ``.ljust``/``.rjust``/``.center``;
* the first cell is the title, ``# NN — Title`` with NN the file's number, and it is the only H1;
  every ``##`` section heading names an equation, section or figure of the paper;
* a notebook that runs a computation whose size depends on fast mode prints the full-mode size next to
  the one it used (``omniproof.util.config.size_note``: "... (full mode: ...)").
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))

#: Method names that draw on or style a matplotlib Axes or Figure.
DRAWING = {
    "plot", "semilogx", "semilogy", "loglog", "bar", "barh", "hist", "scatter", "axhline", "axvline",
    "axvspan", "axhspan", "fill_between", "imshow", "contour", "contourf", "quiver", "text", "annotate",
    "legend", "add_subplot", "subplots", "tight_layout", "suptitle", "grid", "twinx", "twiny", "errorbar",
}  # fmt: skip
#: Calls (by name) whose sizes depend on fast mode (omniproof.util.config.Size).
FAST_SIZED = ("campaign(", "probe(", "run_sec4(", "eta_sensitivity(", '"eq15-inside-sampling"')
#: A section heading names an equation, section or figure: "Eq. (9)", "eq. 14", "(13)", "Sec. 4", "Fig. 2".
HEADING_REF = re.compile(r"\b(eqs?|sec|figs?)\.\s*\(?\d|\(\d+\)", re.IGNORECASE)
ALLOWED_SPEC = re.compile(r"^[+]?,?(\.\d+)?[bcdeEfFgGnosxX%]?$")


def _cells(path: Path) -> list[dict]:
    return json.loads(path.read_text())["cells"]


def _code_cells(path: Path) -> list[dict]:
    return [c for c in _cells(path) if c["cell_type"] == "code"]


def _source(cell: dict) -> str:
    return "".join(cell["source"])


def _tree(src: str) -> ast.Module:
    """The cell as Python, IPython magics (``%matplotlib inline``) left out."""
    return ast.parse("\n".join("" if ln.lstrip().startswith(("%", "!")) else ln for ln in src.splitlines()))


def _outputs_text(path: Path) -> str:
    parts = []
    for c in _code_cells(path):
        for o in c["outputs"]:
            parts.append("".join(o.get("text", "")))
            for key in ("text/plain", "text/markdown"):
                parts.append("".join(o.get("data", {}).get(key, "")))
    return "\n".join(parts)


def test_notebooks_are_numbered_in_reading_order():
    names = [p.name for p in NOTEBOOKS]
    assert len(names) >= 8
    assert [n[:3] for n in names] == [f"{i:02d}_" for i in range(1, len(names) + 1)]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_first_cell_is_the_numbered_title_and_the_only_h1(path: Path):
    cells = _cells(path)
    assert cells[0]["cell_type"] == "markdown", "a code cell comes before the title"
    first = _source(cells[0]).splitlines()[0]
    m = re.fullmatch(r"# (\d\d) — (\S.*)", first)
    assert m, f"the first line must be '# NN — Title'; got {first!r}"
    assert m.group(1) == path.name[:2], "the title's number is not the file's"
    h1 = [ln for c in cells if c["cell_type"] == "markdown" for ln in _source(c).splitlines() if ln.startswith("# ")]
    assert h1 == [first], f"more than one H1: {h1}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_section_headings_name_an_equation_section_or_figure(path: Path):
    heads = [ln for c in _cells(path) if c["cell_type"] == "markdown" for ln in _source(c).splitlines()]
    heads = [ln for ln in heads if ln.startswith("## ")]
    assert heads, "no section headings"
    bare = [h for h in heads if not HEADING_REF.search(h)]
    assert not bare, f"headings without an equation, section or figure number: {bare}"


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
    """No function, class, lambda, loop or comprehension in any cell; no error output; nothing ignored."""
    logic = (
        ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda, ast.For, ast.AsyncFor, ast.While,
        ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp,
    )  # fmt: skip
    for c in _code_cells(path):
        src = _source(c)
        found = [type(n).__name__ for n in ast.walk(_tree(src)) if isinstance(n, logic)]
        assert not found, f"logic in a cell ({', '.join(found)}): {src[:120]!r}"
        assert "NBVAL_IGNORE_OUTPUT" not in src
        assert all(o["output_type"] != "error" for o in c["outputs"])


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_drawing_by_hand(path: Path):
    """``plt.`` only as ``plt.show()``; no Axes/Figure method that draws or styles (``set_*`` included)."""
    for c in _code_cells(path):
        src = _source(c)
        for node in ast.walk(_tree(src)):
            if isinstance(node, ast.Attribute):
                base = node.value.id if isinstance(node.value, ast.Name) else None
                assert not (base == "plt" and node.attr != "show"), f"plt.{node.attr} in {src[:120]!r}"
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                name = node.func.attr
                assert name not in DRAWING and not name.startswith("set_"), (
                    f".{name}( draws by hand in {src[:120]!r}: use omniproof.report.plotting"
                )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_table_formatting_by_hand(path: Path):
    """f-string fields round but do not pad or align; no ljust/rjust/center."""
    for c in _code_cells(path):
        src = _source(c)
        for node in ast.walk(_tree(src)):
            if isinstance(node, ast.FormattedValue) and node.format_spec is not None:
                spec = "".join(v.value for v in node.format_spec.values if isinstance(v, ast.Constant))
                assert ALLOWED_SPEC.match(spec), f"format spec {spec!r} pads or aligns (a table) in {src[:120]!r}"
            if isinstance(node, ast.Attribute):
                assert node.attr not in ("ljust", "rjust", "center"), f".{node.attr} in {src[:120]!r}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_fast_mode_sizes_name_the_full_mode_ones(path: Path):
    """A notebook that runs a fast-mode-sized computation shows the full-mode sizes next to its own."""
    code = "\n".join(_source(c) for c in _code_cells(path))
    used = [name for name in FAST_SIZED if name in code]
    if not used:
        pytest.skip("no fast-mode-sized computation")
    text = _outputs_text(path)
    assert "fast mode: " in text and "(full mode: " in text, f"{used} run, but no size note is shown"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_first_code_cell_makes_figures_inline_and_verdicts_are_asserted(path: Path):
    cells = _code_cells(path)
    assert _source(cells[0]).lstrip().startswith("%matplotlib inline")
    assert any("assert " in _source(c) for c in cells), "the notebook asserts no verdict"
