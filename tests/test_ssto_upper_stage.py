"""The SSTO's upper stage (seed 003 sec. IV.III-IV.IV, Table 2): released with 1 t in
the sized vehicle's 200 km circular orbit, it burns, coasts and circularises into a
600 km circular orbit, maximising its final mass (``ssto-upper-stage``).

Seed: "even for the high altitude h = 600 km orbits the final mass is still positive
and m_f >= 700 kg" (sec. IV.IV). Independent check: the minimum-propellant transfer
between coplanar circular orbits of radius ratio below 11.94 is the Hohmann transfer
(Curtis, *Orbital Mechanics for Engineering Students*, 3rd ed., sec. 6.2 and
eq. 6.4; Vallado, 4th ed., sec. 6.3.1): from 200 to 600 km above the equatorial radius,
delta-v = 226.35 m/s with the WGS-84 GM, so m_f = 1000 kg exp(-226.35 / (250 s g0)) =
911.81 kg. The optimum flies the finite-thrust (4.9 kN, 22 s burns) transfer in the
J2-J4 field, whose losses and gains are a fraction of a kilogram: the tolerance is 0.5 %
(4.6 kg, 11 m/s of delta-v).
"""

from __future__ import annotations

import math

import pytest

import spaceflight
from spaceflight.mission.optimize_case import EQUATORIAL_RADIUS

MU = 3.986004418e14  # WGS-84 GM, [m^3/s^2]
G0 = 9.80665  # [m/s^2]


def hohmann_final_mass(h1: float, h2: float, m0: float = 1000.0, isp: float = 250.0) -> float:
    """Final mass [kg] after an impulsive Hohmann transfer between circular orbits of
    altitudes ``h1``, ``h2`` [m] above the equatorial radius (Curtis eq. 6.4)."""
    r1, r2 = EQUATORIAL_RADIUS + h1, EQUATORIAL_RADIUS + h2
    a = 0.5 * (r1 + r2)
    dv = (math.sqrt(MU * (2 / r1 - 1 / a)) - math.sqrt(MU / r1)) + (
        math.sqrt(MU / r2) - math.sqrt(MU * (2 / r2 - 1 / a))
    )
    return m0 * math.exp(-dv / (isp * G0))


def test_upper_stage_reaches_600_km_with_at_least_700_kg(tmp_path) -> None:
    result = spaceflight.optimize("ssto-upper-stage", out=tmp_path)
    summary = result.summary
    assert summary["converged"], result.failure
    final_mass = summary["final"]["mass_kg"]
    assert final_mass >= 700.0  # the seed's number, sec. IV.IV
    assert final_mass == pytest.approx(hohmann_final_mass(200e3, 600e3), rel=0.005)
    orbit = summary["orbit"]
    assert orbit["semi_major_axis_m"] == pytest.approx(EQUATORIAL_RADIUS + 600e3, abs=1.0)
    assert orbit["eccentricity"] < 1e-6
    # the release orbit's plane is kept (no plane change pays): 52.03 deg
    assert orbit["inclination_deg"] == pytest.approx(52.03, abs=0.05)
    # three phases: burn, coast (no thrust), circularisation; times linked
    names = [p["name"] for p in summary["phases"]]
    assert names == ["burn", "coast", "circularisation"]
    for before, after in zip(summary["phases"], summary["phases"][1:], strict=False):
        assert after["start_time_s"] == pytest.approx(before["end_time_s"])
    coast = result.trajectory[result.trajectory["phase"] == "coast"]
    assert coast["mass_kg"].max() - coast["mass_kg"].min() < 1e-6
    # the engine flies the optimum (measured 1.4 m, 2e-4 m/s over 2,840 s)
    resim = summary["resimulation"]
    assert resim["max_position_error_m"] < 50.0 and resim["max_velocity_error_mps"] < 0.1
    assert (tmp_path / "plots" / "time_histories.png").is_file()
    assert (tmp_path / "plots" / "groundtrack.png").is_file()


def combined_plane_change_final_mass(
    h1: float, h2: float, delta_i: float, m0: float = 1000.0, isp: float = 250.0
) -> float:
    """Final mass [kg] after the two-impulse transfer between circular orbits of
    altitudes ``h1``, ``h2`` [m] that also turns the plane by ``delta_i`` [rad], split
    optimally between the two burns at the nodes.

    Each burn turns the velocity by its share of ``delta_i`` while changing its
    magnitude: ``dv = sqrt(v_a^2 + v_b^2 - 2 v_a v_b cos(di))`` (the law of cosines of a
    combined plane change; Curtis, 3rd ed., sec. 6.9), the split minimised numerically.
    """
    from scipy.optimize import minimize_scalar

    r1, r2 = EQUATORIAL_RADIUS + h1, EQUATORIAL_RADIUS + h2
    a = 0.5 * (r1 + r2)
    v1, v2 = math.sqrt(MU / r1), math.sqrt(MU / r2)
    vp, va = math.sqrt(MU * (2 / r1 - 1 / a)), math.sqrt(MU * (2 / r2 - 1 / a))

    def dv(share: float) -> float:
        first = math.sqrt(v1**2 + vp**2 - 2 * v1 * vp * math.cos(share * delta_i))
        return first + math.sqrt(va**2 + v2**2 - 2 * va * v2 * math.cos((1 - share) * delta_i))

    best = minimize_scalar(dv, bounds=(0.0, 1.0), method="bounded", options={"xatol": 1e-10})
    return m0 * math.exp(-best.fun / (isp * G0))


def sun_synchronous(a: float, j2: float = 1.08262668e-3) -> float:
    """Inclination [rad] of a circular orbit of radius ``a`` [m] whose J2 nodal rate,
    -3/2 n J2 (R/a)^2 cos i, equals the mean Sun's 2 pi / 365.2421897 d (Vallado, 4th ed.,
    eqs. 9-41, 9-42)."""
    n = math.sqrt(MU / a**3)
    sun = 2 * math.pi / (365.2421897 * 86400.0)
    return math.acos(-sun / (1.5 * n * j2 * (EQUATORIAL_RADIUS / a) ** 2))


def test_sun_synchronous_upper_stage_changes_plane_with_the_transfer(tmp_path) -> None:
    """``ssto-sso-upper-stage``: from the 200 km SSO (96.33 deg) to the 600 km SSO
    (97.79 deg, the J2 nodal rate of the mean Sun; Vallado eqs. 9-41, 9-42)."""
    result = spaceflight.optimize("ssto-sso-upper-stage", out=tmp_path)
    summary = result.summary
    assert summary["converged"], result.failure
    i1, i2 = sun_synchronous(EQUATORIAL_RADIUS + 200e3), sun_synchronous(EQUATORIAL_RADIUS + 600e3)
    assert math.degrees(i2) == pytest.approx(97.79, abs=0.01)
    orbit = summary["orbit"]
    assert orbit["inclination_deg"] == pytest.approx(math.degrees(i2), abs=1e-3)
    assert orbit["semi_major_axis_m"] == pytest.approx(EQUATORIAL_RADIUS + 600e3, abs=1.0)
    assert orbit["eccentricity"] < 1e-6
    final_mass = summary["final"]["mass_kg"]
    # the impulsive two-body optimum with the plane change split between the burns:
    # 885.18 kg (measured 887.88 kg, +0.30 %: J2's short-period term of the osculating
    # semi-major axis, (3/2) J2 R^2/a sin^2 i cos 2u, about 9 km, puts the release near
    # the ground track's apex and the arrival near a node on different mean orbits);
    # tolerance 0.5 %
    reference = combined_plane_change_final_mass(200e3, 600e3, i2 - i1)
    assert final_mass == pytest.approx(reference, rel=0.005)
    assert final_mass < hohmann_final_mass(200e3, 600e3) - 20.0  # the plane costs
    assert final_mass >= 700.0  # the seed's lower bound (sec. IV.IV)
    # the engine flies the optimum (measured 233 m, 0.31 m/s over 4,070 s)
    resim = summary["resimulation"]
    assert resim["max_position_error_m"] < 500.0 and resim["max_velocity_error_mps"] < 1.0
