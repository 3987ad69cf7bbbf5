"""CR3BP propagation on the engine (DOP853), the isee3-l1-linear case and the halo
generator."""

from __future__ import annotations

import tomllib
from importlib import resources

import numpy as np
import pytest

from spaceflight.analysis.halo import halo_orbit, richardson_halo_guess, run_halo_case
from spaceflight.environment.cr3bp import (
    Cr3bpSystem,
    jacobi_constant,
    sun_earth_moon_system,
)
from spaceflight.io.casefile import validate_case
from spaceflight.mission.cr3bp import Cr3bpHaloCase, Cr3bpPropagationCase
from spaceflight.simulate.cr3bp import PLANE_CROSSING, propagate_cr3bp, run_cr3bp_case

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
    run = propagate_cr3bp(SYSTEM, orbit.initial_state, orbit.period,
                          relative_tolerance=1e-13, absolute_tolerance=1e-14)
    assert np.max(np.abs(run.final_state - orbit.initial_state)) < 1e-9
    assert orbit.closure_error < 1e-9


def test_jacobi_constant_conserved_over_one_period(halo):
    # Conservation of the Jacobi integral (Szebehely 1967, eq. 1.4-6): 1e-10 relative.
    orbit, _ = halo
    run = propagate_cr3bp(SYSTEM, orbit.initial_state, orbit.period,
                          relative_tolerance=1e-12, absolute_tolerance=1e-14)
    c = run.sample(orbit.period * SYSTEM.time_unit / 199)["jacobi_constant"].to_numpy()
    assert c.size >= 200
    assert np.max(np.abs(c / c[0] - 1.0)) < 1e-10
    assert c[0] == pytest.approx(jacobi_constant(orbit.initial_state, MU), rel=1e-15)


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


# Today's figures before the move to the engine: SciPy solve_ivp DOP853 (rtol 1e-13,
# atol 1e-14) with its own plane-crossing event, at HEAD f1bdf9e, from
# spaceflight.run(spaceflight.load_case("isee3-halo")).summary and halo_orbit(...):
SCIPY_PERIOD_CANONICAL = 3.0596821917361017
SCIPY_PERIOD_DAYS = 177.86653221854448
SCIPY_JACOBI_CONSTANT = 3.0008272108210585
SCIPY_STABILITY_INDEX_1 = 867.6913748286265


def test_halo_on_the_engine_reproduces_the_scipy_corrector(halo):
    # Same orbit from the engine's DOP853 and plane-crossing event: period and Jacobi
    # constant to 1e-9 relative (measured 1.3e-15 and 0), initial state to 1e-12.
    orbit, _ = halo
    assert orbit.period == pytest.approx(SCIPY_PERIOD_CANONICAL, rel=1e-9)
    assert orbit.jacobi_constant == pytest.approx(SCIPY_JACOBI_CONSTANT, rel=1e-9)
    expected = [0.9888370271153459, 0.0, 0.0008021504509187823, 0.0, 0.008937173288776528,
                0.0]
    assert np.max(np.abs(orbit.initial_state - expected)) < 1e-12
    # nu1 = (lambda + 1/lambda) / 2 amplifies integration error by ~1e3: 1e-7 relative
    assert orbit.stability_indices[0] == pytest.approx(SCIPY_STABILITY_INDEX_1, rel=1e-7)


def test_half_period_crossing_is_an_engine_event(halo):
    # The y = 0 crossing with direction -1 (y decreasing, vy0 > 0) stops the run at T/2.
    # The 6-state run takes other steps than the corrector's 42-state one; each carries a
    # global position error of order 1e-13 (rtol), i.e. 1e-13 / |vy| = 1e-11 canonical time
    # at the crossing (|vy| = 0.0098): 1e-10 relative (0.8 ms) bounds their difference.
    orbit, _ = halo
    run = propagate_cr3bp(SYSTEM, orbit.initial_state, orbit.period, crossing_direction=-1)
    assert [e.name for e in run.run.events] == [PLANE_CROSSING]
    assert run.event_time() == pytest.approx(orbit.period / 2, rel=1e-10)
    assert abs(run.final_state[1]) < 1e-13
    # the x-z plane is crossed perpendicularly: vx = vz = 0 (corrector tolerance 1e-12)
    assert max(abs(run.final_state[3]), abs(run.final_state[5])) < 1e-11
    # the other direction is first crossed only at the end of the period
    other = propagate_cr3bp(SYSTEM, orbit.initial_state, 0.9 * orbit.period,
                            crossing_direction=1)
    assert other.event_time() is None


def test_arenstorf_orbit_closes_after_its_published_period():
    # Hairer, Norsett & Wanner (1993), sec. II.0, eq. (0.1) and Fig. 0.1: the Arenstorf
    # orbit of the planar CR3BP, mu = 0.012277471, y(0) = (0.994, 0), y'(0) = (0,
    # -2.00158510637908252240537862224), period T = 17.0652165601579625588917206249. Our
    # frame R is theirs (larger primary at -mu). At rtol 1e-13 the orbit closes to 1e-9
    # canonical (0.4 m in Earth-Moon units; measured 4.2e-10, SciPy's DOP853 5.4e-11)
    # through two close lunar approaches.
    system = Cr3bpSystem(mass_parameter=0.012277471, length_unit=384400e3,
                         time_unit=375190.0, name="Earth-Moon (Arenstorf)")
    x0 = np.array([0.994, 0.0, 0.0, 0.0, -2.00158510637908252240537862224, 0.0])
    run = propagate_cr3bp(system, x0, 17.0652165601579625588917206249,
                          relative_tolerance=1e-13, absolute_tolerance=1e-14)
    assert np.max(np.abs(run.final_state - x0)) < 1e-9


def test_engine_dop853_agrees_with_scipy_dop853_on_the_halo(halo):
    # The same method in SciPy (solve_ivp DOP853, rtol 1e-13, atol 1e-14): one period of
    # the unstable halo (nu1 = 868), states agree to 1e-11 canonical (1.5 m).
    from scipy.integrate import solve_ivp

    from spaceflight.dynamics.cr3bp import cr3bp_rhs

    orbit, _ = halo
    ours = propagate_cr3bp(SYSTEM, orbit.initial_state, orbit.period,
                           relative_tolerance=1e-13, absolute_tolerance=1e-14)
    ref = solve_ivp(lambda _t, y: cr3bp_rhs(y, MU), (0.0, orbit.period),
                    orbit.initial_state, method="DOP853", rtol=1e-13, atol=1e-14)
    assert np.max(np.abs(ours.final_state - ref.y[:, -1])) < 1e-11
    # same method, same step-size control: the step counts agree within 10 %
    assert len(ours.run.times) == pytest.approx(ref.t.size, rel=0.1)
