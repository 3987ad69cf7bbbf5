"""Tests of spaceflight.frames.earth: Earth rotation angle and frame transforms."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.frames.dcm import check_dcm, rot2, rot3
from spaceflight.frames.earth import (
    OMEGA_EARTH_WGS84,
    dcm_EI,
    dcm_LE,
    dcm_LE_enu,
    earth_fixed_to_inertial,
    earth_rotation_angle,
    inertial_to_earth_fixed,
)


def test_era_sofa_check_value():
    # SOFA t_sofa.c, test of iauEra00(2400000.5, 54388.0): 0.4022837240028158102 rad,
    # tolerance there 1e-12 rad.
    assert abs(earth_rotation_angle(2400000.5, 54388.0) - 0.4022837240028158102) < 1e-12
    assert abs(earth_rotation_angle(2400000.5 + 54388.0) - 0.4022837240028158102) < 1e-9


def test_era_at_j2000_and_sidereal_rate():
    # IERS Conventions (2010) eq. 5.15: ERA(J2000.0 UT1) = 2 pi 0.7790572732640 rad, and
    # the angle advances 2 pi * 1.00273781191135448 per UT1 day, i.e. one turn per
    # stellar day of 86164.098903691 s (IERS; Capitaine et al. 2000), 1 us tolerance.
    assert abs(earth_rotation_angle(2451545.0) - 2 * math.pi * 0.7790572732640) < 1e-12
    rate = 2 * math.pi * 1.00273781191135448 / 86400.0
    assert abs(2 * math.pi / rate - 86164.098903691) < 1e-6
    assert abs(rate - OMEGA_EARTH_WGS84) < 5e-12  # WGS-84: 7.292115e-5, half last digit
    one_day = earth_rotation_angle(2451546.0) - earth_rotation_angle(2451545.0)
    assert abs(one_day % (2 * math.pi) - 2 * math.pi * 0.00273781191135448) < 1e-12
    with pytest.raises(ValueError, match="jd_ut1"):
        earth_rotation_angle(float("nan"))


def test_dcm_EI_is_rot3_of_the_angle():
    np.testing.assert_allclose(dcm_EI(100.0, 0.5, 1e-3), rot3(0.6), atol=1e-15)


@settings(max_examples=200, deadline=None)
@given(
    st.tuples(*[st.floats(-1e7, 1e7)] * 3),
    st.tuples(*[st.floats(-1e4, 1e4)] * 3),
    st.floats(0.0, 1e6),
    st.floats(0.0, 2 * math.pi),
)
def test_inertial_earth_fixed_round_trip(r, v, t, era0):
    r_I, v_I = np.array(r), np.array(v)
    r_E, v_E = inertial_to_earth_fixed(r_I, v_I, t, era0, OMEGA_EARTH_WGS84)
    r_back, v_back = earth_fixed_to_inertial(r_E, v_E, t, era0, OMEGA_EARTH_WGS84)
    np.testing.assert_allclose(r_back, r_I, atol=1e-8)  # [m]
    np.testing.assert_allclose(v_back, v_I, atol=1e-11)  # [m/s]


def test_point_fixed_on_earth_has_zero_earth_relative_velocity():
    # Transport theorem (Vallado 2013, Sec. 3.7): a point fixed in E moves in I with
    # v_I = omega x r_I; its Earth-relative velocity is zero. Check by a central
    # difference of r_I(t) = dcm_EI(t)^T r_E (h = 0.1 s: truncation ~4e-9 m/s,
    # round-off ~5e-9 m/s).
    r_E = np.array([4e6, 3e6, 4e6])
    h, t = 0.1, 1234.0
    r_I = lambda time: dcm_EI(time, 0.3, OMEGA_EARTH_WGS84).T @ r_E  # noqa: E731
    v_I = (r_I(t + h) - r_I(t - h)) / (2 * h)
    _, v_E = inertial_to_earth_fixed(r_I(t), v_I, t, 0.3, OMEGA_EARTH_WGS84)
    np.testing.assert_allclose(v_E, 0.0, atol=1e-7)


@settings(max_examples=100, deadline=None)
@given(st.floats(-math.pi / 2, math.pi / 2), st.floats(-math.pi, math.pi))
def test_ned_and_enu_geometry(latitude, longitude):
    ned = dcm_LE(latitude, longitude)
    check_dcm(ned, tolerance=1e-14)
    up = np.array([
        math.cos(latitude) * math.cos(longitude),
        math.cos(latitude) * math.sin(longitude),
        math.sin(latitude),
    ])  # fmt: skip
    np.testing.assert_allclose(ned[2], -up, atol=1e-15)  # down is -radial
    assert abs(ned[1, 2]) < 1e-15 and ned[0, 2] >= -1e-15  # east horizontal, north to +z
    # Stevens, Lewis & Johnson Sec. 1.6: C_NED/ECEF = R2(-lat - pi/2) R3(lon)
    np.testing.assert_allclose(ned, rot2(-latitude - math.pi / 2) @ rot3(longitude),
                               atol=1e-15)  # fmt: skip
    enu = dcm_LE_enu(latitude, longitude)
    check_dcm(enu, tolerance=1e-14)
    np.testing.assert_allclose(enu, np.array([ned[1], ned[0], -ned[2]]), atol=1e-15)


def test_symbolic_transforms():
    r = ca.MX.sym("r", 3)
    v = ca.MX.sym("v", 3)
    t = ca.MX.sym("t")
    r_E, v_E = inertial_to_earth_fixed(r, v, t, 0.2, OMEGA_EARTH_WGS84)
    f = ca.Function("f", [r, v, t], [r_E, v_E])
    r0, v0 = np.array([7e6, 1e5, -2e5]), np.array([10.0, 7.5e3, 100.0])
    r_num, v_num = inertial_to_earth_fixed(r0, v0, 500.0, 0.2, OMEGA_EARTH_WGS84)
    r_sym, v_sym = f(r0, v0, 500.0)
    np.testing.assert_allclose(np.array(r_sym).ravel(), r_num, atol=1e-8)
    np.testing.assert_allclose(np.array(v_sym).ravel(), v_num, atol=1e-11)
