"""References as sums of sinusoids (eq. 4), the Sec. 4 reference, and the eq. (5) feasibility checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from omniproof.model.references import (
    SinusoidReference,
    check_feasible,
    random_reference,
    sec4_reference,
)

SEED = 20261215


def test_sec4_reference_matches_printed_formulas():
    ref = sec4_reference()
    t = np.random.default_rng(SEED).uniform(0, 60, 200)
    x, y, th = ref.pose(t)
    assert x.shape == (200, 1)
    np.testing.assert_allclose(x[:, 0], 0.75 * np.sin(2 * np.pi * t / 45), atol=1e-15)
    np.testing.assert_allclose(y[:, 0], np.sin(4 * np.pi * t / 45), atol=1e-15)
    np.testing.assert_allclose(th[:, 0], np.pi * np.cos(np.pi * t / 16) / 4, atol=1e-15)


def test_eq4_inputs_rotate_to_world_rates():
    ref = random_reference(np.random.default_rng(SEED), 7, V=2.0, d=0.7, eps=0.05)
    t = np.linspace(0, 20, 101)
    vx, vy, w = ref.inputs(t)
    xd, yd, thd = ref.rates(t)
    _, _, th = ref.pose(t)
    np.testing.assert_allclose(np.cos(th) * vx - np.sin(th) * vy, xd, atol=1e-14)
    np.testing.assert_allclose(np.sin(th) * vx + np.cos(th) * vy, yd, atol=1e-14)
    np.testing.assert_array_equal(w, thd)


def test_rates_are_exact_derivatives():
    ref = random_reference(np.random.default_rng(SEED + 1), 5, V=2.0, d=0.7, eps=0.05)
    t = np.linspace(0.5, 30, 60)
    h = 1e-5
    qp, qm = np.array(ref.pose(t + h)), np.array(ref.pose(t - h))
    np.testing.assert_allclose((qp - qm) / (2 * h), np.array(ref.rates(t)), atol=1e-8)


def test_random_reference_eq5_bound_holds_for_all_t():
    rng = np.random.default_rng(SEED)
    n = 300
    V = rng.uniform(1, 3, n)
    d = rng.uniform(0.2, 1.0, n)
    eps = rng.uniform(0.01, 0.3, n)
    ref = random_reference(rng, n, V=V, d=d, eps=eps, fill=(0.5, 0.95))
    lb = ref.load_bound(V=V, d=d)
    assert np.all(lb <= 0.95 * (1 - eps) * (1 + 1e-12))
    t = np.linspace(0, 200, 4001)
    vx, vy, w = ref.inputs(t)
    load = (np.abs(vx) + np.abs(vy) + d * np.abs(w)) / V
    assert np.all(load <= lb * (1 + 1e-12))  # the all-time bound bounds every sample
    res = check_feasible(ref, V=V, d=d, eps=eps, t_grid=t)
    assert res.ok and res.provable_ok and res.margin > 0


def test_random_reference_scaled_to_fill():
    ref = random_reference(np.random.default_rng(3), 20, V=2.0, d=0.7, eps=0.1, fill=0.8)
    np.testing.assert_allclose(ref.load_bound(V=2.0, d=0.7), 0.8 * 0.9, rtol=1e-12)


def test_random_reference_deterministic():
    a = random_reference(np.random.default_rng(11), 4, V=2, d=0.7, eps=0.01)
    b = random_reference(np.random.default_rng(11), 4, V=2, d=0.7, eps=0.01)
    for f in ("amplitude", "frequency", "phase", "offset"):
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f))


def test_eq5_violation_rejected_naming_time_and_margin():
    # v_xr = 1.1 * 2.1 cos(2.1 t) / ... : load 1.05 at t = 0 > 0.99
    amp = np.array([[[1.0]], [[0.0]], [[0.0]]])
    freq = np.array([[[2.1]], [[1.0]], [[1.0]]])
    ref = SinusoidReference(amp, freq, np.zeros((3, 1, 1)), np.zeros(3))
    t = np.linspace(0.25, 10, 400)
    with pytest.raises(ValueError, match=r"breaks eq\. \(5\) at t = .*load 1\.0.* > 1 - eps = 0\.99 \(by 0\.0"):
        check_feasible(ref, V=2.0, d=0.7, eps=0.01, t_grid=t)
    res = check_feasible(ref, V=2.0, d=0.7, eps=0.01, t_grid=t, raise_on_failure=False)
    assert not res.ok and res.margin < 0 and not res.provable_ok
    assert math.isclose(math.cos(2.1 * res.grid.worst_time) ** 2, 1.0, abs_tol=1e-3)


def test_eq5_violation_in_one_robot_of_many_is_named():
    ref = random_reference(np.random.default_rng(5), 6, V=2.0, d=0.7, eps=0.05, fill=0.9)
    amp = np.array(ref.amplitude)
    amp[:, 4] *= 2.0  # robot 4 only: all-time bound 1.8 (1 - eps)
    bad = SinusoidReference(amp, ref.frequency, ref.phase, ref.offset)
    t = np.linspace(0, 400, 20001)
    res = check_feasible(bad, V=2.0, d=0.7, eps=0.05, t_grid=t, raise_on_failure=False)
    assert not res.provable_ok and not res.ok and res.worst_robot == 4
    with pytest.raises(ValueError, match=r"^robot 4: reference breaks eq\. \(5\) at t = "):
        check_feasible(bad, V=2.0, d=0.7, eps=0.05, t_grid=t)
    good = check_feasible(bad.select([0, 1, 2, 3, 5]), V=2.0, d=0.7, eps=0.05, t_grid=t)
    assert good.ok


def test_stepper_matches_evaluate():
    ref = random_reference(np.random.default_rng(9), 50, V=2, d=0.7, eps=0.01)
    st = ref.stepper(0.005, reseed_every=256)
    worst = 0.0
    for j in range(1, 1001):
        s = st.advance()
        e = ref.evaluate(j * 0.005)
        worst = max(worst, max(np.max(np.abs(getattr(s, f) - getattr(e, f))) for f in s.__dataclass_fields__))
    assert worst < 1e-12


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(amplitude=np.full((3, 1, 1), np.nan)), "amplitude must be finite"),
        (dict(amplitude=np.ones((2, 1, 1))), r"amplitude must have shape \(3, N, K\)"),
        (dict(offset=np.ones((3, 4))), "offset must have shape"),
        (dict(frequency=np.ones((3, 2, 2))), "broadcastable"),
    ],
)
def test_reference_validation(kwargs, match):
    base = dict(
        amplitude=np.ones((3, 1, 3)), frequency=np.ones((3, 1, 3)), phase=np.zeros((3, 1, 3)), offset=np.zeros(3)
    )
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        SinusoidReference(**base)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(n=0), "n must be an integer >= 1"),
        (dict(eps=1.5), "eps must satisfy 0 < eps < 1"),
        (dict(V=-1.0), "V must be finite and > 0"),
        (dict(d=[0.7, 0.7]), r"d must be a scalar or have shape \(3,\)"),
        (dict(fill=1.0), "fill must satisfy 0 < fill < 1"),
        (dict(rng=3), "rng must be a numpy.random.Generator"),
    ],
)
def test_random_reference_validation(kwargs, match):
    args = dict(rng=np.random.default_rng(0), n=3, V=2.0, d=0.7, eps=0.01)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        random_reference(args.pop("rng"), args.pop("n"), **args)
