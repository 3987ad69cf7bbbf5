"""Tests of spaceflight.frames states: orbital elements, spherical state, anomalies."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from spaceflight.frames.anomaly import (
    apoapsis_radius,
    eccentric_to_mean_anomaly,
    eccentric_to_true_anomaly,
    hyperbolic_to_mean_anomaly,
    hyperbolic_to_true_anomaly,
    mean_to_eccentric_anomaly,
    mean_to_hyperbolic_anomaly,
    mean_to_true_anomaly,
    orbital_period,
    periapsis_radius,
    true_to_eccentric_anomaly,
    true_to_hyperbolic_anomaly,
    true_to_mean_anomaly,
)
from spaceflight.frames.earth import OMEGA_EARTH_WGS84
from spaceflight.frames.elements import elements_to_cartesian
from spaceflight.frames.states import CartesianState, OrbitalElements, SphericalState

KM = 1e3
DEG = math.pi / 180
MU_VALLADO = 398600.4418e9  # [m^3/s^2], Vallado (2013) Example 2-5 (EGM-96 value)
MU_CURTIS = 398600e9  # [m^3/s^2], Curtis, Table A.3


def _wrap(angle: float) -> float:
    return math.remainder(angle, 2 * math.pi)


# ----------------------------------------------------------- published check values
def test_vallado_example_2_5_rv2coe():
    # Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., Example 2-5.
    # Published: p = 11067.790 km, a = 36127.343 km, e = 0.832853, i = 87.870 deg,
    # RAAN = 227.89 deg, omega = 53.38 deg, nu = 92.335 deg. Vallado works with rounded
    # intermediate values; tolerances: a, p 10 m; e 1e-6; i 0.002 deg; RAAN/omega
    # 0.01 deg (published to 2 decimals); nu 0.001 deg.
    r_I = np.array([6524.834, 6862.875, 6448.296]) * KM
    v_I = np.array([4.901327, 5.533756, -1.976341]) * KM
    el = CartesianState(r_I, v_I, "I").to_elements(MU_VALLADO)
    assert abs(el.semi_latus_rectum - 11067.790 * KM) < 10.0
    assert abs(el.semi_major_axis - 36127.343 * KM) < 10.0
    assert abs(el.eccentricity - 0.832853) < 1e-6
    assert abs(el.inclination - 87.870 * DEG) < 0.002 * DEG
    assert abs(el.raan - 227.89 * DEG) < 0.01 * DEG
    assert abs(el.argument_of_periapsis - 53.38 * DEG) < 0.01 * DEG
    assert abs(el.true_anomaly - 92.335 * DEG) < 0.001 * DEG


def test_vallado_example_2_6_coe2rv():
    # Vallado, 4th ed., Example 2-6: p = 11067.790 km, e = 0.83285, i = 87.87 deg,
    # RAAN = 227.89 deg, omega = 53.38 deg, nu = 92.335 deg ->
    # r = [6525.368, 6861.532, 6449.119] km, v = [4.902279, 5.533140, -1.975710] km/s.
    # Tolerance: half the last published digit, 0.5 m and 0.5 mm/s.
    e = 0.83285
    el = OrbitalElements(11067.790 * KM / (1 - e**2), e, 87.87 * DEG, 227.89 * DEG,
                         53.38 * DEG, 92.335 * DEG)  # fmt: skip
    state = el.to_cartesian(MU_VALLADO)
    np.testing.assert_allclose(state.position, np.array([6525.368, 6861.532, 6449.119]) * KM,
                               atol=0.5)  # fmt: skip
    np.testing.assert_allclose(
        state.velocity, np.array([4.902279, 5.533140, -1.975710]) * KM, atol=5e-4
    )


def test_curtis_example_4_3_state_to_elements():
    # Curtis, Orbital Mechanics for Engineering Students, Example 4.3 (2nd/3rd ed.):
    # r = [-6045, -3490, 2500] km, v = [-3.457, 6.618, 2.533] km/s, mu = 398600 ->
    # h = 58310 km^2/s, i = 153.2 deg, RAAN = 255.3 deg, e = 0.1712, omega = 20.07 deg,
    # theta = 28.45 deg, rp = 7284 km, ra = 10290 km, a = 8788 km, T = 2.278 h.
    # Tolerance: one unit of the last published digit (Curtis rounds intermediates).
    state = CartesianState(np.array([-6045.0, -3490.0, 2500.0]) * KM,
                           np.array([-3.457, 6.618, 2.533]) * KM)  # fmt: skip
    el = state.to_elements(MU_CURTIS)
    assert abs(el.specific_angular_momentum(MU_CURTIS) - 58310e6) < 10e6
    assert abs(el.inclination - 153.2 * DEG) < 0.1 * DEG
    assert abs(el.raan - 255.3 * DEG) < 0.1 * DEG
    assert abs(el.eccentricity - 0.1712) < 1e-4
    assert abs(el.argument_of_periapsis - 20.07 * DEG) < 0.01 * DEG
    assert abs(el.true_anomaly - 28.45 * DEG) < 0.01 * DEG
    assert abs(el.periapsis_radius - 7284 * KM) < 1 * KM
    assert abs(el.apoapsis_radius - 10290 * KM) < 10 * KM
    assert abs(el.semi_major_axis - 8788 * KM) < 1 * KM
    assert abs(orbital_period(el.semi_major_axis, MU_CURTIS) - 2.278 * 3600) < 0.001 * 3600


def test_curtis_example_4_7_hyperbolic_elements_to_state():
    # Curtis, Example 4.7: h = 80000 km^2/s, e = 1.4, i = 30 deg, RAAN = 40 deg,
    # omega = 60 deg, theta = 30 deg -> r = [-4040, 4815, 3629] km,
    # v = [-10.39, -4.772, 1.744] km/s. Tolerance: one unit of the last digit.
    h, e = 80000e6, 1.4
    a = (h**2 / MU_CURTIS) / (1 - e**2)
    el = OrbitalElements(a, e, 30 * DEG, 40 * DEG, 60 * DEG, 30 * DEG)
    state = el.to_cartesian(MU_CURTIS)
    np.testing.assert_allclose(state.position, np.array([-4040, 4815, 3629]) * KM, atol=1 * KM)
    published_v = np.array([-10.39, -4.772, 1.744]) * KM
    assert np.all(np.abs(state.velocity - published_v) < np.array([10.0, 1.0, 1.0]))  # [m/s]
    back = state.to_elements(MU_CURTIS)
    assert abs(back.true_anomaly - 30 * DEG) < 1e-12 and back.semi_major_axis < 0


def test_vallado_example_2_1_kepler_equation():
    # Vallado, 4th ed., Example 2-1: M = 235.4 deg, e = 0.4 -> E = 220.512074767522 deg.
    E = mean_to_eccentric_anomaly(235.4 * DEG, 0.4)
    assert abs(E / DEG - 220.512074767522) < 1e-10


def test_curtis_example_3_1_anomalies():
    # Curtis, Example 3.1: rp = 9600 km, ra = 21000 km, theta = 120 deg ->
    # e = 0.37255, E = 1.7281 rad, Me = 1.3601 rad, T = 18834 s, t = 4077 s.
    rp, ra = 9600 * KM, 21000 * KM
    a, e = 0.5 * (rp + ra), (ra - rp) / (ra + rp)
    assert abs(e - 0.37255) < 1e-5
    assert abs(true_to_eccentric_anomaly(120 * DEG, e) - 1.7281) < 1e-4
    M = true_to_mean_anomaly(120 * DEG, e)
    assert abs(M - 1.3601) < 1e-4
    period = orbital_period(a, MU_CURTIS)
    assert abs(period - 18834) < 1
    assert abs(M / (2 * math.pi) * period - 4077) < 1
    assert abs(periapsis_radius(a, e) - rp) < 1e-6 and abs(apoapsis_radius(a, e) - ra) < 1e-6


# ------------------------------------------------------------------ analytic identities
elliptic = st.tuples(
    st.floats(6.6e6, 5e7),  # a [m]
    st.floats(0.0, 0.95),  # e
    st.floats(0.0, math.pi),  # i
    st.floats(0.0, 2 * math.pi),  # RAAN
    st.floats(0.0, 2 * math.pi),  # omega
    st.floats(-math.pi, math.pi),  # nu
)


@settings(max_examples=200, deadline=None)
@given(elliptic)
def test_vis_viva_and_angular_momentum(values):
    # Vis-viva v^2 = mu (2/r - 1/a) and |r x v| = sqrt(mu p) (Vallado 2013, Sec. 1.3 and 2.2).
    el = OrbitalElements(*values)
    state = el.to_cartesian(MU_VALLADO)
    r = np.linalg.norm(state.position)
    v2 = state.velocity @ state.velocity
    assert abs(v2 - MU_VALLADO * (2 / r - 1 / el.semi_major_axis)) < 1e-9 * v2
    h = np.linalg.norm(np.cross(state.position, state.velocity))
    assert abs(h - el.specific_angular_momentum(MU_VALLADO)) < 1e-12 * h


def _position_error(el: OrbitalElements, other: OrbitalElements, mu: float) -> float:
    a, b = el.to_cartesian(mu), other.to_cartesian(mu)
    return float(np.linalg.norm(a.position - b.position))


@settings(max_examples=300, deadline=None)
@given(elliptic)
def test_cartesian_elements_round_trip(values):
    # Cartesian -> elements -> Cartesian: position to 1e-6 m, velocity to 1e-9 m/s
    # (relative 1e-13), for all inclinations (prograde and retrograde).
    state = OrbitalElements(*values).to_cartesian(MU_VALLADO)
    back = state.to_elements(MU_VALLADO).to_cartesian(MU_VALLADO)
    scale = np.linalg.norm(state.position)
    assert np.linalg.norm(back.position - state.position) < 1e-13 * scale + 1e-6
    assert np.linalg.norm(back.velocity - state.velocity) < 1e-9 * 1e3


@settings(max_examples=200, deadline=None)
@given(elliptic.filter(lambda v: 1e-3 < v[1] and 1e-3 < v[2] < math.pi - 1e-3))
def test_elements_round_trip_generic(values):
    # Away from the special cases every element comes back: a to 1e-6 m, angles to
    # 1e-9 rad.
    el = OrbitalElements(*values)
    back = el.to_cartesian(MU_VALLADO).to_elements(MU_VALLADO)
    assert abs(back.semi_major_axis - el.semi_major_axis) < 1e-6 + 1e-14 * el.semi_major_axis
    assert abs(back.eccentricity - el.eccentricity) < 1e-12
    for name in ("inclination", "raan", "argument_of_periapsis", "true_anomaly"):
        assert abs(_wrap(getattr(back, name) - getattr(el, name))) < 1e-9, name


@settings(max_examples=200, deadline=None)
@given(elliptic, st.floats(1e-10, 1e-8), st.sampled_from([0.0, 1.0]))
def test_near_circular_and_near_equatorial_round_trip(values, small, retro):
    # e ~ 1e-9 and i ~ 1e-9 (or pi - 1e-9): individual angles are ill-conditioned
    # (error ~ 1e-16 / small), but the well-defined combinations come back:
    # argument of latitude (omega + nu), longitude of periapsis for i ~ 0, and the
    # position to 1e-6 m.
    a, _, _, raan, argp, nu = values
    inclination = retro * math.pi + (1 - 2 * retro) * small
    el = OrbitalElements(a, small, inclination, raan, argp, nu)
    back = el.to_cartesian(MU_VALLADO).to_elements(MU_VALLADO)
    assert abs(back.eccentricity - small) < 1e-12
    assert abs(back.inclination - inclination) < 1e-12
    sign = 1 - 2 * retro  # retrograde equatorial: longitudes measured the other way
    true_longitude = raan + sign * (argp + nu)
    back_longitude = back.raan + sign * (back.argument_of_periapsis + back.true_anomaly)
    assert abs(_wrap(back_longitude - true_longitude)) < 1e-6
    assert _position_error(el, back, MU_VALLADO) < 1e-6


@pytest.mark.parametrize("inclination", [0.0, math.pi])
def test_exactly_equatorial_circular_convention_and_strict(inclination):
    el = OrbitalElements(7e6, 0.0, inclination, 0.7, 0.4, 1.1)
    state = el.to_cartesian(MU_VALLADO)
    back = state.to_elements(MU_VALLADO)
    assert back.raan == 0.0 and back.argument_of_periapsis == 0.0
    assert _position_error(el, back, MU_VALLADO) < 1e-6
    with pytest.raises(ValueError, match="RAAN .* undefined"):
        state.to_elements(MU_VALLADO, strict=True)
    inclined = OrbitalElements(7e6, 0.0, 0.5, 0.7, 0.4, 1.1).to_cartesian(MU_VALLADO)
    with pytest.raises(ValueError, match="argument of periapsis .* undefined"):
        inclined.to_elements(MU_VALLADO, strict=True)
    assert abs(inclined.to_elements(MU_VALLADO).true_anomaly - 1.5) < 1e-12  # = omega + nu


@settings(max_examples=100, deadline=None)
@given(st.floats(1.05, 5.0), st.floats(0.0, math.pi), st.floats(-0.95, 0.95))
def test_hyperbolic_round_trip(e, inclination, fraction):
    nu = fraction * math.acos(-1 / e)  # inside the asymptotes
    el = OrbitalElements(-2e7, e, inclination, 1.0, 2.0, nu)
    back = el.to_cartesian(MU_VALLADO).to_elements(MU_VALLADO)
    assert abs(back.semi_major_axis - el.semi_major_axis) < 1e-5
    assert abs(back.true_anomaly - nu) < 1e-9


def test_invalid_elements_and_states_are_rejected():
    with pytest.raises(ValueError, match="eccentricity must be >= 0"):
        OrbitalElements(7e6, -0.1, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="parabola"):
        OrbitalElements(7e6, 1.0, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="semi_major_axis must be < 0"):
        OrbitalElements(7e6, 1.5, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="inclination must be in"):
        OrbitalElements(7e6, 0.1, 3.5, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="asymptotes"):
        OrbitalElements(-7e6, 2.0, 0.0, 0.0, 0.0, math.radians(150))
    r = np.array([7e6, 0.0, 0.0])
    with pytest.raises(ValueError, match="rectilinear"):
        CartesianState(r, np.array([1e3, 0.0, 0.0])).to_elements(MU_VALLADO)
    v_parabolic = math.sqrt(2 * MU_VALLADO / 7e6)
    with pytest.raises(ValueError, match="parabolic"):
        CartesianState(r, np.array([0.0, v_parabolic, 0.0])).to_elements(MU_VALLADO)
    with pytest.raises(ValueError, match="frame 'I'"):
        CartesianState(r, np.array([0.0, 7e3, 0.0]), "E").to_elements(MU_VALLADO)
    with pytest.raises(ValueError, match="frame must be"):
        CartesianState(r, r, "B")  # type: ignore[arg-type]


def test_elements_to_cartesian_symbolic():
    a = ca.SX.sym("a")
    nu = ca.SX.sym("nu")
    r_I, v_I = elements_to_cartesian(a, 0.1, 0.5, 1.0, 2.0, nu, MU_VALLADO)
    f = ca.Function("f", [a, nu], [r_I, v_I])
    r_num, v_num = elements_to_cartesian(7e6, 0.1, 0.5, 1.0, 2.0, 0.3, MU_VALLADO)
    r_sym, v_sym = f(7e6, 0.3)
    np.testing.assert_allclose(np.array(r_sym).ravel(), r_num, atol=1e-6)
    np.testing.assert_allclose(np.array(v_sym).ravel(), v_num, atol=1e-9)


# ------------------------------------------------------------------------ anomalies
@settings(max_examples=300, deadline=None)
@given(st.floats(-20.0, 20.0), st.floats(0.0, 0.99))
def test_kepler_solver_satisfies_kepler_equation(mean_anomaly, e):
    E = mean_to_eccentric_anomaly(mean_anomaly, e)
    assert abs(E - e * math.sin(E) - mean_anomaly) < 1e-12
    assert abs(eccentric_to_mean_anomaly(E, e) - mean_anomaly) < 1e-12
    nu = mean_to_true_anomaly(mean_anomaly, e)
    assert abs(true_to_mean_anomaly(nu, e) - mean_anomaly) < 1e-9
    assert abs(eccentric_to_true_anomaly(true_to_eccentric_anomaly(nu, e), e) - nu) < 1e-9


@settings(max_examples=200, deadline=None)
@given(st.floats(-50.0, 50.0), st.floats(1.01, 10.0))
def test_hyperbolic_kepler_solver(mean_anomaly, e):
    H = mean_to_hyperbolic_anomaly(mean_anomaly, e)
    assert abs(hyperbolic_to_mean_anomaly(H, e) - mean_anomaly) < 1e-12 * max(1, abs(mean_anomaly))
    nu = hyperbolic_to_true_anomaly(H, e)
    assume(abs(H) < 15)  # tanh saturates beyond; nu -> asymptote
    assert abs(true_to_hyperbolic_anomaly(nu, e) - H) < 1e-7 * max(1, abs(H))


def test_anomaly_input_errors():
    with pytest.raises(ValueError, match="eccentricity must be in"):
        mean_to_eccentric_anomaly(1.0, 1.2)
    with pytest.raises(ValueError, match="eccentricity must be > 1"):
        mean_to_hyperbolic_anomaly(1.0, 0.5)
    with pytest.raises(ValueError, match="open orbits|eccentricity must be in"):
        apoapsis_radius(-7e6, 1.5)
    with pytest.raises(ValueError, match="asymptotes"):
        true_to_hyperbolic_anomaly(math.radians(170), 1.5)


# ------------------------------------------------------------------ spherical state
spherical = st.tuples(
    st.floats(6.3e6, 4e7),
    st.floats(-math.pi, math.pi),
    st.floats(-1.5, 1.5),  # latitude, away from the poles
    st.floats(1.0, 1e4),
    st.floats(-1.5, 1.5),  # flight-path angle, away from vertical
    st.floats(0.0, 2 * math.pi - 1e-9),
)


@settings(max_examples=300, deadline=None)
@given(spherical, st.floats(0.0, 1e5), st.floats(0.0, 2 * math.pi))
def test_spherical_inertial_round_trip(values, t, era0):
    state = SphericalState(*values)
    inertial = state.to_inertial(t, era0, OMEGA_EARTH_WGS84)
    back = inertial.to_spherical(t, era0, OMEGA_EARTH_WGS84)
    assert abs(back.radius - state.radius) < 1e-6  # [m]
    assert abs(back.speed - state.speed) < 1e-9 * 1e4  # [m/s]
    for name in ("longitude", "latitude", "flight_path_angle", "heading"):
        assert abs(_wrap(getattr(back, name) - getattr(state, name))) < 1e-9, name  # [rad]


def test_spherical_geometry_identities():
    # Analytic: at the equator/prime meridian, due-east horizontal flight is +y in E;
    # a 30 deg climb heading north at (0, 0) has v_E = V [sin30, 0, cos30].
    east = SphericalState(7e6, 0.0, 0.0, 100.0, 0.0, math.pi / 2).to_earth_fixed()
    np.testing.assert_allclose(east.position, [7e6, 0, 0])
    np.testing.assert_allclose(east.velocity, [0, 100.0, 0], atol=1e-12)
    climb = SphericalState(7e6, 0.0, 0.0, 100.0, math.radians(30), 0.0).to_earth_fixed()
    np.testing.assert_allclose(climb.velocity, [50.0, 0.0, 100 * math.cos(math.radians(30))],
                               atol=1e-12)  # fmt: skip
    # Inertial speed of a body at rest on the equator: omega_E R (transport theorem).
    rest = SphericalState(6378137.0, 0.3, 0.0, 0.0, 0.0, 0.0).to_inertial(
        0.0, 0.0, OMEGA_EARTH_WGS84
    )
    assert abs(np.linalg.norm(rest.velocity) - OMEGA_EARTH_WGS84 * 6378137.0) < 1e-9


def test_spherical_undefined_cases_raise():
    vertical = CartesianState([7e6, 0, 0], [100.0, 0, 0], "E")
    with pytest.raises(ValueError, match="heading is undefined"):
        vertical.to_spherical()
    s = vertical.to_spherical(heading_when_undefined=1.0)
    assert s.heading == 1.0 and abs(s.flight_path_angle - math.pi / 2) < 1e-15
    with pytest.raises(ValueError, match="pole"):
        CartesianState([0, 0, 7e6], [100.0, 0, 0], "E").to_spherical()
    with pytest.raises(ValueError, match="omega_E"):
        CartesianState([7e6, 0, 0], [0, 7e3, 0], "I").to_spherical()
    with pytest.raises(ValueError, match="latitude must be in"):
        SphericalState(7e6, 0.0, 2.0, 1.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="radius must be > 0"):
        SphericalState(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)


def test_states_are_immutable():
    state = CartesianState([7e6, 0, 0], [0, 7e3, 0])
    with pytest.raises(ValueError):
        state.position[0] = 1.0
    with pytest.raises(AttributeError):
        state.frame = "E"  # type: ignore[misc]
