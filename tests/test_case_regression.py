"""Regression tests on the shipped cases' summaries: they pin the numbers that
docs/validation.md reports, so the validation table stays true.

Each expected value is ours as measured and recorded in docs/validation.md, next to the
seed's published value it is compared with there; tolerances are in physical units and
cover integrator and platform round-off, not model changes.
"""

from __future__ import annotations

import math

import pytest

import spaceflight


def _run(name: str) -> dict:
    result = spaceflight.run(spaceflight.load_case(name))
    assert result.failure is None, result.failure
    return result.summary


def _event(summary: dict, name: str) -> float:
    times = [e["time_s"] for e in summary["events"] if e["name"] == name]
    assert times, f"no {name!r} event in {summary['events']}"
    return times[0]


def _constraint(summary: dict, name: str) -> dict:
    return next(c for c in summary["constraints"] if c["name"] == name)


def test_hermes_aoa_bank_meets_target_within_limits() -> None:
    # seed 001: 10 km and Mach 0.85 within 440 kW/m^2 and 14.4 kPa (paper: 1165 s)
    s = _run("hermes-aoa-bank")
    assert s["events"][-1]["name"] == "target_reached"
    assert s["target"]["met"]
    assert _event(s, "target_reached") == pytest.approx(968.5, abs=0.5)
    assert s["target"]["final_mach"] == pytest.approx(0.85, abs=5e-3)
    assert _constraint(s, "heat_flux")["satisfied"]
    assert _constraint(s, "dynamic_pressure")["satisfied"]
    assert _constraint(s, "heat_flux")["max"] == pytest.approx(435.6e3, abs=1e3)
    assert _constraint(s, "dynamic_pressure")["max"] == pytest.approx(13642, abs=50)
    # Table 3 estimates: 5000 km downrange; target longitude -65 deg
    assert s["downrange_km"] == pytest.approx(4980, abs=10)
    assert s["final"]["longitude_deg"] == pytest.approx(-65.0, abs=0.1)
    # "28 Mach" for the orbital cases (sec. 5)
    assert s["max"]["mach"] == pytest.approx(27.94, abs=0.05)


def test_hermes_aoa_only_skips_out() -> None:
    # seed 001 case 1: the vehicle is rejected by the atmosphere
    s = _run("hermes-aoa-only")
    assert _event(s, "skip_out") == pytest.approx(765.8, abs=1.0)
    assert s["max"]["altitude_m"] == pytest.approx(131.9e3, abs=200)
    assert _event(s, "target_reached") == pytest.approx(4568.7, abs=2.0)
    assert not s["target"]["met"]  # Mach 0.30 at 10 km, documented


def test_hermes_vega_suborbital_reading_of_table4() -> None:
    # seed 001 case 3, read as documented: Table 4 orbit, start at its 60 km crossing
    s = _run("hermes-vega-suborbital")
    start = s["initial_state"]
    assert start["altitude_m"] == pytest.approx(60e3, abs=1.0)
    assert start["flight_path_angle_deg"] == pytest.approx(21.64, abs=0.02)
    assert s["max"]["altitude_m"] == pytest.approx(234.2e3, abs=300)  # paper: ~130 km
    assert _event(s, "target_reached") == pytest.approx(607.2, abs=0.5)
    assert s["target"]["final_mach"] == pytest.approx(0.848, abs=3e-3)
    assert not _constraint(s, "dynamic_pressure")["satisfied"]  # documented


def test_isee3_l1_linear_eigenvalues() -> None:
    # seed 002: B_L1 = 4.06107, eigenvalues +-2.533, +-2.087i (2.0865), +-2.015i
    s = _run("isee3-l1-linear")
    assert s["B_L1"] == pytest.approx(4.06107, abs=5e-6)
    pairs = sorted((abs(re), abs(im)) for re, im in s["eigenvalues"])
    magnitudes = sorted({round(max(a, b), 3) for a, b in pairs})
    assert magnitudes == [2.015, 2.086, 2.533]


def test_isee3_halo_period_and_amplitude() -> None:
    # Farquhar et al. (1979): ISEE-3 halo period about 178 days; Az = 120,000 km
    s = _run("isee3-halo")
    assert s["max_abs_z_km"] == pytest.approx(120000.0, abs=1.0)
    assert s["period_days"] == pytest.approx(177.87, abs=0.05)
    assert s["jacobi_constant"] == pytest.approx(3.00082721, abs=1e-8)


def test_isee3_stability_charts_agree_with_eigenvalues() -> None:
    for name in ("isee3-stability-nonspinning", "isee3-stability-spinning"):
        s = _run(name)
        assert s["agreement"] == 1.0 and s["disagreeing_points"] == 0
    assert _run("isee3-stability-spinning")["isee3_stable"]


def test_isee3_nutation_cases() -> None:
    # seed 002 Fig. 6 reports ~0.05 deg (spinning) and ~0.33 deg (non-spinning); ours
    # follow the exact solutions documented in docs/validation/attitude.md
    spinning = _run("isee3-nutation-spinning")
    nonspinning = _run("isee3-nutation-nonspinning")
    assert spinning["max"]["nutation_angle_deg"] == pytest.approx(1.83e-6, rel=0.05)
    # non-spinning: T t^2 / (2 I1) with T = 1e-7 N m, t = 9000 s, I1 = 7031.4 kg m^2
    expected = math.degrees(1e-7 * 9000.0**2 / (2 * 7031.44))
    assert nonspinning["max"]["nutation_angle_deg"] == pytest.approx(expected, rel=0.02)


def test_isee3_nominal_spin_is_steady() -> None:
    s = _run("isee3-nominal-spin")
    assert s["max"]["nutation_angle_deg"] < 1e-6
    assert s["final"]["omega_z_radps"] == pytest.approx(20 * 2 * math.pi / 60, rel=1e-9)


@pytest.mark.slow
def test_isee3_pid_boundary_is_linear() -> None:
    # seed 002 Fig. 9: the largest stable ki is exactly linear in kd
    s = _run("isee3-pid")
    assert s["boundary_max_linear_residual"] < 1e-9
    assert s["boundary_slope"] == pytest.approx(s["routh_slope_kp_over_I"], rel=2e-3)


@pytest.mark.slow
def test_isee3_damper_damps_nutation() -> None:
    # seed 002 Fig. 12: nutation damped from 1 deg over 250,000 s
    s = _run("isee3-damper")
    assert s["initial_nutation_deg"] == 1.0
    assert s["final_nutation_deg"] < 0.01


@pytest.mark.slow
def test_isee3_spin_sweep() -> None:
    s = _run("isee3-spin-sweep")
    assert s["n_spin_rates"] >= 40
    assert s["non_spinning_time_to_threshold_s"] == pytest.approx(4946, abs=5)
