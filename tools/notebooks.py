#!/usr/bin/env python3
"""Author and execute omniproof's notebooks.

    python tools/notebooks.py execute [NOTEBOOK ...]   run each notebook (all by default) and store outputs
    python tools/notebooks.py from-py SRC.py OUT.ipynb  build a notebook from a percent-format script
                                                       ("# %%" code cells, "# %% [markdown]" cells)

``python3 tasks.py notebooks`` calls ``execute`` with the environment the tests use
(IPYKERNEL_CELL_NAME fixed, MPLBACKEND unset), so that strict nbval reproduces the stored outputs.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
NB_DIR = ROOT / "notebooks"


def _clean(nb: nbformat.NotebookNode) -> None:
    nb.metadata.pop("widgets", None)
    nb.metadata["kernelspec"] = {"display_name": "Python 3", "language": "python", "name": "python3"}
    nb.metadata["language_info"] = {"name": "python"}
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        cell.pop("id", None)
        if cell.cell_type == "code":
            cell.outputs = _coalesce_streams(cell.outputs)


def _coalesce_streams(outputs: list) -> list:
    """Merge consecutive stream outputs of one name (how they split depends on timing, not content)."""
    merged: list = []
    for out in outputs:
        if (
            out.output_type == "stream"
            and merged
            and merged[-1].output_type == "stream"
            and merged[-1].name == out.name
        ):
            merged[-1].text += out.text
        else:
            merged.append(out)
    return merged


def execute(paths: list[Path]) -> int:
    failed = 0
    for path in paths:
        nb = nbformat.read(path, as_version=4)
        client = NotebookClient(nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": str(NB_DIR)}})
        try:
            client.execute()
        except Exception as exc:  # noqa: BLE001 - report and go on with the next notebook
            print(f"{path.name}: FAILED: {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}")
            failed += 1
        _clean(nb)
        nbformat.validator.normalize(nb)
        nb.nbformat_minor = 4
        nbformat.write(nb, path)
        print(f"{path.name}: executed, {sum(c.cell_type == 'code' for c in nb.cells)} code cells")
    return 1 if failed else 0


def from_py(src: Path, out: Path) -> None:
    text = src.read_text()
    cells: list[nbformat.NotebookNode] = []
    kind, buf = None, []

    def flush() -> None:
        body = "\n".join(buf).strip("\n")
        if kind == "markdown":
            lines = [ln[2:] if ln.startswith("# ") else ln.lstrip("#") for ln in body.splitlines()]
            cells.append(nbformat.v4.new_markdown_cell("\n".join(lines)))
        elif kind == "code" and body:
            cells.append(nbformat.v4.new_code_cell(body))

    for line in text.splitlines():
        if line.startswith("# %%"):
            if kind is not None:
                flush()
            kind, buf = ("markdown" if "[markdown]" in line else "code"), []
        elif kind is not None:
            buf.append(line)
    if kind is not None:
        flush()
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.nbformat_minor = 4
    _clean(nb)
    nbformat.write(nb, out)
    print(f"wrote {out} ({len(cells)} cells)")


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in {"execute", "from-py"}:
        print(__doc__)
        return 2
    if argv[0] == "from-py":
        if len(argv) != 3:
            print("usage: notebooks.py from-py SRC.py OUT.ipynb", file=sys.stderr)
            return 2
        from_py(Path(argv[1]), Path(argv[2]))
        return 0
    paths = [Path(p).resolve() for p in argv[1:]] or sorted(NB_DIR.glob("*.ipynb"))
    return execute(paths)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
