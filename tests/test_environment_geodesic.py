"""Vincenty's inverse geodesic against its published worked example."""

from __future__ import annotations

import math

import pytest

from spaceflight.environment.geodesic import geodetic_from_geocentric_latitude, inverse_geodesic
from spaceflight.environment.shapes import WGS84, Spheroid


def _dms(d: float, m: float, s: float) -> float:
    return math.radians(d + m / 60 + s / 3600)


def test_flinders_peak_to_buninyong() -> None:
    # Vincenty (1975) as worked by Geoscience Australia (GDA technical manual): GRS 80,
    # Flinders Peak -37 57 03.72030, 144 25 29.52440 to Buninyong -37 39 10.15610,
    # 143 55 35.38390: s = 54 972.271 m, azimuth 306 52 05.37
    a, f = 6378137.0, 1 / 298.257222101
    grs80 = Spheroid(a, a * (1 - f))
    s, azimuth = inverse_geodesic(
        grs80,
        -_dms(37, 57, 3.72030),
        _dms(144, 25, 29.52440),
        -_dms(37, 39, 10.15610),
        _dms(143, 55, 35.38390),
    )
    assert s == pytest.approx(54972.271, abs=1e-3)
    assert azimuth == pytest.approx(_dms(306, 52, 5.37), abs=math.radians(0.01 / 3600))


def test_meridian_quarter_and_surface_latitude() -> None:
    # equator to pole along a meridian: the WGS-84 quarter meridian, 10 001 965.729 m, as
    # tabulated with the ellipsoid's derived constants (e.g. Torge & Mueller, Geodesy,
    # 4th ed., 2012, ch. 4)
    s, azimuth = inverse_geodesic(WGS84, 0.0, 0.0, math.radians(89.999999999), 0.0)
    assert s == pytest.approx(10001965.729, abs=0.01)
    assert azimuth == pytest.approx(0.0, abs=1e-9)
    # geocentric -> geodetic on the surface: 45 deg geodetic is 44.8076 deg geocentric
    geocentric = math.atan((1 - 1 / 298.257223563) ** 2 * math.tan(math.radians(45.0)))
    assert math.degrees(geodetic_from_geocentric_latitude(WGS84, geocentric)) == pytest.approx(
        45.0, abs=1e-12
    )
