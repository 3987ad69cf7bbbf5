"""The scalar root finder and maximiser behind event location and peak refinement,
checked against closed-form or classical published roots."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from spaceflight._numerics import bracketed_maximum, bracketed_root


@pytest.mark.parametrize(
    ("f", "a", "b", "root"),
    [
        # the Dottie number, the fixed point of cos (OEIS A003957: 0.739085133215160641...)
        (lambda x: math.cos(x) - x, 0.0, 1.0, 0.7390851332151607),
        # Wallis's cubic x^3 - 2x - 5 = 0, Newton's classic example: 2.0945514815423265...
        (lambda x: x**3 - 2 * x - 5, 2.0, 3.0, 2.0945514815423265),
        (lambda x: math.exp(x) - 1e-3, -10.0, 0.0, math.log(1e-3)),
        (lambda x: (x - 0.3) ** 9, 0.0, 1.0, 0.3),  # flat: needs the bisection safeguard
        (lambda x: 1.0 if x > 0.123456 else -1.0, 0.0, 1.0, 0.123456),  # a step
    ],
)
def test_bracketed_root(f, a, b, root) -> None:
    assert bracketed_root(f, a, b, xtol=1e-9) == pytest.approx(root, abs=2e-9)


@given(st.floats(-1e3, 1e3), st.floats(1e-3, 1e3))
def test_bracketed_root_of_lines(root: float, slope: float) -> None:
    x = bracketed_root(lambda t: slope * (t - root), root - 7.0, root + 11.0, xtol=1e-9)
    assert abs(x - root) <= 2e-9 * max(1.0, abs(root))


def test_bracketed_root_needs_a_bracket() -> None:
    with pytest.raises(ValueError, match="no sign change"):
        bracketed_root(lambda x: x * x + 1.0, -1.0, 1.0, xtol=1e-9)


def test_bracketed_maximum() -> None:
    x, value = bracketed_maximum(math.sin, 0.0, 3.0, xtol=1e-7)
    assert x == pytest.approx(math.pi / 2, abs=1e-6)
    assert value == pytest.approx(1.0, abs=1e-12)
    x, value = bracketed_maximum(lambda t: -t, 0.0, 1.0, xtol=1e-7)  # maximum at an end
    assert x == 0.0 and value == 0.0
