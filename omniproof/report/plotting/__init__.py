"""Figures: the octahedron of eq. (3) (Fig. 2), the construction of Sec. 3.2, and the Sec. 4 runs
(Figs. 3-4).  Each submodule holds the figures of one part; all use matplotlib's object API with a
fixed ``figsize`` so that notebook outputs are reproducible.
"""

__all__: list[str] = []
