"""Verdict tables: a few claims run together and shown as one table (plain text and Markdown).

A notebook section ends with the verdicts of the claims it discussed (eq. 1-15 and Sec. 4 claim ids,
see :mod:`omniproof.claims`); :func:`verdict_table` runs them and returns a :class:`VerdictTable`
whose ``repr`` is a plain table and whose ``_repr_markdown_`` is the rendered one.  Neither shows
seconds, so that stored notebook outputs reproduce.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from ..util.markdown import Tabular, md_table
from . import ClaimResult, get_claim, run_claim

__all__ = ["VerdictTable", "verdict_table"]


@dataclass(frozen=True, repr=False)
class VerdictTable(Tabular):
    """The results of running some claims, in the order asked for.

    Attributes
    ----------
    results : tuple of ClaimResult
    evidence : bool
        Whether the tables show each claim's one-line evidence (off by default: some evidence
        lines name solver seconds, which change from run to run).
    """

    results: tuple[ClaimResult, ...]
    evidence: bool = False

    @property
    def verdicts(self) -> dict[str, str]:
        """Claim id -> verdict."""
        return {r.id: r.verdict for r in self.results}

    def __getitem__(self, claim_id: str) -> ClaimResult:
        """The result of claim ``claim_id`` (KeyError naming the ids in the table otherwise)."""
        for r in self.results:
            if r.id == claim_id:
                return r
        raise KeyError(f"{claim_id!r} is not in this table; it holds {', '.join(r.id for r in self.results)}")

    @property
    def errors(self) -> dict[str, str]:
        """Claim id -> error, for the checks that crashed (empty when none did)."""
        return {r.id: r.error for r in self.results if r.error is not None}

    def table(self) -> str:
        """Plain text: one line per claim with id, verdict and method (and evidence when asked for)."""
        w = max(len("claim"), *(len(r.id) for r in self.results))
        head = f"{'claim':<{w}}  {'verdict':<12}  {'method':<17}" + ("  evidence" if self.evidence else "")
        lines = [head.rstrip()]
        for r in self.results:
            line = f"{r.id:<{w}}  {r.verdict:<12}  {r.method:<17}" + (f"  {r.evidence}" if self.evidence else "")
            lines.append(line.rstrip())
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown table: claim, section, verdict (bold), method, the paper's statement (and evidence)."""
        cols = ["claim", "Sec.", "verdict", "method", "statement"] + (["evidence"] if self.evidence else [])
        rows = [
            [f"`{r.id}`", r.section, f"**{r.verdict}**", r.method, r.statement]
            + ([r.evidence] if self.evidence else [])
            for r in self.results
        ]
        return md_table(cols, rows)


def verdict_table(ids: Iterable[str] | Mapping[str, str], *, evidence: bool = False) -> VerdictTable:
    """Run the claims ``ids`` (an iterable of ids, or a mapping whose keys are ids) and tabulate their verdicts.

    Parameters
    ----------
    ids : iterable of str, or mapping
        Claim ids in the order to show them; with a mapping ``{id: expected verdict}`` only the keys are
        used (compare :attr:`VerdictTable.verdicts` with it).
    evidence : bool
        Show each claim's one-line evidence.

    Raises
    ------
    ValueError
        For an unknown id (before any check runs) or an empty list.
    """
    chosen = list(ids.keys() if isinstance(ids, Mapping) else ids)
    if not chosen:
        raise ValueError("ids must name at least one claim; got none")
    for cid in chosen:
        get_claim(cid)
    return VerdictTable(tuple(run_claim(cid) for cid in chosen), evidence=evidence)
