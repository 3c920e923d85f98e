"""Figures and tables of notebook 09: P per layout (eq. 3 generalised), the construction of Sec. 3.2 on a base."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from omniproof.model.base import PRESETS
from omniproof.report.plotting.construction import BASE_STATE, plot_construction
from omniproof.report.plotting.polytope import plot_layouts, plot_polytope, polytope_faces
from omniproof.symbolic.construction import construction_points
from omniproof.symbolic.polytope import layout_table, polytope_check


def test_faces_are_the_facet_polygons_on_their_planes():
    b = PRESETS["irregular"]
    faces = polytope_faces(b)
    assert len(faces) == len(b.facets()) == 10
    for f, poly in zip(b.facets(), faces, strict=True):
        np.testing.assert_allclose(poly @ f.normal_numeric, 1.0, rtol=1e-14)


def test_plot_layouts_draws_one_panel_per_base():
    fig = plot_layouts(PRESETS.values())
    assert len(fig.axes) == 4 and all(ax.name == "3d" for ax in fig.axes)
    assert fig.axes[1].get_title() == "kiwi: 8 vertices, 6 facets"
    plt.close(fig)
    with pytest.raises(ValueError, match=r"ax must be a 3-D Axes"):
        plot_polytope(plt.figure().add_subplot(), base=PRESETS["kiwi"])
    plt.close("all")


def test_construction_on_a_base_reaches_its_boundary_with_M_N_P():
    """On the kiwi base M, N, P are on the boundary of P (load 1) and C, D, E inside, E the law's input."""
    pts = construction_points(**BASE_STATE, base=PRESETS["kiwi"])
    for name in "MNP":
        assert pts.loads[name] == pytest.approx(1.0, abs=1e-12)
    assert all(pts.loads[n] < 1 for n in "ABCDE")
    ax, again = plot_construction(base=PRESETS["kiwi"])
    np.testing.assert_array_equal(again.E, pts.E)
    plt.close(ax.figure)
    with pytest.raises(ValueError, match=r"unknown keys \['V'\]"):
        plot_construction(base=PRESETS["kiwi"], state={"V": 2.0})


def test_layout_table_names_shapes_symmetry_and_lever():
    t = layout_table(PRESETS.values())
    assert [r[0] for r in t.rows] == ["mecanum", "kiwi", "x-drive", "irregular"]
    assert [r[5] for r in t.rows] == ["octahedron", "parallelepiped", "octahedron", "polytope"]
    assert [r[6] for r in t.rows] == ["yes", "no", "yes", "no"]
    assert t.rows[0][7] == "7/10 = 0.7000"
    assert "| kiwi | 3 | 1, 1, 1 | 8 | 6 | parallelepiped | no | 4/15 = 0.2667 |" in t.markdown()
    assert "facets n . (v_x, v_y, omega) <= 1:" in repr(polytope_check(PRESETS["kiwi"]))


def test_wheel_speed_figure_of_a_base_run_shows_its_wheels_and_limits():
    """The irregular base: five rim speeds and its two limits (1 and 0.5), each as +-V."""
    import omniproof as op
    from omniproof.report.plotting.simulation import plot_wheel_speeds

    run = op.simulate(op.sec4_reference(), (-0.5, 0.2, 0.0), base=PRESETS["irregular"], kt=1e-4, dt=0.01, T=0.5)
    fig = plot_wheel_speeds(run)
    levels = sorted({round(float(ln.get_ydata()[0]), 12) for ln in fig.axes[0].lines[5:]})
    assert len(fig.axes[0].lines) == 5 + 4 and levels == [-1.0, -0.5, 0.5, 1.0]
    plt.close(fig)
