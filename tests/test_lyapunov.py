"""omniproof.symbolic.lyapunov: eq. (10) under the law (9), the decay bound, and the conditions of Sec. 3.1."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from omniproof.model.error_model import error_symbols, printed_error_dynamics
from omniproof.model.gains import lyapunov
from omniproof.symbolic.lyapunov import (
    CONDITIONS,
    check_conditions,
    decay_bound,
    derive_vddot,
    derive_vdot,
    derive_vdot_time_varying_kt,
    gain_symbols,
    law_eq9,
    lyapunov_expr,
    simulate_eq9,
    sinc_bound_certificate,
    vdot_numeric,
)

RNG_SEED = 10


def _points(rng, n):
    p = rng.uniform(-2, 2, size=(6, n))
    p[2, :3] = 0.0  # theta_e = 0 (sinc branch)
    return p


def test_eq10_lyapunov_expr_matches_numeric_lyapunov():
    s, g = error_symbols(), gain_symbols()
    f = sp.lambdify((s.x_e, s.y_e, s.theta_e, g.k_t), lyapunov_expr(s.x_e, s.y_e, s.theta_e, g.k_t), "numpy")
    rng = np.random.default_rng(RNG_SEED)
    P = rng.uniform(-2, 2, size=(3, 50))
    assert np.allclose(f(*P, 0.3), lyapunov(*P, kt=0.3), rtol=1e-14)


def test_eq10_vdot_under_eq9_matches_printed():
    der = derive_vdot()
    assert der.holds and der.difference == 0


def test_eq10_vdot_numeric_matches_printed_at_random_points():
    rng = np.random.default_rng(RNG_SEED)
    p = _points(rng, 300)
    kx, ky, kth, kt = 0.7, 1.9, 0.4, 0.05
    num = vdot_numeric(*p, kx=kx, ky=ky, k_theta=kth, kt=kt)
    assert np.max(np.abs(num - (-kx * p[0] ** 2 - ky * p[1] ** 2 - kth / kt * p[2] ** 2))) < 1e-10


def test_eq10_derivation_detects_a_wrong_law():
    # flipping the sign of the k_t term in (9) must leave a nonzero remainder
    s, g = error_symbols(), gain_symbols()
    u = law_eq9(s, g)
    u[2] = u[2] - 2 * g.k_t * (s.v_xr * s.y_e - s.v_yr * s.x_e) * sp.sin(s.theta_e) / s.theta_e
    f = printed_error_dynamics(s).subs({s.v_x: u[0], s.v_y: u[1], s.omega: u[2]})
    V = lyapunov_expr(s.x_e, s.y_e, s.theta_e, g.k_t)
    vdot = sum(V.diff(v) * fi for v, fi in zip((s.x_e, s.y_e, s.theta_e), f, strict=True))
    assert sp.simplify(vdot - derive_vdot().printed) != 0


def test_eq10_time_varying_kt_extra_term():
    tv = derive_vdot_time_varying_kt()
    assert tv.extra_matches
    assert sp.simplify(tv.extra) != 0


def test_eq10_time_varying_kt_extra_term_numeric():
    # central difference of V(e(t), k_t(t)) along the loop vs printed Vdot + the derived extra term
    from omniproof.model.controller import control_eq9
    from omniproof.model.error_model import error_dynamics

    rng = np.random.default_rng(RNG_SEED)
    xe, ye, te, vxr, vyr, wr = rng.uniform(-1, 1, 6)
    kx, ky, kth = 0.8, 1.1, 0.6
    t0, h = 0.3, 1e-5

    def kt(t):
        return 0.5 + 0.2 * math.sin(t)

    u = control_eq9(xe, ye, te, vxr, vyr, wr, kx=kx, ky=ky, k_theta=kth, kt=kt(t0))
    f = error_dynamics(xe, ye, te, vxr, vyr, wr, u.vx, u.vy, u.omega)
    e = np.array([xe, ye, te])
    fv = np.array([float(f.xe_dot), float(f.ye_dot), float(f.theta_e_dot)])
    vp = lyapunov(*(e + h * fv), kt=kt(t0 + h))
    vm = lyapunov(*(e - h * fv), kt=kt(t0 - h))
    fd = float(vp - vm) / (2 * h)
    tv = derive_vdot_time_varying_kt()
    s = error_symbols()
    kt_f = next(iter(tv.extra.atoms(sp.Derivative))).expr
    extra = tv.extra.subs(kt_f.diff(next(iter(kt_f.free_symbols))), 0.2 * math.cos(t0)).subs(kt_f, kt(t0))
    extra = float(extra.subs(s.theta_e, te))
    printed = -kx * xe**2 - ky * ye**2 - kth / kt(t0) * te**2
    assert abs(extra) > 1e-3  # the extra term is really there
    assert fd == pytest.approx(printed + extra, abs=1e-8)
    assert abs(fd - printed) > 1e-3


def test_sec31_decay_bound_holds():
    b = decay_bound()
    assert b.holds and b.identity_difference == 0 and b.coefficients_nonnegative


def test_sec31_decay_bound_numeric_at_random_points():
    rng = np.random.default_rng(RNG_SEED + 2)
    for _ in range(5):
        p = _points(rng, 200)
        kx, ky, kth, kt = rng.uniform(0.05, 3.0, 4)
        m = min(kx, ky, kth)
        vd = vdot_numeric(*p, kx=kx, ky=ky, k_theta=kth, kt=kt)
        assert np.all(vd + 2 * m * lyapunov(p[0], p[1], p[2], kt=kt) <= 1e-12)


def test_sec31_decay_bound_fails_for_a_too_large_rate():
    # the bound is sharp: with rate 2 (m + 0.1) it fails on the axis of the smallest gain
    kx, ky, kth, kt = 0.5, 1.0, 2.0, 1.0
    vd = vdot_numeric(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, kx=kx, ky=ky, k_theta=kth, kt=kt)
    assert float(vd + 2 * (kx + 0.1) * lyapunov(1.0, 0.0, 0.0, kt=kt)) > 0


def test_sec31_vddot_dependencies():
    dep = set(derive_vddot().depends_on)
    assert {"v_xr", "v_yr", "omega_r", "dk_x/dt", "dk_y/dt", "dk_theta/dt"} <= dep
    assert not any(n.startswith("dv_") or n == "domega_r/dt" for n in dep)


def test_sec31_sinc_certificate():
    c = sinc_bound_certificate()
    assert c.holds and c.limit_at_0 == 1


def test_sec31_conditions_record_quotes_only_when_stated():
    ids = [c.id for c in CONDITIONS]
    assert len(ids) == len(set(ids))
    for c in CONDITIONS:
        assert bool(c.quote) == c.stated
    assert {c.id for c in CONDITIONS if not c.stated} >= {"gains-bounded-below", "V-positive-definite"}


def test_sec31_conditions_constant_vs_time_varying():
    checks = {c.id: c for c in check_conditions()}
    assert set(checks) == {c.id for c in CONDITIONS}
    assert all(c.constant_gains for c in checks.values())
    assert not checks["gains-bounded-below"].time_varying_gains
    assert not checks["gains-bounded-with-derivatives"].time_varying_gains
    assert checks["V-positive-definite"].constant_gains


def test_vdot_numeric_rejects_bad_inputs():
    with pytest.raises(ValueError, match=r"^xe must be finite"):
        vdot_numeric(math.nan, 0, 0, 0, 0, 0, kx=1, ky=1, k_theta=1, kt=1)
    with pytest.raises(ValueError, match=r"^kt must be finite and > 0"):
        vdot_numeric(0, 0, 0, 0, 0, 0, kx=1, ky=1, k_theta=1, kt=0.0)


def test_simulate_eq9_constant_gains_obey_the_decay_bound():
    kx, ky, kth, kt = 0.8, 0.5, 1.5, 0.2
    traj = simulate_eq9(
        np.array([0.5]),
        -0.2,
        math.pi / 4,
        kx=kx,
        ky=ky,
        k_theta=kth,
        kt=kt,
        vxr=0.3,
        vyr=lambda t: 0.2 * math.sin(t),
        wr=0.1,
        t_end=5.0,
        dt=0.01,
    )
    V = lyapunov(traj.x_e[:, 0], traj.y_e[:, 0], traj.theta_e[:, 0], kt=kt)
    m = min(kx, ky, kth)
    assert np.all(V <= V[0] * np.exp(-2 * m * traj.t) * (1 + 1e-8))
    assert V[-1] < 1e-2 * V[0]


def test_simulate_eq9_time_varying_gain_counterexample():
    traj = simulate_eq9(
        np.array([0.5, -1.0]), 0.0, 0.0, kx=lambda t: math.exp(-t), ky=1.0, k_theta=1.0, kt=1.0, t_end=10.0, dt=0.01
    )
    exact = np.array([0.5, -1.0]) * math.exp(-(1 - math.exp(-10.0)))
    assert np.allclose(traj.x_e[-1], exact, rtol=1e-9)


def test_simulate_eq9_rejects_bad_kt():
    with pytest.raises(ValueError, match=r"^kt must be finite and > 0"):
        simulate_eq9(0.1, 0.0, 0.0, kx=1.0, ky=1.0, k_theta=1.0, kt=-1.0, t_end=1.0, dt=0.1)
