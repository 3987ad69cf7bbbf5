"""CR3BP propagation, the isee3-l1-linear case and the halo generator."""

from __future__ import annotations

import tomllib
from importlib import resources

import numpy as np
import pytest

from spaceflight.analysis.halo import halo_orbit, richardson_halo_guess, run_halo_case
from spaceflight.environment.cr3bp import jacobi_constant, sun_earth_moon_system
from spaceflight.io.casefile import validate_case
from spaceflight.mission.cr3bp import Cr3bpHaloCase, Cr3bpPropagationCase
from spaceflight.simulate.cr3bp import propagate_cr3bp, run_cr3bp_case

SYSTEM = sun_earth_moon_system()
MU = SYSTEM.mass_parameter


def _shipped(name, cls):
    text = resources.files("spaceflight").joinpath(f"cases/{name}.toml").read_text()
    return validate_case(cls, tomllib.loads(text), name)


@pytest.fixture(scope="module")
def halo():
    return halo_orbit(SYSTEM, 120000e3)


def test_halo_is_periodic(halo):
    # Differential correction converges: the state returns to itself after one period
    # within 1e-9 canonical (150 m, 3e-5 m/s).
    orbit, _ = halo
    sol = propagate_cr3bp(orbit.initial_state, MU, orbit.period,
                          relative_tolerance=1e-13, absolute_tolerance=1e-14)
    assert np.max(np.abs(sol.y[:, -1] - orbit.initial_state)) < 1e-9
    assert orbit.closure_error < 1e-9


def test_jacobi_constant_conserved_over_one_period(halo):
    # Conservation of the Jacobi integral (Szebehely 1967, eq. 1.4-6): 1e-10 relative.
    orbit, _ = halo
    sol = propagate_cr3bp(orbit.initial_state, MU, orbit.period, np.linspace(0, orbit.period, 200))
    c = jacobi_constant(sol.y.T, MU)
    assert np.max(np.abs(c / c[0] - 1.0)) < 1e-10


def test_halo_period_and_shape_match_isee3(halo):
    # Farquhar, Muhonen & Richardson (1977/79), ISEE-3 halo: Ax ~ 206,000 km,
    # Ay ~ 665,000 km, Az = 120,000 km, period ~ 178 days. Tolerance 1 day / 2 %.
    orbit, guess = halo
    period_days = orbit.period * SYSTEM.time_unit / 86400
    assert period_days == pytest.approx(178.0, abs=1.0)
    # Richardson's third-order period is within 0.5 day of the corrected one
    assert guess.period * SYSTEM.time_unit / 86400 == pytest.approx(period_days, abs=0.5)
    # Sun-Earth L1 halos are unstable with one large stability index (Howell 1984,
    # Fig. 7 order of magnitude 1e2-1e3) and one near 1.
    nu1, nu2 = orbit.stability_indices
    assert 100 < nu1 < 3000
    assert abs(nu2) < 1.0 + 1e-6


def test_isee3_halo_case_summary():
    result = run_halo_case(_shipped("isee3-halo", Cr3bpHaloCase))
    s = result.summary
    assert s["max_abs_z_km"] == pytest.approx(120000.0, abs=1e-3)  # 1 m
    assert s["period_days"] == pytest.approx(178.0, abs=1.0)
    assert s["amplitude_y_km"] == pytest.approx(665000.0, rel=0.02)
    assert s["amplitude_x_km"] == pytest.approx(206000.0, rel=0.02)
    assert 3.0 < s["jacobi_constant"] < 3.001
    assert len(s["stability_indices"]) == 2


def test_isee3_l1_linear_case():
    # Seed 002 sec. 6.1 / Fig. 4: the linear orbit stays within the ~ +-700,000 km y-range
    # and the +-120,000 km z-range over 170 days, back near its start after ~6 months.
    result = run_cr3bp_case(_shipped("isee3-l1-linear", Cr3bpPropagationCase))
    s = result.summary
    assert s["B_L1"] == pytest.approx(4.06107, abs=5e-6)
    eig = sorted(s["eigenvalues"], key=lambda p: (-abs(p[0]), -abs(p[1])))
    assert abs(abs(eig[0][0]) - 2.533) < 1e-3
    imag = sorted({round(abs(p[1]), 6) for p in s["eigenvalues"] if p[1] != 0})
    assert abs(imag[0] - 2.015) < 1e-3 and abs(imag[1] - 2.087) < 1e-3
    t = result.trajectory
    assert t["time_s"].iloc[-1] == pytest.approx(170 * 86400)
    assert t["y_km"].abs().max() == pytest.approx(7.2e5, rel=0.05)
    assert t["z_km"].abs().max() == pytest.approx(1.2e5, rel=0.01)
    assert "nonlinear_x_km" in t and s["jacobi_constant_relative_drift"] < 1e-10


def test_bad_input():
    with pytest.raises(ValueError, match="amplitude_z"):
        richardson_halo_guess(MU, -1.0)
    with pytest.raises(ValueError, match="max_abs_z"):
        halo_orbit(SYSTEM, 0.0)
