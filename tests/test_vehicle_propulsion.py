"""Tests of spaceflight.vehicle.propulsion."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.vehicle.propulsion import (
    STANDARD_GRAVITY,
    PropulsionModel,
    RocketEngine,
    evaluate_rocket,
    rocket_function,
    rocket_thrust,
)

# RS-25D at 109 % power level (NASA / Aerojet Rocketdyne published data): vacuum
# thrust 2279 kN (512,300 lbf), sea-level thrust 1860 kN (418,000 lbf), Isp 452.3 s
# vacuum and 366 s at sea level, nozzle exit diameter 2.304 m (90.7 in).
RS25 = RocketEngine(
    vacuum_thrust=2279.0e3,
    vacuum_specific_impulse=452.3,
    nozzle_exit_area=math.pi / 4 * 2.304**2,
    name="RS-25D",
)


def test_rs25_sea_level_thrust_and_isp() -> None:
    thrust, mdot = evaluate_rocket(RS25, 1.0, 101_325.0)
    # Published 1860 kN; tolerance 10 kN (0.5 %: rounding of the published diameter
    # and thrusts).
    assert float(thrust) == pytest.approx(1860.0e3, abs=10e3)
    isp_sea_level = float(thrust) / (float(mdot) * STANDARD_GRAVITY)
    # Published 366 s; tolerance 3 s.
    assert isp_sea_level == pytest.approx(366.0, abs=3.0)
    # Mass flow T_vac / (g0 Isp_vac) = 513.8 kg/s (published ~514 kg/s per engine).
    assert float(mdot) == pytest.approx(2279.0e3 / (9.80665 * 452.3), rel=1e-12)


def test_vacuum_thrust_and_from_sea_level_round_trip() -> None:
    thrust, _ = evaluate_rocket(RS25, 1.0, 0.0)
    assert float(thrust) == pytest.approx(2279.0e3, rel=1e-14)
    other = RocketEngine.from_sea_level(
        float(evaluate_rocket(RS25, 1.0, 101_325.0)[0]), 452.3, RS25.nozzle_exit_area
    )
    assert other.vacuum_thrust == pytest.approx(RS25.vacuum_thrust, rel=1e-12)


@settings(max_examples=50, deadline=None)
@given(throttle=st.floats(0.0, 1.0), p_a=st.floats(0.0, 1.1e5))
def test_thrust_equation_property(throttle: float, p_a: float) -> None:
    # T + p_a A_e = eta T_vac (Sutton & Biblarz sec. 2.3), mdot linear in throttle.
    thrust, mdot = evaluate_rocket(RS25, throttle, p_a)
    assert float(thrust) + p_a * RS25.nozzle_exit_area == pytest.approx(
        throttle * RS25.vacuum_thrust, rel=1e-12, abs=1e-6
    )
    assert float(mdot) == pytest.approx(throttle * RS25.max_mass_flow_rate, rel=1e-12, abs=1e-12)


def test_casadi_expressions_and_protocol() -> None:
    eta, p = ca.SX.sym("eta"), ca.SX.sym("p")
    thrust, mdot = rocket_thrust(RS25, eta, p)
    assert float(ca.Function("d", [eta, p], [ca.jacobian(thrust, p)])(1.0, 0.0)) == (
        pytest.approx(-RS25.nozzle_exit_area)
    )
    assert isinstance(RS25, PropulsionModel)
    t2, _ = RS25.expressions(eta, p, mach=ca.SX.sym("mach"))
    assert ca.is_equal(ca.simplify(t2 - thrust), ca.SX(0))
    assert rocket_function(RS25).name_out() == ["thrust", "mass_flow_rate"]


def test_seed003_oms_engine() -> None:
    # Seed 003: 4.9 kN, Isp 250 s, exit diameter 1 m -> mdot = 1.999 kg/s.
    oms = RocketEngine(4.9e3, 250.0, math.pi / 4 * 1.0**2)
    assert oms.max_mass_flow_rate == pytest.approx(4.9e3 / (9.80665 * 250.0), rel=1e-12)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"vacuum_thrust": -1.0}, "vacuum_thrust"),
        ({"vacuum_specific_impulse": 0.0}, "vacuum_specific_impulse"),
        ({"nozzle_exit_area": -0.1}, "nozzle_exit_area"),
        ({"min_throttle": 0.8, "max_throttle": 0.5}, "throttle"),
    ],
)
def test_bad_engine_raises(kwargs: dict, match: str) -> None:
    base = {"vacuum_thrust": 1e5, "vacuum_specific_impulse": 300.0, "nozzle_exit_area": 0.5}
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        RocketEngine(**base)


def test_throttle_outside_range_raises() -> None:
    engine = RocketEngine(1e5, 300.0, 0.5, min_throttle=0.4, max_throttle=1.0)
    with pytest.raises(ValueError, match="throttle"):
        evaluate_rocket(engine, np.array([0.5, 1.2]), 0.0)
    with pytest.raises(ValueError, match="ambient_pressure"):
        evaluate_rocket(engine, 0.5, -1.0)
