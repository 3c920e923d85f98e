"""Batch RK4 simulator of the closed loop (1), (6), (15): shapes, per-step tracking, eq. (2)/(3)/(10)
consistency, batch = single runs, the derived law's octahedron property, validation, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from omniproof.model.gains import lyapunov
from omniproof.model.kinematics import body_to_world, wheel_speeds
from omniproof.model.references import SinusoidReference, random_reference, sec4_reference
from omniproof.simulation.closed_loop import closed_loop_rhs, initial_errors, kt_sec4, simulate

SEED = 7
POSE0 = (-0.5, 0.2, 0.0)


@pytest.fixture(scope="module")
def batch():
    rng = np.random.default_rng(SEED)
    n = 40
    pose0 = rng.normal(scale=0.5, size=(n, 3))
    V = rng.uniform(1.5, 2.5, n)
    d = rng.uniform(0.4, 0.9, n)
    ref = random_reference(np.random.default_rng(SEED + 1), n, V=V, d=d, eps=0.02, fill=(0.5, 0.95))
    res = simulate(ref, pose0, V=V, d=d, kt=1e-3, dt=1e-2, T=3.0, record_every=1)
    return ref, pose0, V, d, res


def test_eq6_initial_errors_sec4():
    e = initial_errors(sec4_reference(), POSE0)
    np.testing.assert_allclose([e.x_e[0], e.y_e[0], e.theta_e[0]], [0.5, -0.2, math.pi / 4], atol=1e-15)


def test_sec4_kt_closed_form():
    kt = kt_sec4(sec4_reference(), POSE0, d=0.7, eps=0.01, alpha=1.0, mu=0.99)
    assert kt.shape == (1,)
    assert f"{kt[0]:.4e}" == "1.6203e-04"


def test_shapes_and_records(batch):
    _, _, _, _, r = batch
    assert r.t.shape == (301,) and r.t[0] == 0.0 and math.isclose(r.t[-1], 3.0)
    assert r.x_e.shape == (301, 40) and r.wheel.shape == (301, 4, 40) and r.max_load.shape == (40,)
    assert r.n_steps == 300 and r.pose.shape == (301, 3, 40) and r.final_errors.shape == (3, 40)


def test_record_every_keeps_last_step():
    r = simulate(sec4_reference(), POSE0, V=2, d=0.7, kt=1e-3, dt=0.01, T=0.25, record_every=10)
    np.testing.assert_allclose(r.t, [0.0, 0.1, 0.2, 0.25])
    r2 = simulate(sec4_reference(), POSE0, V=2, d=0.7, kt=1e-3, dt=0.01, T=0.25, record_every=None)
    np.testing.assert_allclose(r2.t, [0.0, 0.25])
    np.testing.assert_array_equal(r.x[-1], r2.x[-1])
    np.testing.assert_array_equal(r.max_load, r2.max_load)  # per-step tracking does not depend on records


def test_eq2_eq3_eq10_consistency(batch):
    _, _, V, d, r = batch
    for j in (0, 13, 39):
        np.testing.assert_allclose(r.wheel[:, :, j], wheel_speeds(r.vx[:, j], r.vy[:, j], r.omega[:, j], d=d[j]).T)
    np.testing.assert_allclose(r.load, (np.abs(r.vx) + np.abs(r.vy) + d * np.abs(r.omega)) / V, rtol=1e-15)
    np.testing.assert_allclose(r.lyapunov, lyapunov(r.x_e, r.y_e, r.theta_e, kt=1e-3), rtol=1e-14)
    # eq. (6) on the recorded pose and reference
    c, s = np.cos(r.theta), np.sin(r.theta)
    np.testing.assert_allclose(r.x_e, c * (r.x_r - r.x) + s * (r.y_r - r.y), atol=1e-14)


def test_per_step_tracking_equals_records_when_every_step_recorded(batch):
    _, _, V, _, r = batch
    np.testing.assert_array_equal(r.max_load, r.load.max(axis=0))
    np.testing.assert_allclose(r.max_wheel_speed, np.abs(r.wheel).max(axis=(0, 1)), rtol=1e-15)
    np.testing.assert_array_equal(r.max_lyapunov_increase, np.diff(r.lyapunov, axis=0).max(axis=0))
    np.testing.assert_array_equal(r.min_kx, r.kx.min(axis=0))
    np.testing.assert_array_equal(r.max_load_time, r.t[r.load.argmax(axis=0)])


def test_eq1_pose_follows_inputs_sec4():
    # central difference of the RK4 pose vs R(theta)(v_x, v_y, omega) of eq. (1): agreement to O(dt^2)
    r = simulate(sec4_reference(), POSE0, V=2, d=0.7, kt=1.6203e-4, dt=1e-3, T=2.0, record_every=1)
    dpose = (r.pose[2:] - r.pose[:-2]) / (2 * 1e-3)
    rates = np.moveaxis(body_to_world(r.theta, r.vx, r.vy, r.omega), 0, 1)[1:-1]
    assert np.max(np.abs(dpose - rates)) < 1e-4


def test_one_rk4_step_by_hand(batch):
    ref, pose0, V, d, _ = batch
    from omniproof.model.eta import eta_tanh

    kw = dict(V=V, d=d, kt=np.full(40, 1e-3), eta1=eta_tanh, eta2=eta_tanh, eta3=eta_tanh, variant="derived")
    h = 0.01
    p = np.array(pose0, dtype=float).T
    k1, _ = closed_loop_rhs(0.0, p, ref, **kw)
    k2, _ = closed_loop_rhs(h / 2, p + h / 2 * k1, ref, **kw)
    k3, _ = closed_loop_rhs(h / 2, p + h / 2 * k2, ref, **kw)
    k4, _ = closed_loop_rhs(h, p + h * k3, ref, **kw)
    expect = p + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    got = simulate(ref, pose0, V=V, d=d, kt=1e-3, dt=h, T=h, record_every=1).pose[-1]
    np.testing.assert_allclose(got, expect, rtol=0, atol=1e-14)


def test_batch_equals_single_runs(batch):
    ref, pose0, V, d, r = batch
    for j in (0, 17, 39):
        s = simulate(ref.select([j]), pose0[j], V=V[j], d=d[j], kt=1e-3, dt=1e-2, T=3.0, record_every=1)
        np.testing.assert_allclose(s.x[:, 0], r.x[:, j], rtol=0, atol=1e-13)
        np.testing.assert_allclose(s.theta_e[:, 0], r.theta_e[:, j], rtol=0, atol=1e-13)
        assert abs(s.max_load[0] - r.max_load[j]) < 1e-13


def test_derived_law_stays_in_octahedron_and_gains_positive(batch):
    _, _, _, _, r = batch
    assert np.all(r.max_load <= 1.0 + 1e-12)
    assert np.all(r.max_load_B < 1.0)
    assert np.all(r.min_kx >= 0) and np.all(r.min_ky >= 0) and np.all(r.min_k_theta >= 0)


def test_shared_reference_many_robots_and_lyapunov_decreases():
    rng = np.random.default_rng(SEED)
    pose0 = rng.normal(scale=0.3, size=(25, 3))
    r = simulate(sec4_reference(), pose0, V=2.0, d=0.7, kt=0.05, dt=1e-2, T=5.0, record_every=50, tol=1e-2)
    assert r.n_robots == 25
    assert np.all(r.max_lyapunov_increase <= 1e-12 * r.lyapunov[0])
    assert np.all(r.lyapunov[-1] < r.lyapunov[0])
    assert np.all(np.isfinite(r.time_to_tol)) and np.all(r.time_to_tol <= 5.0)


def test_time_to_tol_is_last_crossing():
    r = simulate(sec4_reference(), POSE0, V=2, d=0.7, kt=1.6203e-4, dt=1e-2, T=6.0, record_every=1, tol=1e-2)
    err = np.max(np.abs(r.errors[:, :, 0]), axis=1)
    k = np.flatnonzero(err > 1e-2)[-1]
    assert math.isclose(r.time_to_tol[0], r.t[k + 1])
    short = simulate(sec4_reference(), POSE0, V=2, d=0.7, kt=1.6203e-4, dt=1e-2, T=0.5, record_every=None, tol=1e-2)
    assert math.isnan(short.time_to_tol[0])


def test_deterministic():
    kw = dict(V=2.0, d=0.7, kt=1e-3, dt=1e-2, T=1.0, record_every=5)
    ref = random_reference(np.random.default_rng(1), 8, V=2.0, d=0.7, eps=0.01)
    p0 = np.random.default_rng(2).normal(size=(8, 3))
    a, b = simulate(ref, p0, **kw), simulate(ref, p0, **kw)
    for f in ("x", "y", "theta", "load", "lyapunov", "max_load", "max_lyapunov_increase"):
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(pose0=(np.nan, 0, 0)), "pose0 must be finite"),
        (dict(pose0=np.zeros((2, 2))), r"pose0 must have shape \(3,\) or \(N, 3\)"),
        (dict(pose0=[]), "pose0 must not be empty"),
        (dict(V=np.inf), "V must be finite"),
        (dict(d=0.0), "d must be finite and > 0"),
        (dict(kt=[1e-3, 2e-3, 3e-3], pose0=np.zeros((2, 3))), "must agree on the number of robots"),
        (dict(dt=0.3), "T/dt must be a positive integer"),
        (dict(dt=-1.0), "dt must be finite and > 0"),
        (dict(record_every=0), "record_every must be an integer >= 1"),
        (dict(variant="other"), "variant must be one of"),
        (dict(eta="sigmoid"), "eta1 must be one of"),
        (dict(eps=1.0), "eps must satisfy 0 < eps < 1"),
        (dict(reference="sec4"), r"reference must be a reference \(SinusoidReference"),
    ],
)
def test_validation(kwargs, match):
    args = dict(reference=sec4_reference(), pose0=POSE0, V=2.0, d=0.7, kt=1e-3, dt=0.01, T=0.1)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        simulate(args.pop("reference"), args.pop("pose0"), **args)


def test_reference_breaking_eq5_rejected_before_simulating():
    amp = np.array([[[1.0]], [[0.0]], [[0.0]]])
    freq = np.array([[[2.1]], [[1.0]], [[1.0]]])
    ref = SinusoidReference(amp, freq, np.zeros((3, 1, 1)), np.zeros(3))
    with pytest.raises(
        ValueError, match=r"robot 0: reference breaks eq\. \(5\) at t = 0: load 1\.05 > 1 - eps = 0\.99"
    ):
        simulate(ref, POSE0, V=2.0, d=0.7, kt=1e-3, dt=0.01, T=1.0, eps=0.01)
    # without eps the law's own need (load < 1) is checked
    with pytest.raises(ValueError, match=r"breaks eq\. \(5\) at t = 0: load 1\.05"):
        simulate(ref, POSE0, V=2.0, d=0.7, kt=1e-3, dt=0.01, T=1.0)


def _spinning_reference() -> SinusoidReference:
    """x_r = y_r = 0 and omega_r = -cos(0.01 t) ~ -1: v_xr = v_yr = 0, reference load d/V = 0.35."""
    amp = np.array([0.0, 0.0, 100.0]).reshape(3, 1, 1)
    phase = np.array([0.0, 0.0, math.pi]).reshape(3, 1, 1)
    return SinusoidReference(amp, np.full((3, 1, 1), 0.01), phase, np.zeros(3))


def test_eq15_printed_leaves_octahedron_and_the_run_reports_it():
    """Eq. (15) as printed (d[omega_B], no |.|) at V = 2, d = 0.7, omega_r = -1, x_e = 1: load 1.378 > 1.

    The per-step maxima must show the violation (the check can fail); the derived law stays inside.
    """
    ref = _spinning_reference()
    th = float(ref.evaluate(0.0).theta_r[0])
    kw = dict(V=2.0, d=0.7, kt=0.05, dt=1e-2, T=1.0, record_every=None)
    printed = simulate(ref, (-1.0, 0.0, th), variant="printed", **kw)
    e0 = (printed.x_e[0, 0], printed.y_e[0, 0], printed.theta_e[0, 0])
    assert e0 == pytest.approx((1.0, 0.0, 0.0), abs=1e-12)
    assert printed.max_load[0] == pytest.approx(1.3781521, abs=1e-6) and printed.max_load_time[0] == 0.0
    assert printed.max_wheel_speed[0] > 2.0
    derived = simulate(ref, (-1.0, 0.0, th), variant="derived", **kw)
    assert derived.max_load[0] <= 1.0


def test_eq15_printed_k_theta_negative_raises_lyapunov_and_the_run_reports_it():
    """Printed k_theta (no division by theta_e) is negative for theta_e < 0: V of eq. (10) increases."""
    ref = _spinning_reference()
    th = float(ref.evaluate(0.0).theta_r[0])
    kw = dict(V=2.0, d=0.7, kt=0.05, dt=1e-2, T=1.0, record_every=None)
    printed = simulate(ref, (-1.0, 0.0, th + 0.5), variant="printed", **kw)
    assert printed.theta_e[0, 0] == pytest.approx(-0.5)
    assert printed.min_k_theta[0] < 0 and printed.max_lyapunov_increase[0] > 1e-3 * printed.lyapunov[0, 0]
    derived = simulate(ref, (-1.0, 0.0, th + 0.5), variant="derived", **kw)
    assert derived.min_k_theta[0] > 0 and derived.max_lyapunov_increase[0] < 0


@pytest.mark.parametrize("bad", [np.nan, np.inf, []])
def test_non_finite_or_empty_kt_rejected(bad):
    with pytest.raises(ValueError, match="kt must"):
        simulate(sec4_reference(), POSE0, V=2.0, d=0.7, kt=bad, dt=0.01, T=0.1)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -1.0])
def test_non_finite_horizon_rejected(bad):
    with pytest.raises(ValueError, match="T must be finite and > 0"):
        simulate(sec4_reference(), POSE0, V=2.0, d=0.7, kt=1e-3, dt=0.01, T=bad)
