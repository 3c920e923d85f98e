"""README.md: the Quickstart has the two commands CI runs, and the claims table says what the
checks compute (regenerate with `python tools/claims_table.py`)."""

from __future__ import annotations

import re
from pathlib import Path

from omniproof.claims import registry

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_quickstart_has_the_two_commands_and_ci_runs_the_test_one():
    quick = README.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    cmds = re.findall(r"^python3 tasks\.py (\w+)", quick, re.M)
    assert cmds == ["verify", "test"]
    assert "python3 tasks.py test" in (ROOT / ".ci" / "run").read_text()


def test_claims_table_lists_every_claim_with_its_computed_verdict(claim_result):
    rows = dict(re.findall(r"^\| `([^`]+)` \| [^|]+ \| \*\*(\w+)\*\* \|", README, re.M))
    reg = registry()
    assert list(rows) == list(reg), "README claims table is stale: run python tools/claims_table.py"
    for cid, verdict in rows.items():
        assert claim_result(cid).verdict == verdict, cid


def test_python_example_in_readme_runs():
    """The 'Using the helpers from Python' block runs as printed (paper Sec. 4: k_t = 1.6203e-04)."""
    block = README.split("## Using the helpers from Python", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    scope: dict = {}
    exec(compile(block, "README.md", "exec"), scope)  # noqa: S102 - the README's own example
    assert f"{scope['kt']:.4e}" == "1.6203e-04"
    assert scope["w"].shape == (4, 1)
    assert float(scope["load"]) <= 1.0
