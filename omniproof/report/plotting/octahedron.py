"""The admissible-input octahedron of eq. (3) in (v_x, v_y, omega) space (the paper's Fig. 2).

The region ``|v_x|/V + |v_y|/V + |omega|/(V/d) <= 1`` has the six vertices ``(+-V, 0, 0)``,
``(0, +-V, 0)``, ``(0, 0, +-V/d)`` and one triangular face per sign octant.  :func:`plot_octahedron`
draws it with translucent faces on a 3-D Axes that other figures (the Sec. 3.2 construction) can draw on.
"""

from __future__ import annotations

import itertools

import numpy as np

from ...model.kinematics import octahedron_vertices
from ...util.validate import check_open_interval, check_positive

__all__ = ["FIGSIZE", "octahedron_faces", "plot_octahedron"]

#: Figure size used when :func:`plot_octahedron` creates the figure.
FIGSIZE = (6.0, 5.0)


def octahedron_faces(*, V: float, d: float) -> np.ndarray:
    """The 8 triangular faces of the eq. (3) octahedron, shape ``(8, 3, 3)`` (face, corner, coordinate).

    Face ``s = (s_1, s_2, s_3)`` has corners ``(s_1 V, 0, 0)``, ``(0, s_2 V, 0)``, ``(0, 0, s_3 V/d)``.
    """
    verts = octahedron_vertices(V=V, d=d)  # validates V, d
    ix = {1: 0, -1: 1}
    faces = [
        [verts[ix[s1]], verts[2 + ix[s2]], verts[4 + ix[s3]]] for s1, s2, s3 in itertools.product((1, -1), repeat=3)
    ]
    return np.array(faces)


def plot_octahedron(
    ax=None,
    *,
    V: float,
    d: float,
    face_color: str = "tab:blue",
    face_alpha: float = 0.15,
    edge_color: str = "tab:blue",
    show_vertices: bool = True,
    label_vertices: bool = True,
    title: str | None = "Admissible inputs, eq. (3)",
):
    """Draw the admissible-input octahedron of eq. (3) (Fig. 2) with translucent faces.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        3-D Axes to draw on; a new figure of size :data:`FIGSIZE` is created when omitted.
    V, d : float
        Wheel-speed limit and lever arm ``d = L_x + L_y`` (both > 0).
    face_color, edge_color : str
        Matplotlib colours.
    face_alpha : float
        Face opacity, ``0 < face_alpha < 1``.
    show_vertices, label_vertices : bool
        Mark the six vertices; annotate them with their coordinates.
    title : str or None
        Axes title.

    Returns
    -------
    mpl_toolkits.mplot3d.Axes3D
        The Axes (axis labels ``v_x``, ``v_y``, ``omega``; equal-looking box aspect).
    """
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    V = check_positive("V", V)
    d = check_positive("d", d)
    face_alpha = check_open_interval("face_alpha", face_alpha, 0.0, 1.0)
    if ax is None:
        fig = plt.figure(figsize=FIGSIZE)
        ax = fig.add_subplot(projection="3d")
    elif getattr(ax, "name", "") != "3d":
        raise ValueError(
            f"ax must be a 3-D Axes (projection='3d'); got {type(ax).__name__} {getattr(ax, 'name', '')!r}"
        )
    faces = octahedron_faces(V=V, d=d)
    coll = Poly3DCollection(faces, facecolors=face_color, edgecolors=edge_color, linewidths=0.8, alpha=face_alpha)
    coll.set_edgecolor(edge_color)
    ax.add_collection3d(coll)
    verts = octahedron_vertices(V=V, d=d)
    if show_vertices:
        ax.scatter(verts[:, 0], verts[:, 1], verts[:, 2], color=edge_color, s=12, depthshade=False)
    if label_vertices:
        for vx, vy, w in verts:
            ax.text(vx, vy, w, f"({vx:g}, {vy:g}, {w:.3g})", fontsize=7)
    w = V / d
    ax.set_xlim(-V, V)
    ax.set_ylim(-V, V)
    ax.set_zlim(-w, w)
    ax.set_box_aspect((1.0, 1.0, 1.0))
    ax.set_xlabel(r"$v_x$")
    ax.set_ylabel(r"$v_y$")
    ax.set_zlabel(r"$\omega$")
    if title:
        ax.set_title(title)
    return ax
