"""The fast kernel (omniproof.simulation.fastsim) against the numpy law of eq. (15) and numpy RK4 (Sec. 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from omniproof.model.controller import _control_core
from omniproof.model.eta import ETAS
from omniproof.model.references import random_reference, sec4_reference
from omniproof.simulation import fastsim
from omniproof.simulation.closed_loop import kt_sec4, simulate

V, D = 2.0, 0.7
VARIANTS = ("derived", "printed")
ETA_NAMES = ("tanh", "rational", "exp")


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    fastsim.warm_up()


def _law_numpy(pose, rows, kt, eta1, eta2, eta3, variant):
    """Eq. (6) errors, law (15) by omniproof.model.controller._control_core, kinematics (1): the numpy way."""
    x, y, th = pose.T
    xr, yr, thr, _, _, vxr, vyr, wr = rows.T
    c, s = np.cos(th), np.sin(th)
    xe = c * (xr - x) + s * (yr - y)
    ye = -s * (xr - x) + c * (yr - y)
    te = thr - th
    vx, vy, w = _control_core(xe, ye, te, vxr, vyr, wr, V, D, kt, ETAS[eta1], ETAS[eta2], ETAS[eta3], variant)[:3]
    return np.column_stack([c * vx - s * vy, s * vx + c * vy, w])


def _random_states(rng, n, scale):
    """Poses around Sec. 4 reference rows at random times, errors of size ``scale``."""
    rows = fastsim.reference_table(sec4_reference(), rng.uniform(0, 60, n))
    pose = np.column_stack(
        [
            rows[:, 0] + rng.uniform(-scale, scale, n),
            rows[:, 1] + rng.uniform(-scale, scale, n),
            rows[:, 2] + rng.uniform(-4 * scale, 4 * scale, n),
        ]
    )
    return pose, rows


@pytest.mark.parametrize(
    ("name", "series", "exact"),
    [
        ("sin", lambda p: p + p * fastsim._sin_q(p * p), math.sin),
        ("cos-1", lambda p: fastsim._cos_m1(p * p), lambda p: -2.0 * math.sin(p / 2) ** 2),
        ("tanh", fastsim._tanh_small, math.tanh),
        ("1-exp(-p)", fastsim._em1_small, lambda p: -math.expm1(-p)),
    ],
)
def test_small_argument_series_match_libm(name, series, exact):
    """The Taylor series used for |p| <= SMALL agree with libm to a few ulp (relative 1e-15)."""
    ps = np.concatenate([np.linspace(-fastsim.SMALL, fastsim.SMALL, 801), np.geomspace(1e-12, fastsim.SMALL, 200)])
    worst = max(abs(series(p) - exact(p)) / max(abs(exact(p)), 1e-300) for p in ps if p != 0.0)
    assert worst < 1e-15, f"{name}: relative error {worst:.2e}"


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("eta", ETA_NAMES)
@pytest.mark.parametrize("scale", [1.0, 0.02, 0.0])
def test_eq15_rhs_fast_equals_numpy_law(variant, eta, scale):
    """RHS of (1) under (15): fast lanes and the libm path equal the numpy law to 1e-12 on random states."""
    rng = np.random.default_rng(15)
    pose, rows = _random_states(rng, 200, scale)
    kt = rng.uniform(1e-5, 1e-2, 200)
    want = _law_numpy(pose, rows, kt, eta, eta, eta, variant)
    got, flagged = fastsim.rhs_fast(pose, rows, V=V, d=D, kt=kt, eta=eta, variant=variant)
    assert not flagged.any()
    assert np.max(np.abs(got - want)) < 1e-12
    got_libm, _ = fastsim.rhs_fast(pose, rows, V=V, d=D, kt=kt, eta=eta, variant=variant, libm=True)
    assert np.max(np.abs(got_libm - want)) < 1e-12


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("eta", ["tanh", "exp"])
def test_eq15_rhs_anchored_equals_numpy_law(variant, eta):
    """With anchors up to SMALL away (angle addition, tanh/exp addition theorems) the RHS still equals numpy."""
    rng = np.random.default_rng(16)
    n = 400
    pose, rows = _random_states(rng, n, 1.0)
    kt = np.full(n, 1.6203e-4)
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    dx, dy = rows[:, 0] - pose[:, 0], rows[:, 1] - pose[:, 1]
    b = np.abs(np.column_stack([c * dx + s * dy, -s * dx + c * dy, rows[:, 2] - pose[:, 2]]))
    a = np.maximum(b + rng.uniform(-0.999, 0.999, b.shape) * fastsim.SMALL, 0.0)
    tha = pose[:, 2] + rng.uniform(-0.999, 0.999, n) * fastsim.SMALL
    f = ETAS[eta]
    anchors = np.column_stack(
        [tha, np.cos(tha), np.sin(tha), a[:, 0], f(a[:, 0]), a[:, 1], f(a[:, 1]), a[:, 2], f(a[:, 2])]
    )
    got, flagged = fastsim.rhs_fast(pose, rows, V=V, d=D, kt=kt, eta=eta, variant=variant, anchors=anchors)
    assert not flagged.any()
    want = _law_numpy(pose, rows, kt, eta, eta, eta, variant)
    assert np.max(np.abs(got - want)) < 1e-12
    far = anchors.copy()
    far[:, 0] += 2 * fastsim.SMALL
    assert fastsim.rhs_fast(pose, rows, V=V, d=D, kt=kt, eta=eta, variant=variant, anchors=far)[1].all()


def _poses(rng, n):
    return np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-math.pi, math.pi, n)])


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("eta", ETA_NAMES)
def test_sec4_trajectory_matches_numpy_rk4(variant, eta):
    """Sec. 4 reference, random poses: fast RK4 and numpy simulate() agree to 1e-9 at dt = 1 ms."""
    ref = sec4_reference()
    pose = _poses(np.random.default_rng(4), 20)
    kt = kt_sec4(ref, pose, d=D, eps=0.01)
    kw = dict(V=V, d=D, kt=kt, eta=eta, variant=variant, dt=1e-3, T=1.0, record_every=10)
    a = simulate(ref, pose, **kw)
    b = fastsim.simulate_fast(ref, pose, **kw)
    assert np.array_equal(a.t, b.t)
    assert np.max(np.abs(a.pose - b.pose)) < 1e-9


def test_mixed_etas_and_large_steps_match_numpy_rk4():
    """eta_1, eta_2, eta_3 set one by one, and dt = 20 ms (increments beyond SMALL: libm fallback)."""
    ref = sec4_reference()
    pose = _poses(np.random.default_rng(5), 12)
    for variant in VARIANTS:
        kw = dict(V=V, d=D, kt=1e-3, eta1="exp", eta2="tanh", eta3="rational", variant=variant, dt=2e-2, T=2.0)
        a = simulate(ref, pose, record_every=5, **kw)
        b = fastsim.simulate_fast(ref, pose, record_every=5, **kw)
        assert np.max(np.abs(a.pose - b.pose)) < 1e-9


def test_deterministic_across_threads_blocks_and_grouping():
    """Bit-identical results for 1 or 2 threads, any time block, and any order of the robots."""
    ref = sec4_reference()
    pose = _poses(np.random.default_rng(6), 37)
    kw = dict(V=V, d=D, kt=1.6203e-4, dt=1e-3, T=0.5, record_every=50)
    a = fastsim.simulate_fast(ref, pose, threads=1, **kw)
    b = fastsim.simulate_fast(ref, pose, threads=2, block=7 * 50, **kw)
    assert np.array_equal(a.pose, b.pose)
    perm = np.random.default_rng(7).permutation(37)
    c = fastsim.simulate_fast(ref, pose[perm], **kw)
    assert np.array_equal(a.pose[:, :, perm], c.pose)
    assert np.array_equal(fastsim.simulate_fast(ref, pose, **kw).pose, a.pose)
    r1 = fastsim.simulate_fast(ref, pose, threads=1, refine=8, **kw)
    r2 = fastsim.simulate_fast(ref, pose[perm], threads=2, refine=8, block=50, **kw)
    assert r1.refined_fraction > 0 and np.array_equal(r1.pose[:, :, perm], r2.pose)


def test_refine_without_kinks_is_plain_rk4():
    """refine > 1 changes nothing where no kink is crossed (kink_tol = inf): plain RK4 to rounding."""
    ref = sec4_reference()
    pose = _poses(np.random.default_rng(8), 10)
    kw = dict(V=V, d=D, kt=1.6203e-4, dt=2.5e-3, T=1.0, record_every=4)
    a = fastsim.simulate_fast(ref, pose, **kw)
    b = fastsim.simulate_fast(ref, pose, refine=16, kink_tol=math.inf, **kw)
    assert b.refined_fraction == 0.0 and b.refine == 16
    assert np.max(np.abs(a.pose - b.pose)) < 1e-12


def test_kink_refinement_beats_plain_rk4_at_1ms():
    """Sec. 4, random poses: dt = 2.5 ms with kink refinement has a smaller worst pose error (vs cvodes)
    than plain RK4 at dt = 1 ms, refining under 2% of the robot-steps."""
    from omniproof.simulation.casadi_ref import reference_trajectory

    ref = sec4_reference()
    pose = _poses(np.random.default_rng(2026), 4)
    kt = kt_sec4(ref, pose, d=D, eps=0.01)
    t = np.arange(201) * 0.01
    tight = reference_trajectory(ref, pose, V=V, d=D, kt=kt, t_out=t, abstol=1e-13, reltol=1e-13).pose
    plain = fastsim.simulate_fast(ref, pose, V=V, d=D, kt=kt, dt=1e-3, T=2.0, record_every=10)
    fine = fastsim.simulate_fast(ref, pose, V=V, d=D, kt=kt, dt=2.5e-3, T=2.0, record_every=4, refine=16)
    err_plain = np.max(np.abs(plain.pose - tight))
    err_fine = np.max(np.abs(fine.pose - tight))
    assert 0 < fine.refined_fraction < 0.02
    assert err_fine < err_plain, (err_fine, err_plain)


def test_bad_input_names_the_parameter():
    ref = sec4_reference()
    with pytest.raises(ValueError, match="shared by all robots"):
        fastsim.simulate_fast(
            random_reference(np.random.default_rng(0), 2, V=V, d=D, eps=0.01), (0, 0, 0), V=V, d=D, kt=1e-3, T=0.1
        )
    with pytest.raises(ValueError, match="eta2 must be one of"):
        fastsim.simulate_fast(ref, (0, 0, 0), V=V, d=D, kt=1e-3, T=0.1, eta2="step")
    with pytest.raises(ValueError, match="T/dt must be a positive integer"):
        fastsim.simulate_fast(ref, (0, 0, 0), V=V, d=D, kt=1e-3, T=0.1005)
    with pytest.raises(ValueError, match="kt must be finite and > 0"):
        fastsim.simulate_fast(ref, (0, 0, 0), V=V, d=D, kt=-1.0, T=0.1)
    with pytest.raises(ValueError, match="record_every must divide"):
        fastsim.simulate_fast(ref, (0, 0, 0), V=V, d=D, kt=1e-3, T=0.1, record_every=7)
    with pytest.raises(ValueError, match="refine must be an integer"):
        fastsim.simulate_fast(ref, (0, 0, 0), V=V, d=D, kt=1e-3, T=0.1, record_every=1, refine=0)
    with pytest.raises(ValueError, match="kink_tol must be >= 0"):
        fastsim.simulate_fast(ref, (0, 0, 0), V=V, d=D, kt=1e-3, T=0.1, record_every=1, refine=4, kink_tol=-1.0)


def test_reference_breaking_eq5_rejected():
    """As simulation.simulate: the law needs the reference inside the octahedron (eq. 5)."""
    from omniproof.model.references import SinusoidReference

    ref = SinusoidReference(
        np.array([[[1.0]], [[0.0]], [[0.0]]]), np.full((3, 1, 1), 2.1), np.zeros((3, 1, 1)), np.zeros(3)
    )
    with pytest.raises(ValueError, match=r"breaks eq\. \(5\) at t = 0: load 1\.05"):
        fastsim.simulate_fast(ref, (0, 0, 0), V=V, d=D, kt=1e-3, T=0.1)
    with pytest.raises(ValueError, match="pose0 must be finite"):
        fastsim.simulate_fast(sec4_reference(), (0, np.nan, 0), V=V, d=D, kt=1e-3, T=0.1)
