"""Gravity field: analytic values, spherical vs Cartesian forms, gradient of the potential."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.environment.gravity import (
    EARTH_EGM96_J2_J4,
    EARTH_REENTRY_TABLE1,
    EARTH_WGS84_J2,
    GravityField,
    cartesian_function,
    potential_function,
)

MU = 3.986004418e14
RE = 6378137.0


def _unit_vectors(latitude: float, longitude: float) -> tuple[np.ndarray, np.ndarray]:
    up = np.array(
        [
            np.cos(latitude) * np.cos(longitude),
            np.cos(latitude) * np.sin(longitude),
            np.sin(latitude),
        ]
    )
    north = np.array(
        [
            -np.sin(latitude) * np.cos(longitude),
            -np.sin(latitude) * np.sin(longitude),
            np.cos(latitude),
        ]
    )
    return up, north


def test_point_mass_is_mu_over_r_squared() -> None:
    # Newton: |g| = mu / r^2, radial and inward.
    field = GravityField(mu=MU, equatorial_radius=RE)
    for r, lat in [(RE, 0.0), (7.0e6, 0.7), (4.2164e7, -1.2)]:
        g_r, g_n = field.evaluate_spherical(r, lat)
        assert g_r == pytest.approx(-MU / r**2, rel=1e-14)
        assert abs(g_n) < 1e-18
    # sea-level point-mass value 9.798 m/s^2 for the WGS-84 GM and a (Vallado 2013, sec. 8.6)
    assert -field.evaluate_spherical(RE, 0.0)[0] == pytest.approx(9.7983, abs=1e-4)


def test_j2_closed_form_equator_and_pole() -> None:
    # Vallado (2013) eq. 8-21 evaluated at the equator and the pole:
    # equator: g = -mu/r^2 [1 + 1.5 J2 (R/r)^2], pole: g = -mu/r^2 [1 - 3 J2 (R/r)^2].
    field = EARTH_WGS84_J2
    for r in (RE, 7.0e6):
        ratio2 = (RE / r) ** 2
        g_r, g_n = field.evaluate_spherical(r, 0.0)
        assert g_r == pytest.approx(-MU / r**2 * (1.0 + 1.5 * field.j2 * ratio2), rel=1e-14)
        assert abs(g_n) < 1e-15
        g_r, g_n = field.evaluate_spherical(r, np.pi / 2)
        assert g_r == pytest.approx(-MU / r**2 * (1.0 - 3.0 * field.j2 * ratio2), rel=1e-14)
        assert abs(g_n) < 1e-12
    # 45 deg: g_north = -3 mu/r^2 J2 (R/r)^2 sin(d) cos(d) = -1.5 mu J2 / R^2 at r = R
    _, g_n = field.evaluate_spherical(RE, np.pi / 4)
    assert g_n == pytest.approx(-1.5 * MU * field.j2 / RE**2, rel=1e-13)
    # J2 effect at the equator: about +0.0159 m/s^2 stronger attraction (1.5 J2 g)
    assert -field.evaluate_spherical(RE, 0.0)[0] - MU / RE**2 == pytest.approx(0.015912, abs=2e-6)


def test_j3_north_component_at_equator() -> None:
    # g_delta = -mu/r^2 J3 (R/r)^3 P3'(0), P3'(0) = -3/2  (from U of Vallado eq. 8-20)
    field = GravityField(mu=MU, equatorial_radius=RE, j3=-2.53265648533e-6)
    _, g_n = field.evaluate_spherical(7.0e6, 0.0)
    assert g_n == pytest.approx(1.5 * MU / 7.0e6**2 * field.j3 * (RE / 7.0e6) ** 3, rel=1e-13)


def test_j2_cartesian_matches_vallado_8_21() -> None:
    # a_x = -mu x/r^3 [1 - 1.5 J2 (R/r)^2 (5 z^2/r^2 - 1)],
    # a_z = -mu z/r^3 [1 - 1.5 J2 (R/r)^2 (5 z^2/r^2 - 3)]
    field = EARTH_WGS84_J2
    r_vec = np.array([-4.2e6, 3.1e6, 4.4e6])
    r = np.linalg.norm(r_vec)
    s2 = (r_vec[2] / r) ** 2
    k = 1.5 * field.j2 * (RE / r) ** 2
    expected = (
        -MU
        / r**3
        * r_vec
        * np.array([1 - k * (5 * s2 - 1), 1 - k * (5 * s2 - 1), 1 - k * (5 * s2 - 3)])
    )
    np.testing.assert_allclose(field.evaluate_cartesian(r_vec), expected, rtol=1e-13)


@settings(max_examples=200, deadline=None)
@given(
    radius=st.floats(6.3e6, 5.0e7),
    latitude=st.floats(-np.pi / 2, np.pi / 2),
    longitude=st.floats(-np.pi, np.pi),
)
def test_spherical_and_cartesian_forms_agree(
    radius: float, latitude: float, longitude: float
) -> None:
    field = EARTH_EGM96_J2_J4
    up, north = _unit_vectors(latitude, longitude)
    g_r, g_n = field.evaluate_spherical(radius, latitude)
    cartesian = field.evaluate_cartesian(radius * up)
    rotated = g_r * up + g_n * north
    assert np.max(np.abs(rotated - cartesian)) <= 1e-12 * np.linalg.norm(cartesian)


def test_cartesian_is_gradient_of_potential() -> None:
    field = EARTH_EGM96_J2_J4
    r = ca.SX.sym("r", 3)
    radius = ca.norm_2(r)
    u = field.potential(radius, ca.asin(r[2] / radius))
    gradient = ca.Function("grad", [r], [ca.gradient(u, r)])
    potential = ca.Function("u", [r], [u])
    rng = np.random.default_rng(4)
    for _ in range(20):
        point = rng.normal(size=3)
        point *= rng.uniform(6.4e6, 2.0e7) / np.linalg.norm(point)
        accel = field.evaluate_cartesian(point)
        # exact derivative of the potential expression
        np.testing.assert_allclose(
            np.asarray(gradient(point)).ravel(), accel, rtol=1e-12, atol=1e-15
        )
        # central finite differences, step 1 m: truncation ~ g''' h^2 ~ 1e-19 m/s^2
        numeric = np.array(
            [(float(potential(point + e)) - float(potential(point - e))) / 2.0 for e in np.eye(3)]
        )
        np.testing.assert_allclose(numeric, accel, rtol=0, atol=2e-7)


def test_functions_are_cached_and_symbolic() -> None:
    assert cartesian_function(EARTH_REENTRY_TABLE1) is cartesian_function(EARTH_REENTRY_TABLE1)
    assert potential_function(EARTH_REENTRY_TABLE1).n_in() == 2
    radius, latitude = ca.SX.sym("r"), ca.SX.sym("d")
    g_r, g_n = EARTH_REENTRY_TABLE1.spherical_components(radius, latitude)
    jac = ca.Function(
        "j", [radius, latitude], [ca.jacobian(ca.vertcat(g_r, g_n), ca.vertcat(radius, latitude))]
    )
    assert np.all(np.isfinite(np.asarray(jac(6.5e6, np.pi / 2))))


def test_reentry_table1_constants() -> None:
    # seed 001, Table 1
    assert EARTH_REENTRY_TABLE1.mu == 398602.0e9
    assert EARTH_REENTRY_TABLE1.equatorial_radius == 6378135.0
    assert EARTH_REENTRY_TABLE1.j2 == 0.0010827


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(mu=-1.0, equatorial_radius=RE),
        dict(mu=MU, equatorial_radius=0.0),
        dict(mu=MU, equatorial_radius=RE, j2=float("nan")),
    ],
)
def test_bad_parameters_raise(kwargs: dict) -> None:
    with pytest.raises(ValueError, match="GravityField"):
        GravityField(**kwargs)


def test_bad_evaluation_inputs_raise() -> None:
    with pytest.raises(ValueError, match="radius"):
        EARTH_WGS84_J2.evaluate_spherical(-1.0, 0.0)
    with pytest.raises(ValueError, match="shape"):
        EARTH_WGS84_J2.evaluate_cartesian([1.0, 2.0])
