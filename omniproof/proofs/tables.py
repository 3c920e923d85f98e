"""Tables of z3 obligations for notebooks: name, what is proved, status; no solver seconds.

:func:`omniproof.proofs.smt.obligations_markdown` is the report's table (it shows solver seconds).
A notebook's stored outputs must reproduce exactly, so the tables here leave the seconds out.  Used
for the uniqueness lemmas of eq. (13) and the closed form (eq. 14), and for the chain of Sec. 3.2.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ..util.markdown import Tabular, md_table
from .smt import ProofResult, chain_status

__all__ = ["ProofTable", "proof_table"]


@dataclass(frozen=True, repr=False)
class ProofTable(Tabular):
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
        title = f"**{self.title}**\n\n" if self.title else ""
        return title + md_table(
            ["obligation", "statement", "z3"], [[f"`{r.name}`", r.statement, r.status] for r in self.results]
        )


def proof_table(results: Iterable[ProofResult], title: str = "") -> ProofTable:
    """A :class:`ProofTable` of ``results`` (at least one), in the order given."""
    res = tuple(results)
    if not res:
        raise ValueError("results must contain at least one ProofResult; got none")
    for r in res:
        if not isinstance(r, ProofResult):
            raise ValueError(f"results must be ProofResult objects; got {type(r).__name__}")
    return ProofTable(res, title)
