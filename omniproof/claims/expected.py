"""Expected verdicts: a JSON file {claim id: verdict} that CI compares the computed verdicts with.

``omniproof verify --write-expected FILE`` writes one, ``omniproof verify --expect FILE`` compares with
one and exits 1 when they differ.  The repository keeps its own, ``expected-verdicts.json``, with the
verdict of every registered claim (eq. (1) to Sec. 4 and the Monte Carlo claims); the test suite
compares it with the fast-mode results.

Both directions count as a difference:

* a claim in the file that was not computed (the claim was removed or renamed): **gone**;
* a computed claim that is not in the file (a new claim): **new**; run ``--write-expected`` to add it;
* a claim in both with another verdict: **changed** (old -> new).

With ``only`` (``verify --only``), just those ids are compared: the file's other entries are ignored.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import VERDICTS, ClaimResult, registry

__all__ = [
    "ExpectedComparison",
    "compare_expected",
    "dump_expected",
    "load_expected",
    "parse_expected",
    "update_command",
]


def update_command(file: str = "expected-verdicts.json") -> str:
    """The command that rewrites ``file`` from the computed verdicts (fast mode gives the same verdicts)."""
    return f"omniproof verify --fast --write-expected {file}"


@dataclass(frozen=True)
class ExpectedComparison:
    """Computed verdicts against an expected-verdicts file.

    Attributes
    ----------
    compared : tuple of str
        The ids that were compared, in registry order (computed ones first, then the file's others).
    changed : tuple of (id, old, new)
        Claims in both whose verdict differs: ``old`` from the file, ``new`` computed.
    new : tuple of str
        Computed claims the file does not list (new claims).
    gone : tuple of str
        Claims the file lists that were not computed (removed or renamed claims, or ids of ``only``
        that did not run).
    """

    compared: tuple[str, ...]
    changed: tuple[tuple[str, str, str], ...]
    new: tuple[str, ...]
    gone: tuple[str, ...]

    @property
    def ok(self) -> bool:
        """True when every compared claim has its expected verdict and nothing is new or gone."""
        return not (self.changed or self.new or self.gone)

    def lines(self, file: str = "expected-verdicts.json") -> list[str]:
        """One line per difference (empty when :attr:`ok`), then how to update ``file``."""
        out = [f"{cid}: {old} -> {new}" for cid, old, new in self.changed]
        out += [f"{cid}: new claim, not in {file}" for cid in self.new]
        out += [f"{cid}: in {file} but not computed (claim removed or renamed?)" for cid in self.gone]
        if out:
            out.append(f"if the new verdicts are right, update the file: {update_command(file)}")
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            "ok": self.ok,
            "compared": list(self.compared),
            "changed": [{"id": c, "expected": o, "computed": n} for c, o, n in self.changed],
            "new": list(self.new),
            "gone": list(self.gone),
        }


def _verdicts(results: Iterable[ClaimResult] | Mapping[str, str]) -> dict[str, str]:
    if isinstance(results, Mapping):
        return {str(k): str(v) for k, v in results.items()}
    return {r.id: r.verdict for r in results}


def compare_expected(
    results: Iterable[ClaimResult] | Mapping[str, str],
    expected: Mapping[str, str],
    only: Sequence[str] | None = None,
) -> ExpectedComparison:
    """Compare computed verdicts with expected ones.

    Parameters
    ----------
    results : iterable of ClaimResult, or mapping id -> verdict
        What was computed.
    expected : mapping id -> verdict
        The file's content (:func:`load_expected`).
    only : sequence of str, optional
        Compare just these ids (``verify --only``); None compares every id of either side.

    Returns
    -------
    ExpectedComparison
        ``changed`` (old -> new), ``new`` (computed, not expected) and ``gone`` (expected, not computed).
    """
    got = _verdicts(results)
    if only is not None:
        chosen = list(dict.fromkeys(only))
        got = {k: v for k, v in got.items() if k in chosen}
        exp = {k: v for k, v in expected.items() if k in chosen}
    else:
        exp = dict(expected)
    order = {cid: i for i, cid in enumerate(registry())}
    ids = sorted(set(got) | set(exp), key=lambda c: (order.get(c, len(order)), c))
    changed = tuple((c, exp[c], got[c]) for c in ids if c in got and c in exp and got[c] != exp[c])
    new = tuple(c for c in ids if c in got and c not in exp)
    gone = tuple(c for c in ids if c in exp and c not in got)
    return ExpectedComparison(tuple(ids), changed, new, gone)


def parse_expected(text: str, name: str = "expected file") -> dict[str, str]:
    """Parse the JSON text of an expected-verdicts file; ValueError (naming ``name``) if it is not one."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{name} is not valid JSON: {exc.msg} (line {exc.lineno})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{name} must hold a JSON object {{claim id: verdict}}; got a {type(data).__name__}")
    for cid, verdict in data.items():
        if verdict not in VERDICTS:
            raise ValueError(f"{name}: verdict of {cid!r} must be one of {', '.join(VERDICTS)}; got {verdict!r}")
    return data


def load_expected(path: str | Path) -> dict[str, str]:
    """Read an expected-verdicts file; ValueError naming the file when it is missing or malformed."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"expect file {str(path)!r} does not exist (write one with --write-expected)")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"expect file {str(path)!r} cannot be read: {exc}") from None
    return parse_expected(text, f"expect file {str(path)!r}")


def dump_expected(verdicts: Iterable[ClaimResult] | Mapping[str, str]) -> str:
    """The file's text: a JSON object in registry order (unregistered ids last), 2-space indent, final newline."""
    got = _verdicts(verdicts)
    order = {cid: i for i, cid in enumerate(registry())}
    ids = sorted(got, key=lambda c: (order.get(c, len(order)), c))
    return json.dumps({c: got[c] for c in ids}, indent=2) + "\n"
