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
