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
from ..util.markdown import Tabular, md_table

__all__ = ["PolytopeCheck", "polytope_check", "shape_name", "LayoutTable", "layout_table"]


def shape_name(n_vertices: int, n_facets: int) -> str:
    """``"octahedron"`` (6 vertices, 8 facets), ``"parallelepiped"`` (8, 6), else ``"polytope"``."""
    return {(6, 8): "octahedron", (8, 6): "parallelepiped"}.get((n_vertices, n_facets), "polytope")


@dataclass(frozen=True, repr=False)
class PolytopeCheck(Tabular):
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

    def _head(self) -> str:
        checks = (
            f"every vertex at load 1 (exact): {self.vertices_on_boundary}; facets planar: {self.facets_planar}; "
            f"Euler: {self.euler}; scipy hull agrees: {self.hull_agrees}"
        )
        return f"{self.name}: {len(self.vertices)} vertices, {len(self.facets)} facets ({self.shape}); {checks}"

    def table(self) -> str:
        """Plain text: the checks, the facets ``n . u <= 1`` and the vertices, exact."""
        lines = [self._head(), "facets n . (v_x, v_y, omega) <= 1:"] + [f"  {f}" for f in self.facets]
        return "\n".join(lines + ["vertices (v_x, v_y, omega):"] + [f"  {v}" for v in self.vertices])

    def markdown(self) -> str:
        """Markdown: the checks, a table of the facets and one of the vertices."""
        facets = md_table(["facet n . (v_x, v_y, omega) <= 1"], [[f] for f in self.facets])
        verts = md_table(["vertex (v_x, v_y, omega)"], [[v] for v in self.vertices])
        return f"{self._head()}\n\n{facets}\n\n{verts}"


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


_LAYOUT_COLUMNS = ("layout", "wheels", "limits V_i", "vertices", "facets", "shape", "omega-symmetric", "D")


@dataclass(frozen=True, repr=False)
class LayoutTable(Tabular):
    """One row per base: wheels, limits, P's vertices and facets, its shape, whether P is symmetric under
    ``omega -> -omega`` (then eq. (5) gives (12)), and the lever D of the k_t bound (eq. 13 on P)."""

    rows: tuple[tuple[str, ...], ...]

    def table(self) -> str:
        """Plain text, one line per base."""
        return "\n".join("  ".join(r) for r in ((_LAYOUT_COLUMNS,) + self.rows))

    def markdown(self) -> str:
        """Markdown table."""
        return md_table(_LAYOUT_COLUMNS, self.rows)


def layout_table(bases) -> LayoutTable:
    """:class:`LayoutTable` of ``bases`` (an iterable of :class:`OmniBase`)."""
    bases = list(bases)
    if not bases or not all(isinstance(b, OmniBase) for b in bases):
        raise ValueError(f"bases must be a non-empty iterable of OmniBase; got {bases!r}")
    rows = []
    for b in bases:
        p = polytope_check(b)
        lims = ", ".join(str(v) for v in b.exact_limits)
        D = b.kt_lever()
        rows.append(
            (b.name, str(b.n_wheels), lims, str(len(p.vertices)), str(len(p.facets)), p.shape,
             "yes" if b.omega_symmetric else "no", f"{D} = {float(D):.4f}")
        )  # fmt: skip
    return LayoutTable(tuple(rows))
