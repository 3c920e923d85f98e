#!/usr/bin/env python3
"""Rewrite the claims table of README.md from a run of every claim check.

    python tools/claims_table.py          # run the checks (fast mode) and rewrite the table
    python tools/claims_table.py --check  # exit 1 if the README table differs from the computed one

The table lists id, verdict and method only (these do not depend on fast mode); the evidence, with
its numbers, comes from `omniproof verify`.  tests/test_readme.py checks the table against the
registry's computed verdicts.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
START, END = "<!-- claims-table:start -->", "<!-- claims-table:end -->"


def table(results) -> str:
    rows = ["| claim | section | verdict | method |", "|---|---|---|---|"]
    rows += [f"| `{r.id}` | {r.section} | **{r.verdict}** | {r.method} |" for r in results]
    return "\n".join(rows)


def main(argv: list[str]) -> int:
    os.environ.setdefault("OMNIPROOF_FAST", "1")
    sys.path.insert(0, str(ROOT))
    from omniproof.claims import run_claims

    new = table(run_claims())
    readme = ROOT / "README.md"
    text = readme.read_text()
    pattern = re.compile(re.escape(START) + r".*?" + re.escape(END), re.S)
    updated = pattern.sub(START + "\n" + new + "\n" + END, text)
    if "--check" in argv:
        if updated != text:
            print("README claims table is out of date: run python tools/claims_table.py")
            return 1
        return 0
    readme.write_text(updated)
    print(new)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
