"""The Sec. 4 set-up is stated once (omniproof.model.paper) and the numeric reference agrees with it."""

from __future__ import annotations

import numpy as np
import sympy as sp

from omniproof.model.paper import SEC4, sec4_initial_errors, sec4_reference_sympy
from omniproof.model.references import sec4_reference


def test_sec4_parameters_as_printed():
    """paper Sec. 4: V = 2 m/s, d = 0.7 m, eps = 0.01, alpha = 1, mu = 0.99, pose (-0.5, 0.2, 0)."""
    assert (SEC4.V, SEC4.d, SEC4.eps, SEC4.alpha, SEC4.mu) == (2.0, 0.7, 0.01, 1.0, 0.99)
    assert SEC4.pose0 == (-0.5, 0.2, 0.0)
    assert SEC4.kt_printed == "1.6203e-04"


def test_sec4_initial_errors_are_exact():
    """eq. (6) at t = 0: (x_e, y_e, theta_e) = (1/2, -1/5, pi/4)."""
    assert sec4_initial_errors() == (sp.Rational(1, 2), sp.Rational(-1, 5), sp.pi / 4)


def test_numeric_sec4_reference_matches_the_sympy_one():
    """references.sec4_reference() and paper.sec4_reference_sympy() are the same path (seeded times)."""
    t = sp.Symbol("t", real=True)
    exprs = sec4_reference_sympy(t)
    f = sp.lambdify(t, exprs + tuple(sp.diff(e, t) for e in exprs), "numpy")
    ts = np.random.default_rng(4).uniform(0, 120, 50)
    sym = np.array(f(ts))
    ref = sec4_reference()
    pose = np.array(ref.pose(ts))[..., 0]
    rates = np.array(ref.rates(ts))[..., 0]
    assert np.allclose(pose, sym[:3], atol=1e-13)
    assert np.allclose(rates, sym[3:], atol=1e-13)
