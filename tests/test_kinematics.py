"""omniproof.model.kinematics: eq. (1), (2), (4) symbolic and numeric forms, checked against each other."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from omniproof.model.kinematics import (
    body_to_world,
    kinematic_model,
    octahedron_vertices,
    rotation,
    so3_residuals,
    wheel_matrix,
    wheel_speeds,
)

RNG_SEED = 11


def test_eq1_rotation_is_in_so3_symbolically():
    th = sp.Symbol("theta", real=True)
    orth, det = so3_residuals(rotation(th))
    assert orth == sp.zeros(3, 3)
    assert det == 0


def test_eq1_so3_residuals_detect_a_non_rotation():
    th = sp.Symbol("theta", real=True)
    bad = rotation(th)
    bad[0, 1] = sp.sin(th)  # a reflection-like shear: not orthogonal
    orth, _ = so3_residuals(bad)
    assert orth != sp.zeros(3, 3)


def test_eq1_rotation_numeric_at_random_points():
    rng = np.random.default_rng(RNG_SEED)
    th = sp.Symbol("theta", real=True)
    f = sp.lambdify(th, rotation(th), "numpy")
    for t in rng.uniform(-10, 10, 50):
        R = np.asarray(f(t), dtype=float)
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-14)
        assert math.isclose(np.linalg.det(R), 1.0, abs_tol=1e-14)


def test_eq1_kinematic_model_matches_body_to_world():
    th, vx, vy, w = sp.symbols("theta v_x v_y omega", real=True)
    f = sp.lambdify((th, vx, vy, w), kinematic_model(th, vx, vy, w), "numpy")
    rng = np.random.default_rng(RNG_SEED)
    P = rng.normal(size=(4, 30))
    num = body_to_world(*P)
    sym = np.stack([np.asarray(f(*p), dtype=float).ravel() for p in P.T], axis=1)
    assert np.max(np.abs(num - sym)) < 1e-13


def test_eq1_body_to_world_heading():
    out = body_to_world(np.pi / 2, 1.0, 0.0, 0.3)
    assert np.allclose(out, [0.0, 1.0, 0.3], atol=1e-15)


def test_eq2_wheel_speeds_match_wheel_matrix():
    rng = np.random.default_rng(RNG_SEED)
    d = 0.7
    W = np.asarray(wheel_matrix(d), dtype=float)
    U = rng.normal(size=(3, 100))
    assert np.max(np.abs(wheel_speeds(*U, d=d) - W @ U)) < 1e-14


def test_eq2_wheel_matrix_entries():
    d = sp.Symbol("d", positive=True)
    assert wheel_matrix(d) == sp.Matrix([[1, -1, -d], [1, 1, d], [1, 1, -d], [1, -1, d]])


def test_eq2_wheel_speeds_broadcast_shape():
    out = wheel_speeds(np.zeros((2, 3)), 1.0, np.ones(3), d=0.5)
    assert out.shape == (4, 2, 3)


@pytest.mark.parametrize("d", [0.0, -0.7, math.nan, math.inf])
def test_eq2_wheel_speeds_rejects_bad_d(d):
    with pytest.raises(ValueError, match=r"d must be finite and > 0"):
        wheel_speeds(1.0, 0.0, 0.0, d=d)


@pytest.mark.parametrize(
    ("name", "kwargs"), [("vx", {"vx": math.nan}), ("vy", {"vy": math.inf}), ("omega", {"omega": []})]
)
def test_eq2_wheel_speeds_rejects_bad_inputs(name, kwargs):
    args = {"vx": 1.0, "vy": 0.0, "omega": 0.0} | kwargs
    with pytest.raises(ValueError, match=rf"^{name} must"):
        wheel_speeds(args["vx"], args["vy"], args["omega"], d=0.7)


def test_eq2_wheel_speeds_rejects_wrong_shapes():
    with pytest.raises(ValueError):
        wheel_speeds(np.zeros(2), np.zeros(3), 0.0, d=0.7)


def test_eq3_octahedron_vertices_values():
    v = octahedron_vertices(V=2.0, d=0.5)
    assert v.shape == (6, 3)
    expected = {(2, 0, 0), (-2, 0, 0), (0, 2, 0), (0, -2, 0), (0, 0, 4), (0, 0, -4)}
    assert {tuple(r) for r in v.tolist()} == expected


def test_eq3_octahedron_vertices_reach_the_wheel_limit():
    V, d = 2.0, 0.7
    v = octahedron_vertices(V=V, d=d)
    assert np.allclose(np.max(np.abs(wheel_speeds(v[:, 0], v[:, 1], v[:, 2], d=d)), axis=0), V)


@pytest.mark.parametrize(
    ("kw", "name"), [({"V": 0.0, "d": 1.0}, "V"), ({"V": 1.0, "d": -1.0}, "d"), ({"V": math.nan, "d": 1.0}, "V")]
)
def test_eq3_octahedron_vertices_rejects(kw, name):
    with pytest.raises(ValueError, match=rf"^{name} must be finite and > 0"):
        octahedron_vertices(**kw)


def test_eq2_wheel_speeds_names_the_unbroadcastable_parameters():
    with pytest.raises(ValueError, match=r"vx, vy, omega must have broadcastable shapes; got vx \(2,\), vy \(3,\)"):
        wheel_speeds(np.zeros(2), np.zeros(3), 0.0, d=0.7)


def test_eq1_body_to_world_rejects_nan():
    from omniproof.model.kinematics import body_to_world

    with pytest.raises(ValueError, match=r"theta must be finite.*got nan"):
        body_to_world(float("nan"), 0.0, 0.0, 0.0)
