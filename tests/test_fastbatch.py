"""The fast batch kernel (omniproof.simulation.fastbatch) pinned against the numpy simulator, case by case.

Same draws (campaign seed, index), the two engines: per-trajectory statistics equal to rounding, every
campaign count, worst case and printed statistic equal.  Tolerances: 1e-9 relative (plus 1e-12 absolute) on
loads, gains, errors and V(0); 1e-12 on the step increase of V relative to V(0) (V itself rounds at about
1e-16 V(0), and the checked threshold is 1e-8); step times exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from omniproof.model.references import SinusoidReference, random_reference, sec4_reference
from omniproof.simulation import fastbatch
from omniproof.simulation import montecarlo as mc
from omniproof.simulation.closed_loop import kt_sec4, simulate
from omniproof.simulation.engine import simulate as simulate_auto

REL, ABS = 1e-9, 1e-12
N, T = 30, 4.0  # five of each eta combination, 400 RK4 steps


@pytest.fixture(scope="module")
def campaigns():
    return {
        (v, e): mc.run_campaign(N, 11, variant=v, horizon=T, engine=e)
        for v in ("derived", "printed")
        for e in ("fast", "numpy")
    }


def _close(a, b, rel=REL, abs_=ABS):
    return a == b or (a is not None and b is not None and math.isclose(a, b, rel_tol=rel, abs_tol=abs_))


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_campaign_fast_equals_numpy_case_by_case(campaigns, variant):
    """Each trajectory: same statistics (to rounding), same check flags, same step times."""
    fast, plain = campaigns[(variant, "fast")], campaigns[(variant, "numpy")]
    assert fast.engine == "fast" and plain.engine == "numpy"
    for cf, cn in zip(fast.cases, plain.cases, strict=True):
        assert cf.index == cn.index and cf.etas == cn.etas and cf.kt == cn.kt
        rf, rn = cf.result, cn.result
        for name in ("max_load", "max_load_B", "lyapunov0", "min_kx", "min_ky", "min_k_theta", "final_error"):
            assert _close(getattr(rf, name), getattr(rn, name)), (cf.index, name)
        assert _close(rf.lyapunov_increase_rel, rn.lyapunov_increase_rel, rel=0.0, abs_=1e-12), cf.index
        assert (rf.max_load_time, rf.time_to_tol) == (rn.max_load_time, rn.time_to_tol), cf.index
        assert (rf.load_ok, rf.lyapunov_ok, rf.gains_ok, rf.converged) == (
            rn.load_ok,
            rn.lyapunov_ok,
            rn.gains_ok,
            rn.converged,
        ), cf.index


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_campaign_statistics_equal(campaigns, variant):
    """Every reported count, worst case and (rounded, as printed) statistic is the same on both engines."""
    fast, plain = campaigns[(variant, "fast")], campaigns[(variant, "numpy")]
    df, dn = fast.to_dict(), plain.to_dict()
    assert (df["engine"], dn["engine"]) == ("fast", "numpy")
    for key in ("violations", "lyapunov_increases", "negative_gains", "converged", "trajectories"):
        assert df[key] == dn[key], key
    for key in ("max_load", "max_load_B", "min_gain", "max_final_error", "max_time_to_tol"):
        assert _close(df[key], dn[key]), key
    assert _close(df["max_lyapunov_increase_relative"], dn["max_lyapunov_increase_relative"], rel=0.0, abs_=1e-12)
    for kind in ("load", "lyapunov", "gain", "convergence"):
        assert df["worst_cases"][kind]["index"] == dn["worst_cases"][kind]["index"], kind
    assert fast.summary_lines() == plain.summary_lines()
    if variant == "printed":  # the comparison covers real violations, not only clean runs
        assert df["violations"] > 0 and df["negative_gains"] > 0


def test_records_and_statistics_match_numpy_simulate():
    """simulate_batch returns simulate()'s SimResult: every recorded field and per-robot statistic to rounding.

    A reference per robot (3 terms, random_reference) and a shared one with 1 term (Sec. 4, padded to KMAX).
    """
    rng = np.random.default_rng(3)
    n = 20
    V, d = rng.uniform(0.5, 3.0, n), rng.uniform(0.2, 1.0, n)
    per = random_reference(rng, n, V=V, d=d, eps=0.05)
    pose = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-3, 3, n)])
    shared = sec4_reference()
    for ref, Vv, dv in ((per, V, d), (shared, 2.0, 0.7)):
        kt = kt_sec4(ref, pose, d=dv, eps=0.05)
        for variant in ("derived", "printed"):
            kw = dict(V=Vv, d=dv, kt=kt, eta1="exp", eta2="tanh", eta3="rational", variant=variant, dt=5e-3, T=2.0)
            a = simulate(ref, pose, record_every=40, **kw)
            b = fastbatch.simulate_batch(ref, pose, record_every=40, **kw)
            assert (a.engine, b.engine) == ("numpy", "fast") and np.array_equal(a.t, b.t)
            for name in (*fastbatch.REC_FIELDS, "wheel", "max_load", "max_wheel_speed", "min_kx", "min_ky"):
                x, y = getattr(a, name), getattr(b, name)
                assert np.allclose(x, y, rtol=REL, atol=1e-11), (variant, name, np.max(np.abs(x - y)))
            for name in ("min_k_theta", "max_load_B", "max_lyapunov_increase"):
                assert np.allclose(getattr(a, name), getattr(b, name), rtol=REL, atol=1e-9), (variant, name)
            assert np.array_equal(a.max_load_time, b.max_load_time)
            assert np.array_equal(a.time_to_tol, b.time_to_tol, equal_nan=True)


def test_bit_identical_across_threads_blocks_and_order():
    """A robot's result does not depend on thread count, time block, its neighbours or its group."""
    cases = [mc.draw_case(5, i, horizon=1.0) for i in range(40)]
    campaign_a = mc._run_cases(cases, desc="t")
    perm = np.random.default_rng(1).permutation(len(cases))
    campaign_b = mc._run_cases([cases[i] for i in perm], desc="t")
    for j, i in enumerate(perm):
        assert campaign_b[j].result == campaign_a[i].result
    ref, pose = sec4_reference(), np.array([[-0.5, 0.2, 0.0], [0.3, -0.1, 1.0], [1.0, 1.0, -2.0]])
    kw = dict(V=2.0, d=0.7, kt=1.6e-4, dt=1e-2, T=3.0, record_every=7)
    one = fastbatch.simulate_batch(ref, pose, threads=1, block=300, **kw)
    two = fastbatch.simulate_batch(ref, pose, threads=2, block=13, **kw)
    assert np.array_equal(one.pose, two.pose) and np.array_equal(one.load, two.load)


def test_custom_eta_or_unknown_reference_falls_back_and_says_so():
    """A Python eta (or a reference beyond the kernel) runs on numpy under engine='auto', and the result says why."""
    ref, pose = sec4_reference(), (-0.5, 0.2, 0.0)
    kw = dict(V=2.0, d=0.7, kt=1.6e-4, dt=1e-2, T=0.5)

    def my_eta(x):
        return x / (2.0 + x)

    r = simulate_auto(ref, pose, eta=my_eta, **kw)
    assert r.engine == "numpy" and "my_eta" in r.engine_note and "Python function" in r.engine_note
    assert simulate_auto(ref, pose, eta="rational", **kw).engine == "fast"
    with pytest.raises(ValueError, match="engine 'fast' cannot run this: eta1 is a Python function"):
        simulate_auto(ref, pose, eta=my_eta, engine="fast", **kw)
    with pytest.raises(ValueError, match="run it with omniproof.simulation.closed_loop.simulate"):
        fastbatch.simulate_batch(ref, pose, eta3=my_eta, **kw)
    many = SinusoidReference(np.full((3, 1, 4), 0.01), np.full((3, 1, 4), 0.1), np.zeros((3, 1, 4)), np.zeros((3, 1)))
    r = simulate_auto(many, pose, **kw)
    assert r.engine == "numpy" and "4 terms" in r.engine_note
    assert np.array_equal(r.pose, simulate(many, pose, **kw).pose)


def test_b_outside_raises_or_is_recorded_as_numpy_does():
    """k_t far above the bound (13) moves B of eq. (11) out of the octahedron: both engines raise the same
    error (robot, time, load_B) with outside='raise' and count the same steps with outside='record'."""
    ref = sec4_reference()
    pose = np.array([[-0.5, 0.2, 0.0], [0.4, -0.9, 2.0]])
    kw = dict(V=2.0, d=0.7, kt=np.array([1.6e-4, 200.0]), dt=1e-2, T=2.0)
    msgs = []
    for fn in (simulate, fastbatch.simulate_batch):
        with pytest.raises(ValueError, match="left the admissible set for robot 1") as info:
            fn(ref, pose, **kw)
        msgs.append(str(info.value).split(":")[0])
    assert msgs[0] == msgs[1]
    a, b = simulate(ref, pose, outside="record", **kw), fastbatch.simulate_batch(ref, pose, outside="record", **kw)
    assert a.b_outside_steps[1] > 0 and np.array_equal(a.b_outside_steps, b.b_outside_steps)


@pytest.mark.parametrize("name", ["mecanum", "kiwi", "x-drive", "irregular"])
def test_any_base_fast_equals_numpy(name):
    """A wheel layout (OmniBase): the ray-casting construction on P in the kernel equals raycast._base_core
    under numpy's simulate(base=...): records, rim speeds and per-step statistics to rounding; B outside P
    (k_t too large for one robot) recorded identically."""
    from omniproof.model.base import PRESETS

    base = PRESETS[name]
    rng = np.random.default_rng(11)
    n = 6
    ref = random_reference(rng, n, eps=0.05, base=base, fill=0.8)
    st = ref.evaluate(0.0)
    pose0 = np.column_stack([st.x_r[0] + rng.normal(size=n), st.y_r[0] + rng.normal(size=n), rng.uniform(-3, 3, n)])
    kt = kt_sec4(ref, pose0, eps=0.05, base=base)
    kt[:3] *= 1e6  # B leaves P for these robots: recorded (a load violation), as the Monte Carlo does
    etas = dict(eta1=["tanh", "rational", "exp"] * 2, eta2="exp", eta3=["rational"] * 3 + ["tanh"] * 3)
    kw = dict(base=base, kt=kt, dt=0.01, T=2.0, record_every=25, outside="record")
    b = fastbatch.simulate_batch(ref, pose0, **etas, **kw)
    for j in range(n):  # numpy takes one eta per slot: robot by robot
        ej = {k: (v[j] if isinstance(v, list) else v) for k, v in etas.items()}
        a = simulate(ref.select([j]), pose0[j], **ej, **{**kw, "kt": kt[j]})
        assert b.wheel.shape[1] == base.n_wheels == a.wheel.shape[1]
        for f in (*fastbatch.REC_FIELDS, "wheel", "max_load", "max_wheel_speed", "min_kx", "min_ky", "min_k_theta"):
            x, y = getattr(a, f)[..., 0], getattr(b, f)[..., j]
            assert np.allclose(x, y, rtol=REL, atol=1e-10), (name, j, f, np.max(np.abs(x - y)))
        assert a.b_outside_steps[0] == b.b_outside_steps[j] and a.max_load_time[0] == b.max_load_time[j]
    assert b.b_outside_steps[:3].max() > 0 and np.all(np.isnan(b.V))


def test_cli_engine_option_and_reproduce_reports_the_engine(capsys, monkeypatch, tmp_path):
    """montecarlo --engine numpy runs the plain simulator (same counts); reproduce --json names its engine and
    notes a numpy fallback on stderr."""
    import json

    from omniproof.cli import main

    argv = ["montecarlo", "--samples", "6", "--horizon", "1", "--json"]
    assert main(argv) == 0
    fast = json.loads(capsys.readouterr().out)
    assert main([*argv, "--engine", "numpy"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert (fast["engine"], plain["engine"]) == ("fast", "numpy")
    assert fast["violations"] == plain["violations"] and fast["worst"]["index"] == plain["worst"]["index"]
    assert main(["reproduce", "--fast", "--json", "--out", str(tmp_path)]) == 0
    assert json.loads(capsys.readouterr().out)["engine"] == {"path": "fast", "note": None}
    from omniproof.cli import reproduce

    def short_custom_run(**_):  # a Python eta: the numpy path, 1 s of Sec. 4
        return simulate_auto(
            sec4_reference(), (-0.5, 0.2, 0.0), V=2.0, d=0.7, kt=1.6203e-4, eta3=lambda x: x / (1 + x), dt=1e-2, T=1.0
        )

    monkeypatch.setattr(reproduce, "run_sec4", short_custom_run)
    assert main(["reproduce", "--json", "--out", str(tmp_path)]) == 0
    cap = capsys.readouterr()
    assert "note: numpy path: eta3 is a Python function" in cap.err
    assert json.loads(cap.out)["engine"]["path"] == "numpy"
