"""Laws under one wheel limit (omniproof.model.baselines): the wheel matrix of eq. (2), the load of eq. (3),
per-wheel clipping with least-squares realisation, direction-keeping scaling, and the laws (9), (15)."""

from __future__ import annotations

import numpy as np
import pytest

from omniproof.model.base import OmniBase
from omniproof.model.baselines import (
    ConstantGainLaw,
    ConstructionLaw,
    MixedEta,
    WheelLimit,
    clip_wheels,
    eq9_twist,
    paper_wheel_matrix,
    scale_wheels,
)
from omniproof.model.constraints import octahedron_load
from omniproof.model.controller import control, control_eq9
from omniproof.model.kinematics import wheel_speeds

RNG = np.random.default_rng(11)


def _twists(n=200, scale=3.0):
    return RNG.normal(scale=scale, size=(3, n))


def test_paper_matrix_is_eq2():
    """Eq. (2): W(d) u equals omniproof.wheel_speeds for random twists and d."""
    u = _twists()
    d = RNG.uniform(0.2, 1.0, u.shape[1])
    lim = WheelLimit.paper(2.0, d)
    w = lim.wheels(u)
    for j in range(0, 200, 13):
        np.testing.assert_allclose(w[:, j], wheel_speeds(u[0, j], u[1, j], u[2, j], d=d[j]), rtol=0, atol=1e-14)
    assert paper_wheel_matrix(0.7).shape == (4, 3) and paper_wheel_matrix(d).shape == (200, 4, 3)


def test_paper_load_is_the_octahedron_load_of_eq3():
    """Eq. (3): max_i |v_iw| / V = (|v_x| + |v_y| + d|omega|) / V."""
    u = _twists()
    lim = WheelLimit.paper(2.0, 0.7)
    np.testing.assert_allclose(lim.load(u), octahedron_load(u[0], u[1], u[2], V=2.0, d=0.7), rtol=1e-14)


KIWI = OmniBase.kiwi(0.3, 1.0)


@pytest.mark.parametrize("A", [paper_wheel_matrix(0.7), KIWI.matrix], ids=["paper", "kiwi"])
def test_clip_keeps_every_wheel_and_realises_the_least_squares_twist(A):
    lim = WheelLimit(A, 1.5)
    u = _twists()
    out = clip_wheels(u, lim)
    assert np.all(np.abs(out.wheels) <= 1.5)
    for j in range(0, 200, 37):
        ls = np.linalg.lstsq(A, out.wheels[:, j], rcond=None)[0]
        np.testing.assert_allclose(out.twist[:, j], ls, atol=1e-12)
        assert out.residual[j] == pytest.approx(np.linalg.norm(A @ ls - out.wheels[:, j]), abs=1e-12)
    inside = lim.load(u) <= 1.0
    np.testing.assert_allclose(out.twist[:, inside], u[:, inside], atol=1e-12)
    assert np.all(out.residual[inside] < 1e-12)


def test_clip_slips_on_the_paper_robot_but_never_on_a_square_base():
    """Four wheels, 3 DOF: clipped speeds leave range(A) (slip); three wheels: A is invertible, no slip."""
    u = _twists()
    paper = clip_wheels(u, WheelLimit(paper_wheel_matrix(0.7), 1.0))
    kiwi = clip_wheels(u, WheelLimit.from_bases(KIWI))
    assert paper.residual.max() > 0.1
    assert kiwi.residual.max() < 1e-12


def test_scale_keeps_the_direction_and_puts_the_largest_wheel_on_the_limit():
    lim = WheelLimit(paper_wheel_matrix(0.7), 2.0)
    u = _twists()
    out = scale_wheels(u, lim)
    load = lim.load(u)
    over = load > 1
    assert over.any() and (~over).any()
    np.testing.assert_allclose(lim.wheel_load(out.wheels)[over], 1.0, rtol=1e-14)
    np.testing.assert_allclose(out.twist[:, over] * load[over], u[:, over], rtol=1e-13)
    np.testing.assert_array_equal(out.twist[:, ~over], u[:, ~over])
    assert np.all(out.residual == 0)


def test_eq9_twist_matches_control_eq9():
    e = RNG.normal(size=(3, 50))
    r = RNG.normal(scale=0.3, size=(3, 50))
    u = eq9_twist(*e, *r, kx=2.0, ky=3.0, k_theta=4.0, kt=0.1)
    ref = control_eq9(*e, *r, kx=2.0, ky=3.0, k_theta=4.0, kt=0.1)
    np.testing.assert_allclose(u, np.stack([ref.vx, ref.vy, ref.omega]), rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_construction_law_is_omniproof_control(variant):
    e = RNG.normal(scale=0.5, size=(3, 80))
    r = RNG.uniform(-0.25, 0.25, size=(3, 80))
    law = ConstructionLaw(variant, V=2.0, d=0.7, kt=1e-3, eta1="tanh", eta2="rational", eta3="exp")
    out = law(0.0, *e, *r)
    ref = control(*e, *r, V=2.0, d=0.7, kt=1e-3, eta1="tanh", eta2="rational", eta3="exp", variant=variant)
    np.testing.assert_array_equal(out.command, np.stack([ref.vx, ref.vy, ref.omega]))
    np.testing.assert_array_equal(out.command, out.twist)


def test_mixed_eta_is_elementwise_per_robot():
    x = np.array([0.3, 0.3, 0.3])
    eta = MixedEta(["tanh", "rational", "exp"])
    np.testing.assert_array_equal(eta(x), [np.tanh(0.3), 0.3 / 1.3, -np.expm1(-0.3)])


def test_constant_gain_law_command_and_limiters():
    lim = WheelLimit.paper(1.0, 0.5)
    e = RNG.normal(scale=2.0, size=(3, 40))
    r = np.zeros((3, 40))
    for limiter in ("clip", "scale"):
        law = ConstantGainLaw(limiter, kx=5.0, ky=5.0, k_theta=5.0, kt=0.01, limit=lim)
        out = law(0.0, *e, *r)
        np.testing.assert_allclose(out.command, eq9_twist(*e, *r, kx=5.0, ky=5.0, k_theta=5.0, kt=0.01))
        assert lim.wheel_load(out.wheels).max() <= 1.0 + 1e-12
        assert law.name == f"eq9-{limiter}"


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"matrix": np.ones((4, 3)), "limits": 1.0}, "rank 3"),
        ({"matrix": paper_wheel_matrix(0.7), "limits": -1.0}, "limits must be > 0"),
        ({"matrix": np.ones((2, 3)), "limits": 1.0}, "n >= 3"),
        ({"matrix": paper_wheel_matrix(0.7), "limits": [1.0, 2.0]}, "limits must be"),
        ({"matrix": paper_wheel_matrix(0.7) * np.nan, "limits": 1.0}, "matrix must be finite"),
    ],
)
def test_wheel_limit_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        WheelLimit(**kwargs)


def test_constant_gain_law_rejects_nonpositive_gains():
    with pytest.raises(ValueError, match="kx must be > 0"):
        ConstantGainLaw("clip", kx=0.0, ky=1.0, k_theta=1.0, kt=0.1, limit=WheelLimit.paper(2.0, 0.7))
    with pytest.raises(ValueError, match="limiter must be one of"):
        ConstantGainLaw("saturate", kx=1.0, ky=1.0, k_theta=1.0, kt=0.1, limit=WheelLimit.paper(2.0, 0.7))


def test_base_construction_on_mecanum_is_the_derived_law_and_keeps_the_kiwi_limit():
    """omnibase: on OmniBase.mecanum(lx, ly, V) the ray-cast construction equals derived (15) with d = lx + ly;
    on the kiwi base its inputs stay inside that base's P."""
    from omniproof.model.baselines import BaseConstructionLaw

    e = RNG.normal(scale=0.5, size=(3, 60))
    r = RNG.uniform(-0.2, 0.2, size=(3, 60))
    mec = BaseConstructionLaw(OmniBase.mecanum(0.35, 0.35, 2.0), kt=1e-3)(0.0, *e, *r)
    ref = ConstructionLaw("derived", V=2.0, d=0.7, kt=1e-3)(0.0, *e, *r)
    np.testing.assert_allclose(mec.command, ref.command, atol=1e-12)
    kiwi = BaseConstructionLaw([OmniBase.kiwi(0.4, 2.0)] * 60, kt=1e-3, eta2="exp")
    out = kiwi(0.0, *e, *(0.3 * r))
    assert kiwi.limit.wheel_load(out.wheels).max() <= 1.0 + 1e-12
