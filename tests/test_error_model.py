"""omniproof.model.error_model: eq. (6), (7) symbolic derivation, numeric helpers, RK4 integration."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import sympy as sp

from omniproof.model.error_model import (
    ErrorRates,
    TrackingErrors,
    derive_error_dynamics,
    eq6_matrix,
    error_dynamics,
    error_symbols,
    integrate_errors,
    printed_error_dynamics,
    tracking_errors,
)
from omniproof.model.kinematics import body_to_world, rotation

RNG_SEED = 7


def test_eq6_matrix_is_rotation_transpose():
    th = sp.Symbol("theta", real=True)
    assert sp.simplify(eq6_matrix(th) - rotation(th).T) == sp.zeros(3, 3)


def test_eq6_tracking_errors_sec4_initial_values():
    # Sec. 4: reference (0, 0, pi/4) at t = 0, robot (-0.5, 0.2, 0)
    e = tracking_errors(-0.5, 0.2, 0.0, 0.0, 0.0, math.pi / 4)
    assert isinstance(e, TrackingErrors)
    assert (float(e.x_e), float(e.y_e), float(e.theta_e)) == pytest.approx((0.5, -0.2, math.pi / 4))


def test_eq6_tracking_errors_match_formula_at_random_points():
    rng = np.random.default_rng(RNG_SEED)
    P = rng.uniform(-3, 3, size=(6, 200))
    e = tracking_errors(*P)
    x, y, th, xr, yr, thr = P
    assert np.allclose(e.x_e, np.cos(th) * (xr - x) + np.sin(th) * (yr - y), atol=1e-14)
    assert np.allclose(e.y_e, -np.sin(th) * (xr - x) + np.cos(th) * (yr - y), atol=1e-14)
    assert np.allclose(e.theta_e, thr - th, atol=1e-14)
    assert np.allclose(np.hypot(e.x_e, e.y_e), np.hypot(xr - x, yr - y), atol=1e-13)


def test_eq6_tracking_errors_broadcast():
    e = tracking_errors(np.zeros((2, 1)), 0.0, 0.0, np.arange(3.0), 0.0, 0.0)
    assert e.x_e.shape == (2, 3) and np.allclose(e.x_e[1], [0.0, 1.0, 2.0])


def test_eq6_result_is_frozen():
    e = tracking_errors(0, 0, 0, 1, 0, 0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        e.x_e = 0.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"x": math.nan}, r"^x must be finite"),
        ({"theta_r": math.inf}, r"^theta_r must be finite"),
        ({"y_r": []}, r"^y_r must not be empty"),
        ({"x": np.zeros(2), "y": np.zeros(3)}, r"must have broadcastable shapes; got x\(2,\), y\(3,\)"),
        ({"theta": "north"}, r"^theta must be an array of real numbers"),
    ],
)
def test_eq6_tracking_errors_rejects_bad_inputs(kwargs, pattern):
    args = {"x": 0.0, "y": 0.0, "theta": 0.0, "x_r": 1.0, "y_r": 0.0, "theta_r": 0.0} | kwargs
    with pytest.raises(ValueError, match=pattern):
        tracking_errors(**args)


def test_eq7_derivation_matches_printed():
    der = derive_error_dynamics()
    assert der.holds
    assert der.difference == sp.zeros(3, 1)
    assert der.printed == printed_error_dynamics(der.symbols)


def test_eq7_derivation_detects_a_wrong_printed_form():
    der = derive_error_dynamics()
    s = der.symbols
    wrong = der.printed.copy()
    wrong[0] = wrong[0] - s.omega * s.y_e + s.omega_r * s.y_e  # omega_r instead of omega: a plausible misprint
    diff = (der.derived - wrong).applyfunc(sp.simplify)
    assert diff[0] != 0


def test_eq7_derived_pose_form_numeric_at_random_points():
    der = derive_error_dynamics()
    s = der.symbols
    args = (s.x, s.y, s.theta, s.x_r, s.y_r, s.theta_r, s.v_x, s.v_y, s.omega, s.v_xr, s.v_yr, s.omega_r)
    f = sp.lambdify(args, der.derived_pose, "numpy")
    rng = np.random.default_rng(RNG_SEED)
    P = rng.uniform(-2, 2, size=(12, 100))
    e = tracking_errors(*P[:6])
    r = error_dynamics(e.x_e, e.y_e, e.theta_e, P[9], P[10], P[11], P[6], P[7], P[8])
    assert (
        np.max(np.abs(np.asarray(f(*P), dtype=float).reshape(3, -1) - np.stack([r.xe_dot, r.ye_dot, r.theta_e_dot])))
        < 1e-12
    )


def test_eq7_error_dynamics_matches_finite_difference():
    rng = np.random.default_rng(RNG_SEED + 1)
    P = rng.uniform(-2, 2, size=(12, 100))
    h = 1e-5
    rob = body_to_world(P[2], P[6], P[7], P[8])
    ref = body_to_world(P[5], P[9], P[10], P[11])
    ep = tracking_errors(*(P[:3] + h * rob), *(P[3:6] + h * ref))
    em = tracking_errors(*(P[:3] - h * rob), *(P[3:6] - h * ref))
    e = tracking_errors(*P[:6])
    r = error_dynamics(e.x_e, e.y_e, e.theta_e, P[9], P[10], P[11], P[6], P[7], P[8])
    assert isinstance(r, ErrorRates)
    assert np.allclose((ep.x_e - em.x_e) / (2 * h), r.xe_dot, atol=1e-7)
    assert np.allclose((ep.y_e - em.y_e) / (2 * h), r.ye_dot, atol=1e-7)
    assert np.allclose((ep.theta_e - em.theta_e) / (2 * h), r.theta_e_dot, atol=1e-7)


def test_eq7_error_dynamics_rejects_bad_inputs():
    with pytest.raises(ValueError, match=r"^omega must be finite"):
        error_dynamics(0, 0, 0, 0, 0, 0, 0, 0, math.nan)
    with pytest.raises(ValueError, match=r"must have broadcastable shapes"):
        error_dynamics(np.zeros(2), 0, 0, 0, 0, 0, np.zeros(3), 0, 0)
    with pytest.raises(ValueError, match=r"^vxr must not be empty"):
        error_dynamics(0, 0, 0, [], 0, 0, 0, 0, 0)


def test_eq7_integrate_errors_rk4_exact_decay():
    # law v_x = k x_e, stationary reference, y_e = theta_e = 0: x_e(t) = x_e(0) exp(-k t)
    k = 1.3

    def law(t, xe, ye, te):
        z = np.zeros_like(xe)
        return z, z, z, k * xe, z, z

    traj = integrate_errors(law, np.array([0.5, -1.0]), 0.0, 0.0, t_end=2.0, dt=0.01)
    assert traj.t[0] == 0.0 and traj.t[-1] == pytest.approx(2.0)
    assert traj.x_e.shape == (201, 2)
    assert np.allclose(traj.x_e[-1], np.array([0.5, -1.0]) * math.exp(-k * 2.0), rtol=1e-9)
    assert np.all(traj.y_e == 0.0) and np.all(traj.theta_e == 0.0)


def test_eq7_integrate_errors_hits_t_end_exactly():
    def law(t, xe, ye, te):
        z = np.zeros_like(xe)
        return z, z, 1.0 + z, z, z, z  # thetadot_e = omega_r = 1

    traj = integrate_errors(law, 0.0, 0.0, 0.0, t_end=1.0, dt=0.3)
    assert traj.dt == pytest.approx(0.25) and traj.theta_e[-1] == pytest.approx(1.0)


@pytest.mark.parametrize(("kw", "name"), [({"t_end": 0.0}, "t_end"), ({"dt": -0.1}, "dt"), ({"dt": math.nan}, "dt")])
def test_eq7_integrate_errors_rejects_bad_horizon(kw, name):
    args = {"t_end": 1.0, "dt": 0.1} | kw
    with pytest.raises(ValueError, match=rf"^{name} must be finite and > 0"):
        integrate_errors(lambda *a: (0, 0, 0, 0, 0, 0), 0.0, 0.0, 0.0, **args)


def test_error_symbols_are_real_and_named_as_in_the_paper():
    s = error_symbols()
    assert s.x_e.name == "x_e" and s.theta_e.name == "theta_e" and s.v_xr.name == "v_xr"
    assert all(v.is_real for v in dataclasses.astuple(s))
