"""The eta functions of Sec. 3.2: the paper's three properties and the strict ones."""

from __future__ import annotations

import numpy as np
import pytest

from omniproof.model.eta import ETAS, NONSTRICT_ETAS, check_eta, eta_clip, eta_step, get_eta


@pytest.mark.parametrize("name", sorted(ETAS))
def test_shipped_etas_have_the_paper_and_the_strict_properties(name):
    res = check_eta(ETAS[name], name)
    assert res.paper and res.strict and res.problems == ()
    x = np.array([1e-6, 0.5, 3.0, 10.0])
    y = ETAS[name](x)
    assert np.all((y > 0) & (y < 1)) and ETAS[name](np.array([0.0]))[0] == 0.0


def test_clip_and_step_satisfy_the_paper_but_not_the_strict_properties():
    for f in (eta_clip, eta_step):
        res = check_eta(f)
        assert res.paper and not res.strict
    assert eta_clip(np.array([1.0, 2.0])).tolist() == [1.0, 1.0]  # reaches 1 at finite x
    assert np.all(eta_step(np.linspace(0, 1, 11)) == 0.0)  # zero on [0, 1]
    assert set(NONSTRICT_ETAS) == {"clip", "step"}


def test_get_eta_resolves_names_and_checks_callables():
    assert get_eta("tanh") is ETAS["tanh"] and get_eta("clip") is eta_clip
    f = get_eta(lambda x: x / (2.0 + x))  # admissible
    assert f(np.array([2.0]))[0] == 0.5


@pytest.mark.parametrize(
    ("f", "match"),
    [
        (lambda x: 0.5 + 0 * x, r"eta\(0\) must be 0; got 0.5"),
        (lambda x: np.sin(x) ** 2, r"must be non-decreasing"),
        (lambda x: 2 * np.tanh(x), r"must lie in \[0, 1\]"),
        (lambda x: 0.5 * np.tanh(x), r"eta\(inf\) must be 1"),
        (lambda x: np.log(x), r"not finite"),
        (lambda x: np.ones(3), r"elementwise"),
    ],
)
def test_etas_breaking_a_paper_property_are_rejected(f, match):
    with pytest.raises(ValueError, match=match):
        get_eta(f)


def test_unknown_names_and_non_callables_are_rejected():
    with pytest.raises(ValueError, match=r"eta1 must be one of 'tanh', 'rational', 'exp', 'clip', 'step'.*'relu'"):
        get_eta("relu", "eta1")
    with pytest.raises(ValueError, match=r"eta must be a name .* or a callable; got 3"):
        get_eta(3)
