"""Layer 1, the model: the paper's equations as numeric (numpy) and symbolic (sympy) functions.

- :mod:`~omniproof.model.kinematics`   eq. (1), (2), (4): rotation, wheel speeds, octahedron vertices
- :mod:`~omniproof.model.base`         eq. (2), (3) for any wheel layout: OmniBase, its polytope P (exact facets)
- :mod:`~omniproof.model.constraints`  eq. (3), (5): the octahedron load, the reference margin
- :mod:`~omniproof.model.error_model`  eq. (6), (7): tracking errors and their dynamics
- :mod:`~omniproof.model.gains`        eq. (10), (13), (14): the Lyapunov value and k_t
- :mod:`~omniproof.model.eta`          Sec. 3.2: the eta functions and their properties
- :mod:`~omniproof.model.controller`   eq. (9), (11), (15): the control laws
- :mod:`~omniproof.model.raycast`      Sec. 3.2 on any base's P: the construction by ray casting
- :mod:`~omniproof.model.references`   eq. (4), (5): reference trajectories (sinusoids, callables, splines)
- :mod:`~omniproof.model.paper`        the Sec. 4 set-up, stated once

May import: :mod:`omniproof.util`.
"""

__all__: list[str] = []
