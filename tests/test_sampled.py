"""The sampled (zero-order-hold) simulator: exact plant under a held twist, the continuous limit, batch =
single runs, the motor lag, seeded noise, the metrics' definitions, divergence, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from omniproof.model.baselines import ConstantGainLaw, ConstructionLaw, LawOutput, WheelLimit
from omniproof.model.references import SinusoidReference, random_reference, sec4_reference
from omniproof.simulation.closed_loop import kt_sec4, simulate
from omniproof.simulation.sampled import default_substeps, simulate_sampled

POSE0 = (-0.5, 0.2, 0.0)
KT = float(kt_sec4(sec4_reference(), POSE0, d=0.7, eps=0.01)[0])


def _static_reference(n=1):
    z = np.zeros((3, n, 1))
    return SinusoidReference(z, z + 1.0, z, np.zeros((3, n)))


class _ConstantTwist:
    """A law that always sends the same twist (for the plant check)."""

    name = "constant"
    params: dict = {}

    def __init__(self, u, limit):
        self.u = np.asarray(u, dtype=float)
        self.limit = limit

    def __call__(self, t, xe, ye, te, vxr, vyr, wr):
        u = np.broadcast_to(self.u[:, None], (3, np.size(xe))).copy()
        return LawOutput(u, self.limit.wheels(u), u, np.zeros(np.size(xe)))


def test_default_substep_is_at_most_one_millisecond():
    assert [default_substeps(h) for h in (1e-3, 5e-3, 1e-2, 0.02, 0.05, 0.1)] == [1, 5, 10, 20, 50, 100]
    assert default_substeps(3e-4) == 1 and default_substeps(1.5e-3) == 2


def test_held_twist_moves_the_robot_on_the_exact_arc_of_eq1():
    """Eq. (1) with a constant twist: theta = theta0 + w t, p = p0 + integral of R(theta) (v_x, v_y)."""
    u = (0.3, -0.1, 0.7)
    lim = WheelLimit.paper(2.0, 0.5)
    res = simulate_sampled(_static_reference(), (0.0, 0.0, 0.2), _ConstantTwist(u, lim), kt=1.0, h=0.05, T=2.0)
    th0, T = 0.2, 2.0
    th = th0 + u[2] * T
    x = (u[0] * (math.sin(th) - math.sin(th0)) + u[1] * (math.cos(th) - math.cos(th0))) / u[2]
    y = (-u[0] * (math.cos(th) - math.cos(th0)) + u[1] * (math.sin(th) - math.sin(th0))) / u[2]
    # errors against the static reference at the origin: R(theta)^T (0 - p), theta_r - theta
    c, s = math.cos(th), math.sin(th)
    expect = (c * -x + s * -y, -s * -x + c * -y, -th)
    got = (res.x_e[-1, 0], res.y_e[-1, 0], res.theta_e[-1, 0])
    np.testing.assert_allclose(got, expect, atol=1e-12)


def test_small_period_approaches_the_continuous_simulation_at_first_order():
    """ZOH at h against omniproof.simulate (RK4, dt = h) on Sec. 4 over 1 s: the gap is O(h) (halves with h)."""
    ref = sec4_reference()
    law = ConstructionLaw("derived", V=2.0, d=0.7, kt=KT)
    gaps = []
    for h in (4e-3, 2e-3):
        every = int(round(0.1 / h))
        zoh = simulate_sampled(ref, POSE0, law, kt=KT, h=h, T=1.0, record_every=every)
        cont = simulate(ref, POSE0, V=2.0, d=0.7, kt=KT, dt=h, T=1.0, record_every=every)
        gaps.append(max(np.abs(getattr(zoh, k) - getattr(cont, k)).max() for k in ("x_e", "y_e", "theta_e")))
        assert zoh.max_load[0] == pytest.approx(cont.max_load[0], abs=1e-2)
    assert gaps[1] < 1e-3
    assert 1.6 < gaps[0] / gaps[1] < 2.4


def _batch(n=3, seed=5):
    rng = np.random.default_rng(seed)
    V = rng.uniform(1.0, 2.0, n)
    d = rng.uniform(0.3, 0.8, n)
    ref = random_reference(np.random.default_rng(seed + 1), n, V=V, d=d, eps=0.05, fill=(0.3, 0.9))
    pose0 = rng.normal(scale=0.5, size=(n, 3))
    return ref, pose0, V, d


@pytest.mark.parametrize("kind", ["derived", "eq9-clip"])
def test_a_batch_equals_its_robots_run_alone(kind):
    """Replay rests on this: a robot's numbers do not depend on the rest of the batch (noise and lag on)."""
    ref, pose0, V, d = _batch()
    kt = np.array([0.01, 0.02, 0.03])

    def law(idx):
        if kind == "derived":
            return ConstructionLaw("derived", V=V[idx], d=d[idx], kt=kt[idx], eta2="rational")
        return ConstantGainLaw("clip", kx=3.0, ky=3.0, k_theta=2.0, kt=kt[idx], limit=WheelLimit.paper(V[idx], d[idx]))

    kw = dict(h=0.02, T=1.0, noise=1e-3, lag=0.03, seed=4)
    allr = simulate_sampled(ref, pose0, law(slice(None)), kt=kt, noise_keys=[7, 8, 9], **kw)
    for j in range(3):
        one = simulate_sampled(ref.select([j]), pose0[j], law([j]), kt=kt[j], noise_keys=[7 + j], **kw)
        for name in ("max_load", "max_command_load", "iae", "final_error", "time_to_tol", "slip_max"):
            assert getattr(one, name)[0] == getattr(allr, name)[j], name


def test_noise_is_seeded_per_key_and_zero_noise_is_exact():
    ref, pose0, V, d = _batch(n=1)
    law = ConstructionLaw("derived", V=V, d=d, kt=0.01)
    kw = dict(kt=0.01, h=0.01, T=1.0)
    a = simulate_sampled(ref, pose0, law, noise=1e-2, seed=1, **kw)
    b = simulate_sampled(ref, pose0, law, noise=1e-2, seed=1, **kw)
    c = simulate_sampled(ref, pose0, law, noise=1e-2, seed=2, **kw)
    z = simulate_sampled(ref, pose0, law, noise=0.0, **kw)
    assert a.iae[0] == b.iae[0] and a.iae[0] != c.iae[0] and a.iae[0] != z.iae[0]


def test_lag_starts_the_motors_at_rest_and_vanishes_as_tau_goes_to_zero():
    lim = WheelLimit.paper(2.0, 0.5)
    u = (0.4, 0.0, 0.0)
    fast = simulate_sampled(_static_reference(), (0.0, 0.0, 0.0), _ConstantTwist(u, lim), kt=1.0, h=0.01, T=1.0)
    kw = dict(kt=1.0, h=0.01, T=1.0)
    tiny = simulate_sampled(_static_reference(), (0.0, 0.0, 0.0), _ConstantTwist(u, lim), substeps=100, lag=1e-3, **kw)
    slow = simulate_sampled(_static_reference(), (0.0, 0.0, 0.0), _ConstantTwist(u, lim), lag=0.2, **kw)
    assert fast.x_e[-1, 0] == pytest.approx(-0.4, abs=1e-12)
    # x(T) = v (T - tau (1 - exp(-T/tau))) for a first-order lag from rest
    assert tiny.x_e[-1, 0] == pytest.approx(-0.4 * (1.0 - 1e-3), abs=1e-9)
    assert slow.x_e[-1, 0] == pytest.approx(-0.4 * (1.0 - 0.2 * (1.0 - math.exp(-5.0))), abs=1e-9)
    with pytest.raises(ValueError, match="lag must be 0 or at least the RK4 substep"):
        simulate_sampled(_static_reference(), (0.0, 0.0, 0.0), _ConstantTwist(u, lim), lag=1e-4, **kw)


def test_time_to_tol_is_inf_when_never_reached_and_converged_follows():
    ref = sec4_reference()
    law = ConstructionLaw("derived", V=2.0, d=0.7, kt=KT)
    short = simulate_sampled(ref, POSE0, law, kt=KT, h=0.01, T=1.0)
    assert short.time_to_tol[0] == math.inf and not short.converged[0]
    longer = simulate_sampled(ref, POSE0, law, kt=KT, h=0.01, T=6.0)
    assert 2.0 < longer.time_to_tol[0] < 6.0 and longer.converged[0]
    assert longer.max_load[0] <= 1.0 and longer.steps_over_limit[0] == 0
    assert longer.iae[0] > 0 and longer.n_samples == 600 and longer.substeps == 10


def test_a_gain_beyond_the_sampling_stability_limit_diverges_and_is_marked():
    """Law (9) with k h > 2 and no limit binding (V huge): the sampled loop is unstable."""
    ref = _static_reference()
    law = ConstantGainLaw("scale", kx=50.0, ky=50.0, k_theta=50.0, kt=0.01, limit=WheelLimit.paper(1e9, 0.5))
    res = simulate_sampled(ref, (0.1, 0.1, 0.1), law, kt=0.01, h=0.1, T=10.0)
    assert res.diverged[0] and res.time_to_tol[0] == math.inf


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"h": 0.03, "T": 1.0}, "T/h must be a positive integer"),
        ({"h": -0.01, "T": 1.0}, "h must be finite and > 0"),
        ({"noise": -1.0}, "noise must be finite and >= 0"),
        ({"lag": float("nan")}, "lag must be finite and >= 0"),
        ({"substeps": 0}, "substeps must be an integer >= 1"),
        ({"kt": -1.0}, "kt must be > 0"),
    ],
)
def test_bad_input_is_named(kwargs, match):
    law = ConstructionLaw("derived", V=2.0, d=0.7, kt=KT)
    kw = {"kt": KT, "h": 0.01, "T": 0.1, **kwargs}
    with pytest.raises(ValueError, match=match):
        simulate_sampled(sec4_reference(), POSE0, law, **kw)


def test_a_reference_beyond_the_wheel_limit_is_refused():
    law = ConstructionLaw("derived", V=0.05, d=0.7, kt=KT)
    with pytest.raises(ValueError, match="not trackable under the wheel limit"):
        simulate_sampled(sec4_reference(), POSE0, law, kt=KT, h=0.01, T=0.1)
