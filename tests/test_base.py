"""OmniBase: wheel rows, limits and the polytope P = {u : |a_i . u| <= V_i} (eq. 2 and 3 generalised)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.spatial import ConvexHull

import omniproof as op
from omniproof.model.base import PRESETS, OmniBase, to_exact
from omniproof.model.constraints import octahedron_load
from omniproof.model.kinematics import wheel_matrix, wheel_speeds

RNG = np.random.default_rng(20261216)


def test_top_level_export():
    assert op.OmniBase is OmniBase


def test_mecanum_is_eq2_and_its_load_is_eq3():
    """Paper eq. (2): rows (1, -1, -d), (1, 1, d), (1, 1, -d), (1, -1, d) with d = L_x + L_y; eq. (3) load."""
    b = OmniBase.mecanum(0.4, 0.3, 2.0)
    assert b.exact_matrix == sp.ImmutableMatrix(wheel_matrix(sp.Rational(7, 10)))
    assert b.matrix[1, 2] == 0.7  # exact 7/10, not the float sum 0.4 + 0.3
    u = RNG.normal(size=(3, 200))
    np.testing.assert_allclose(b.wheel_speeds(*u), wheel_speeds(*u, d=0.7), atol=1e-15)
    np.testing.assert_allclose(b.load(*u), octahedron_load(*u, V=2.0, d=0.7), rtol=1e-15)


def test_omni_rim_speed_is_the_issue_formula():
    """Issue 8: rim speed (v_x - omega y_i) cos phi_i + (v_y + omega x_i) sin phi_i."""
    pos = RNG.uniform(-0.5, 0.5, size=(5, 2))
    phi = RNG.uniform(-math.pi, math.pi, size=5)
    b = OmniBase.omni(pos, phi, [1.0, 2.0, 1.5, 1.0, 0.5])
    vx, vy, w = RNG.normal(size=(3, 50))
    want = [(vx - w * y) * math.cos(p) + (vy + w * x) * math.sin(p) for (x, y), p in zip(pos, phi, strict=True)]
    np.testing.assert_allclose(b.wheel_speeds(vx, vy, w), np.array(want), atol=1e-14)
    np.testing.assert_allclose(b.load(vx, vy, w), np.max(np.abs(want) / b.limits[:, None], axis=0), rtol=1e-15)


def test_kiwi_and_x_drive_rows_are_exact():
    """kiwi: wheels at 90, 210, 330 degrees, tangential: a_i = (-sin t_i, cos t_i, R); x-drive at 45 + k 90."""
    R = sp.Rational(1, 5)
    k = OmniBase.kiwi(R, 1)
    s3 = sp.sqrt(3) / 2
    assert k.exact_matrix == sp.ImmutableMatrix([[-1, 0, R], [sp.Rational(1, 2), -s3, R], [sp.Rational(1, 2), s3, R]])
    x = OmniBase.x_drive(0.25, 1.5)
    s2 = sp.sqrt(2) / 2
    q = sp.Rational(1, 4)
    assert x.exact_matrix == sp.ImmutableMatrix([[-s2, s2, q], [-s2, -s2, q], [s2, -s2, q], [s2, s2, q]])
    assert x.matrix[0, 0] == -math.sqrt(2) / 2


@pytest.mark.parametrize(
    ("matrix", "limits", "match"),
    [
        ([[1, 0, 0], [0, 1, 0], [1, 1, 0]], 1.0, r"rank 3 .*got rank 2"),
        ([[1, 0, 0], [2, 0, 0], [3, 0, 0], [4, 0, 0]], 1.0, r"got rank 1"),
        ([[1, 0, 0], [0, 1, 0]], 1.0, r"shape \(n, 3\) with n >= 3"),
        ([[1, 0], [0, 1], [1, 1]], 1.0, r"shape \(n, 3\)"),
        ([[1, 0, 0], [0, 1, 0], [0, 0, float("nan")]], 1.0, r"matrix\[2\]\[2\] must be finite"),
        ([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]], 1.0, r"row 3 is zero"),
        ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], 0.0, r"limits\[0\] must be finite and > 0"),
        ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [1.0, -2.0, 1.0], r"limits\[1\] must be finite and > 0.*got -2\.0"),
        ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [1.0, 2.0], r"one V_i per wheel \(3\); got 2"),
        ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], float("inf"), r"limits\[0\] must be finite"),
    ],
)
def test_invalid_bases_are_rejected(matrix, limits, match):
    with pytest.raises(ValueError, match=match):
        OmniBase(matrix, limits)


def test_constructor_arguments_are_validated():
    with pytest.raises(ValueError, match=r"R must be finite and > 0"):
        OmniBase.kiwi(-0.2, 1.0)
    with pytest.raises(ValueError, match=r"lx \+ ly must be > 0"):
        OmniBase.mecanum(0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match=r"3 positions and 2 directions"):
        OmniBase.omni([(0, 1), (1, 0), (0, -1)], [0.0, 1.0], 1.0)


def test_base_is_immutable_and_compares_by_exact_entries():
    b = OmniBase.kiwi(0.2, 1.0)
    with pytest.raises(AttributeError):
        b.name = "other"
    with pytest.raises(ValueError):
        b.matrix[0, 0] = 1.0
    assert b == OmniBase.kiwi(sp.Rational(1, 5), 1) and hash(b) == hash(OmniBase.kiwi(sp.Rational(1, 5), 1))
    assert OmniBase.from_dict(b.to_dict()) == b


def test_to_exact_keeps_the_float():
    for x in (0.1, 0.7, 1 / 3, 2.5e-7, -3.0):
        assert float(to_exact(x)) == x
    assert to_exact(sp.sqrt(3) / 2) == sp.sqrt(3) / 2


@pytest.mark.parametrize(
    ("name", "n_vertices", "n_facets", "symmetric"),
    [("mecanum", 6, 8, True), ("kiwi", 8, 6, False), ("x-drive", 6, 8, True), ("irregular", 14, 10, False)],
)
def test_exact_vertices_and_facets_agree_with_a_numeric_hull(name, n_vertices, n_facets, symmetric):
    """Field notes: three omni wheels at 120 degrees give a parallelepiped, X and mecanum octahedra."""
    b = PRESETS[name]
    verts, facets = b.vertices(), b.facets()
    assert (len(verts), len(facets), b.omega_symmetric) == (n_vertices, n_facets, symmetric)
    vnum = b.vertices_numeric()
    np.testing.assert_allclose(b.load(*vnum.T), 1.0, rtol=1e-14)  # every vertex is on the boundary
    for f in facets:  # every facet is a polygon of vertices on its plane
        assert len(f.vertices) >= 3
        np.testing.assert_allclose(vnum[list(f.vertices)] @ f.normal_numeric, 1.0, rtol=1e-14)
    hull = ConvexHull(vnum)
    planes = {tuple(np.round(-eq[:3] / eq[3], 9)) for eq in hull.equations}
    assert planes == {tuple(np.round(f.normal_numeric, 9)) for f in facets}
    assert len(hull.vertices) == n_vertices
    assert n_vertices - (sum(len(f.vertices) for f in facets) // 2) + n_facets == 2  # Euler


def test_mecanum_vertices_are_the_octahedron_of_eq3():
    b = OmniBase.mecanum(0.4, 0.3, 2)
    got = {tuple(v) for v in b.vertices()}
    w = sp.Rational(20, 7)
    assert got == {(2, 0, 0), (-2, 0, 0), (0, 2, 0), (0, -2, 0), (0, 0, w), (0, 0, -w)}
    assert b.kt_lever() == sp.Rational(7, 10)  # D = d on the paper's robot


def test_ray_length_reaches_the_boundary():
    b = PRESETS["irregular"]
    q = RNG.normal(size=(3, 400)) * 0.2
    q = q[:, b.load(*q) < 1]
    for axis in range(3):
        for s in (1.0, -1.0):
            t = b.ray_length(*q, axis, s)
            p = q.copy()
            p[axis] += s * t
            np.testing.assert_allclose(b.load(*p), 1.0, rtol=1e-13)
            assert np.all(t >= 0)


def test_reference_load_is_the_worse_of_omega_and_minus_omega():
    b = PRESETS["kiwi"]
    u = RNG.normal(size=(3, 100)) * 0.2
    np.testing.assert_array_equal(b.reference_load(*u), np.maximum(b.load(*u), b.load(u[0], u[1], -u[2])))
    m = PRESETS["mecanum"]
    np.testing.assert_array_equal(m.reference_load(*u), m.load(*u))
