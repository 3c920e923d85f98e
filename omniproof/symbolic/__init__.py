"""Layer 2, symbolic derivations (sympy): each printed equation re-derived and compared.

- :mod:`~omniproof.symbolic.identity`      the identity check: simplification to zero and random evaluation
- :mod:`~omniproof.symbolic.lyapunov`      eq. (9), (10): the derivative of V and the convergence argument
- :mod:`~omniproof.symbolic.kt_bound`      eq. (13), (14): the k_t bound and its closed form
- :mod:`~omniproof.symbolic.construction`  eq. (11), (15): the spatial-vector construction

May import: :mod:`omniproof.util`, :mod:`omniproof.model`.
"""

__all__: list[str] = []
