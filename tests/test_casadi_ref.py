"""The casadi form of the law (15) agrees with the numpy kernel; RK4 at the dt in use vs cvodes."""

from __future__ import annotations

import numpy as np
import pytest

from omniproof.model.controller import _control_core
from omniproof.model.eta import ETAS
from omniproof.model.references import random_reference, sec4_reference
from omniproof.simulation.casadi_ref import accuracy_study, law_function, law_numeric, reference_trajectory
from omniproof.simulation.closed_loop import kt_sec4, simulate
from omniproof.simulation.sec4 import default_dt

SEED = 31
POSE0 = (-0.5, 0.2, 0.0)


def _states(n=1500):
    rng = np.random.default_rng(SEED)
    xe, ye, te = rng.normal(size=(3, n))
    te[:20] = 0.0  # sinc guard
    xe[20:40] = 0.0  # k_x guard
    ye[40:60] = 0.0
    xe[60:70] = ye[60:70] = te[60:70] = 0.0
    vxr, vyr = rng.uniform(-0.6, 0.6, (2, n))
    wr = rng.uniform(-1.0, 1.0, n)
    return xe, ye, te, vxr, vyr, wr


@pytest.mark.parametrize("variant", ["derived", "printed"])
@pytest.mark.parametrize("eta", list(ETAS))
def test_eq15_casadi_matches_numpy(eta, variant):
    st = _states()
    a = law_numeric(*st, V=2.0, d=0.7, kt=0.02, eta=eta, variant=variant)
    f = ETAS[eta]
    b = _control_core(*st, 2.0, 0.7, 0.02, f, f, f, variant)
    names = ("vx", "vy", "omega", "kx", "ky", "k_theta", "omega_B", "load_B")
    for name, x, y in zip(names, a, b, strict=True):
        assert np.all(np.isfinite(x)), name
        # inputs to rounding; gains divide by the errors and may lose a few more digits
        rtol = 1e-14 if name in ("vx", "vy", "omega", "omega_B", "load_B") else 1e-12
        np.testing.assert_allclose(x, y, rtol=rtol, atol=1e-14, err_msg=name)


def test_casadi_sign_and_sinc_at_zero():
    f = law_function(eta="tanh", variant="derived")
    out = [float(v) for v in f(0.0, 0.0, 0.0, 0.3, -0.2, 0.1, 2.0, 0.7, 0.01)]
    # at zero errors the law returns the reference inputs (cos 0 = 1, sign(0) = 0) and zero gains
    assert out[:3] == pytest.approx([0.3, -0.2, 0.1], abs=1e-15)
    assert out[3:6] == [0.0, 0.0, 0.0]


def test_rk4_at_dt_in_use_matches_cvodes_sec4():
    ref = sec4_reference()
    kt = kt_sec4(ref, POSE0, d=0.7, eps=0.01)
    dt = default_dt()
    T = 4.0
    t_out = np.arange(0, int(round(T / 0.02)) + 1) * 0.02
    cv = reference_trajectory(ref, POSE0, V=2.0, d=0.7, kt=kt, t_out=t_out, abstol=1e-13, reltol=1e-13)
    rk = simulate(ref, POSE0, V=2.0, d=0.7, kt=kt, dt=dt, T=T, record_every=int(round(0.02 / dt)))
    worst = float(np.max(np.abs(rk.pose - cv.pose)))
    # accuracy study over 60 s: worst pose error 1.5e-7 at dt = 1e-2, 6e-9 at dt = 2e-3 (peak near t = 0.87 s)
    assert worst < {1e-2: 1e-6, 2e-3: 5e-8}.get(dt, 1e-6)


def test_rk4_vs_cvodes_random_batch_and_printed():
    rng = np.random.default_rng(SEED)
    ref = random_reference(rng, 3, V=2.0, d=0.7, eps=0.05)
    p0 = rng.normal(scale=0.4, size=(3, 3))
    t_out = np.linspace(0, 2.0, 101)
    for variant in ("derived", "printed"):
        cv = reference_trajectory(ref, p0, V=2.0, d=0.7, kt=0.01, t_out=t_out, eta="exp", variant=variant)
        rk = simulate(ref, p0, V=2.0, d=0.7, kt=0.01, dt=2e-3, T=2.0, record_every=10, eta="exp", variant=variant)
        assert np.max(np.abs(rk.pose - cv.pose)) < 1e-6


def test_accuracy_study_errors_shrink_with_dt():
    ref = sec4_reference()
    kt = kt_sec4(ref, POSE0, d=0.7, eps=0.01)
    st = accuracy_study(ref, POSE0, V=2.0, d=0.7, kt=kt, T=2.0, dts=(2e-2, 1e-2, 5e-3), record_interval=0.02)
    assert st.worst_pose_error[0] > st.worst_pose_error[1] > st.worst_pose_error[2]
    assert st.fitted_order > 1.5  # kinks of |.| and sign make it less than 4
    assert st.reference_error < 0.01 * min(st.worst_pose_error)
    assert st.error_at(1e-2) == st.worst_pose_error[1]
    assert "fitted order" in st.table()
    fine, coarse = st.table().splitlines(), st.table(digits=0).splitlines()
    assert fine[2].split()[:2] == ["1e-02", f"{st.worst_pose_error[1]:.2e}"]
    assert coarse[2].split() == ["1e-02", f"{st.worst_pose_error[1]:.0e}", f"{st.observed_order[0]:.0f}"]
    assert "at t" not in coarse[0] and coarse[-1] == (
        f"fitted order {st.fitted_order:.0f}; cvodes reference trusted to {st.reference_error:.0e}"
    )
    with pytest.raises(ValueError, match="digits"):
        st.table(digits=-1)


def test_casadi_is_quiet(capfd):
    ref = sec4_reference()
    reference_trajectory(ref, POSE0, V=2.0, d=0.7, kt=1e-3, t_out=np.linspace(0, 0.5, 6))
    law_numeric(0.1, 0.2, 0.3, 0.1, 0.1, 0.1, V=2.0, d=0.7, kt=0.01)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(eta="sigmoid"), "eta must be one of"),
        (dict(variant="x"), "variant must be one of"),
        (dict(t_out=[0.0, 0.2, 0.1]), "t_out must be a strictly increasing"),
        (dict(pose0=np.zeros((20, 3))), "N must be <= max_robots"),
    ],
)
def test_reference_trajectory_validation(kwargs, match):
    args = dict(pose0=POSE0, V=2.0, d=0.7, kt=1e-3, t_out=[0.0, 0.1])
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        reference_trajectory(sec4_reference(), args.pop("pose0"), **args)
