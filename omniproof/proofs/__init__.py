"""Layer 3, solver proofs (z3): every inequality as obligations, each stated as "a violation exists".

- :mod:`~omniproof.proofs.smt`           one obligation, one fresh solver, one timeout
- :mod:`~omniproof.proofs.kt_bound`      eq. (13), (14): uniqueness of the root, the guarantee of the closed form
- :mod:`~omniproof.proofs.chain`         the inequality chain of Sec. 3.2 after eq. (13)
- :mod:`~omniproof.proofs.construction`  eq. (15): the construction stays in the octahedron; gain signs
- :mod:`~omniproof.proofs.bench`         seconds per proof

May import: :mod:`omniproof.util`, :mod:`omniproof.model`, :mod:`omniproof.symbolic`.
"""

__all__: list[str] = []
