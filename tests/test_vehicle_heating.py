"""Tests of spaceflight.vehicle.heating."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pint
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.vehicle.heating import (
    CHAPMAN_EARTH,
    SEED001_HEAT_FLUX_COEFFICIENT,
    STEFAN_BOLTZMANN,
    SUTTON_GRAVES_EARTH,
    chapman_heat_flux,
    equivalent_nose_radius,
    evaluate_heat_flux,
    evaluate_wall_temperature,
    heat_flux_function,
    power_law_coefficient,
    power_law_heat_flux,
    radiative_equilibrium_wall_temperature,
    sutton_graves_heat_flux,
)

UREG = pint.UnitRegistry()


def test_published_constants() -> None:
    # Sutton & Graves 1971 (NASA TR R-376): k = 1.7415e-4 kg^0.5/m for Earth air
    # (also seed 003, eq. 1); CODATA 2018 sigma = 5.670374419e-8 W m^-2 K^-4 (exact);
    # seed 001 sec. 3: heat-flow constant 0.000164.
    assert SUTTON_GRAVES_EARTH == 1.7415e-4
    assert STEFAN_BOLTZMANN == 5.670374419e-8
    assert SEED001_HEAT_FLUX_COEFFICIENT == 0.000164
    assert CHAPMAN_EARTH == 1.83e-4  # Tauber 1989, NASA TP-2914


def test_units_of_seed_constant() -> None:
    # q = C rho^0.5 V^3 in W/m^2 requires C in kg^0.5 m^-1.5, i.e. k / sqrt(R_n).
    c = SEED001_HEAT_FLUX_COEFFICIENT * UREG("kg**0.5 / m**1.5")
    q = c * (1.0 * UREG("kg/m**3")) ** 0.5 * (1.0 * UREG("m/s")) ** 3
    assert q.to("W/m**2").magnitude == pytest.approx(SEED001_HEAT_FLUX_COEFFICIENT)
    k_over_sqrt_r = SUTTON_GRAVES_EARTH * UREG("kg**0.5/m") / (1.0 * UREG("m")) ** 0.5
    assert k_over_sqrt_r.dimensionality == c.dimensionality


def test_seed_constant_equivalent_nose_radius() -> None:
    # (1.7415e-4 / 1.64e-4)^2 = 1.1276 m; tolerance 1 mm.
    assert equivalent_nose_radius() == pytest.approx(1.1276, abs=1e-3)
    assert power_law_coefficient(equivalent_nose_radius()) == pytest.approx(1.64e-4, rel=1e-12)


def test_sutton_graves_worked_value() -> None:
    # Worked value: V = 7.8 km/s, h = 80 km with rho = 1.225 exp(-80/8.5) kg/m^3,
    # R_n = 0.5 m, k = 1.7415e-4 -> about 1.17 MW/m^2 (novasolver.jp "atmospheric
    # re-entry" Sutton-Graves calculator, default case). Tolerance 0.01 MW/m^2 (the
    # published figure's rounding).
    rho = 1.225 * math.exp(-80.0 / 8.5)
    q = float(evaluate_heat_flux(rho, 7800.0, "sutton_graves", nose_radius=0.5))
    assert q == pytest.approx(1.17e6, abs=0.01e6)


def test_seed_power_law_equals_sutton_graves_at_equivalent_radius() -> None:
    rho = np.array([1e-6, 3e-5, 2e-4])
    v = np.array([7500.0, 6000.0, 3000.0])
    seed = evaluate_heat_flux(rho, v, "power_law")
    sg = evaluate_heat_flux(rho, v, "sutton_graves", nose_radius=equivalent_nose_radius())
    np.testing.assert_allclose(seed, sg, rtol=1e-12)


def test_chapman_cold_wall_and_hot_wall_factor() -> None:
    # Cold wall: k_C/k = 1.83/1.7415 = 1.0508 times Sutton-Graves (Tauber 1989).
    rho, v, rn = 1e-4, 7000.0, 1.0
    cold = float(evaluate_heat_flux(rho, v, "chapman", nose_radius=rn))
    sg = float(evaluate_heat_flux(rho, v, "sutton_graves", nose_radius=rn))
    assert cold / sg == pytest.approx(1.83 / 1.7415, rel=1e-12)
    # Hot wall: factor 1 - cp Tw / (cp T + V^2/2) with cp = 1004.5 J/(kg K).
    hot = float(evaluate_heat_flux(rho, v, "chapman", nose_radius=rn,
                                   wall_temperature=1500.0, free_stream_temperature=220.0))
    factor = 1.0 - 1004.5 * 1500.0 / (1004.5 * 220.0 + 0.5 * v * v)
    assert hot == pytest.approx(cold * factor, rel=1e-12)


def test_wall_temperature_stefan_boltzmann_identity() -> None:
    # q = eps sigma (Tw^4 - Tinf^4) with sigma = 5.670374419e-8 (CODATA 2018):
    # eps = 0.8 (seed 003), Tw = 1500 K, Tinf = 250 K. Tolerance 1e-9 K.
    q = 0.8 * 5.670374419e-8 * (1500.0**4 - 250.0**4)
    assert float(evaluate_wall_temperature(q, 0.8, 250.0)) == pytest.approx(1500.0, abs=1e-9)
    # Black body radiating 1 W/m^2 into 0 K: T = sigma^(-1/4) = 64.80 K.
    assert float(evaluate_wall_temperature(1.0, 1.0)) == pytest.approx(64.80, abs=0.01)


def test_seed_heat_flux_limit_wall_temperature() -> None:
    # Seed 001's limit 440 kW/m^2 with seed 003's eps = 0.8 -> (q/(eps sigma))^0.25.
    t = float(evaluate_wall_temperature(440e3, 0.8))
    assert t == pytest.approx((440e3 / (0.8 * 5.670374419e-8)) ** 0.25, rel=1e-14)
    assert 1760.0 < t < 1770.0


@settings(max_examples=50, deadline=None)
@given(
    rho=st.floats(1e-9, 1.2),
    v=st.floats(100.0, 11000.0),
    rn=st.floats(0.05, 5.0),
)
def test_sutton_graves_scaling_property(rho: float, v: float, rn: float) -> None:
    # q ~ sqrt(rho / R_n) V^3: quadrupling rho and R_n leaves q unchanged; doubling V
    # multiplies it by 8.
    q = sutton_graves_heat_flux(rho, v, rn)
    assert sutton_graves_heat_flux(4 * rho, v, 4 * rn) == pytest.approx(q, rel=1e-12)
    assert sutton_graves_heat_flux(rho, 2 * v, rn) == pytest.approx(8 * q, rel=1e-12)


def test_expressions_are_differentiable_casadi() -> None:
    rho, v = ca.SX.sym("rho"), ca.SX.sym("v")
    q = power_law_heat_flux(rho, v)
    dq_dv = ca.Function("d", [rho, v], [ca.jacobian(q, v)])
    # d/dV (C rho^0.5 V^3) = 3 C rho^0.5 V^2
    assert float(dq_dv(1e-4, 7000.0)) == pytest.approx(3 * 1.64e-4 * 1e-2 * 7000.0**2)
    t = radiative_equilibrium_wall_temperature(q, 0.8)
    assert isinstance(t, ca.SX)
    assert isinstance(chapman_heat_flux(rho, v, 1.0, 1000.0, 200.0), ca.SX)
    assert heat_flux_function("sutton_graves", nose_radius=1.0).n_in() == 4


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: sutton_graves_heat_flux(1e-4, 7000.0, -1.0), "nose_radius"),
        (lambda: radiative_equilibrium_wall_temperature(1e5, 1.5), "emissivity"),
        (lambda: heat_flux_function("fay_riddell"), "model"),
        (lambda: power_law_heat_flux(1e-4, 7000.0, coefficient=0.0), "coefficient"),
    ],
)
def test_bad_input_raises(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()
