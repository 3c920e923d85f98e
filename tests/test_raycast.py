"""The construction of Sec. 3.2 on any base's P (ray casting), control(base=...), outside=, wrap_heading, kt arrays."""

from __future__ import annotations

import math

import numpy as np
import pytest

import omniproof as op
from omniproof.model.base import PRESETS, OmniBase
from omniproof.model.error_model import tracking_errors
from omniproof.model.gains import kt_closed_form

FIELDS = ("vx", "vy", "omega", "kx", "ky", "k_theta", "omega_B", "load_B")


def _states(rng, n, d, V=2.0):
    """Random errors (both signs, a block of exact zeros in each) and references inside the octahedron."""
    xe, ye = rng.normal(size=(2, n)) * rng.choice([0.01, 1.0, 5.0], size=(2, n))
    te = rng.uniform(-math.pi, math.pi, n)
    k = n // 10
    xe[:k] = 0.0
    ye[k : 2 * k] = 0.0
    te[2 * k : 3 * k] = 0.0
    xe[3 * k : 4 * k] = ye[3 * k : 4 * k] = te[3 * k : 4 * k] = 0.0
    split = rng.dirichlet([1.0, 1.0, 1.0], n) * (V * rng.uniform(0.0, 0.99, n))[:, None]
    sg = rng.choice([-1.0, 1.0], size=(n, 3))
    return xe, ye, te, sg[:, 0] * split[:, 0], sg[:, 1] * split[:, 1], sg[:, 2] * split[:, 2] / d


@pytest.mark.parametrize("eta", ["tanh", "rational", "exp", "clip", "step"])
def test_ray_casting_on_mecanum_equals_the_derived_law_15(eta):
    """Issue 8: on OmniBase.mecanum the construction by ray casting is the derived (15), to rounding.

    12,000 random states per eta (errors of both signs, each error exactly 0 in a block), k_t per state."""
    rng = np.random.default_rng(8)
    base = OmniBase.mecanum(0.4, 0.3, 2.0)
    d = float(base.matrix[1, 2])
    n = 12_000
    xe, ye, te, vxr, vyr, wr = _states(rng, n, d)
    kt = rng.uniform(1e-6, 1e-3, n)
    a = op.control(xe, ye, te, vxr, vyr, wr, V=2.0, d=d, kt=kt, eta=eta, variant="derived")
    b = op.control(xe, ye, te, vxr, vyr, wr, base=base, kt=kt, eta=eta)
    assert not a.scaled.any() and not b.scaled.any()
    for f in FIELDS:
        np.testing.assert_allclose(getattr(b, f), getattr(a, f), rtol=1e-12, atol=4e-15, err_msg=f)
    for f, e in (("kx", xe), ("ky", ye), ("k_theta", te)):
        assert np.all(getattr(b, f)[e == 0] == 0.0)
    for e in (xe, ye, te):
        assert {-1.0, 0.0, 1.0} <= set(np.unique(np.sign(e)))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_law_stays_in_P_with_nonnegative_gains_on_every_preset(name):
    """Sampling companion of the layout-<name>-law-inside proofs: 5,000 states with B inside P."""
    base = PRESETS[name]
    rng = np.random.default_rng(11)
    n = 5000
    xe, ye = rng.normal(size=(2, n)) * 2
    te = rng.uniform(-math.pi, math.pi, n)
    vr = rng.normal(size=(3, n))
    vr *= rng.uniform(0, 0.95, n) / base.reference_load(*vr)
    r = op.control(xe, ye, te, *vr, base=base, kt=1e-3, eta="tanh")
    assert np.all(r.load_B < 1)
    assert base.load(r.vx, r.vy, r.omega).max() <= 1 + 1e-12
    assert min(r.kx.min(), r.ky.min(), r.k_theta.min()) >= 0.0


def test_kt_and_limits_broadcast_per_robot():
    """kt (and V, d) as arrays: the same as one call per robot."""
    rng = np.random.default_rng(2)
    xe, ye, te = rng.normal(size=(3, 6)) * 0.3
    kt = rng.uniform(1e-4, 1e-2, 6)
    V = rng.uniform(1.5, 2.5, 6)
    r = op.control(xe, ye, te, 0.1, 0.2, 0.1, V=V, d=0.7, kt=kt)
    rb = op.control(xe, ye, te, 0.1, 0.2, 0.1, base=PRESETS["kiwi"], kt=kt)
    for j in range(6):
        one = op.control(xe[j], ye[j], te[j], 0.1, 0.2, 0.1, V=V[j], d=0.7, kt=kt[j])
        oneb = op.control(xe[j], ye[j], te[j], 0.1, 0.2, 0.1, base=PRESETS["kiwi"], kt=kt[j])
        for f in FIELDS:
            assert float(getattr(one, f)) == getattr(r, f)[j]
            assert float(getattr(oneb, f)) == getattr(rb, f)[j]
    r2 = op.control(0.1, 0.1, 0.1, 0.1, 0.1, 0.1, V=2.0, d=0.7, kt=kt[:, None] * np.ones((6, 2)))
    assert r2.vx.shape == (6, 2)
    with pytest.raises(ValueError, match=r"kt must be finite and > 0.*got -0\.1 at index 1"):
        op.control(0.1, 0.1, 0.1, 0.1, 0.1, 0.1, V=2.0, d=0.7, kt=[0.1, -0.1])
    with pytest.raises(ValueError, match=r"kt, V, d must broadcast with the errors \(3,\)"):
        op.control(np.zeros(3), 0.1, 0.1, 0.1, 0.1, 0.1, V=2.0, d=0.7, kt=[0.1, 0.2])


def test_b_outside_raises_by_default_naming_sample_and_load():
    """Issue 8: k_t for 5 cm errors, then errors of 100 m, gave 4.97 m/s against V = 1.2 without a word."""
    kt = kt_closed_form(0.05, 0.0, 0.0, d=0.7, eps=0.01, alpha=1.0, mu=0.99)
    args = ([0.01, -100.0], [0.0, 100.0], 0.3, 0.8, 0.2, 0.0)
    with pytest.raises(ValueError, match=r"lies outside the admissible set at sample 1: load_B = \d+\.\d+ >= 1"):
        op.control(*args, V=1.2, d=0.7, kt=kt)
    with pytest.raises(ValueError, match=r"at sample 1: load_B"):
        op.control(*args, base=OmniBase.mecanum(0.4, 0.3, 1.2), kt=kt)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_outside_scale_pulls_b_back_and_v_may_increase(name):
    """outside="scale": every input in P, B pulled back only where it was outside; and Vdot > 0 can occur
    (the cross term of (9) no longer cancels), as its docstring says."""
    base = PRESETS[name]
    rng = np.random.default_rng(5)
    n = 4000
    xe, ye = rng.normal(size=(2, n)) * 20
    te = rng.uniform(-3, 3, n)
    vr = rng.normal(size=(3, n))
    vr *= rng.uniform(0.05, 0.9, n) / base.load(*vr)
    kt = 0.2
    r = op.control(xe, ye, te, *vr, base=base, kt=kt, outside="scale")
    assert r.scaled.sum() > 100 and np.array_equal(r.scaled, r.load_B >= 1)
    assert base.load(r.vx, r.vy, r.omega).max() <= 1 + 1e-12
    ok = ~r.scaled
    plain = op.control(xe[ok], ye[ok], te[ok], *(v[ok] for v in vr), base=base, kt=kt)
    np.testing.assert_array_equal(plain.vx, r.vx[ok])
    c, s = np.cos(te), np.sin(te)
    xd = vr[0] * c - vr[1] * s + r.omega * ye - r.vx  # eq. (7)
    yd = vr[0] * s + vr[1] * c - r.omega * xe - r.vy
    vdot = xe * xd + ye * yd + te * (vr[2] - r.omega) / kt
    assert vdot[ok].max() <= 1e-9 * np.abs(vdot).max()
    assert vdot[r.scaled].max() > 0


def test_outside_scale_on_mecanum_base_equals_the_octahedron_fallback():
    rng = np.random.default_rng(6)
    xe, ye, te, vxr, vyr, wr = _states(rng, 3000, 0.7)
    xe, ye = xe * 30, ye * 30
    a = op.control(xe, ye, te, vxr, vyr, wr, V=2.0, d=0.7, kt=0.05, outside="scale")
    b = op.control(xe, ye, te, vxr, vyr, wr, base=OmniBase.mecanum(0.4, 0.3, 2.0), kt=0.05, outside="scale")
    assert a.scaled.sum() > 100 and np.array_equal(a.scaled, b.scaled)
    for f in FIELDS:
        np.testing.assert_allclose(getattr(b, f), getattr(a, f), rtol=1e-12, atol=4e-15, err_msg=f)


def test_wrap_heading_the_issue_example():
    """Issue 8: theta = pi - 0.05, theta_r = -pi + 0.05 gives theta_e = -6.18 and omega = -2.67 rad/s; wrapped,
    theta_e = 0.1 and omega = 0.27.  The issue does not state its reference inputs: its numbers are those of
    zero position error with |v_xr| + |v_yr| = 0.13, omega_r = 0 (here (0.1, 0.03, 0)), V = 2, d = 0.7,
    k_t = 1.6203e-4, eta = tanh (with v_r = 0: -2.857 and 0.285)."""
    e = tracking_errors(0.0, 0.0, math.pi - 0.05, 0.0, 0.0, -math.pi + 0.05)
    ew = tracking_errors(0.0, 0.0, math.pi - 0.05, 0.0, 0.0, -math.pi + 0.05, wrap_heading=True)
    assert float(e.theta_e) == pytest.approx(-2 * math.pi + 0.1, abs=1e-15)
    assert float(ew.theta_e) == pytest.approx(0.1, abs=1e-14)
    kw = dict(V=2.0, d=0.7, kt=1.6203e-4, eta="tanh")
    raw = op.control(e.x_e, e.y_e, e.theta_e, 0.1, 0.03, 0.0, **kw)
    wrapped = op.control(e.x_e, e.y_e, e.theta_e, 0.1, 0.03, 0.0, **kw, wrap_heading=True)
    assert round(float(raw.omega), 2) == -2.67
    assert round(float(wrapped.omega), 2) == 0.27
    same = op.control(ew.x_e, ew.y_e, ew.theta_e, 0.1, 0.03, 0.0, **kw)
    assert float(same.omega) == pytest.approx(float(wrapped.omega), abs=1e-14)


def test_wrap_angle_range():
    x = np.array([-3 * math.pi, -math.pi, -0.1, 0.0, math.pi, 3 * math.pi - 1e-9, 7.0])
    w = op.wrap_angle(x)
    assert np.all((w > -math.pi) & (w <= math.pi))
    np.testing.assert_allclose(np.cos(w), np.cos(x), atol=1e-12)
    assert w[1] == math.pi and w[3] == 0.0


def test_base_argument_errors():
    b = PRESETS["kiwi"]
    with pytest.raises(ValueError, match=r"either base .* or V and d"):
        op.control(0.1, 0.1, 0.1, 0.0, 0.0, 0.0, base=b, V=1.0, kt=0.1)
    with pytest.raises(ValueError, match=r"variant must be 'derived' with a base"):
        op.control(0.1, 0.1, 0.1, 0.0, 0.0, 0.0, base=b, kt=0.1, variant="printed")
    with pytest.raises(ValueError, match=r"V and d must be given"):
        op.control(0.1, 0.1, 0.1, 0.0, 0.0, 0.0, kt=0.1)
    with pytest.raises(ValueError, match=r"base must be an OmniBase"):
        op.control(0.1, 0.1, 0.1, 0.0, 0.0, 0.0, base="kiwi", kt=0.1)
    with pytest.raises(ValueError, match=r"outside must be one of 'raise', 'scale'"):
        op.control(0.1, 0.1, 0.1, 0.0, 0.0, 0.0, base=b, kt=0.1, outside="clip")
    with pytest.raises(ValueError, match=r"eq\. \(5\), max_i \|a_i \. \(vxr, vyr, wr\)\| / V_i"):
        op.control(0.1, 0.1, 0.1, 2.0, 0.0, 0.0, base=b, kt=0.1)
