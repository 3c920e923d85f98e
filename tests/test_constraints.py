"""omniproof.model.constraints (eq. 3, 5) and omniproof.report.plotting.octahedron (Fig. 2)."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest

from omniproof.model.constraints import ReferenceCheck, check_reference, octahedron_load, require_reference
from omniproof.model.kinematics import octahedron_vertices, wheel_speeds
from omniproof.report.plotting.octahedron import FIGSIZE, octahedron_faces, plot_octahedron

RNG_SEED = 12


def test_eq3_load_equals_max_wheel_speed_over_V():
    rng = np.random.default_rng(RNG_SEED)
    V, d = 2.0, 0.7
    U = rng.normal(size=(3, 500))
    load = octahedron_load(*U, V=V, d=d)
    assert np.max(np.abs(load - np.max(np.abs(wheel_speeds(*U, d=d)), axis=0) / V)) < 1e-14


def test_eq3_load_known_value():
    assert octahedron_load(1.0, -0.5, 1.0, V=2.0, d=0.5) == pytest.approx((1.0 + 0.5 + 0.5) / 2.0)


@pytest.mark.parametrize(
    ("kw", "name"), [({"V": 0.0}, "V"), ({"V": -2.0}, "V"), ({"d": 0.0}, "d"), ({"d": math.inf}, "d")]
)
def test_eq3_load_rejects_bad_parameters(kw, name):
    args = {"V": 2.0, "d": 0.7} | kw
    with pytest.raises(ValueError, match=rf"^{name} must be finite and > 0"):
        octahedron_load(0.0, 0.0, 0.0, **args)


@pytest.mark.parametrize("bad", [math.nan, math.inf, []])
def test_eq3_load_rejects_bad_inputs(bad):
    with pytest.raises(ValueError, match=r"^vy must"):
        octahedron_load(0.0, bad, 0.0, V=2.0, d=0.7)


def test_eq5_check_reference_reports_worst_sample():
    t = np.linspace(0, 1, 11)
    vxr = np.where(t == 0.5, 1.99, 0.1)
    res = check_reference(vxr, 0.0 * t, 0.0 * t, V=2.0, d=0.7, eps=0.01, t=t)
    assert isinstance(res, ReferenceCheck)
    assert not res.ok and res.n_failing == 1 and res.worst_time == pytest.approx(0.5)
    assert res.excess == pytest.approx(1.99 / 2 - 0.99)
    assert "t = 0.5" in res.message()


def test_eq5_check_reference_callable_and_ok():
    res = check_reference(
        lambda t: (0.1 * np.sin(t), 0.1 * np.cos(t), 0.0 * t), V=2.0, d=0.7, eps=0.01, t=np.linspace(0, 10, 101)
    )
    assert res.ok and res.max_load <= res.bound and "holds" in res.message()


def test_eq5_require_reference_raises_with_time_and_margin():
    with pytest.raises(ValueError, match=r"t = 0\.5.*1 - eps"):
        require_reference(np.array([0.0, 2.5]), np.zeros(2), np.zeros(2), V=2.0, d=0.7, eps=0.1, t=np.array([0.0, 0.5]))


@pytest.mark.parametrize("eps", [0.0, 1.0, -0.1, math.nan])
def test_eq5_check_reference_rejects_bad_eps(eps):
    with pytest.raises(ValueError, match=r"eps must satisfy 0 < eps < 1"):
        check_reference(0.0, 0.0, 0.0, V=2.0, d=0.7, eps=eps)


def test_eq5_check_reference_callable_needs_t():
    with pytest.raises(ValueError, match=r"t must be given"):
        check_reference(lambda t: (t, t, t), V=2.0, d=0.7, eps=0.1)


def test_fig2_octahedron_faces_lie_on_the_boundary():
    V, d = 2.0, 0.7
    faces = octahedron_faces(V=V, d=d)
    assert faces.shape == (8, 3, 3)
    rng = np.random.default_rng(RNG_SEED)
    w = rng.dirichlet(np.ones(3), size=(8, 20))  # random points of each face
    pts = np.einsum("fnk,fkc->fnc", w, faces).reshape(-1, 3)
    assert np.allclose(octahedron_load(pts[:, 0], pts[:, 1], pts[:, 2], V=V, d=d), 1.0, atol=1e-14)
    assert {tuple(r) for r in faces.reshape(-1, 3).tolist()} == {
        tuple(r) for r in octahedron_vertices(V=V, d=d).tolist()
    }


def test_fig2_plot_octahedron_creates_labelled_figure():
    ax = plot_octahedron(V=2.0, d=0.7)
    try:
        assert ax.name == "3d"
        assert tuple(ax.figure.get_size_inches()) == FIGSIZE
        assert ax.get_xlabel() == r"$v_x$" and ax.get_ylabel() == r"$v_y$" and ax.get_zlabel() == r"$\omega$"
        assert ax.get_zlim() == pytest.approx((-2.0 / 0.7, 2.0 / 0.7))
        assert len(ax.collections) >= 1
    finally:
        plt.close(ax.figure)


def test_fig2_plot_octahedron_reuses_given_axes():
    fig = plt.figure(figsize=(3, 3))
    ax = fig.add_subplot(projection="3d")
    try:
        out = plot_octahedron(ax, V=1.0, d=1.0, show_vertices=False, label_vertices=False, title=None)
        assert out is ax and len(fig.axes) == 1 and len(ax.texts) == 0
    finally:
        plt.close(fig)


def test_fig2_plot_octahedron_rejects_bad_input():
    with pytest.raises(ValueError, match=r"^V must be finite and > 0"):
        plot_octahedron(V=0.0, d=0.7)
    with pytest.raises(ValueError, match=r"face_alpha must satisfy 0 < face_alpha < 1"):
        plot_octahedron(V=1.0, d=0.7, face_alpha=1.5)
    fig, ax2d = plt.subplots()
    try:
        with pytest.raises(ValueError, match=r"ax must be a 3-D Axes"):
            plot_octahedron(ax2d, V=1.0, d=0.7)
    finally:
        plt.close(fig)
