"""omniproof.util.validate: every check names the parameter, the value and the allowed range."""

from __future__ import annotations

import math

import numpy as np
import pytest

from omniproof.util.validate import check_choice, check_finite_array, check_open_interval, check_positive


@pytest.mark.parametrize("value", [0, -1.5, math.inf, math.nan])
def test_check_positive_rejects(value):
    with pytest.raises(ValueError) as exc:
        check_positive("V", value)
    msg = str(exc.value)
    assert "V" in msg and "> 0" in msg and repr(value) in msg


def test_check_positive_rejects_non_numbers():
    with pytest.raises(ValueError, match=r"d must be a real number; got 'abc'"):
        check_positive("d", "abc")


def test_check_positive_accepts_and_converts():
    out = check_positive("V", np.float32(2.5))
    assert isinstance(out, float) and out == 2.5


@pytest.mark.parametrize("value", [0.0, 1.0, -0.1, 1.5, math.nan, math.inf])
def test_check_open_interval_rejects(value):
    with pytest.raises(ValueError) as exc:
        check_open_interval("eps", value, 0.0, 1.0)
    msg = str(exc.value)
    assert "eps" in msg and "0 < eps < 1" in msg and repr(value) in msg


def test_check_open_interval_accepts():
    assert check_open_interval("mu", 0.99, 0.0, 1.0) == 0.99


@pytest.mark.parametrize(
    ("bad", "shown"), [([1.0, math.nan], "nan"), ([math.inf], "inf"), ([[0.0, -math.inf]], "-inf")]
)
def test_check_finite_array_rejects_non_finite(bad, shown):
    with pytest.raises(ValueError) as exc:
        check_finite_array("xe", bad)
    msg = str(exc.value)
    assert msg.startswith("xe must be finite") and shown in msg and "-inf < xe < inf" in msg


def test_check_finite_array_rejects_empty_unless_allowed():
    with pytest.raises(ValueError, match=r"xe must not be empty"):
        check_finite_array("xe", [])
    assert check_finite_array("xe", [], allow_empty=True).size == 0


def test_check_finite_array_rejects_non_numeric():
    with pytest.raises(ValueError, match=r"ye must be an array of real numbers"):
        check_finite_array("ye", ["a", "b"])


def test_check_finite_array_returns_float_array():
    out = check_finite_array("x", [[1, 2], [3, 4]])
    assert out.dtype == float and out.shape == (2, 2)


def test_check_choice():
    assert check_choice("variant", "printed", ("derived", "printed")) == "printed"
    with pytest.raises(ValueError, match=r"variant must be one of 'derived', 'printed'; got 'x'"):
        check_choice("variant", "x", ("derived", "printed"))


def test_check_int_names_parameter_value_and_range():
    from omniproof.util.validate import check_int

    assert check_int("n", 3, 1) == 3
    for bad in (0, -1, 1.5, True, "2", None):
        with pytest.raises(ValueError, match=r"n must be an integer >= 1 \(allowed range: 1 <= n\); got"):
            check_int("n", bad, 1)
