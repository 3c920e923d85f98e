"""omniproof.symbolic.lyapunov_tables and its figure: the conditions of the Sec. 3.1 argument tied to the paper's
words, and k_x = exp(-t) > 0 leaving x_e -> x_e(0)/e under law (9)."""

from __future__ import annotations

import math

import pytest

from omniproof.report.plotting.lyapunov import FIGSIZE, plot_decaying_gain
from omniproof.symbolic.lyapunov import CONDITIONS
from omniproof.symbolic.lyapunov_tables import condition_table, decaying_gain_demo


@pytest.fixture(scope="module")
def demo():
    return decaying_gain_demo(0.5, T=10.0, dt=0.01)


def test_condition_table_has_every_condition_and_what_time_varying_gains_miss():
    """Claim sec3.1-conditions: time-varying gains miss gains-bounded-with-derivatives and gains-bounded-below."""
    t = condition_table()
    assert [r.id for r in t.rows] == [c.id for c in CONDITIONS]
    assert t.missing_for_time_varying == ("gains-bounded-with-derivatives", "gains-bounded-below")
    assert t.missing_for_constant == ()
    lines = repr(t).splitlines()
    assert lines[2].split() == ["kt-constant-positive", "stated", "True", "True"]
    assert lines[-1].split() == ["gains-bounded-below", "implicit", "True", "False"]


def test_condition_markdown_quotes_the_paper_for_stated_conditions():
    md = condition_table()._repr_markdown_()
    rows = md.splitlines()[2:]
    assert len(rows) == len(CONDITIONS)
    assert sum('"' in r for r in rows) == sum(c.stated for c in CONDITIONS) == 3
    assert '"k_t is positive constants"' in md
    assert rows[-1].endswith("| True | False |") and "*implicit*" in rows[-1]


def test_decaying_gain_tends_to_x0_over_e_and_constant_gain_to_zero(demo):
    """x_e(t) = x_e(0) exp(-(1 - e^-t)) -> x_e(0)/e = 0.1839 for x_e(0) = 0.5; k_x = 1: 0.5 e^-10."""
    dec, const = demo.xe_T
    assert demo.limit == pytest.approx(0.5 / math.e)
    assert dec == pytest.approx(0.5 * math.exp(-(1 - math.exp(-10.0))), rel=1e-8)
    assert const == pytest.approx(0.5 * math.exp(-10.0), rel=1e-6)
    assert demo.lyapunov_ratio[0] == pytest.approx((dec / 0.5) ** 2)
    assert demo.lyapunov_decreasing
    text = repr(demo)
    assert "k_x = exp(-t)   0.1839    0.1353" in text and "x_e(0)/e = 0.1839" in text


def test_decaying_gain_demo_names_a_bad_start():
    with pytest.raises(ValueError, match="xe0"):
        decaying_gain_demo(-1.0)


def test_figure_draws_both_runs_and_the_limit(demo):
    fig = plot_decaying_gain(demo)
    assert tuple(fig.get_size_inches()) == FIGSIZE == (6.0, 3.5)
    (ax,) = fig.axes
    assert [ln.get_label() for ln in ax.get_lines()] == [r"$k_x = e^{-t}$", r"$k_x = 1$", r"$x_e(0)/e$"]
    assert ax.get_lines()[2].get_ydata()[0] == pytest.approx(0.5 / math.e)
    assert ax.get_xlabel() == "t [s]" and ax.get_ylabel() == r"$x_e$ [m]"
