"""simulate(base=...): the closed loop on any wheel layout, B outside P (raise / record / scale), wrap_heading."""

from __future__ import annotations

import math

import numpy as np
import pytest

import omniproof as op
from omniproof.model.base import PRESETS, OmniBase
from omniproof.model.references import random_reference, sec4_reference

POSE0 = (-0.5, 0.2, 0.0)


def test_mecanum_base_reproduces_the_paper_simulation():
    """Sec. 4 set-up (V = 2, d = 0.7, k_t = 1.6203e-4): the base path and the (V, d) path agree to rounding."""
    kw = dict(kt=1.6203e-4, dt=0.01, T=3.0, record_every=10)
    a = op.simulate(sec4_reference(), POSE0, V=2.0, d=0.7, **kw)
    b = op.simulate(sec4_reference(), POSE0, base=OmniBase.mecanum(0.4, 0.3, 2.0), **kw)
    np.testing.assert_allclose(b.pose, a.pose, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b.load, a.load, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b.wheel, a.wheel, rtol=0, atol=1e-12)
    assert b.base is not None and np.all(np.isnan(b.V)) and b.b_outside_steps.tolist() == [0]


@pytest.mark.parametrize("name", ["kiwi", "irregular"])
def test_base_closed_loop_stays_in_P_and_V_decreases(name):
    base = PRESETS[name]
    rng = np.random.default_rng(7)
    n = 16
    ref = random_reference(rng, n, eps=0.05, base=base, fill=0.8)
    st = ref.evaluate(0.0)
    pose0 = np.column_stack([st.x_r[0] + rng.normal(size=n), st.y_r[0] + rng.normal(size=n), rng.uniform(-3, 3, n)])
    kt = op.kt_sec4(ref, pose0, eps=0.05, base=base)
    sim = op.simulate(ref, pose0, base=base, kt=kt, dt=0.01, T=10.0, record_every=100, eps=0.05)
    assert sim.wheel.shape == (sim.t.size, base.n_wheels, n)
    assert sim.max_load.max() <= 1 + 1e-12 and sim.max_load_B.max() < 1
    assert np.all(sim.max_lyapunov_increase <= 1e-8 * sim.lyapunov[0])
    assert min(sim.min_kx.min(), sim.min_ky.min(), sim.min_k_theta.min()) >= 0
    assert np.all(sim.lyapunov[-1] < 0.5 * sim.lyapunov[0])


def test_b_outside_raises_records_or_scales():
    """Kiwi (R = 0.2, V = 1), reference along x at 0.5 m/s, y_e(0) = 19.1 m, k_t = 0.5: omega_B = 4.8, load_B 1.2."""
    base = PRESETS["kiwi"]
    ref = op.CallableReference(lambda t: (0.5 * t, 0 * t, 0 * t, 0.5 + 0 * t, 0 * t, 0 * t))
    pose0 = (0.0, -20.0, -0.3)
    kw = dict(base=base, kt=0.5, dt=0.01, T=1.0, record_every=None)
    with pytest.raises(ValueError, match=r"left the admissible set for robot 0 at t = 0: load_B = \d"):
        op.simulate(ref, pose0, **kw)
    rec = op.simulate(ref, pose0, outside="record", **kw)
    assert rec.b_outside_steps[0] > 0 and rec.max_load[0] > 1  # the violation is recorded, never silent
    sc = op.simulate(ref, pose0, outside="scale", **kw)
    assert sc.b_outside_steps[0] > 0 and sc.max_load[0] <= 1 + 1e-12
    with pytest.raises(ValueError, match=r"outside='scale' needs a base"):
        op.simulate(ref, pose0, V=2.0, d=0.7, kt=0.05, dt=0.01, T=1.0, outside="scale")


def test_wrap_heading_in_simulate_turns_the_short_way():
    """theta_e(0) = -2 pi + 0.1: unwrapped the robot turns about 6.18 rad, wrapped 0.1 rad."""
    ref = op.CallableReference(lambda t: (0 * t, 0 * t, -math.pi + 0.05 + 0 * t, 0 * t, 0 * t, 0 * t))
    kw = dict(V=2.0, d=0.7, kt=1.6203e-4, dt=0.01, T=8.0, record_every=1)
    raw = op.simulate(ref, (0.0, 0.0, math.pi - 0.05), **kw)
    wrapped = op.simulate(ref, (0.0, 0.0, math.pi - 0.05), wrap_heading=True, **kw)
    turned_raw = float(np.ptp(raw.theta[:, 0]))
    turned_wrapped = float(np.ptp(wrapped.theta[:, 0]))
    assert turned_raw == pytest.approx(2 * math.pi - 0.1, abs=1e-2)
    assert turned_wrapped == pytest.approx(0.1, abs=1e-3)
    assert abs(wrapped.theta_e[-1, 0]) < 1e-3 and wrapped.wrap_heading
