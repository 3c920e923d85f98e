"""The admissible polytope P of a base (eq. 3 generalised), derived exactly and cross-checked numerically.

P = {u : |a_i . u| <= V_i} (:class:`omniproof.model.base.OmniBase`).  :meth:`OmniBase.vertices` solves every triple
of wheel planes ``+-a_i . u = V_i`` exactly (sympy) and keeps the points of P; :meth:`OmniBase.facets` keeps the
half-spaces whose plane holds an affinely 2-dimensional set of vertices (the others are redundant).
:func:`polytope_check` verifies that derivation exactly (every vertex has load exactly 1, every facet polygon lies
on its plane, Euler's ``V - E + F = 2``) and numerically (``scipy.spatial.ConvexHull`` of the float vertices has
the same vertices and the same facet planes), and names the shape: on the paper's robot (eq. 2) P is the
octahedron of eq. (3), with the vertices ``(+-V, 0, 0), (0, +-V, 0), (0, 0, +-V/d)``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..model.base import OmniBase

__all__ = ["PolytopeCheck", "polytope_check", "shape_name"]


def shape_name(n_vertices: int, n_facets: int) -> str:
    """``"octahedron"`` (6 vertices, 8 facets), ``"parallelepiped"`` (8, 6), else ``"polytope"``."""
    return {(6, 8): "octahedron", (8, 6): "parallelepiped"}.get((n_vertices, n_facets), "polytope")


@dataclass(frozen=True)
class PolytopeCheck:
    """Exact facets and vertices of P and the checks of :func:`polytope_check`.

    Attributes
    ----------
    name : str
        The base's name.
    vertices, facets : tuple of str
        Exact vertices ``(v_x, v_y, omega)`` and facet planes ``n . u <= 1`` (sympy strings).
    redundant : tuple of str
        Wheel half-spaces ``+-a_i . u <= V_i`` that are not facets (implied by the others).
    shape : str
        :func:`shape_name`.
    vertices_on_boundary : bool
        Exactly: ``max_i |a_i . v| / V_i == 1`` at every vertex (sympy, canonical forms).
    facets_planar : bool
        Exactly: every facet's vertices satisfy ``n . v == 1`` (at least three, affinely independent).
    euler : bool
        ``V - E + F == 2`` with ``E`` half the sum of the facet polygon sizes.
    hull_agrees : bool
        ``scipy.spatial.ConvexHull`` of the float vertices: the same number of vertices and the same facet planes
        (to 1e-9).
    max_hull_error : float
        Largest ``|n_hull - n_exact|`` over the facet planes.
    holds : bool
        All of the above.
    """

    name: str
    vertices: tuple[str, ...]
    facets: tuple[str, ...]
    redundant: tuple[str, ...]
    shape: str
    vertices_on_boundary: bool
    facets_planar: bool
    euler: bool
    hull_agrees: bool
    max_hull_error: float
    holds: bool

    def table(self) -> str:
        """Markdown: the facets and vertices."""
        lines = [f"**{self.name}**: {len(self.vertices)} vertices, {len(self.facets)} facets ({self.shape})", ""]
        lines += ["| facet n . (v_x, v_y, omega) <= 1 |", "|---|"] + [f"| {f} |" for f in self.facets]
        lines += ["", "| vertex (v_x, v_y, omega) |", "|---|"] + [f"| {v} |" for v in self.vertices]
        return "\n".join(lines)

    def _repr_markdown_(self) -> str:
        return self.table()


def _canon(x) -> sp.Expr:
    return sp.expand(sp.radsimp(sp.expand(x)))


@functools.lru_cache(maxsize=16)
def polytope_check(base: OmniBase) -> PolytopeCheck:
    """Derive P's facets and vertices exactly and cross-check them (module docstring)."""
    from scipy.spatial import ConvexHull

    verts, facets = base.vertices(), base.facets()
    M, lim, n = base.exact_matrix, base.exact_limits, base.n_wheels

    def load_exact(v) -> sp.Expr:
        vals = [_canon(sp.Abs(sum(M[i, j] * v[j] for j in range(3))) / lim[i]) for i in range(n)]
        return max(vals, key=lambda e: float(sp.N(e, 30)))

    on_boundary = all(_canon(load_exact(v) - 1) == 0 for v in verts)
    planar = all(
        len(f.vertices) >= 3
        and all(_canon(sum(f.normal[j] * verts[k][j] for j in range(3)) - 1) == 0 for k in f.vertices)
        for f in facets
    )
    edges = sum(len(f.vertices) for f in facets) / 2
    euler = len(verts) - edges + len(facets) == 2
    vnum = base.vertices_numeric()
    hull = ConvexHull(vnum)
    hull_planes = np.unique(np.round(-hull.equations[:, :3] / hull.equations[:, 3:], 9), axis=0)
    exact_planes = np.array([f.normal_numeric for f in facets])
    same = hull_planes.shape == exact_planes.shape and len(hull.vertices) == len(verts)
    err = np.inf
    if same:
        dist = np.abs(hull_planes[:, None, :] - exact_planes[None, :, :]).max(axis=2)
        err = float(dist.min(axis=1).max())
        same = bool(err < 1e-9 and np.all(dist.min(axis=0) < 1e-9))
    facet_rows = {(i, s) for f in facets for i, s in f.wheels}
    redundant = tuple(
        f"{'+' if s > 0 else '-'}a_{i + 1} . u <= V_{i + 1}"
        for i in range(n)
        for s in (1, -1)
        if (i, s) not in facet_rows
    )
    return PolytopeCheck(
        name=base.name,
        vertices=tuple(f"({', '.join(str(c) for c in v)})" for v in verts),
        facets=tuple(f"({', '.join(str(c) for c in f.normal)})" for f in facets),
        redundant=redundant,
        shape=shape_name(len(verts), len(facets)),
        vertices_on_boundary=bool(on_boundary),
        facets_planar=bool(planar),
        euler=bool(euler),
        hull_agrees=bool(same),
        max_hull_error=err,
        holds=bool(on_boundary and planar and euler and same),
    )
