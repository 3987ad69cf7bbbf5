"""CR3BP system: canonical units, libration points, Jacobi constant, linearisation at L1."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.dynamics.cr3bp import (
    collinear_coefficient,
    cr3bp_rhs,
    linear_collinear_eigenvalues,
    linear_collinear_matrix,
)
from spaceflight.environment.cr3bp import (
    SUN_EARTH_MOON_MASS_PARAMETER as MU,
)
from spaceflight.environment.cr3bp import (
    jacobi_constant,
    libration_point,
    libration_points,
    sun_earth_moon_system,
    system_from_gm,
)


def test_l1_distance_matches_richardson_1980():
    # Richardson (1980), Celest. Mech. 22, p. 250: mu = 3.040357143e-6 gives
    # gamma_L1 = 1.001090475e-2 (L1 distance from the Earth-Moon barycentre, in AU units).
    # Tolerance 5e-12 (half a unit of the last published digit), i.e. 0.75 m.
    gamma = 1.0 - MU - libration_point(MU, "L1")[0]
    assert gamma == pytest.approx(1.001090475e-2, abs=5e-12)
    assert libration_point(MU, "L1")[0] == pytest.approx(0.98998605, abs=5e-9)


def test_collinear_points_match_szebehely_series():
    # Szebehely (1967) sec. 4.5 / Murray & Dermott (1999) eqs. 3.83-3.84, alpha =
    # (mu / (3 (1 - mu)))^(1/3): r_L1 = alpha - alpha^2/3 - alpha^3/9 - 23 alpha^4/81,
    # r_L2 = alpha + alpha^2/3 - alpha^3/9 - 31 alpha^4/81 (+ O(alpha^5) ~ 1e-10);
    # L3: distance from the larger primary 1 - 7 mu / 12 (+ O(mu^3)).
    alpha = (MU / (3.0 * (1.0 - MU))) ** (1.0 / 3.0)
    r_l1 = alpha - alpha**2 / 3 - alpha**3 / 9 - 23 * alpha**4 / 81
    r_l2 = alpha + alpha**2 / 3 - alpha**3 / 9 - 31 * alpha**4 / 81
    points = libration_points(MU)
    assert 1.0 - MU - points["L1"][0] == pytest.approx(r_l1, abs=3 * alpha**5)
    assert points["L2"][0] - (1.0 - MU) == pytest.approx(r_l2, abs=3 * alpha**5)
    assert -MU - points["L3"][0] == pytest.approx(1.0 - 7.0 * MU / 12.0, abs=1e-12)


def test_triangular_points_are_equilateral():
    # Szebehely (1967) sec. 4.2: L4/L5 at (1/2 - mu, +-sqrt(3)/2) exactly.
    for mu in (MU, 0.01215, 0.3):
        pts = libration_points(mu)
        assert pts["L4"] == pytest.approx([0.5 - mu, math.sqrt(3) / 2, 0.0], abs=1e-13)
        assert pts["L5"] == pytest.approx([0.5 - mu, -math.sqrt(3) / 2, 0.0], abs=1e-13)


@settings(max_examples=30, deadline=None)
@given(mu=st.floats(min_value=1e-7, max_value=0.5))
def test_libration_points_are_equilibria(mu):
    for r in libration_points(mu).values():
        assert np.max(np.abs(cr3bp_rhs(np.concatenate([r, np.zeros(3)]), mu))) < 1e-11


def test_b_coefficient_and_seed_eigenvalues():
    # Seed 002 sec. 5.1: B_L1 = 4.06107; eigenvalues +-2.533, +-2.087i, +-2.015i.
    b = collinear_coefficient(MU, "L1")
    assert b == pytest.approx(4.06107, abs=5e-6)
    x = libration_point(MU, "L1")[0]
    assert b == pytest.approx((1 - MU) / abs(x + MU) ** 3 + MU / abs(x - 1 + MU) ** 3, rel=1e-14)
    closed = linear_collinear_eigenvalues(4.06107)
    numeric = np.linalg.eigvals(linear_collinear_matrix(4.06107))
    for lam in closed:
        assert np.min(np.abs(numeric - lam)) < 1e-12
    assert abs(closed[0].real - 2.533) < 1e-3
    assert abs(closed[4].imag - 2.015) < 1e-3
    # The seed prints 2.087; the exact value is 2.08645 (a last-digit rounding slip), so
    # this one matches to 1e-3 but not to half a unit of the third decimal.
    assert abs(closed[2].imag - 2.087) < 1e-3
    assert closed[2].imag == pytest.approx(2.08645, abs=1e-5)


def test_canonical_units():
    # Richardson (1980): 1/n with n = 1.990986606e-7 rad/s; 2 pi / n = one sidereal year
    # (365.25636 d, Astronomical Almanac), tolerance 1e-4 d = 9 s.
    s = sun_earth_moon_system()
    assert 2 * math.pi * s.time_unit / 86400 == pytest.approx(365.25636, abs=1e-4)
    gm_sun = 1.32712440018e20
    custom = system_from_gm(gm_sun, gm_sun * MU / (1 - MU), 1.495978714e11)
    assert custom.mass_parameter == pytest.approx(MU, rel=1e-12)
    assert custom.time_unit == pytest.approx(s.time_unit, rel=1e-5)
    with pytest.raises(ValueError, match="gm_secondary"):
        system_from_gm(1.0, 2.0, 1.0)
    with pytest.raises(ValueError, match="mass_parameter"):
        libration_point(0.7, "L1")


def test_jacobi_constant_of_l1_matches_potential():
    # At rest at L1, C = 2 Omega = x^2 + 2(1-mu)/r1 + 2 mu/r2 (Szebehely 1967, eq. 1.4-6).
    x = libration_point(MU, "L1")[0]
    expected = x**2 + 2 * (1 - MU) / abs(x + MU) + 2 * MU / abs(x - 1 + MU)
    assert jacobi_constant([x, 0, 0, 0, 0, 0], MU) == pytest.approx(expected, rel=1e-15)
