"""Earth shapes and geodetic conversions."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.environment.shapes import (
    EARTH_REENTRY_TABLE1,
    EARTH_SPHERE,
    WGS84,
    Spheroid,
    altitude_function,
    altitude_numeric,
    ecef_to_geodetic,
    geodetic_to_ecef,
    sphere,
)


def test_wgs84_defining_and_derived_constants() -> None:
    # NIMA TR8350.2 (3rd ed., 2000), Tables 3.1 and 3.3: b = 6356752.3142 m, e^2 = 6.69437999014e-3
    assert WGS84.equatorial_radius == 6378137.0
    assert 1.0 / WGS84.flattening == pytest.approx(298.257223563, rel=1e-12)
    assert WGS84.polar_radius == pytest.approx(6356752.3142, abs=1e-4)
    assert WGS84.eccentricity_squared == pytest.approx(6.69437999014e-3, rel=1e-11)
    # seed 001, Table 1
    assert (EARTH_REENTRY_TABLE1.equatorial_radius, EARTH_REENTRY_TABLE1.polar_radius) == (
        6378135.0,
        6356912.0,
    )
    assert EARTH_SPHERE.is_sphere and not WGS84.is_sphere


def test_vallado_example_3_3() -> None:
    # Vallado (2013), Example 3-3: r_ECEF = (6524.834, 6862.875, 6448.296) km on WGS-84
    # -> geodetic latitude 34.352496 deg, longitude 46.4464 deg, height 5085.22 km.
    r = np.array([6524.834e3, 6862.875e3, 6448.296e3])
    for method in ("closed_form", "iterative"):
        lat, lon, h = ecef_to_geodetic(WGS84, r, method=method)
        assert np.degrees(lat) == pytest.approx(34.352496, abs=1e-6)
        assert np.degrees(lon) == pytest.approx(46.4464, abs=1e-4)
        assert h == pytest.approx(5085.22e3, abs=10.0)  # printed to 10 m


def test_surface_point_and_pole() -> None:
    # h = 0 on the equator at x = a and on the pole at z = b, by definition
    for shape in (WGS84, EARTH_REENTRY_TABLE1):
        for method in ("closed_form", "iterative"):
            lat, _, h = ecef_to_geodetic(
                shape, [[shape.equatorial_radius, 0, 0], [0, 0, shape.polar_radius]], method
            )
            np.testing.assert_allclose(h, 0.0, atol=1e-6)
            np.testing.assert_allclose(lat, [0.0, np.pi / 2], atol=1e-12)


@settings(max_examples=300, deadline=None)
@given(
    latitude=st.floats(-np.pi / 2, np.pi / 2),
    longitude=st.floats(-np.pi, np.pi),
    height=st.floats(-10e3, 1000e3),
)
def test_round_trip_and_methods_agree(latitude: float, longitude: float, height: float) -> None:
    r = geodetic_to_ecef(WGS84, latitude, longitude, height)
    lat_c, lon_c, h_c = ecef_to_geodetic(WGS84, r, "closed_form")
    lat_i, lon_i, h_i = ecef_to_geodetic(WGS84, r, "iterative")
    # < 1 mm in height and along the meridian (latitude error times a)
    assert abs(h_c - height) < 1e-3 and abs(h_i - height) < 1e-3
    assert abs(lat_c - latitude) * 6.4e6 < 1e-3 and abs(lat_i - latitude) * 6.4e6 < 1e-3
    assert abs(h_c - h_i) < 1e-3 and abs(lat_c - lat_i) * 6.4e6 < 1e-3
    if abs(latitude) < np.pi / 2 - 1e-6:
        assert abs(np.angle(np.exp(1j * (lon_c - longitude)))) < 1e-9


@settings(max_examples=200, deadline=None)
@given(latitude=st.floats(-np.pi / 2, np.pi / 2), height=st.floats(-10e3, 1000e3))
def test_altitude_from_geocentric(latitude: float, height: float) -> None:
    for shape in (WGS84, EARTH_REENTRY_TABLE1):
        radius, geocentric = shape.geocentric_from_geodetic(latitude, height)
        assert abs(altitude_numeric(shape, float(radius), float(geocentric)) - height) < 1e-3


def test_sphere_altitude_is_r_minus_radius() -> None:
    body = sphere(6371e3)
    np.testing.assert_allclose(
        altitude_numeric(body, [6371e3, 7e6], [0.3, -1.2]), [0.0, 7e6 - 6371e3], atol=1e-9
    )


def test_geocentric_latitude_of_surface_point() -> None:
    # on the surface tan(delta) = (1 - e^2) tan(phi) (Torge & Mueller 2012, eq. 4.11)
    phi = np.radians(45.0)
    radius, delta = WGS84.geocentric_from_geodetic(phi, 0.0)
    assert float(delta) == pytest.approx(
        np.arctan((1 - WGS84.eccentricity_squared) * np.tan(phi)), abs=1e-14
    )
    # the largest difference, 11.5 arc minutes near 45 deg (Torge & Mueller 2012, sec. 4.1.2)
    assert np.degrees(phi - float(delta)) * 60 == pytest.approx(11.5, abs=0.1)
    # the surface radius at that geocentric latitude is the distance of that surface point
    assert float(WGS84.surface_radius(delta)) == pytest.approx(float(radius), rel=1e-14)


def test_altitude_expression_has_finite_gradients() -> None:
    f = altitude_function(WGS84)
    x = ca.SX.sym("x", 2)
    grad = ca.Function("g", [x], [ca.gradient(f(x[0], x[1]), x)])
    for point in ([6378137.0, 0.0], [6356752.3, np.pi / 2], [6356752.3, -np.pi / 2], [7.4e6, 0.8]):
        value = np.asarray(grad(point)).ravel()
        assert np.all(np.isfinite(value))
        assert value[0] == pytest.approx(1.0, abs=1e-3)  # dh/dr close to 1


@pytest.mark.parametrize("a,b", [(-1.0, 1.0), (6e6, 6.1e6), (float("inf"), 6e6)])
def test_bad_spheroid_raises(a: float, b: float) -> None:
    with pytest.raises(ValueError, match="Spheroid"):
        Spheroid(a, b)


def test_bad_method_raises() -> None:
    with pytest.raises(ValueError, match="method"):
        ecef_to_geodetic(WGS84, [7e6, 0, 0], method="newton")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="iterations"):
        WGS84.altitude(7e6, 0.1, iterations=0)
