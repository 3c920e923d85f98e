"""The control laws (9) and (15): derivation vs numpy, broadcasting, sinc at 0, invalid input."""

from __future__ import annotations

import numpy as np
import pytest

from omniproof.model.controller import _control_core, control, control_eq9, sinc
from omniproof.model.eta import eta_tanh
from omniproof.simulation.eq15_sampling import inside_sampling
from omniproof.symbolic.construction import numpy_agreement

KW = {"V": 2.0, "d": 0.7, "kt": 1.6203e-4}


def _load(r, V=2.0, d=0.7):
    return (np.abs(r.vx) + np.abs(r.vy) + d * np.abs(r.omega)) / V


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_eq15_numpy_matches_the_sympy_derivation(variant):
    diffs = numpy_agreement(variant, n_points=300)
    assert set(diffs) == {"v_x", "v_y", "omega", "k_x", "k_y", "k_theta"}
    assert max(diffs.values()) < 1e-12, diffs


def test_sinc_is_exact_at_zero_and_unnormalised():
    assert sinc(0.0) == 1.0
    x = np.array([0.0, -0.0, 1e-300, 0.5, -2.0])
    out = sinc(x)
    assert out[0] == 1.0 and out[1] == 1.0 and out[2] == 1.0
    np.testing.assert_allclose(out[3:], np.sin(x[3:]) / x[3:], rtol=0, atol=0)


def test_control_at_theta_e_zero_uses_sinc_one():
    r = control(0.3, -0.2, 0.0, 0.5, 0.4, 0.1, V=2.0, d=0.7, kt=0.1)
    assert float(r.omega_B) == pytest.approx(0.1 + 0.1 * (0.5 * -0.2 - 0.4 * 0.3), abs=1e-15)
    assert float(r.k_theta) == 0.0 and float(r.omega) == float(r.omega_B)


def test_broadcasting_of_arbitrary_shapes():
    rng = np.random.default_rng(3)
    xe = rng.normal(size=(2, 1, 3))
    ye = rng.normal(size=(4, 1))
    r = control(xe, ye, 0.2, 0.3, np.array([0.1, -0.1, 0.2]), 0.2, **KW)
    for name in ("vx", "vy", "omega", "kx", "ky", "k_theta", "omega_B", "load_B"):
        assert getattr(r, name).shape == (2, 4, 3), name
    one = control(xe[1, 0, 2], ye[3, 0], 0.2, 0.3, 0.2, 0.2, **KW)
    assert float(one.vx) == pytest.approx(r.vx[1, 3, 2], abs=1e-15)


def test_result_is_frozen():
    r = control(0.1, 0.1, 0.1, 0.1, 0.1, 0.1, **KW)
    with pytest.raises(AttributeError):
        r.vx = 0.0


def test_gains_are_zero_at_zero_error_and_eq9_reproduces_eq15():
    rng = np.random.default_rng(4)
    n = 500
    xe, ye, te = (rng.normal(size=n) for _ in range(3))
    xe[:50] = 0.0
    r = control(xe, ye, te, 0.4, -0.3, 0.5, V=2.0, d=0.7, kt=0.05)
    assert np.all(r.kx[:50] == 0.0)
    r9 = control_eq9(xe, ye, te, 0.4, -0.3, 0.5, kx=r.kx, ky=r.ky, k_theta=r.k_theta, kt=0.05)
    for a in ("vx", "vy", "omega"):
        np.testing.assert_allclose(getattr(r9, a), getattr(r, a), rtol=0, atol=1e-12)


def test_printed_law_leaves_the_octahedron_where_derived_does_not():
    # V = 2, d = 0.7, v_xr = v_yr = 0, omega_r = -1, x_e = 1, eta = tanh (omega_B < 0)
    p = control(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, **KW, variant="printed")
    q = control(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, **KW, variant="derived")
    assert float(_load(p)) == pytest.approx(1.3781521105, abs=1e-9)
    assert float(_load(q)) <= 1.0


def test_eq15_inside_sampling_1e5_admissible_samples():
    r = inside_sampling(100_000, seed=99)
    assert r.n == 100_000
    assert r.n_outside == 0 and r.max_load <= 1 + 1e-12
    assert r.n_negative_gain == 0 and r.max_load_B < 1
    assert r.printed_n_outside > 0  # the same samples do catch the printed law
    assert r.public_max_diff < 1e-12


def test_control_core_signature_is_the_simulators_kernel():
    out = _control_core(
        np.array([0.2]),
        np.array([0.1]),
        np.array([0.3]),
        0.1,
        0.2,
        0.3,
        2.0,
        0.7,
        1e-3,
        eta_tanh,
        eta_tanh,
        eta_tanh,
        "derived",
    )
    assert len(out) == 8
    r = control(0.2, 0.1, 0.3, 0.1, 0.2, 0.3, V=2.0, d=0.7, kt=1e-3)
    for got, name in zip(out, ("vx", "vy", "omega", "kx", "ky", "k_theta", "omega_B", "load_B"), strict=True):
        assert float(got[0]) == pytest.approx(float(getattr(r, name)), abs=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"V": 0.0}, r"V must be finite and > 0.*got 0\.0"),
        ({"V": -1.0}, r"V must be finite and > 0.*got -1\.0"),
        ({"d": 0.0}, r"d must be finite and > 0.*got 0\.0"),
        ({"kt": -0.1}, r"kt must be finite and > 0.*got -0\.1"),
        ({"kt": float("inf")}, r"kt must be finite and > 0"),
        ({"variant": "paper"}, r"variant must be one of 'derived', 'printed'; got 'paper'"),
        ({"eta": "sigmoid"}, r"eta1 must be one of .*got 'sigmoid'"),
    ],
)
def test_invalid_scalars_name_parameter_value_and_range(kwargs, match):
    kw = dict(KW) | kwargs
    with pytest.raises(ValueError, match=match):
        control(0.1, 0.1, 0.1, 0.1, 0.1, 0.1, **kw)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_errors_are_rejected(bad):
    with pytest.raises(ValueError, match=r"theta_e must be finite \(allowed range: -inf < theta_e < inf\)"):
        control(0.1, 0.1, [0.0, bad], 0.1, 0.1, 0.1, **KW)


def test_unbroadcastable_shapes_are_rejected():
    with pytest.raises(ValueError, match=r"broadcastable shapes.*xe \(2,\).*ye \(3,\)"):
        control(np.zeros(2), np.zeros(3), 0.0, 0.1, 0.1, 0.1, **KW)


def test_eta_breaking_the_paper_properties_is_rejected():
    with pytest.raises(ValueError, match=r"eta2 breaks the properties of Sec. 3.2: .*eta2\(0\) must be 0; got 1"):
        control(0.1, 0.1, 0.1, 0.1, 0.1, 0.1, **KW, eta2=np.cos)
    with pytest.raises(ValueError, match=r"eta3 must be non-decreasing"):
        control(0.1, 0.1, 0.1, 0.1, 0.1, 0.1, **KW, eta3=lambda x: np.sin(x) ** 2)


def test_reference_breaking_eq5_is_rejected():
    with pytest.raises(ValueError, match=r"eq\. \(5\).*got load 1\.025 at sample 1"):
        control(0.1, 0.1, 0.1, [0.1, 1.6], 0.1, 0.5, **KW)
