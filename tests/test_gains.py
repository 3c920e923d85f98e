"""omniproof.model.gains, omniproof.symbolic.kt_bound, omniproof.proofs.kt_bound: eq. (10), (13), (14), Sec. 4's k_t."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from omniproof.model import gains
from omniproof.proofs import kt_bound as kt_proofs
from omniproof.symbolic import kt_bound

SEC4 = dict(kt_bound.SEC4_PARAMS)
SEC4_ERR = (0.5, -0.2, math.pi / 4)
FUNCS = (gains.kt_closed_form, gains.kt_from_bound, gains.kt_alpha_inside)


def _points(n: int = 60, seed: int = 7) -> np.ndarray:
    return kt_bound.random_kt_points(n, seed)


def test_sec4_kt_closed_form_value():
    """paper Sec. 4: k_t = 1.6203e-04 (closed form at x_e0 = 0.5, y_e0 = -0.2, theta_e0 = pi/4)."""
    k = gains.kt_closed_form(*SEC4_ERR, **SEC4)
    assert f"{k:.4e}" == "1.6203e-04"
    assert k == pytest.approx(1.62033e-04, rel=5e-6)


def test_sec4_kt_eq13_as_printed_differs():
    """paper Sec. 4: k_t = 1.6203e-04, but eq. (13) as printed gives 1.57017e-04."""
    k = gains.kt_from_bound(*SEC4_ERR, **SEC4)
    assert k == pytest.approx(1.57017e-04, rel=5e-6)
    assert f"{k:.4e}" != "1.6203e-04"


def test_sec4_initial_errors_by_eq6():
    xe, ye, te = kt_bound.sec4_initial_errors()
    assert (xe, ye) == (sp.Rational(1, 2), sp.Rational(-1, 5))
    assert sp.simplify(te - sp.pi / 4) == 0
    # numpy route of eq. (6) (omniproof.model.error_model) at the Sec. 4 reference at t = 0
    error_model = pytest.importorskip("omniproof.model.error_model")
    t = 0.0
    ref = (
        0.75 * math.sin(2 * math.pi * t / 45),
        math.sin(4 * math.pi * t / 45),
        math.pi * math.cos(math.pi * t / 16) / 4,
    )
    e = error_model.tracking_errors(-0.5, 0.2, 0.0, *ref)
    assert (float(e.x_e), float(e.y_e), float(e.theta_e)) == pytest.approx((float(xe), float(ye), float(te)), abs=1e-15)


def test_eq13_kt_from_bound_solves_eq13():
    for x, y, t, d, e, a, m in _points():
        kw = {"d": d, "eps": e, "alpha": a, "mu": m}
        k = gains.kt_from_bound(x, y, t, **kw)
        assert abs(gains.eq13_residual(k, x, y, t, **kw)) < 1e-12 * m * e * 10
        assert 0 < k < m * e / a


def test_eq13_zero_initial_errors_root_is_mu_eps_over_alpha():
    k = gains.kt_from_bound(0.0, 0.0, 0.0, d=0.7, eps=0.01, alpha=2.0, mu=0.5)
    assert k == pytest.approx(0.5 * 0.01 / 2.0, rel=1e-14)


def test_eq13_residual_is_increasing_in_kt():
    """eq. (13): k (2 d sqrt(V(0)) + alpha) is increasing in k (uniqueness of the root)."""
    ks = np.geomspace(1e-8, 1.0, 200)
    r = [gains.eq13_residual(k, *SEC4_ERR, **SEC4) for k in ks]
    assert np.all(np.diff(r) > 0)


def test_eq14_alpha_inside_equals_closed_form():
    for x, y, t, d, e, a, m in _points(seed=8):
        kw = {"d": d, "eps": e, "alpha": a, "mu": m}
        k = gains.kt_closed_form(x, y, t, **kw)
        assert gains.kt_alpha_inside(x, y, t, **kw) == pytest.approx(k, rel=1e-12)
        assert abs(gains.alpha_inside_residual(k, x, y, t, **kw)) < 1e-11 * m * e
        # the guarantee used by the chain's step 5
        V0 = float(gains.lyapunov(x, y, t, kt=k))
        assert 2 * d * k * math.sqrt(V0) < m * e


def test_eq14_closed_form_does_not_solve_eq13():
    k = gains.kt_closed_form(*SEC4_ERR, **SEC4)
    assert gains.eq13_residual(k, *SEC4_ERR, **SEC4) == pytest.approx(1.5943e-4, rel=1e-3)


def test_eq14_closed_form_equals_printed_naive_formula():
    """The cancellation-free evaluation equals the formula exactly as printed after (13)."""
    for x, y, t, d, e, a, m in _points(seed=9):
        A = x * x + y * y + 2 * a
        naive = (-(t**2) * d + math.sqrt(t**4 * d * d + 2 * A * m * m * e * e)) / (2 * A * d)
        assert gains.kt_closed_form(x, y, t, d=d, eps=e, alpha=a, mu=m) == pytest.approx(naive, rel=1e-9)


def test_lyapunov_eq10():
    assert float(gains.lyapunov(0.5, -0.2, 1.0, kt=0.5)) == pytest.approx(0.5 * (0.25 + 0.04 + 2.0))
    with pytest.raises(ValueError, match="kt"):
        gains.lyapunov(0.0, 0.0, 0.0, kt=0.0)


BAD = [
    ("d", 0.0, "0 < d"),
    ("d", -1.0, "0 < d"),
    ("eps", 0.0, "0 < eps < 1"),
    ("eps", 1.0, "0 < eps < 1"),
    ("alpha", 0.0, "0 < alpha"),
    ("alpha", -2.0, "0 < alpha"),
    ("mu", 1.0, "0 < mu < 1"),
    ("mu", 0.0, "0 < mu < 1"),
    ("mu", float("nan"), "0 < mu < 1"),
    ("d", float("inf"), "0 < d"),
]


@pytest.mark.parametrize("fn", FUNCS, ids=lambda f: f.__name__)
@pytest.mark.parametrize(("name", "value", "allowed"), BAD)
def test_validation_names_parameter_value_range(fn, name, value, allowed):
    kw = dict(SEC4)
    kw[name] = value
    with pytest.raises(ValueError) as info:
        fn(*SEC4_ERR, **kw)
    msg = str(info.value)
    assert name in msg and allowed in msg and repr(value) in msg


@pytest.mark.parametrize("fn", FUNCS, ids=lambda f: f.__name__)
@pytest.mark.parametrize("pos", [0, 1, 2])
@pytest.mark.parametrize("value", [float("nan"), float("inf"), "abc"])
def test_validation_initial_errors(fn, pos, value):
    args = list(SEC4_ERR)
    args[pos] = value
    name = ("xe0", "ye0", "theta_e0")[pos]
    with pytest.raises(ValueError) as info:
        fn(*args, **SEC4)
    assert name in str(info.value) and repr(value) in str(info.value)


def test_residual_validates_kt():
    with pytest.raises(ValueError, match="kt must be finite and > 0"):
        gains.eq13_residual(-1.0, *SEC4_ERR, **SEC4)


# --- symbolic identities of omniproof.symbolic.kt_bound, also evaluated at seeded random points -------------------


def test_derivation_symbolic_flags():
    der = kt_bound.derive_kt()
    assert der.quadratic13_ok and der.root13_ok and der.g_at_bound_ok and der.f_derivative_positive
    assert der.quadratic14_ok and der.closed_form_solves_alpha_inside
    assert not der.closed_form_solves_eq13_symbolically


def _lam(expr):
    S = kt_bound.kt_symbols()
    return sp.lambdify((S.xe0, S.ye0, S.theta_e0, S.d, S.eps, S.alpha, S.mu, S.k), expr, "math")


def test_derivation_numerically_at_random_points():
    S = kt_bound.kt_symbols()
    der = kt_bound.derive_kt()
    V0 = kt_bound.lyapunov0(S)
    me = S.mu * S.eps
    q13, root13, cf, q14 = (_lam(e) for e in (der.quadratic13, der.root13, der.closed_form, der.quadratic14))
    sq13 = _lam(4 * S.d**2 * S.k**2 * V0 - (me - S.alpha * S.k) ** 2)
    sq14 = _lam(4 * S.d**2 * S.k**2 * (V0 + S.alpha) - me**2)
    rng = np.random.default_rng(11)
    for x, y, t, d, e, a, m in _points(seed=10):
        k = float(rng.uniform(1e-4, 1.0))
        args = (x, y, t, d, e, a, m)
        assert q13(*args, k) == pytest.approx(sq13(*args, k), rel=1e-9, abs=1e-12)
        assert q14(*args, k) == pytest.approx(sq14(*args, k), rel=1e-9, abs=1e-12)
        kw = {"d": d, "eps": e, "alpha": a, "mu": m}
        assert root13(*args, 1.0) == pytest.approx(gains.kt_from_bound(x, y, t, **kw), rel=1e-9)
        assert cf(*args, 1.0) == pytest.approx(gains.kt_closed_form(x, y, t, **kw), rel=1e-9)


def test_eq13_uniqueness_lemmas_proved():
    res = kt_proofs.eq13_uniqueness_proofs()
    assert [r.status for r in res] == ["proved"] * 5


def test_alpha_inside_guarantee_proved():
    assert kt_proofs.alpha_inside_guarantee_proof().proved


def test_sec4_kt_both_numbers():
    s4 = kt_bound.sec4_kt()
    assert s4.closed_form_matches and not s4.eq13_matches
    assert s4.closed_form == pytest.approx(s4.closed_form_numpy, rel=1e-13)
    assert s4.eq13_root == pytest.approx(s4.eq13_root_numpy, rel=1e-13)
    assert s4.margin_closed_form > 0 and s4.margin_eq13 > 0
    assert abs(s4.alpha_inside_residual_of_closed_form) < 1e-20


def test_round_sig():
    assert kt_bound.round_sig(1.6203296e-4, 5) == 1.6203e-4
    assert kt_bound.round_sig(1.5701676e-4, 5) == 1.5702e-4


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: gains.lyapunov([1.0, float("nan")], 0.0, 0.0, kt=1.0), "xe must be finite"),
        (lambda: gains.lyapunov([], 0.0, 0.0, kt=1.0), "xe must not be empty"),
        (lambda: gains.lyapunov(0.0, "a", 0.0, kt=1.0), "ye must be an array of real numbers"),
        (lambda: kt_bound.round_sig(1.0, 0), "sig must be an integer >= 1"),
        (
            lambda: kt_bound.random_kt_points(0, seed=1),
            "n must be an integer >= 1",
        ),
    ],
)
def test_public_helpers_reject_bad_input(call, needle):
    with pytest.raises(ValueError, match=needle):
        call()


def test_identity_helper_needs_both_halves():
    import sympy as sp

    from omniproof.symbolic.identity import identity_holds, numeric_zero

    x = sp.Symbol("x", real=True)
    assert identity_holds(sp.sin(x) ** 2 + sp.cos(x) ** 2, sp.Integer(1), seed=3)
    assert not identity_holds(sp.sin(x) ** 2, sp.Integer(1), seed=3)
    assert not numeric_zero(sp.sin(x) - x, seed=3)
    with pytest.raises(ValueError, match="n must be an integer >= 1"):
        numeric_zero(x, seed=3, n=0)
