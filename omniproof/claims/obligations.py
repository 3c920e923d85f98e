"""Every solver obligation that ``verify`` runs, with the claims that ask it and the claims that rest on it.

Two records come with each :class:`~omniproof.claims.ClaimResult`: ``asked`` (every
:func:`omniproof.proofs.smt.prove` call made while its check ran, recorded by :func:`omniproof.proofs.smt.collect`)
and ``proofs`` (the obligations its verdict rests on, given to :func:`omniproof.claims.decide`).
:func:`obligation_table` merges them over a list of results: one :class:`ObligationRecord` per distinct
obligation (same name and the same SMT-LIB text).  ``bench --proofs`` times exactly these, and
``verify --report`` writes each one as an SMT-LIB file (the equation numbers are those of the claims).

The claims that run no solver are simulations and sampling (methods ``simulation``, ``sampling``):
:func:`solver_claim_ids` leaves them out; a test checks on every claim that they ask nothing.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ..proofs.smt import Obligation, ProofResult

__all__ = ["ObligationRecord", "obligation_table", "solver_claim_ids", "NO_SOLVER_METHODS"]

#: Methods whose checks run no solver (left out when only the obligations are wanted).
NO_SOLVER_METHODS = ("simulation", "sampling")


@dataclass(frozen=True)
class ObligationRecord:
    """One distinct obligation of a ``verify`` run.

    Attributes
    ----------
    result : ProofResult
        Both solvers' answers (the first time it was asked).
    obligation : Obligation or None
        The obligation as asked (None if no check asked it while being recorded: then it came from a cache
        outside :func:`omniproof.proofs.smt.prove`).
    claims : tuple of str
        Claims whose verdict rests on it (``data["obligations"]``).
    asked_by : tuple of str
        Claims whose check asked it.
    """

    result: ProofResult
    obligation: Obligation | None
    claims: tuple[str, ...]
    asked_by: tuple[str, ...]

    @property
    def name(self) -> str:
        return self.result.name

    @property
    def key(self) -> tuple[str, str]:
        """(name, SMT-LIB text): what makes two obligations the same."""
        return (self.result.name, self.result.smt2)


def solver_claim_ids() -> list[str]:
    """Ids of the registered claims whose method may run a solver (not simulation or sampling)."""
    from . import registry

    return [cid for cid, c in registry().items() if c.method not in NO_SOLVER_METHODS]


def obligation_table(results: Iterable) -> list[ObligationRecord]:
    """The distinct obligations of the claim results, in first-seen order (asked, then rested on).

    Parameters
    ----------
    results : iterable of ClaimResult
    """
    order: list[tuple[str, str]] = []
    res: dict[tuple[str, str], ProofResult] = {}
    obs: dict[tuple[str, str], Obligation] = {}
    claims: dict[tuple[str, str], list[str]] = {}
    asked: dict[tuple[str, str], list[str]] = {}

    def add(key: tuple[str, str], r: ProofResult) -> None:
        if key not in res:
            order.append(key)
            res[key] = r
            claims[key], asked[key] = [], []

    for cr in results:
        for ob, r in cr.asked:
            key = (r.name, r.smt2)
            add(key, r)
            obs.setdefault(key, ob)
            if cr.id not in asked[key]:
                asked[key].append(cr.id)
        for r in cr.proofs:
            key = (r.name, r.smt2)
            add(key, r)
            if cr.id not in claims[key]:
                claims[key].append(cr.id)
    return [ObligationRecord(res[k], obs.get(k), tuple(claims[k]), tuple(asked[k])) for k in order]
