"""The admissible polytope P of any base (eq. 3 generalised; the paper's Fig. 2 for its robot), drawn from the
exact facets and vertices of :class:`omniproof.model.base.OmniBase`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...model.base import OmniBase
from ...util.validate import check_open_interval

__all__ = ["FIGSIZE", "polytope_faces", "plot_polytope", "plot_layouts"]

#: Figure size of :func:`plot_polytope` when it creates the figure; :func:`plot_layouts` uses ``(4 n, 4.2)``.
FIGSIZE = (6.0, 5.0)


def polytope_faces(base: OmniBase) -> list[np.ndarray]:
    """The facet polygons of P, each an array ``(k, 3)`` of its vertices in cyclic order."""
    if not isinstance(base, OmniBase):
        raise ValueError(f"base must be an OmniBase; got {base!r}")
    v = base.vertices_numeric()
    return [v[list(f.vertices)] for f in base.facets()]


def plot_polytope(
    ax=None,
    *,
    base: OmniBase,
    face_color: str = "tab:blue",
    face_alpha: float = 0.15,
    edge_color: str = "tab:blue",
    show_vertices: bool = True,
    title: str | None = None,
):
    """Draw P of ``base`` with translucent facets on a 3-D Axes (axes ``v_x``, ``v_y``, ``omega``).

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        A 3-D Axes; a new figure of size :data:`FIGSIZE` is created when omitted.
    base : OmniBase
    face_color, edge_color : str
    face_alpha : float
        ``0 < face_alpha < 1``.
    show_vertices : bool
    title : str or None
        Default: the base's name with its numbers of vertices and facets.

    Returns
    -------
    mpl_toolkits.mplot3d.Axes3D
    """
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    face_alpha = check_open_interval("face_alpha", face_alpha, 0.0, 1.0)
    faces = polytope_faces(base)
    if ax is None:
        fig = plt.figure(figsize=FIGSIZE)
        ax = fig.add_subplot(projection="3d")
    elif getattr(ax, "name", "") != "3d":
        raise ValueError(f"ax must be a 3-D Axes (projection='3d'); got {type(ax).__name__}")
    coll = Poly3DCollection(faces, facecolors=face_color, edgecolors=edge_color, linewidths=0.8, alpha=face_alpha)
    coll.set_edgecolor(edge_color)
    ax.add_collection3d(coll)
    v = base.vertices_numeric()
    if show_vertices:
        ax.scatter(v[:, 0], v[:, 1], v[:, 2], color=edge_color, s=10, depthshade=False)
    hi = np.abs(v).max(axis=0)
    ax.set_xlim(-hi[0], hi[0])
    ax.set_ylim(-hi[1], hi[1])
    ax.set_zlim(-hi[2], hi[2])
    ax.set_box_aspect((1.0, 1.0, 1.0))
    ax.set_xlabel(r"$v_x$")
    ax.set_ylabel(r"$v_y$")
    ax.set_zlabel(r"$\omega$")
    ax.set_title(f"{base.name}: {len(v)} vertices, {len(faces)} facets" if title is None else title, fontsize=10)
    return ax


def plot_layouts(bases: Sequence[OmniBase], *, title: str | None = "Admissible inputs P per layout (eq. 3)"):
    """One 3-D panel of P per base, side by side; returns the Figure."""
    import matplotlib.pyplot as plt

    bases = list(bases)
    if not bases or not all(isinstance(b, OmniBase) for b in bases):
        raise ValueError(f"bases must be a non-empty sequence of OmniBase; got {bases!r}")
    fig = plt.figure(figsize=(4.0 * len(bases), 4.2))
    for i, b in enumerate(bases):
        plot_polytope(fig.add_subplot(1, len(bases), i + 1, projection="3d"), base=b)
    if title:
        fig.suptitle(title)
    return fig
