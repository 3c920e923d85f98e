"""Layer 3, solver proofs: every inequality as obligations (hypotheses => conclusion), checked by z3 and cvc5.

- :mod:`~omniproof.proofs.smt`           one obligation: z3, its hypotheses alone, cvc5; the verdict rule
- :mod:`~omniproof.proofs.smtlib`        the standard SMT-LIB 2.6 text of an obligation (what cvc5 reads)
- :mod:`~omniproof.proofs.second_solver` cvc5 on that text, under its own deterministic budget
- :mod:`~omniproof.proofs.kt_bound`      eq. (13), (14): uniqueness of the root, the guarantee of the closed form
- :mod:`~omniproof.proofs.chain`         the inequality chain of Sec. 3.2 after eq. (13)
- :mod:`~omniproof.proofs.construction`  eq. (15): the construction stays in the octahedron; gain signs
- :mod:`~omniproof.proofs.bench`         seconds per proof, per solver

May import: :mod:`omniproof.util`, :mod:`omniproof.model`, :mod:`omniproof.symbolic`.
"""

__all__: list[str] = []
