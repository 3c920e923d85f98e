"""Tables of z3 obligations for notebooks: name, what is proved, status; no solver seconds.

:func:`omniproof.proofs.smt.obligations_markdown` is the report's table (it shows solver seconds).
A notebook's stored outputs must reproduce exactly, so the tables here leave the seconds out.  Used
for the uniqueness lemmas of eq. (13) and the closed form (eq. 14), and for the chain of Sec. 3.2.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ..util.markdown import md_cell
from .smt import ProofResult, chain_status

__all__ = ["ProofTable", "proof_table"]


@dataclass(frozen=True)
class ProofTable:
    """Some z3 obligations shown together (plain ``repr`` and Markdown), with their combined status.

    Attributes
    ----------
    results : tuple of ProofResult
    title : str
        One line above the table ("" for none).
    """

    results: tuple[ProofResult, ...]
    title: str = ""

    @property
    def status(self) -> str:
        """:func:`omniproof.proofs.smt.chain_status` of the obligations."""
        return chain_status(self.results)

    @property
    def all_proved(self) -> bool:
        """Every obligation is proved (its violation is unsat)."""
        return all(r.proved for r in self.results)

    def table(self) -> str:
        """Plain text: one line per obligation, ``name  status  statement``."""
        w = max(len("obligation"), *(len(r.name) for r in self.results))
        lines = [self.title] if self.title else []
        lines.append(f"{'obligation':<{w}}  {'status':<14}  statement")
        lines += [f"{r.name:<{w}}  {r.status:<14}  {r.statement}" for r in self.results]
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown table: obligation, what it states, z3 status."""
        rows = [f"**{self.title}**", ""] if self.title else []
        rows += ["| obligation | statement | z3 |", "|---|---|---|"]
        rows += [f"| `{r.name}` | {md_cell(r.statement)} | {r.status} |" for r in self.results]
        return "\n".join(rows)

    def _repr_markdown_(self) -> str:
        return self.markdown()

    def __repr__(self) -> str:
        return self.table()


def proof_table(results: Iterable[ProofResult], title: str = "") -> ProofTable:
    """A :class:`ProofTable` of ``results`` (at least one), in the order given."""
    res = tuple(results)
    if not res:
        raise ValueError("results must contain at least one ProofResult; got none")
    for r in res:
        if not isinstance(r, ProofResult):
            raise ValueError(f"results must be ProofResult objects; got {type(r).__name__}")
    return ProofTable(res, title)
