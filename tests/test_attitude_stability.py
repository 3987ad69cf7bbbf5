"""Attitude-stability charts at L1 (seed 002, eqs. 2-9, Figs. 2-3)."""

from __future__ import annotations

import tomllib
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.analysis.attitude_stability import (
    gravity_gradient_coefficient,
    nonspinning_chart,
    run_attitude_stability_case,
    spinning_chart,
)
from spaceflight.environment.cr3bp import SUN_EARTH_MOON_MASS_PARAMETER as MU
from spaceflight.io.casefile import validate_case
from spaceflight.mission.cr3bp import AttitudeStabilityCase

K = gravity_gradient_coefficient(MU)


def _inertia_to_j(i1, i2, i3):
    return (i2 - i3) / i1, (i3 - i1) / i2


def test_k_coefficient_matches_seed():
    # Seed 002 sec. 5.3: k = 3[(1 - m)/rho^3 + m/(1 - rho)^3] = 12.092 with rho = 0.99,
    # m = 3e-6. Exact L1 (mu = 3.040357143e-6): k = 3 B_L1 = 3 x 4.06107 = 12.183.
    m, rho = 3e-6, 0.99
    assert 3 * ((1 - m) / rho**3 + m / (1 - rho) ** 3) == pytest.approx(12.092, abs=5e-4)
    assert K == pytest.approx(3 * 4.06107, abs=2e-5)


def test_region_one_point_is_stable():
    # Seed 002 sec. 5.2 / Robinson (1974): region I, I3 > I2 > I1, is stable.
    j1, j2 = _inertia_to_j(1.0, 2.0, 2.5)
    chart = nonspinning_chart([j1], [j2], K)
    assert chart.routh_stable[0, 0] and chart.eigen_stable[0, 0] and chart.region[0, 0] == 1


def test_region_two_point_and_unstable_orderings():
    # Region II (I2 > I1 > I3) is stable only while a = 1 + k J2 - J1 J2 > 0: a thin body
    # with I3 just below I1. I2 > I3 > I1 (J1 > 0, J2 > 0 => b < 0) is unstable, and so
    # is any body with I1 > I2 (kJ3 > 0 in eq. 2).
    j1, j2 = _inertia_to_j(1.0, 1.5, 0.98)
    assert nonspinning_chart([j1], [j2], K).region[0, 0] == 2
    j1, j2 = _inertia_to_j(1.0, 1.5, 0.7)  # deep in I2 > I1 > I3: a < 0
    assert not nonspinning_chart([j1], [j2], K).routh_stable[0, 0]
    for inertia in ((1.0, 2.5, 2.0), (2.0, 1.0, 2.5)):
        j1, j2 = _inertia_to_j(*inertia)
        chart = nonspinning_chart([j1], [j2], K)
        assert not chart.routh_stable[0, 0] and not chart.eigen_stable[0, 0]


def test_two_body_limit_lagrange_region():
    # With k = 3 the equations reduce to the circular-orbit gravity-gradient problem
    # (Hughes 1986, sec. 9.3): the Lagrange region (I3 > I2 > I1 here, i.e. minimum axis
    # to the primary, maximum axis normal to the orbit) is stable.
    j1, j2 = _inertia_to_j(1.0, 1.2, 1.4)
    assert nonspinning_chart([j1], [j2], 3.0).routh_stable[0, 0]


@pytest.mark.parametrize("name", ["isee3-stability-nonspinning", "isee3-stability-spinning"])
def test_shipped_charts_routh_agrees_with_eigenvalues(name):
    text = resources.files("spaceflight").joinpath(f"cases/{name}.toml").read_text()
    case = validate_case(AttitudeStabilityCase, tomllib.loads(text), name)
    result = run_attitude_stability_case(case)
    chart = result.extras["chart"]
    assert np.array_equal(chart.routh_stable, chart.eigen_stable)
    assert result.summary["disagreeing_points"] == 0
    assert 0 < result.summary["stable_points"] < result.summary["grid_points"]
    if chart.body == "non-spinning":
        assert result.summary["region_I_points"] > 0 and result.summary["region_II_points"] > 0
        assert result.summary["other_stable_points"] == 0
    else:
        # Seed 002 sec. 5.3: ISEE-3 (I = 13500/7000 > 1, 20 rpm) is stable at L1.
        assert result.summary["isee3_stable"]


@settings(max_examples=200, deadline=None)
@given(i1=st.floats(1.0, 10.0), i2=st.floats(1.0, 10.0), i3=st.floats(1.0, 10.0))
def test_nonspinning_routh_agrees_with_eigenvalues_random(i1, i2, i3):
    if i1 + i2 <= i3 or i2 + i3 <= i1 or i1 + i3 <= i2:
        return
    j1, j2 = _inertia_to_j(i1, i2, i3)
    chart = nonspinning_chart([j1], [j2], K)
    margin = min(abs(j1), abs(j2), abs(j1 + j2))
    if margin > 1e-6:
        assert chart.routh_stable[0, 0] == chart.eigen_stable[0, 0]
    if i3 > i2 > i1:
        assert chart.routh_stable[0, 0]


def test_spinner_at_zero_relative_spin_equals_nonspinning_axisymmetric():
    # Two independent derivations (eqs. 6 and 9) agree for I1 = I2 and r = 0.
    for ratio in (0.3, 0.8, 1.3, 1.9):
        j1, j2 = 1.0 - ratio, ratio - 1.0
        a = spinning_chart([ratio], [0.0], K).routh_stable[0, 0]
        # the axis-3 equation is neutral (J3 = 0) for the axisymmetric body, so compare the
        # coupled pair only: a > 0, b > 0, a^2 > 4b with a, b from eq. (6)
        aa, bb = 1 + K * j2 - j1 * j2, -(1 + K) * j1 * j2
        assert a == bool(aa > 0 and bb > 0 and aa * aa > 4 * bb)


def test_bad_input():
    with pytest.raises(ValueError, match="j1"):
        nonspinning_chart([1.5], [0.0], K)
    with pytest.raises(ValueError, match="inertia_ratio"):
        spinning_chart([2.5], [0.0], K)
