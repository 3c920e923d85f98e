"""The construction of Sec. 3.2 in (v_x, v_y, omega) space (as in the paper's Fig. 2): the vectors
OA, AB, BC, CD, DE of eq. (11) and the boundary points M, N, P, drawn inside the octahedron of eq. (3), or inside
the polytope P of any base (``base=``, :mod:`omniproof.model.raycast`).
"""

from __future__ import annotations

from ...symbolic.construction import ConstructionPoints, construction_points
from .octahedron import plot_octahedron
from .polytope import plot_polytope

__all__ = ["FIGSIZE", "DEFAULT_STATE", "BASE_STATE", "plot_construction"]

#: Figure size of :func:`plot_construction` when it creates the figure.
FIGSIZE = (7.0, 6.0)

#: A state where every vector of (11) is visible (V = 2, d = 0.7 of Sec. 4; a large k_t to show AB).
DEFAULT_STATE = {
    "xe": 0.5,
    "ye": -0.6,
    "theta_e": 0.9,
    "vxr": 0.3,
    "vyr": 0.2,
    "wr": 0.4,
    "V": 2.0,
    "d": 0.7,
    "kt": 1.5,
    "eta": "tanh",
}

#: The same on a base (no V, d): a state of the three-wheel (kiwi) preset, R = 0.2, V = 1, where every vector shows.
BASE_STATE = {
    "xe": 0.4,
    "ye": -0.5,
    "theta_e": 0.8,
    "vxr": 0.25,
    "vyr": 0.15,
    "wr": 2.0,
    "kt": 8.0,
    "eta": "tanh",
}

_VECTORS = (
    ("O", "A", "OA", "tab:gray"),
    ("A", "B", "AB", "tab:purple"),
    ("B", "C", "BC", "tab:red"),
    ("C", "D", "CD", "tab:green"),
    ("D", "E", "DE", "tab:orange"),
)


def plot_construction(ax=None, *, state: dict | None = None, title: str | None = "Construction of Sec. 3.2", base=None):
    """Draw OA, AB, BC, CD, DE (arrows), the lines to M, N, P (dashed) and mark O, A, B, C, D, E, M, N, P.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        A 3-D Axes; a new figure of size :data:`FIGSIZE` is created when omitted.
    state : dict, optional
        Keys of :data:`DEFAULT_STATE` (errors, reference, V, d, kt, eta); defaults to it.  With ``base``: keys of
        :data:`BASE_STATE` (no V, d), default :data:`BASE_STATE`.
    title : str or None
    base : OmniBase, optional
        Draw the construction on this base's polytope P (ray casting) instead of the octahedron.

    Returns
    -------
    (Axes3D, ConstructionPoints)
    """
    import matplotlib.pyplot as plt

    default = DEFAULT_STATE if base is None else BASE_STATE
    st = dict(default)
    if state:
        unknown = set(state) - set(default)
        if unknown:
            raise ValueError(f"state has unknown keys {sorted(unknown)}; allowed: {sorted(default)}")
        st.update(state)
    on = {"V": st["V"], "d": st["d"]} if base is None else {"base": base}
    pts: ConstructionPoints = construction_points(
        st["xe"], st["ye"], st["theta_e"], st["vxr"], st["vyr"], st["wr"], kt=st["kt"], eta=st["eta"], **on
    )
    if ax is None:
        fig = plt.figure(figsize=FIGSIZE)
        ax = fig.add_subplot(projection="3d")
    if base is None:
        plot_octahedron(ax, V=st["V"], d=st["d"], label_vertices=False, title=title)
    else:
        plot_polytope(ax, base=base, show_vertices=False, title=title)
    p = pts.as_dict()
    for a, b, name, color in _VECTORS:
        u, v = p[a], p[b]
        ax.quiver(u[0], u[1], u[2], *(v - u), color=color, arrow_length_ratio=0.15, linewidth=2, label=name)
    for a, b in (("B", "M"), ("C", "N"), ("D", "P")):
        u, v = p[a], p[b]
        ax.plot([u[0], v[0]], [u[1], v[1]], [u[2], v[2]], linestyle="--", color="k", linewidth=0.8)
    for name, q in p.items():
        marker = "s" if name in "MNP" else "o"
        ax.scatter([q[0]], [q[1]], [q[2]], color="k", s=14, marker=marker, depthshade=False)
        ax.text(q[0], q[1], q[2], f" {name}", fontsize=9)
    ax.legend(loc="upper left", fontsize=8)
    return ax, pts
