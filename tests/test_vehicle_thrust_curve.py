"""Tests of spaceflight.vehicle.thrust_curve (tabulated and constant rocket motors).

Reference values are hand calculations: mass flow :math:`\\dot m = T_{vac}/(g_0 I_{sp})`
(definition of specific impulse), Tsiolkovsky's rocket equation
:math:`\\Delta v = g_0 I_{sp} \\ln(m_0/m_1)` (Sutton & Biblarz 2017, eq. 4-6), the hand
integral of a trapezoidal thrust curve, and the exit-pressure term
:math:`T = T_{vac} - p_a A_e` (Sutton & Biblarz 2017, sec. 2.3).
"""

from __future__ import annotations

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from spaceflight.vehicle.data_files import DataFileError
from spaceflight.vehicle.propulsion import (
    STANDARD_GRAVITY,
    PropulsionModel,
    RocketEngine,
    evaluate_rocket,
)
from spaceflight.vehicle.thrust_curve import BURN_EDGE, ThrustCurve, thrust_curve_from_csv

G0 = 9.80665
SEA_LEVEL = 101_325.0
# Trapezoid: 0 -> 1000 N in 1 s, 1000 N until 3 s, down to 0 N at 4 s.
TRAPEZOID = ThrustCurve((0.0, 1000.0, 1000.0, 0.0), 250.0, 0.01, variable="time",
                        grid=(0.0, 1.0, 3.0, 4.0), name="trapezoid")


def _csv(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "motor.csv"
    path.write_text(text, encoding="utf-8")
    return path


def test_constant_motor_mass_flow_and_tsiolkovsky() -> None:
    motor = ThrustCurve(10.0e3, 300.0, burn_time=10.0)
    thrust, mdot = motor.evaluate(1.0, 0.0, time=5.0)
    assert float(thrust) == 10.0e3
    assert float(mdot) == pytest.approx(10.0e3 / (G0 * 300.0), rel=1e-15)  # 3.39905 kg/s
    assert motor.propellant_mass() == pytest.approx(10.0e3 * 10.0 / (G0 * 300.0), rel=1e-15)
    assert motor.total_impulse() == pytest.approx(1.0e5, rel=1e-15)
    # Gravity-free vacuum burn of a 100 kg vehicle, RK4 on the model's own expressions:
    # Tsiolkovsky dv = g0 Isp ln(m0 / m1), m1 = 100 - 33.9905 kg.
    v, m, dt = 0.0, 100.0, 0.01

    def rate(time: float, mass: float) -> tuple[float, float]:
        f, q = motor.evaluate(1.0, 0.0, time=time)
        return float(f) / mass, -float(q)

    for step in range(1000):
        t = step * dt  # the last stage k4 evaluates at 10.0 s exactly, inside the burn
        k1 = rate(t, m)
        k2 = rate(t + dt / 2, m + dt / 2 * k1[1])
        k3 = rate(t + dt / 2, m + dt / 2 * k2[1])
        k4 = rate(t + dt, m + dt * k3[1])
        v += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        m += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    m1 = 100.0 - 10.0e3 * 10.0 / (G0 * 300.0)
    assert m == pytest.approx(m1, abs=1e-9)
    assert v == pytest.approx(G0 * 300.0 * math.log(100.0 / m1), abs=1e-6)  # 1226.27 m/s


def test_trapezoid_total_impulse_and_propellant() -> None:
    # hand integral: 0.5*1*1000 + 2*1000 + 0.5*1*1000 = 3000 N s
    assert TRAPEZOID.total_impulse() == pytest.approx(3000.0, rel=1e-15)
    assert TRAPEZOID.propellant_mass() == pytest.approx(3000.0 / (G0 * 250.0), rel=1e-14)
    # at sea level the exit-pressure term acts during the 4 s burn
    assert TRAPEZOID.total_impulse(SEA_LEVEL) == pytest.approx(
        3000.0 - SEA_LEVEL * 0.01 * 4.0, rel=1e-14
    )
    # linear between nodes: 500 N at 0.5 s, 750 N at 3.25 s (vacuum)
    thrust, _ = TRAPEZOID.evaluate(1.0, 0.0, time=[0.5, 2.0, 3.25])
    np.testing.assert_allclose(thrust, [500.0, 1000.0, 750.0], rtol=1e-15)


def test_variable_isp_propellant_mass_against_the_log_integral() -> None:
    # T = 1000 N, Isp 200 -> 300 s over 10 s: m = T/(g0 dIsp/dt) ln(300/200) = 4.13459 kg
    motor = ThrustCurve((1000.0, 1000.0), (200.0, 300.0), variable="time", grid=(0.0, 10.0))
    assert motor.propellant_mass() == pytest.approx(1000.0 / (G0 * 10.0) * math.log(1.5),
                                                    rel=1e-14)
    # nearly constant Isp: the series branch, against the mean-value hand figure
    slow = ThrustCurve((1000.0, 1000.0), (300.0, 300.3), variable="time", grid=(0.0, 10.0))
    assert slow.propellant_mass() == pytest.approx(
        1000.0 / (G0 * 0.03) * math.log(300.3 / 300.0), rel=1e-14
    )


def test_exit_pressure_correction_at_sea_level() -> None:
    area = math.pi / 4 * 0.5**2
    motor = ThrustCurve(50.0e3, 280.0, area)
    thrust, mdot = motor.evaluate(1.0, SEA_LEVEL)
    assert float(thrust) == pytest.approx(50.0e3 - SEA_LEVEL * area, rel=1e-15)
    assert float(mdot) == pytest.approx(50.0e3 / (G0 * 280.0), rel=1e-15)
    # a sea-level curve gives its own thrust back at sea level, T_vac = T_SL + p_SL A_e
    sea = ThrustCurve.from_sea_level((40e3, 30e3), 280.0, area, variable="time",
                                     grid=(0.0, 5.0))
    assert sea.vacuum_thrust == pytest.approx((40e3 + SEA_LEVEL * area, 30e3 + SEA_LEVEL * area))
    thrust, _ = sea.evaluate(1.0, SEA_LEVEL, time=[0.0, 5.0])
    np.testing.assert_allclose(thrust, [40e3, 30e3], rtol=1e-14)


def test_one_implementation_with_the_rocket_engine() -> None:
    engine = RocketEngine(2279.0e3, 452.3, math.pi / 4 * 2.304**2)
    curve = ThrustCurve(engine.vacuum_thrust, engine.vacuum_specific_impulse,
                        engine.nozzle_exit_area)
    eta, p_a = np.array([0.3, 0.7, 1.0]), np.array([0.0, 5e4, SEA_LEVEL])
    for got, ref in zip(curve.evaluate(eta, p_a), evaluate_rocket(engine, eta, p_a),
                        strict=True):
        np.testing.assert_array_equal(got, ref)
    assert isinstance(curve, PropulsionModel)


def test_throttle_scales_mass_flow_and_burn_window() -> None:
    thrust, mdot = TRAPEZOID.evaluate([0.5, 1.0], 0.0, time=2.0)
    np.testing.assert_allclose(mdot, [500.0 / (G0 * 250.0), 1000.0 / (G0 * 250.0)], rtol=1e-15)
    np.testing.assert_allclose(thrust, [500.0, 1000.0], rtol=1e-15)
    # zero thrust and flow before ignition and after the last node (burnout), also at
    # sea level where the exit-pressure term would otherwise remain (the window's edges
    # are closed to within BURN_EDGE: a clock rounding errors past them still burns)
    thrust, mdot = TRAPEZOID.evaluate(
        1.0, SEA_LEVEL, time=[-2 * BURN_EDGE, 4.0 + 2 * BURN_EDGE, 100.0]
    )
    np.testing.assert_array_equal(thrust, 0.0)
    np.testing.assert_array_equal(mdot, 0.0)
    assert TRAPEZOID.end_time == 4.0 and TRAPEZOID.needs() == ("time",)
    t = ca.SX.sym("t")
    assert float(ca.Function("b", [t], [TRAPEZOID.burnout_expression(t)])(1.0)) == 3.0
    assert ThrustCurve(1e3, 300.0).burnout_expression(t) is None


def test_altitude_and_pressure_tables() -> None:
    by_altitude = ThrustCurve((900.0, 1000.0), (280.0, 310.0), 0.0, variable="altitude",
                              grid=(0.0, 20e3))
    thrust, mdot = by_altitude.evaluate(1.0, 0.0, altitude=[10e3, 50e3])
    np.testing.assert_allclose(thrust, [950.0, 1000.0], rtol=1e-15)  # edge value above 20 km
    assert float(mdot[0]) == pytest.approx(950.0 / (G0 * 295.0), rel=1e-15)
    assert by_altitude.needs() == ("altitude",)
    assert len(by_altitude.range_warnings([0.0, 30e3, 40e3], time=[0, 1, 2])) == 1
    with pytest.raises(ValueError, match="altitude"):
        by_altitude.expressions(1.0, 0.0, time=0.0)
    with pytest.raises(ValueError, match="trajectory"):
        by_altitude.total_impulse()
    by_pressure = ThrustCurve(1000.0, (300.0, 250.0), 0.0, variable="ambient_pressure",
                              grid=(0.0, SEA_LEVEL))
    _, mdot = by_pressure.evaluate(1.0, SEA_LEVEL / 2)
    assert float(mdot) == pytest.approx(1000.0 / (G0 * 275.0), rel=1e-15)
    p = ca.SX.sym("p")
    thrust_p, _ = by_pressure.expressions(1.0, p)
    assert ca.depends_on(thrust_p, p)


def test_from_csv_units_and_sea_level(tmp_path: Path) -> None:
    text = ("time_s,thrust_sea_level_kN,specific_impulse_vacuum_s\n"
            "0,0,240\n0.5,12,250\n2.5,10,250\n3.0,0,245\n")
    curve = thrust_curve_from_csv(_csv(tmp_path, text), thrust_column="thrust_sea_level",
                                  nozzle_exit_area=0.02)
    assert curve.grid == (0.0, 0.5, 2.5, 3.0)
    thrust, _ = curve.evaluate(1.0, SEA_LEVEL, time=[0.5, 2.5])
    np.testing.assert_allclose(thrust, [12e3, 10e3], rtol=1e-14)
    constant_isp = thrust_curve_from_csv(
        _csv(tmp_path, "time_s,thrust_vacuum_N\n0,100\n2,100\n"), vacuum_specific_impulse=200.0
    )
    assert constant_isp.propellant_mass() == pytest.approx(200.0 / (STANDARD_GRAVITY * 200.0))


@pytest.mark.parametrize(
    "text,column,match",
    [
        ("time_s,thrust_vacuum_N,specific_impulse_vacuum_s\n0.1,1,200\n1,1,200\n", "time",
         "start at 0"),
        ("time_s,thrust_vacuum_N,specific_impulse_vacuum_s\n0,-1,200\n1,1,200\n",
         "thrust_vacuum", ">= 0"),
        ("time_s,thrust_vacuum_N,specific_impulse_vacuum_s\n0,1,0\n1,1,200\n",
         "specific_impulse_vacuum", "> 0"),
        ("time_s,thrust_vacuum_N\n0,1\n1,1\n", "specific_impulse_vacuum", "headers found"),
        ("time_s,thrust_vacuum_N,specific_impulse_vacuum_s\n0,1,nan\n1,1,200\n",
         "specific_impulse_vacuum", "finite"),
    ],
)
def test_bad_csv(tmp_path: Path, text: str, column: str, match: str) -> None:
    path = _csv(tmp_path, text)
    with pytest.raises(DataFileError, match=match) as info:
        thrust_curve_from_csv(path)
    assert info.value.column == column and info.value.path == str(path)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"vacuum_thrust": 0.0}, "vacuum_thrust"),
        ({"vacuum_specific_impulse": -1.0}, "vacuum_specific_impulse"),
        ({"nozzle_exit_area": -0.1}, "nozzle_exit_area"),
        ({"burn_time": 0.0}, "burn_time"),
        ({"variable": "mach", "grid": (0, 1), "vacuum_thrust": (1, 2)}, "variable"),
        ({"variable": "time", "grid": (0, 2, 1), "vacuum_thrust": (1, 2, 3)}, "increasing"),
        ({"variable": "time", "grid": (0, 1), "vacuum_thrust": (1, 2, 3)}, "one per node"),
        ({"vacuum_thrust": (1.0, 2.0)}, "variable"),
        ({"min_throttle": 0.9, "max_throttle": 0.5}, "throttle"),
    ],
)
def test_bad_curves(kwargs: dict, match: str) -> None:
    base = {"vacuum_thrust": 1e3, "vacuum_specific_impulse": 300.0}
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        ThrustCurve(**base)


def test_burn_window_edges_closed_for_a_clock_rounding_past_them() -> None:
    # a step ending on the burnout instant evaluates its last stage a few rounding
    # errors past it (330 s = 230 s + 100 s on a 10 ms clock): still the full mass flow
    curve = ThrustCurve(52955.91, 270.0, 0.1, burn_time=100.0)
    flow = 52955.91 / (G0 * 270.0)
    time = np.array([-4e-14, 0.0, 100.0, 100.0 + 5.7e-14])
    thrust, mdot = curve.evaluate(1.0, 0.0, time=time)
    np.testing.assert_allclose(mdot, flow, rtol=1e-15)
    np.testing.assert_allclose(thrust, 52955.91, rtol=1e-15)
