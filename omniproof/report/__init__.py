"""Layer 6, reports and figures: the Markdown report of ``verify --report`` and every plot.

- :mod:`~omniproof.report.writer`    the report: verdict table, each claim's derivation or counterexample
- :mod:`~omniproof.report.plotting`  figures (the octahedron of Fig. 2, the construction, Sec. 4, ...)

May import: every lower layer (util, model, symbolic, proofs, simulation, claims).
"""

__all__: list[str] = []
