"""The compiled zero-order-hold kernel against the numpy sampled simulator, case by case; engine selection.

Tolerance: both paths do the same arithmetic in the same order (the numpy simulator's own reference arrays,
the same RK4 hold formulas, the same statistics) with the same cos and sin; only tanh and exp differ (libm's
in the kernel, numpy's SIMD versions in the reference), and only the etas of (15) use them, so law (9) must
agree bit for bit and the construction to rounding, which the contracting closed loop does not amplify
(measured: loads equal, IAE 5e-16, final errors 5e-14 relative).  RTOL = 1e-9 leaves room for another
machine's libm and is far below any digit a table prints (3-4 significant digits); errors near 0 also get an
absolute 1e-14 (m, rad).  Counts (samples over the limit, V increases, converged, diverged) and ``time_to_tol``
(a substep index) must be equal.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from omniproof.model.base import OmniBase
from omniproof.model.baselines import BaseConstructionLaw, ConstantGainLaw, ConstructionLaw, WheelLimit
from omniproof.model.references import sec4_reference
from omniproof.simulation import compare
from omniproof.simulation.closed_loop import kt_sec4
from omniproof.simulation.engine import simulate_sampled
from omniproof.simulation.fastzoh import fast_zoh_reason, simulate_sampled_fast
from omniproof.simulation.sampled import simulate_sampled as simulate_sampled_numpy
from omniproof.simulation.scenarios import scenario_cases

RTOL = 1e-9
#: max_lyapunov_increase_rel is a difference of two V values over V(0): absolute, far below LYAP_TOL = 1e-8.
LYAP_ATOL = 1e-12
FLOATS = ("max_load", "max_command_load", "iae", "final_error", "slip_max", "slip_mean")
EXACT = ("steps_over_limit", "lyapunov_increases", "diverged", "converged", "time_to_tol")
POSE0 = (-0.5, 0.2, 0.0)
KT = float(kt_sec4(sec4_reference(), POSE0, d=0.7, eps=0.01)[0])


def assert_same_runs(a, b):
    """Every per-robot statistic and record of two SampledResults agrees (module docstring)."""
    assert a.engine == "numpy" and b.engine == "fast"
    for f in FLOATS:
        np.testing.assert_allclose(getattr(b, f), getattr(a, f), rtol=RTOL, atol=1e-14, err_msg=f)
    np.testing.assert_allclose(b.max_lyapunov_increase_rel, a.max_lyapunov_increase_rel, rtol=RTOL, atol=LYAP_ATOL)
    for f in EXACT:
        np.testing.assert_array_equal(getattr(b, f), getattr(a, f), err_msg=f)
    for f in ("x_e", "y_e", "theta_e", "load", "command_load"):
        np.testing.assert_allclose(getattr(b, f), getattr(a, f), rtol=RTOL, atol=1e-14, err_msg=f)
    np.testing.assert_array_equal(b.t, a.t)
    assert (b.h, b.delta, b.substeps, b.n_samples) == (a.h, a.delta, a.substeps, a.n_samples)


#: Constant gains of law (9) in the tests: gentle, brisk, and too high for 50 ms (those runs diverge).
EQ9_GAINS = ((2.0, 2.0, 2.0), (20.0, 20.0, 5.0), (200.0, 200.0, 200.0))


def _mc(law, base, period, noise=0.0, n=6, lag=0.0):
    cases = scenario_cases("montecarlo", samples=n, seed=3, horizon=2.0)
    gains = [None] * n
    if law.startswith("eq9"):
        cases, gains = [c for _ in EQ9_GAINS for c in cases], [g for g in EQ9_GAINS for _ in range(n)]
    sub = compare.default_substeps(period)
    kw = dict(period=period, noise=noise, lag=lag, seed=3, base=base, substeps=sub, desc=None, record_every=5)
    a, _ = compare._simulate(law, cases, gains, engine="numpy", **kw)
    b, _ = compare._simulate(law, cases, gains, engine="fast", **kw)
    return a, b


LAWS = [("derived", "paper"), ("printed", "paper"), ("derived", "kiwi")]
LAWS += [("eq9-clip", "paper"), ("eq9-scale", "paper"), ("eq9-clip", "kiwi"), ("eq9-scale", "kiwi")]


@pytest.mark.parametrize("period", [1e-2, 2.5e-3, 5e-2])  # 2.5 ms: 3 substeps of 0.833 ms (not a multiple of 1 ms)
@pytest.mark.parametrize("law,base", LAWS)
def test_kernel_matches_numpy_on_monte_carlo_draws(law, base, period):
    """Monte Carlo draws (a reference, V, d, k_t and etas per robot), paper robot and a kiwi base per robot;
    law (9) at three gains."""
    a, b = _mc(law, base, period)
    assert_same_runs(a, b)
    assert np.all(a.iae > 0) and np.all(a.max_load > 0.05)  # the robots were driven: errors and loads were tracked
    if law.startswith("eq9"):  # law (9) uses cos and sin only, the same bits on both paths: bit for bit
        for f in FLOATS + EXACT + ("max_lyapunov_increase_rel", "x_e", "y_e", "theta_e", "load", "command_load"):
            np.testing.assert_array_equal(getattr(b, f), getattr(a, f), err_msg=f)
        assert (a.slip_max > 0).any() == (law == "eq9-clip")  # clipped wheel speeds are inconsistent: slip


@pytest.mark.parametrize("period", [1e-2, 3e-3])
def test_kernel_matches_numpy_on_a_shared_mecanum_preset(period):
    """OmniBase.mecanum(0.4, 0.3, 2) shared by every robot (Sec. 3.2 by ray casting), the Sec. 4 reference."""
    base = OmniBase.mecanum(0.4, 0.3, 2.0)
    law = BaseConstructionLaw(base, kt=KT, eta1="tanh", eta2="rational", eta3="exp")
    pose0 = np.array([POSE0, (0.3, -0.4, 0.5), (0.0, 0.0, -1.0)])
    kw = dict(kt=KT, h=period, T=3.0, record_every=7)
    a = simulate_sampled_numpy(sec4_reference(), pose0, law, **kw)
    b = simulate_sampled_fast(sec4_reference(), pose0, law, **kw)
    assert_same_runs(a, b)


@pytest.mark.parametrize("law,base", [("derived", "paper"), ("printed", "paper"), ("eq9-clip", "kiwi")])
@pytest.mark.parametrize("lag,period", [(0.05, 1e-2), (3e-3, 2.5e-3)])
def test_kernel_matches_numpy_under_a_motor_lag(law, base, lag, period):
    """The first-order motor lag tau dw/dt = w_cmd - w (exact within the hold; motors start at rest)."""
    a, b = _mc(law, base, period, lag=lag)
    assert_same_runs(a, b)
    assert a.lag == b.lag == lag
    if law.startswith("eq9"):
        for f in FLOATS + EXACT + ("max_lyapunov_increase_rel", "x_e", "load"):
            np.testing.assert_array_equal(getattr(b, f), getattr(a, f), err_msg=f)


def test_kernel_matches_numpy_under_pose_noise():
    """The same per-robot noise streams (SeedSequence(seed, spawn_key=(case index,))) on both paths."""
    a, b = _mc("derived", "paper", 1e-2, noise=1e-3)
    assert_same_runs(a, b)
    assert a.noise == b.noise == 1e-3


def test_kernel_runs_every_sample_block_the_same():
    """Kernel calls of a few samples each (as under a progress bar) give the same bits as one call."""
    law = ConstructionLaw("printed", V=2.0, d=0.7, kt=KT, eta1="exp", eta2="tanh", eta3="rational")
    one = simulate_sampled_fast(sec4_reference(), POSE0, law, kt=KT, h=0.01, T=3.0, noise=1e-3)
    many = simulate_sampled_fast(sec4_reference(), POSE0, law, kt=KT, h=0.01, T=3.0, noise=1e-3, block=7)
    for f in FLOATS + EXACT + ("x_e", "load"):
        np.testing.assert_array_equal(getattr(many, f), getattr(one, f), err_msg=f)


def test_a_robot_alone_equals_the_robot_in_its_batch():
    """Robots are independent loops: robot 4 of a batch of 6 equals robot 4 run alone, bit for bit."""
    cases = scenario_cases("montecarlo", samples=6, seed=3, horizon=2.0)
    kw = dict(period=0.01, noise=0.0, lag=0.0, seed=3, base="paper", substeps=10, desc=None, engine="fast")
    batch, _ = compare._simulate("derived", cases, [None] * 6, **kw)
    alone, _ = compare._simulate("derived", cases[4:5], [None], **kw)
    for f in FLOATS + EXACT:
        assert getattr(alone, f)[0] == getattr(batch, f)[4], f


class _HalfClip(ConstantGainLaw):
    """A law the kernel does not know (a subclass: its __call__ may differ)."""


def test_auto_picks_the_kernel_for_its_laws_and_numpy_for_the_rest():
    """engine.simulate_sampled: fast for eq. (15) and law (9), with or without a motor lag; numpy (with the
    reason) for another law."""
    law = ConstructionLaw("derived", V=2.0, d=0.7, kt=KT)
    fast = simulate_sampled(sec4_reference(), POSE0, law, kt=KT, h=0.05, T=0.5)
    assert fast.engine == "fast" and fast.engine_note is None and math.isnan(fast.law_seconds)
    gains = dict(kx=2.0, ky=2.0, k_theta=2.0, kt=KT, limit=WheelLimit.paper(2.0, 0.7))
    assert simulate_sampled(sec4_reference(), POSE0, ConstantGainLaw("clip", **gains), kt=KT, h=0.05, T=0.5).engine == (
        "fast"
    )
    res = simulate_sampled(sec4_reference(), POSE0, _HalfClip("clip", **gains), kt=KT, h=0.05, T=0.5)
    assert res.engine == "numpy" and "eq9-clip" in res.engine_note and "_HalfClip" in res.engine_note
    lagged = simulate_sampled(sec4_reference(), POSE0, law, kt=KT, h=0.05, T=0.5, lag=0.05)
    assert lagged.engine == "fast" and lagged.lag == 0.05
    with pytest.raises(ValueError, match="engine 'fast' cannot run this: the law 'eq9-clip' \\(_HalfClip\\)"):
        simulate_sampled(sec4_reference(), POSE0, _HalfClip("clip", **gains), kt=KT, h=0.05, T=0.5, engine="fast")
    assert simulate_sampled(sec4_reference(), POSE0, law, kt=KT, h=0.05, T=0.5, engine="numpy").engine == "numpy"
    assert fast_zoh_reason(sec4_reference(), law) is None


def test_both_paths_refuse_bad_input_with_the_same_message():
    """A reference breaking eq. (5) under the limit, and a bad period: the same ValueError on both paths."""
    law = ConstructionLaw("derived", V=0.3, d=0.7, kt=KT)  # the Sec. 4 reference needs more than V = 0.3
    msgs = []
    for f in (simulate_sampled_numpy, simulate_sampled_fast):
        with pytest.raises(ValueError, match="not trackable under the wheel limit") as e:
            f(sec4_reference(), POSE0, law, kt=KT, h=0.05, T=0.5)
        msgs.append(str(e.value))
    assert msgs[0] == msgs[1]
    for f in (simulate_sampled_numpy, simulate_sampled_fast):
        with pytest.raises(ValueError, match="h must be"):
            f(sec4_reference(), POSE0, law, kt=KT, h=-1.0, T=0.5)


def test_comparison_rows_agree_between_engines():
    """compare.run_rows on Monte Carlo draws: every number of every row within RTOL (timings aside), with and
    without a motor lag."""
    kw = dict(samples=4, seed=1, horizon=2.0, period=0.02, gains=[(2.0, 2.0, 2.0), (50.0, 50.0, 50.0)])
    laws = ["derived", "printed", "eq9-scale", "eq9-clip"]
    a = compare.run_rows("montecarlo", laws, engine="numpy", **kw)
    b = compare.run_rows("montecarlo", laws, engine="auto", **kw)
    assert {r.engine for r in b} == {"fast"} and {r.engine for r in a} == {"numpy"}
    a += compare.run_rows("montecarlo", ["derived", "eq9-clip"], engine="numpy", lag=0.05, **kw)
    b += compare.run_rows("montecarlo", ["derived", "eq9-clip"], engine="auto", lag=0.05, **kw)
    skip = {"seconds_per_step", "seconds_per_step_batch", "wall_seconds", "engine", "engine_note"}
    for ra, rb in zip(a, b, strict=True):
        da, db = ra.to_dict(), rb.to_dict()
        assert da.keys() == db.keys()
        for k in da.keys() - skip:
            if isinstance(da[k], float):
                assert db[k] == pytest.approx(da[k], rel=RTOL, abs=LYAP_ATOL), k
            elif k == "worst":
                assert da[k]["spec"] == db[k]["spec"]
                for m, v in da[k]["metrics"].items():
                    assert db[k]["metrics"][m] == (
                        pytest.approx(v, rel=RTOL, abs=LYAP_ATOL) if isinstance(v, float) else v
                    )
            else:
                assert db[k] == da[k], k
    assert compare.replay(b[0])["reproduces"]
