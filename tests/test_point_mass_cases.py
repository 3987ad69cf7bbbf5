"""Point-mass case files: bad input, physics failures, and the summary contract.

Issue 2 sec. 9: a case-file error names the key path, the value given and what is
allowed (exit status 2, no traceback); a physics failure (here: aerodynamic-table
extrapolation beyond its declared limit) stops the run with the time and the cause and
still returns what was computed. DESIGN.md "Contracts": the summary.json keys.

Each bad file is the shipped ``hermes-aoa-bank.toml`` text with exactly one change.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from spaceflight.cli.main import main
from spaceflight.io.casefile import load_case, read_case, write_case
from spaceflight.io.errors import CaseError
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.point_mass import run_point_mass_case

SHIPPED = "hermes-aoa-bank"
TABLE5_MACH = [2.0, 2.5, 8.0, 10.0, 12.0, 40.0]  # seed 001 Table 5
TABLE5_AOA_DEG = [23.0, 23.0, 31.0, 34.0, 35.0, 35.0]


def _text() -> str:
    return resources.files("spaceflight").joinpath(f"cases/{SHIPPED}.toml").read_text("utf-8")


def _edited(tmp_path: Path, old: str, new: str) -> Path:
    text = _text()
    assert text.count(old) == 1, f"the shipped case no longer contains {old!r} once"
    path = tmp_path / "edited.toml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


def _case_error(path: Path) -> CaseError:
    with pytest.raises(CaseError) as info:
        load_case(path)
    return info.value


# --------------------------------------------------------------- case-file errors
def test_the_shipped_case_loads() -> None:
    case = load_case(SHIPPED)
    assert isinstance(case, PointMassCase)
    assert case.vehicle.mass == 16000.0  # seed 001 sec. 2
    assert case.vehicle.reference_area == 73.0


def test_unknown_key_is_named_with_its_path(tmp_path: Path) -> None:
    error = _case_error(_edited(tmp_path, 'gravity = "j2"', 'gravity = "j2"\ngravty = "j2"'))
    message = str(error)
    assert "environment.gravty" in message
    assert "unknown key" in message and "gravity" in message  # lists the allowed keys


@pytest.mark.parametrize("written", ['"16000"', "16000"])
def test_missing_unit_names_key_value_and_expected_unit(tmp_path: Path, written: str) -> None:
    message = str(_case_error(_edited(tmp_path, 'mass = "16000 kg"', f"mass = {written}")))
    assert "vehicle.mass" in message and "16000" in message
    assert "missing unit" in message and "kg" in message


def test_wrong_unit_names_key_value_and_expected_dimension(tmp_path: Path) -> None:
    message = str(_case_error(_edited(tmp_path, 'mass = "16000 kg"', 'mass = "16000 m"')))
    assert "vehicle.mass" in message and "'16000 m'" in message
    assert "mass" in message and "kg" in message


def test_negative_mass_is_rejected_naming_value_and_limit(tmp_path: Path) -> None:
    message = str(_case_error(_edited(tmp_path, 'mass = "16000 kg"', 'mass = "-16000 kg"')))
    # the limit is stated in words by pydantic ("should be greater than 0")
    assert "mass" in message and "-16000" in message and "greater than 0" in message


def test_negative_mass_error_has_the_full_key_path(tmp_path: Path) -> None:
    error = _case_error(_edited(tmp_path, 'mass = "16000 kg"', 'mass = "-16000 kg"'))
    assert [issue.key_path for issue in error.issues] == ["vehicle.mass"]


def test_angle_of_attack_table_not_increasing_in_mach(tmp_path: Path) -> None:
    message = str(_case_error(_edited(tmp_path, "mach = [2.0, 2.5, 8.0, 10.0, 12.0, 40.0]",
                                      "mach = [2.0, 2.5, 8.0, 7.0, 12.0, 40.0]")))
    assert "guidance.angle_of_attack" in message
    assert "mach" in message and "increasing" in message
    assert "7.0" in message


def test_cli_exits_2_without_traceback_on_a_bad_file(tmp_path: Path, capsys) -> None:
    path = _edited(tmp_path, 'mass = "16000 kg"', 'mass = "16000 m"')
    status = main(["run", str(path), "--no-plots", "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert status == 2
    assert "vehicle.mass" in captured.err and "Traceback" not in captured.err


# ------------------------------------------------------ subsurface periapsis (sec. 9)
_ORBIT_WITH_DEORBIT = 'deorbit_periapsis_altitude = "65 km"\n'


def _low_perigee(tmp_path: Path, allow: bool) -> Path:
    """No de-orbit burn; a = 6700 km, e = 0.06: periapsis radius 6298 km, 59 km below
    the polar radius (6356.912 km, seed 001 Table 1); start at apoapsis (724 km)."""
    text = _text()
    for old, new in ((_ORBIT_WITH_DEORBIT, "allow_subsurface_periapsis = true\n" if allow else ""),
                     ('semi_major_axis = "6878.135 km"', 'semi_major_axis = "6700 km"'),
                     ("eccentricity = 0.0", "eccentricity = 0.06"),
                     ('true_anomaly = "0 deg"', 'true_anomaly = "180 deg"')):
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / f"low_perigee_{allow}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_subsurface_periapsis_is_an_error_unless_allowed(tmp_path: Path) -> None:
    case = load_case(_low_perigee(tmp_path, allow=False))
    with pytest.raises(ValueError) as info:
        run_point_mass_case(case)
    message = str(info.value)
    assert "periapsis" in message and "6298.0 km" in message
    assert "initial.allow_subsurface_periapsis" in message


def test_subsurface_periapsis_cli_exit_status_2(tmp_path: Path, capsys) -> None:
    status = main(["run", str(_low_perigee(tmp_path, allow=False)), "--no-plots",
                   "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert status == 2
    assert "periapsis" in captured.err and "Traceback" not in captured.err


def test_subsurface_periapsis_allowed_flies_from_the_elements(tmp_path: Path) -> None:
    """With allow_subsurface_periapsis the run starts at the elements' own position, the
    apoapsis: altitude a(1 + e) - R_e = 723.9 km on the equator (the 180 deg true anomaly
    of an orbit with zero argument of periapsis is the descending node), no burn, and
    the vehicle comes down into the atmosphere."""
    result = run_point_mass_case(load_case(_low_perigee(tmp_path, allow=True)))
    start = result.summary["initial_state"]
    assert start["deorbit_delta_v_mps"] == 0.0
    assert abs(start["latitude_deg"]) < 1e-9
    assert abs(start["altitude_m"] - (6700e3 * 1.06 - 6378135.0)) < 1.0
    assert result.trajectory["altitude_m"].iloc[-1] < 120e3


# --------------------------------------------------- aerodynamic table limit (sec. 9)
def test_aero_table_limit_stops_the_run_and_keeps_the_trajectory(tmp_path: Path, capsys) -> None:
    """Seed 001 guidance (Table 5, bank 70 -> 80 deg) flown to the ground with
    ``aero_out_of_range = "error"``: the Hermes table starts at Mach 0.3, so the run must
    stop as a failure naming that limit, at the time Mach falls through 0.3 (located to
    1 ms), with the trajectory computed up to there; the CLI exits 1 and still writes
    the trajectory."""
    path = write_case(tmp_path / "aero_error.toml", read_case(SHIPPED).raw, {
        "vehicle.aero_out_of_range": "error",
        "events.target_altitude": "0 km",
        "guidance.angle_of_attack.mach": TABLE5_MACH,
        "guidance.angle_of_attack.angle_of_attack": {"values": TABLE5_AOA_DEG, "unit": "deg"},
        "guidance.bank.start_value": "70 deg",
        "guidance.bank.end_value": "80 deg",
    })
    result = run_point_mass_case(load_case(path))
    assert result.failure is not None
    assert "aerodynamic table" in result.failure and "mach >= 0.3" in result.failure
    assert result.failure.startswith("t = ")
    assert result.summary["failure"] == result.failure
    tr = result.trajectory
    assert tr.notna().all().all()
    t_fail = float(result.failure.split("s:")[0].removeprefix("t = "))
    assert tr["time_s"].iloc[-1] == pytest.approx(t_fail, abs=1e-3)
    assert tr["time_s"].iloc[0] == 0.0 and len(tr) > 500  # the flight up to the failure
    mach_rate = abs(tr["mach"].iloc[-1] - tr["mach"].iloc[-3]) / (
        tr["time_s"].iloc[-1] - tr["time_s"].iloc[-3])
    assert abs(tr["mach"].iloc[-1] - 0.3) <= 1e-3 * mach_rate + 1e-9
    assert tr["mach"].min() >= 0.3 - 1e-3 * mach_rate - 1e-9
    assert tr["altitude_m"].iloc[-1] > 0.0

    status = main(["run", str(path), "--no-plots", "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert status == 1
    assert "mach >= 0.3" in captured.err and "Traceback" not in captured.err
    written = (tmp_path / "out" / "trajectory.csv").read_text().splitlines()
    assert len(written) == len(tr) + 1


# ----------------------------------------------------------- summary contract
DESIGN_COLUMNS = (
    "time_s", "altitude_m", "latitude_deg", "longitude_deg", "velocity_mps", "mach",
    "flight_path_angle_deg", "heading_deg", "angle_of_attack_deg", "bank_angle_deg",
    "lift_N", "drag_N", "dynamic_pressure_Pa", "heat_flux_W_m2", "load_factor_g", "mass_kg",
)


def test_hermes_summary_follows_the_design_contract() -> None:
    """DESIGN.md: summary.json = {"case", "events": [{"name", "time_s"}], "final", "max",
    "min": {column: value}, "constraints": [{"name", "limit", "max", "satisfied"}]};
    trajectory columns at least the point-mass list; the seed's two monitored limits
    (440 kW/m^2, 14,400 Pa, seed 001 sec. 3) are reported."""
    result = run_point_mass_case(load_case(SHIPPED))
    summary = result.summary
    assert {"case", "events", "final", "max", "min", "constraints"} <= set(summary)
    assert summary["case"] == SHIPPED
    assert all(set(e) == {"name", "time_s"} and isinstance(e["time_s"], float)
               for e in summary["events"])
    assert summary["events"] and summary["events"][-1]["name"] == "target_reached"
    for key in ("final", "max", "min"):
        assert set(DESIGN_COLUMNS) <= set(summary[key])
        assert all(isinstance(v, float) and np.isfinite(v) for v in summary[key].values())
    assert set(DESIGN_COLUMNS) <= set(result.trajectory.columns)
    limits = {c["name"]: c for c in summary["constraints"]}
    assert limits["heat_flux"]["limit"] == pytest.approx(440e3)
    assert limits["dynamic_pressure"]["limit"] == pytest.approx(14400.0)
    for c in summary["constraints"]:
        assert {"name", "limit", "max", "satisfied"} <= set(c)
        assert c["satisfied"] == (c["max"] <= c["limit"])
        column = {"heat_flux": "heat_flux_W_m2",
                  "dynamic_pressure": "dynamic_pressure_Pa"}[c["name"]]
        # the constraint peak is located between output samples (engine.peak), so it is
        # at least the sampled maximum and within the sampling's curvature error of it
        assert c["max"] >= summary["max"][column] * (1 - 1e-12)
        assert c["max"] == pytest.approx(summary["max"][column], rel=1e-4)
    assert "failure" not in summary and result.failure is None
    assert summary["final"]["altitude_m"] == pytest.approx(10e3, abs=1.0)
