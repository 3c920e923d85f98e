"""omniproof.symbolic.kt_roots and its figure: eq. (13) and the equation of the closed form (eq. 14) have roots
3.2 % apart on Sec. 4's data, and the gap grows with alpha."""

from __future__ import annotations

import math

import numpy as np
import pytest

from omniproof.model import gains
from omniproof.report.plotting.kt_bound import FIGSIZE, plot_kt_roots
from omniproof.symbolic.kt_roots import TABLE_ALPHAS, kt_root_gap

SEC4 = dict(d=0.7, eps=0.01, mu=0.99)
E0 = (0.5, -0.2, math.pi / 4)


@pytest.fixture(scope="module")
def gap():
    return kt_root_gap()


def test_roots_are_sec4_values(gap):
    """Paper Sec. 4: k_t = 1.6203e-04 (closed form); README: the root of (13) is 1.57017e-04."""
    assert f"{gap.root14:.4e}" == "1.6203e-04"
    assert f"{gap.root13:.5e}" == "1.57017e-04"
    assert gap.relative_gap == pytest.approx((1.62033e-4 - 1.57017e-4) / 1.57017e-4, rel=1e-3)
    assert f"{100 * gap.relative_gap:.2f}" == "3.19"


def test_each_residual_changes_sign_at_its_own_root(gap):
    assert gap.ks[0] < gap.root13 < gap.root14 < gap.ks[-1]
    for res, root in ((gap.residual13, gap.root13), (gap.residual14, gap.root14)):
        assert np.all(np.diff(res) > 0)  # both residuals increase with k_t
        assert np.all(res[gap.ks < root] < 0) and np.all(res[gap.ks > root] > 0)
    # at the closed form's root, (13) is not satisfied (notebook 04: residual 1.5943e-04)
    r = gains.eq13_residual(gap.root14, *E0, alpha=1.0, **SEC4)
    assert f"{r:.4e}" == "1.5943e-04"


def test_gap_closes_as_alpha_goes_to_zero_and_grows_with_alpha(gap):
    g = gap.relative_gaps
    assert np.all(np.diff(g) > 0) and g[0] < 1e-3 and g[-1] > 1.0
    i = int(np.argmin(np.abs(gap.alphas - 1.0)))
    assert g[i] == pytest.approx(gap.relative_gap, rel=1e-9)


def test_table_rows_are_the_roots_at_each_alpha(gap):
    rows = gap.table_rows()
    assert [r[0] for r in rows] == list(TABLE_ALPHAS)
    for a, k13, k14, pct in rows:
        assert k13 == gains.kt_from_bound(*E0, alpha=a, **SEC4)
        assert k14 == gains.kt_closed_form(*E0, alpha=a, **SEC4)
        assert pct == pytest.approx(100 * (k14 - k13) / k13)
    md = gap._repr_markdown_()
    assert "| **1** | **1.57017e-04** | **1.62033e-04** | **3.19 %** |" in md
    assert "| 10 | 1.24041e-04 | 1.61275e-04 | 30.02 % |" in md
    assert "gap 3.19 %" in repr(gap)


def test_bad_grid_arguments_are_named():
    with pytest.raises(ValueError, match="margin"):
        kt_root_gap(margin=1.5)
    with pytest.raises(ValueError, match="alphas"):
        kt_root_gap(alphas=[1.0, -2.0])


def test_figure_shows_both_residuals_on_a_linear_axis_and_the_gap_against_alpha(gap):
    fig = plot_kt_roots(gap)
    assert tuple(fig.get_size_inches()) == FIGSIZE == (11.0, 3.8)
    ax1, ax2 = fig.axes
    assert ax1.get_xscale() == "linear" and ax2.get_xscale() == "log" and ax2.get_yscale() == "log"
    labels = [ln.get_label() for ln in ax1.get_lines() if not ln.get_label().startswith("_")]
    assert len(labels) == 2 and labels[0].startswith("(13)") and labels[1].startswith("closed form")
    assert len(ax1.get_lines()) == 5  # two residuals, the zero line, one vertical line per root
    assert "3.2 % apart" in ax1.get_title() and "different roots" in fig.texts[0].get_text()
    assert ax1.get_xlabel() == r"$k_t$ [$10^{-4}$]" and ax2.get_xlabel() == r"$\alpha$"
    assert len(ax1.patches) == 1  # the shaded gap between the roots
