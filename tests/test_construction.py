"""The sympy derivation of Sec. 3.2: M, N, P on the boundary, eq. (15) term by term, eq. (11)."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from omniproof.symbolic.construction import (
    boundary_residuals,
    compare_eq15,
    construction_points,
    derive_construction,
    eq11_check,
    eq15_symbols,
    reading_b_endpoint_load,
)


@pytest.fixture(scope="module")
def comparisons():
    return {c.term: c for c in compare_eq15(n_points=600)}


def test_boundary_points_M_N_P_solve_eq3():
    s = eq15_symbols()
    con = derive_construction(s)
    assert sp.simplify(con.radius_M - (s.V - sp.Abs(s.A_y) - s.d * sp.Abs(s.omega_B))) == 0
    assert sp.simplify(con.radius_P - (s.V - sp.Abs(s.v_x) - sp.Abs(s.v_y)) / s.d) == 0
    b = boundary_residuals(n_points=500)
    assert all(v == 0 for v in b["symbolic"].values()) and len(b["symbolic"]) == 6
    assert all(v < 1e-12 for v in b["numeric"].values())


def test_eq15_vx_vy_differ_from_the_derivation_only_when_omega_B_is_negative(comparisons):
    s = eq15_symbols()
    w = sp.Symbol("w", nonnegative=True)
    for term in ("v_x", "v_y", "k_x", "k_y"):
        c = comparisons[term]
        assert not c.identical and c.max_abs_difference > 0.1, term
        assert sp.simplify(c.difference.subs(s.omega_B, w)) == 0, term  # d[omega_B] = d|omega_B| when omega_B >= 0
        assert c.witness["omega_B"] < 0, term


def test_eq15_omega_uses_the_wrong_eta_slot(comparisons):
    s = eq15_symbols()
    c = comparisons["omega"]
    assert not c.identical and c.max_abs_difference > 0.1
    same = c.difference.subs(s.eta_2(sp.Abs(s.theta_e)), s.eta_3(sp.Abs(s.theta_e)))
    assert sp.simplify(same) == 0  # the only difference is eta_2 vs eta_3


def test_printed_k_theta_lacks_the_division_by_theta_e(comparisons):
    s = eq15_symbols()
    c = comparisons["k_theta"]
    assert not c.identical
    assert sp.simplify(c.derived * s.theta_e - c.printed) == 0


def test_reading_b_of_the_parentheses_misses_the_boundary():
    r = reading_b_endpoint_load()
    assert r["reading_a"] == pytest.approx(1.0, abs=1e-15)
    assert abs(r["reading_b"] - 1.0) > 0.1


def test_eq11_sum_is_eq9_not_the_printed_OE_and_not_eq7():
    e = eq11_check()
    assert e.diff_eq9 == sp.zeros(3, 1) and e.numeric["eq9"] < 1e-12
    assert e.diff_printed[0] == 0 and e.diff_printed[1] == 0 and e.diff_printed[2] != 0
    assert e.numeric["printed_OE"] > 1 and e.numeric["eq7"] > 1 and e.gains_in_eq7 == ()


def test_construction_points_lie_in_the_octahedron_and_M_N_P_on_its_boundary():
    p = construction_points(0.5, -0.6, 0.9, 0.3, 0.2, 0.4, V=2.0, d=0.7, kt=1.5)
    for name in "MNP":
        assert p.loads[name] == pytest.approx(1.0, abs=1e-14)
    for name in "ABCDE":
        assert p.loads[name] < 1.0
    np.testing.assert_array_equal(p.O, np.zeros(3))
    assert p.C[1] == p.B[1] and p.D[0] == p.C[0] and p.E[:2].tolist() == p.D[:2].tolist()


def test_construction_helpers_reject_bad_input():
    import pytest

    from omniproof.proofs import chain
    from omniproof.symbolic import construction

    with pytest.raises(ValueError, match="n_points must be an integer >= 1"):
        construction.compare_eq15(n_points=0)
    with pytest.raises(ValueError, match="V must be finite and > 0"):
        construction.reading_b_endpoint_load(V=0.0)
    with pytest.raises(ValueError, match="omega_B must be finite"):
        construction.reading_b_endpoint_load(omega_B=float("inf"))
    with pytest.raises(ValueError, match="n must be an integer >= 1"):
        chain.sample_load_B(0, seed=1)


def test_comparison_table_lists_each_term_with_its_difference_and_max(comparisons):
    """Notebook 05: no printed term of (15) is the derived one; the table carries each term's numbers."""
    from omniproof.symbolic.construction import Eq15Comparison

    t = Eq15Comparison(tuple(comparisons.values()))
    assert not t.any_identical
    lines = repr(t).splitlines()[1:]
    assert [ln.split()[0] for ln in lines] == ["v_x", "v_y", "omega", "k_x", "k_y", "k_theta"]
    for ln, c in zip(lines, t.terms, strict=True):
        assert ln.split()[1:] == ["False", f"{c.max_abs_difference:.3f}"]
    rows = t._repr_markdown_().splitlines()[2:]
    assert len(rows) == 6
    for row in rows:  # absolute values are \vert inside the math, so each row keeps its four cells
        assert row.count("|") == 5 and "\\left|" not in row


def test_points_table_has_coordinates_and_loads_of_the_construction():
    """DEFAULT_STATE of the Fig. 2 drawing: M, N, P on the boundary (load 1), E the input of (15)."""
    from omniproof.report.plotting.construction import DEFAULT_STATE
    from omniproof.symbolic.construction import construction_points

    pts = construction_points(**DEFAULT_STATE)
    lines = repr(pts).splitlines()
    assert [ln.split()[0] for ln in lines[1:]] == ["O", "A", "B", "M", "C", "N", "D", "P", "E"]
    for ln, (name, p) in zip(lines[1:], pts.as_dict().items(), strict=True):
        assert ln.split()[1:] == [f"{p[0]:.4f}", f"{p[1]:.4f}", f"{p[2]:.4f}", f"{pts.loads[name]:.4f}"]
    assert "| M | 1.8516 | 0.1243 | 0.0344 | 1.0000 |" in pts._repr_markdown_()


def test_construction_latex_is_one_aligned_block_of_the_six_terms():
    from omniproof.symbolic.construction import derive_construction

    tex = derive_construction().latex()
    assert tex.startswith(r"\begin{aligned}") and tex.endswith(r"\end{aligned}")
    assert tex.count("&=") == 6 and tex.count(r"\\") == 5
    assert r"k_\theta &= " in tex
