"""Any reference (the Reference protocol): callables, waypoint splines, and the reference condition of a base."""

from __future__ import annotations

import math

import numpy as np
import pytest

import omniproof as op
from omniproof.model.base import PRESETS
from omniproof.model.references import (
    CallableReference,
    Reference,
    SinusoidReference,
    SplineReference,
    check_reference_condition,
    random_reference,
    sec4_reference,
)


def _circle(t):
    """x = r cos(w t), y = r sin(w t), theta = w t + pi/2 (driving forward along the circle): v_r = (r w, 0, w)."""
    r, w = 0.5, 0.4
    return (
        r * np.cos(w * t),
        r * np.sin(w * t),
        w * t + np.pi / 2,
        -r * w * np.sin(w * t),
        r * w * np.cos(w * t),
        w + 0 * t,
    )


def test_every_reference_implements_the_protocol():
    tw = np.linspace(0, 10, 11)
    refs = [sec4_reference(), CallableReference(_circle), SplineReference.from_waypoints(tw, tw, 0 * tw, 0 * tw)]
    for r in refs:
        assert isinstance(r, Reference)
        st = r.evaluate(np.linspace(0, 5, 7))
        assert st.v_xr.shape == (7, r.n_robots)


def test_callable_reference_inputs_follow_eq4():
    """A circle driven forward: v_xr = r w, v_yr = 0, omega_r = w (eq. 4: body-frame inputs of the rates)."""
    ref = CallableReference(_circle)
    st = ref.evaluate(np.linspace(0, 20, 50))
    np.testing.assert_allclose(st.v_xr, 0.2, atol=1e-15)
    np.testing.assert_allclose(st.v_yr, 0.0, atol=1e-15)
    np.testing.assert_allclose(st.omega_r, 0.4, atol=0)


def test_callable_reference_for_several_robots_and_bad_callables():
    ref = CallableReference(lambda t: tuple(np.stack([t, 2 * t], axis=-1) for _ in range(6)))
    assert ref.n_robots == 2 and ref.evaluate(np.zeros(3)).x_r.shape == (3, 2)
    with pytest.raises(ValueError, match=r"fn must return six arrays"):
        CallableReference(lambda t: (t, t))
    with pytest.raises(ValueError, match=r"fn must be a callable"):
        CallableReference(3.0)
    with pytest.raises(ValueError, match=r"fn theta_r must be finite"):
        CallableReference(lambda t: (t, t, np.full_like(t, np.nan), t, t, t))


def test_spline_through_waypoints_is_c2_and_refuses_extrapolation():
    """scipy CubicSpline: the pose passes through the waypoints, v_r is continuous (C2 pose)."""
    rng = np.random.default_rng(3)
    tw = np.linspace(0.0, 20.0, 21)
    x, y = np.cumsum(rng.normal(size=(2, 21)) * 0.2, axis=1)
    th = np.cumsum(rng.normal(size=21) * 0.1)
    ref = SplineReference.from_waypoints(tw, x, y, th)
    st = ref.evaluate(tw)
    np.testing.assert_allclose(st.x_r[:, 0], x, atol=1e-12)
    np.testing.assert_allclose(st.theta_r[:, 0], th, atol=1e-12)
    h = 1e-7
    left, right = ref.evaluate(tw[1:-1] - h), ref.evaluate(tw[1:-1] + h)
    jump = max(float(np.max(np.abs(getattr(left, f) - getattr(right, f)))) for f in ("v_xr", "v_yr", "omega_r"))
    assert jump < 1e-5
    with pytest.raises(ValueError, match=r"waypoint span \[0, 20\] \(no extrapolation\); got 20\.5"):
        ref.evaluate(np.array([1.0, 20.5]))
    with pytest.raises(ValueError, match=r"t must be strictly increasing; t\[1\] = 1\.0 >= t\[2\] = 1\.0"):
        SplineReference.from_waypoints([0, 1, 1, 2], [0] * 4, [0] * 4, [0] * 4)
    with pytest.raises(ValueError, match=r"at least 4 waypoint times"):
        SplineReference.from_waypoints([0, 1, 2], [0] * 3, [0] * 3, [0] * 3)


def test_spline_unwraps_headings_by_default():
    tw = np.arange(6.0)
    th = np.array([3.0, -3.2, -3.0, 3.1, 3.0, -3.2])  # modulo 2 pi: a smooth small motion
    ref = SplineReference.from_waypoints(tw, 0 * tw, 0 * tw, th)
    assert np.all(np.abs(ref.evaluate(np.linspace(0, 5, 51)).omega_r) < 1.0)
    raw = SplineReference.from_waypoints(tw, 0 * tw, 0 * tw, th, unwrap=False)
    assert np.max(np.abs(raw.evaluate(np.linspace(0, 5, 51)).omega_r)) > 5.0


def test_reference_condition_kiwi_needs_more_than_eq5():
    """On the kiwi base (R = 0.2, V = 1) (v_xr, v_yr, omega_r) = (0.5, 0, 2) has load 0.65 (eq. 5 holds with eps =
    0.2), but (0.5, 0, -2) has load 0.9: OA at theta_e = pi leaves (1 - eps) P.  The check reports both, on a grid
    (evidence, not proof)."""
    base = PRESETS["kiwi"]

    def spin(t):
        return 0.25 * np.sin(2 * t), -0.25 * np.cos(2 * t), 2 * t, 0.5 * np.cos(2 * t), 0.5 * np.sin(2 * t), 2 + 0 * t

    ref = CallableReference(spin)
    res = check_reference_condition(ref, eps=0.2, t_grid=np.linspace(0, 1, 11), base=base, raise_on_failure=False)
    assert res.max_load == pytest.approx(0.65, abs=1e-12) and res.max_reference_load == pytest.approx(0.9, abs=1e-12)
    assert res.eq5_ok and not res.ok and res.provable_ok is None
    assert "evidence, not proof" in res.message()
    with pytest.raises(ValueError, match=r"breaks the reference condition at t = "):
        check_reference_condition(ref, eps=0.2, t_grid=np.linspace(0, 1, 11), base=base)
    ok = check_reference_condition(ref, eps=0.2, t_grid=np.linspace(0, 1, 11), base=PRESETS["x-drive"])
    assert ok.ok and ok.eq5_ok


def test_sinusoid_bound_for_a_base_holds_on_a_dense_grid():
    for name, base in PRESETS.items():
        ref = random_reference(np.random.default_rng(4), 50, eps=0.1, base=base, fill=0.9)
        np.testing.assert_allclose(ref.load_bound(base=base), 0.9 * 0.9, rtol=1e-12)
        res = check_reference_condition(ref, eps=0.1, t_grid=np.linspace(0, 100, 2001), base=base)
        assert res.ok and res.provable_ok and res.max_reference_load <= 0.81, name


def test_paper_bound_is_unchanged_for_v_and_d():
    """random_reference(V=, d=) draws exactly as before the base option (Monte Carlo JSON depends on it)."""
    a = random_reference(np.random.default_rng(11), 3, V=2.0, d=0.7, eps=0.01)
    assert isinstance(a, SinusoidReference)
    np.testing.assert_allclose(a.load_bound(V=2.0, d=0.7), a.load_bound(base=op.OmniBase.mecanum(0.4, 0.3, 2)))
    with pytest.raises(ValueError, match=r"either base or V and d"):
        random_reference(np.random.default_rng(1), 3, V=2.0, d=0.7, eps=0.1, base=PRESETS["kiwi"])


def test_simulate_accepts_callable_and_spline_references():
    base = PRESETS["kiwi"]
    sim = op.simulate(CallableReference(_circle), (0.6, 0.1, 1.4), base=base, kt=1e-3, dt=0.01, T=2.0, eps=0.05)
    assert sim.max_load.max() <= 1 + 1e-12 and sim.wheel.shape[1] == 3
    tw = np.linspace(0, 4, 9)
    spl = SplineReference.from_waypoints(tw, 0.1 * tw, 0.05 * tw**2 / 4, 0.2 * np.sin(tw))
    sim2 = op.simulate(spl, (0.2, -0.1, 0.3), V=2.0, d=0.7, kt=1e-3, dt=0.01, T=4.0, eps=0.01)
    assert sim2.max_load.max() <= 1 + 1e-12
    with pytest.raises(ValueError, match=r"no extrapolation"):
        op.simulate(spl, (0.2, -0.1, 0.3), V=2.0, d=0.7, kt=1e-3, dt=0.01, T=5.0)


def test_simulate_checks_the_base_reference_condition():
    base = PRESETS["kiwi"]
    fast = CallableReference(lambda t: (0.9 * t, 0 * t, 0 * t, 0.9 + 0 * t, 0 * t, 0 * t))
    with pytest.raises(ValueError, match=r"breaks the reference condition of the base at t = 0"):
        op.simulate(fast, (0.0, 0.0, 0.0), base=base, kt=1e-3, dt=0.01, T=0.1, eps=0.5)
    assert math.isfinite(op.simulate(fast, (0.0, 0.0, 0.0), base=base, kt=1e-3, dt=0.01, T=0.1).max_load[0])
