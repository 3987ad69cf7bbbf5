"""DOP853 (Dormand-Prince 8(5,3), Hairer's coefficients): tableau, order, error estimator,
and adaptive integration on the engine against analytic Kepler orbits."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate._ivp import dop853_coefficients as scipy_dop853

from spaceflight.simulate import dop853
from spaceflight.simulate.engine import OdeSystem, integrate
from spaceflight.simulate.events import EventSpec
from spaceflight.simulate.integrators import (
    IntegratorSettings,
    single_step_function,
    step_function,
)

GM_EARTH = 3.986004418e14  # m^3/s^2 (IERS 2010 / WGS-84 EGM96 value)


def _scalar_rhs() -> ca.Function:
    # y' = y cos t, y(0) = 1: y = exp(sin t)
    t, x, p = ca.SX.sym("t"), ca.SX.sym("x", 1), ca.SX.sym("p", 1)
    return ca.Function("f", [t, x, p], [x * ca.cos(t)])


def test_tableau_matches_scipy_transcription_and_order_conditions():
    # Two independent transcriptions of dop853.f (ours, SciPy's dop853_coefficients.py)
    a = np.zeros((12, 12))
    for i, row in enumerate(dop853.MATRIX):
        a[i, : len(row)] = row
    assert np.array_equal(a, scipy_dop853.A[:12, :12])
    assert np.array_equal(dop853.NODES, scipy_dop853.C[:12])
    assert np.array_equal(dop853.WEIGHTS, scipy_dop853.B)
    assert np.array_equal(dop853.ERROR_5, scipy_dop853.E5[:12])
    assert np.allclose(dop853.ERROR_3, scipy_dop853.E3[:12], rtol=0, atol=1e-16)
    # row sums c_i = sum_j a_ij; quadrature conditions sum_i b_i c_i^(k-1) = 1/k, k = 1..8
    c, b = np.array(dop853.NODES), np.array(dop853.WEIGHTS)
    assert np.max(np.abs(a.sum(axis=1) - c)) < 1e-14
    for k in range(1, 9):
        assert b @ c ** (k - 1) == pytest.approx(1.0 / k, abs=1e-14)
    # the estimators are differences of two consistent solutions: coefficients sum to 0
    assert abs(sum(dop853.ERROR_5)) < 1e-14 and abs(sum(dop853.ERROR_3)) < 1e-14


def test_measured_order_is_eight():
    # Global error of y' = y cos t on [0, 2] with n fixed steps; ratio of errors at h
    # and h/2 is 2^p with p = 8 (measured 8.08 and 8.02).
    single = single_step_function(_scalar_rhs(), "dop853")
    exact = math.exp(math.sin(2.0))
    errors = []
    for n in (4, 8, 16):
        h, y = 2.0 / n, 1.0
        for k in range(n):
            y = float(single(k * h, y, 0.0, h))
        errors.append(abs(y - exact))
    orders = [math.log2(e0 / e1) for e0, e1 in zip(errors, errors[1:], strict=False)]
    assert all(7.7 < p < 8.3 for p in orders), orders


def test_error_estimator_scales_as_h8_for_small_steps():
    # err = err5^2 / sqrt(err5^2 + 0.01 err3^2) with err5 ~ h^6, err3 ~ h^4: err ~ h^8 for
    # small steps (Hairer et al. 1993, II.10). One step from periapsis of a planar Kepler
    # orbit, e = 0.5, mu = 1 (measured slopes 8.42, 8.36, 8.16 as h halves from 0.1).
    t, x, p = ca.SX.sym("t"), ca.SX.sym("x", 4), ca.SX.sym("p", 1)
    rhs = ca.Function("kepler2d", [t, x, p],
                      [ca.vertcat(x[2:4], -x[0:2] / ca.norm_2(x[0:2]) ** 3)])
    x0 = [0.5, 0.0, 0.0, math.sqrt(3.0)]
    estimate = dop853.error_estimate_function(rhs)
    errs = [float(estimate(0.0, x0, 0.0, h, [1e-13, 1e-13])[1])
            for h in (0.05, 0.025, 0.0125)]
    slopes = [math.log2(e0 / e1) for e0, e1 in zip(errs, errs[1:], strict=False)]
    assert all(7.7 < s < 8.5 for s in slopes), slopes


def test_single_step_agrees_with_scipy_dop853_step():
    # One step of given size, ours against SciPy's DOP853 with tolerances loose enough that
    # its first step of h is accepted: same formula, same numbers to round-off.
    from scipy.integrate import DOP853

    h = 0.4
    solver = DOP853(lambda t, y: y * np.cos(t), 0.1, [1.3], 10.0, first_step=h,
                    max_step=h, rtol=1.0, atol=1.0)
    solver.step()
    ours = float(single_step_function(_scalar_rhs(), "dop853")(0.1, 1.3, 0.0, h))
    assert solver.t == pytest.approx(0.1 + h, abs=1e-15)
    assert ours == pytest.approx(float(solver.y[0]), rel=2e-15)


def _kepler_system() -> OdeSystem:
    t, x, p = ca.SX.sym("t"), ca.SX.sym("x", 6), ca.SX.sym("p", 1)
    r, v = x[0:3], x[3:6]
    acc = -p[0] * r / ca.norm_2(r) ** 3
    rhs = ca.Function("kepler", [t, x, p], [ca.vertcat(v, acc)])
    energy = ca.dot(v, v) / 2 - p[0] / ca.norm_2(r)
    momentum = ca.norm_2(ca.cross(r, v))
    return OdeSystem(
        rhs=rhs,
        events=ca.Function("ev", [t, x, p], [x[1]]),
        outputs=ca.Function("out", [t, x, p], [ca.vertcat(energy, momentum)]),
        output_names=("specific_energy_J_kg", "angular_momentum_m2_s"),
        event_specs=(EventSpec("ascending_x_axis", direction=1, action="stop"),),
    )


@pytest.mark.parametrize("eccentricity", [0.0, 0.7])
def test_kepler_orbit_energy_and_period_at_rtol_1e13(eccentricity):
    # Analytic two-body orbit (Vallado 2013, eqs. 1-31 and 2-14): started at periapsis,
    # r_p = a (1 - e), v_p = sqrt(mu (1 + e) / r_p); period T = 2 pi sqrt(a^3 / mu);
    # specific energy -mu / (2a). A geostationary-size orbit, a = 42,164 km (T = 86,164 s).
    a = 42164.0e3
    r_p = a * (1.0 - eccentricity)
    v_p = math.sqrt(GM_EARTH * (1.0 + eccentricity) / r_p)
    x0 = np.array([r_p, 0.0, 0.0, 0.0, v_p, 0.0])
    period = 2.0 * math.pi * math.sqrt(a**3 / GM_EARTH)
    system = _kepler_system()
    settings = IntegratorSettings(method="dop853", rtol=1e-13, atol=1e-9, step=10.0,
                                  max_step=math.inf)
    run = integrate(system, x0, np.array([GM_EARTH]), 1.5 * period, settings)
    assert run.failure is None
    assert [e.name for e in run.events] == ["ascending_x_axis"]
    # the y = 0 upward crossing after one revolution: to 1e-11 relative (1 microsecond)
    assert run.events[0].time_s == pytest.approx(period, rel=1e-11)
    # back at periapsis: 1e-10 relative (4 mm); energy and angular momentum to 1e-12
    assert np.max(np.abs(run.states[-1][:3] - x0[:3])) < 1e-10 * a
    out = np.asarray(system.outputs.map(len(run.times))(run.times, run.states.T,
                                                        GM_EARTH))
    energy = -GM_EARTH / (2.0 * a)
    assert np.max(np.abs(out[0] / energy - 1.0)) < 1e-12
    assert np.max(np.abs(out[1] / (r_p * v_p) - 1.0)) < 1e-12
    # an 8th-order method needs few steps: fewer than 200 attempts per revolution
    assert len(run.times) + run.steps_rejected < 200


def test_dop853_step_function_signature_and_bad_method():
    f = _kepler_system().rhs
    step = step_function(f, IntegratorSettings(method="dop853"))
    assert step.name_in() == ["z", "p", "t_end", "tol"]
    assert step.size1_out(1) == 6 + 3  # record = [t, x..., accepted, h]
    # the step never crosses t_end, and is a no-op there
    z0 = np.concatenate(([0.0, 100.0], [7e6, 0, 0, 0, 7546.0, 0]))
    z1, rec = step(z0, GM_EARTH, 30.0, [1e-10, 1e-6])
    assert float(rec[0]) == pytest.approx(30.0, abs=0.0) and float(rec[-2]) == 1.0
    z2, rec2 = step(z1, GM_EARTH, 30.0, [1e-10, 1e-6])
    assert float(rec2[-1]) == 0.0 and np.array_equal(np.asarray(z2)[2:], np.asarray(z1)[2:])
    with pytest.raises(ValueError, match="dop853"):
        IntegratorSettings(method="dop54")
