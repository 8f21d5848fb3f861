"""Range lists (property-based) and the safe expression evaluator."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sphlink.case.expr import ExpressionError, evaluate, linear_wavelength
from sphlink.case.ranges import format_range_list, parse_range_list


@given(st.sets(st.integers(min_value=0, max_value=500), min_size=1, max_size=40))
def test_range_list_roundtrip(values):
    text = format_range_list(sorted(values))
    assert parse_range_list(text) == tuple(sorted(values))


@given(st.integers(0, 1000), st.integers(0, 1000))
def test_range_item(a, b):
    if b < a:
        with pytest.raises(ValueError, match="ends before it begins"):
            parse_range_list(f"{a}-{b}")
    else:
        assert parse_range_list(f" {a} - {b} ") == tuple(range(a, b + 1))


@pytest.mark.parametrize("bad", ["", " ", "1,,2", "a", "1-", "-3", "1.5", "2-x"])
def test_range_list_errors(bad):
    with pytest.raises(ValueError):
        parse_range_list(bad)


def test_expressions():
    v = {"Dp": 0.01, "x1": 11, "x2": 22}
    assert evaluate("Dp*4", v) == pytest.approx(0.04)
    assert evaluate("dp*4", v) == pytest.approx(0.04)  # case-insensitive names
    assert evaluate("2^3 + sqrt(16) - pow(2,2)", v) == 8
    assert evaluate("x[1]+x[1+1]", v) == 33
    assert evaluate("eval(Dp<0.1, 1, 2)", v) == 1
    assert evaluate("Dp!=0.1 && !(Dp>1) || false", v) == 1
    assert evaluate("sindg(90) + cos(0) + max(1,5,3)", v) == pytest.approx(7)


@pytest.mark.parametrize("bad", ["__import__('os')", "Dp.real", "lambda: 1", "[1,2]", "open('x')", "1/0", "Dp +"])
def test_expressions_rejected(bad):
    with pytest.raises(ExpressionError):
        evaluate(bad, {"Dp": 0.01})


def test_wavelength_limits():
    # deep water L = g T^2 / (2 pi); shallow water L = T sqrt(g d)
    assert linear_wavelength(9.81, 1000.0, 2.0) == pytest.approx(9.81 * 4 / (2 * math.pi), rel=1e-9)
    assert linear_wavelength(9.81, 0.01, 20.0) == pytest.approx(20 * math.sqrt(9.81 * 0.01), rel=1e-3)
