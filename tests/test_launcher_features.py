"""The launcher study's flight features (seed 004, issue 8 items 7 and 9): the de-orbit
impulse as a jump of the mission core, the payload, fairing and de-orbited third stage
flown as spawned bodies, the ambient temperature (Fig. 17), the RCS torque limit.

Independent numbers: the impulse against a hand-computed vector (a 3-4-5 velocity);
the terminal speed of a body falling through sea-level air,
:math:`v_t = \\sqrt{2 m g / (\\rho_0 C_D S)}` (Anderson 2017, Sec. 1.5) for the fairing
and the payload; the US76 temperature from the independent ``ussa1976`` package;
:math:`\\dot\\omega = M_{max} / I` of a rigid body under a saturated torque.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.io.casefile import read_case, validate_case
from spaceflight.io.errors import CaseError
from spaceflight.mission.launcher import LauncherCase
from spaceflight.mission.phases import JumpSpec
from spaceflight.mission.quantity import FieldError
from spaceflight.simulate.launcher import check_masses, run_launcher_case
from spaceflight.simulate.jumps import apply_jump

CARTESIAN = Layout(
    [Variable(n, "m") for n in ("x_E", "y_E", "z_E")]
    + [Variable(n, "m/s") for n in ("vx_E", "vy_E", "vz_E")]
    + [Variable("mass", "kg")]
)
SPHERICAL = Layout(
    [Variable(n, "1") for n in ("radius", "longitude", "latitude", "speed")]
    + [Variable(n, "rad") for n in ("flight_path_angle", "heading")]
    + [Variable("mass", "kg")]
)
SHIPPED = read_case("scott-launcher")
RHO0 = 1.225  # kg/m^3, US76 sea level
G_EQUATOR = 9.78  # m/s^2 near the equator (the impacts are within 6 deg of it)


def _jump(**fields) -> JumpSpec:
    """A jump in SI (the case-file reader converts units before the model sees them)."""
    return JumpSpec.model_validate(fields)


def test_retrograde_impulse_on_a_cartesian_state_is_the_hand_vector():
    # v = (3000, 4000, 0) m/s, |v| = 5000; 2440 m/s against it leaves 2560 m/s along v:
    # (1536, 2048, 0) m/s. Position and mass unchanged (drop_mass applied first).
    x = np.array([7e6, 1.0, 2.0, 3000.0, 4000.0, 0.0, 1100.0])
    out = apply_jump(
        _jump(delta_v=2440.0, direction="retrograde", drop_mass=450.0),
        CARTESIAN,
        x,
        330.0,
        "phases[3].events[0]",
    )
    assert out[3:6] == pytest.approx([1536.0, 2048.0, 0.0], abs=1e-9)
    assert out[:3].tolist() == x[:3].tolist() and out[6] == pytest.approx(650.0)
    prograde = apply_jump(_jump(delta_v=1000.0, direction="prograde"), CARTESIAN, x, 0.0, "k")
    assert np.linalg.norm(prograde[3:6]) == pytest.approx(6000.0, rel=1e-15)


def test_spherical_impulse_changes_the_speed_and_reverses_past_zero():
    x = np.array([6.5e6, 0.1, 0.2, 3000.0, 0.05, 1.0, 500.0])
    out = apply_jump(_jump(delta_v=500.0, direction="retrograde"), SPHERICAL, x, 0.0, "k")
    assert out[3] == 2500.0 and out[4:6].tolist() == [0.05, 1.0]
    back = apply_jump(_jump(delta_v=4000.0, direction="retrograde"), SPHERICAL, x, 0.0, "k")
    assert back[3] == pytest.approx(1000.0) and back[4] == -0.05
    assert back[5] == pytest.approx(1.0 - math.pi)


def test_an_impulse_needs_a_velocity_and_both_keys():
    attitude = Layout([Variable(n, "1") for n in ("q1", "q2", "q3", "q4")])
    with pytest.raises(FieldError) as info:
        apply_jump(_jump(delta_v=1.0, direction="prograde"), attitude, np.ones(4), 0.0, "e")
    assert info.value.key == "e.jump.delta_v" and "velocity state" in str(info.value)
    with pytest.raises(FieldError) as info:
        apply_jump(_jump(delta_v=1.0, direction="prograde"), CARTESIAN, np.zeros(7), 0.0, "e")
    assert "no direction" in str(info.value)


def _deorbit_raw(jump: dict) -> dict:
    raw = copy.deepcopy(SHIPPED.raw)
    raw["phases"][3]["events"][0]["spawn"][1]["jump"] = jump
    return raw


@pytest.mark.parametrize(
    ("jump", "key", "words"),
    [
        ({"delta_v": "2.44 km/s"}, "direction", "needs both"),
        ({"direction": "retrograde"}, "delta_v", "needs both"),
        ({"delta_v": "-2.44 km/s", "direction": "retrograde"}, "delta_v", "greater than 0"),
        ({"delta_v": "2.44 km/s", "direction": "sideways"}, "direction", "retrograde"),
        ({"delta_v": "2.44 kg", "direction": "retrograde"}, "delta_v", ""),
    ],
)
def test_bad_impulse_names_its_key(jump, key, words):
    with pytest.raises(CaseError) as info:
        validate_case(LauncherCase, _deorbit_raw(jump), "launcher.toml", SHIPPED.folder)
    assert info.value.key_path == f"phases[3].events[0].spawn[1].jump.{key}"
    assert words in str(info.value)


def test_released_bodies_must_add_up_and_have_inertia():
    raw = copy.deepcopy(SHIPPED.raw)
    raw["phases"][3]["events"][0]["spawn"][0]["mass"] = "400 kg"
    case = validate_case(LauncherCase, raw, "launcher.toml", SHIPPED.folder)
    with pytest.raises(FieldError) as info:
        check_masses(case)
    assert info.value.key == "phases[3].events[0].spawn" and "1050 kg" in str(info.value)
    raw = copy.deepcopy(SHIPPED.raw)
    raw["vehicle"]["mass_properties"]["payload"][0] |= {"shape": "point"}
    with pytest.raises(CaseError) as info:
        validate_case(LauncherCase, raw, "launcher.toml", SHIPPED.folder)
    assert info.value.key_path == "phases[8].body" and "no inertia" in str(info.value)
    raw = copy.deepcopy(SHIPPED.raw)
    raw["phases"][7]["body"] = "nose cone"
    with pytest.raises(CaseError) as info:
        validate_case(LauncherCase, raw, "launcher.toml", SHIPPED.folder)
    assert info.value.key_path == "phases[7].body" and "'fairing'" in str(info.value)


def test_two_spawned_bodies_need_their_masses():
    raw = copy.deepcopy(SHIPPED.raw)
    del raw["phases"][1]["events"][0]["spawn"][1]["mass"]
    with pytest.raises(CaseError) as info:
        validate_case(LauncherCase, raw, "launcher.toml", SHIPPED.folder)
    assert info.value.key_path == "phases[1].events[0].spawn[1].mass"


def test_the_fairing_split_keeps_table_1_totals():
    """Seed 004 Table 1: configurations of 30,600, 14,100 and 3,100 kg; 1,000 kg leaves
    at the stage-2 separation (stage 2's 850 kg and the 150 kg fairing)."""
    case = SHIPPED.model
    check_masses(case)
    masses = [c["full_mass_kg"] for c in case.vehicle.mass_properties.summary()]
    assert masses == pytest.approx([30600.0, 14100.0, 3100.0], abs=1e-9)
    stage_2 = case.vehicle.mass_properties.stages[1]
    assert stage_2.structural_mass + sum(p.mass for p in stage_2.jettisoned) == 1000.0


@pytest.fixture(scope="module")
def flown():
    return run_launcher_case(SHIPPED.model)


def test_every_released_body_is_flown_to_impact(flown):
    assert flown.failure is None, flown.failure
    bodies = {b["name"]: b for b in flown.summary["bodies"]}
    assert sorted(bodies) == ["fairing", "payload", "stage-1", "stage-2", "stage-3"]
    for name, body in bodies.items():
        assert body["end_event"] == "impact", name
        assert body["impact_downrange_km"] > 0.0
    assert bodies["fairing"]["spawn_time_s"] == pytest.approx(153.0, abs=1e-5)
    assert bodies["payload"]["spawn_time_s"] == bodies["stage-3"]["spawn_time_s"] == 330.0
    frames = flown.extras["bodies"]
    assert frames["fairing"]["mass_kg"].iloc[0] == 150.0
    assert frames["payload"]["mass_kg"].iloc[0] == 450.0
    assert frames["stage-3"]["mass_kg"].iloc[0] == 650.0
    # the vehicle ends at injection: its final state is the payload's first
    assert flown.trajectory["time_s"].iloc[-1] == 330.0


def test_the_deorbit_impulse_takes_exactly_2440_mps_off_the_third_stage(flown):
    """Seed 004: "a 2.44 km/s delta V impulse was applied" to the third stage after the
    payload's separation; against the velocity, the speed falls by exactly that."""
    injection = flown.trajectory.iloc[-1]
    stage_3 = flown.extras["bodies"]["stage-3"].iloc[0]
    payload = flown.extras["bodies"]["payload"].iloc[0]
    assert stage_3["velocity_mps"] == pytest.approx(injection["velocity_mps"] - 2440.0, abs=1e-6)
    assert payload["velocity_mps"] == pytest.approx(injection["velocity_mps"], abs=1e-6)
    assert stage_3["flight_path_angle_deg"] == pytest.approx(
        injection["flight_path_angle_deg"], abs=1e-9
    )  # along the velocity: its direction unchanged
    assert stage_3["altitude_m"] == pytest.approx(injection["altitude_m"], abs=1e-6)


@pytest.mark.parametrize(
    ("name", "mass", "cd", "area"),
    [("fairing", 150.0, 1.2, 1.767146), ("payload", 450.0, 2.2, 1.130973)],
)
def test_light_bodies_land_at_their_terminal_speed(flown, name, mass, cd, area):
    """At the ground, drag balances weight: v_t = sqrt(2 m g / (rho0 CD S))."""
    last = flown.extras["bodies"][name].iloc[-1]
    terminal = math.sqrt(2.0 * mass * G_EQUATOR / (RHO0 * cd * area))
    assert last["velocity_mps"] == pytest.approx(terminal, rel=0.015)
    assert last["flight_path_angle_deg"] < -89.0


def test_temperature_column_is_us76(flown):
    """Fig. 17: the ambient temperature of the case's atmosphere (US76) along the
    flight, against the ``ussa1976`` package at the same geometric altitudes."""
    ussa1976 = pytest.importorskip("ussa1976")
    t = flown.trajectory
    # the package's temperature is molecular-scale below 86 km: the kinetic one below 80 km
    low = t[t["altitude_m"] < 80e3].iloc[::10]
    z = np.clip(low["altitude_m"].to_numpy(), 0.0, None)
    expected = ussa1976.compute(z=z, variables=["t"])["t"].values
    np.testing.assert_allclose(low["temperature_K"].to_numpy(), expected, rtol=1e-6)
    # 86-91 km: isothermal at 186.8673 K (NOAA-S/T 76-1562, Sec. 1.2.6)
    layer = t[(t["altitude_m"] > 86.5e3) & (t["altitude_m"] < 90.5e3)]
    assert len(layer) > 5 and np.allclose(layer["temperature_K"], 186.8673, atol=1e-4)
    assert t["temperature_K"].iloc[0] == pytest.approx(288.15, abs=0.01)


def _rcs_case(limit: str) -> LauncherCase:
    from tests.test_launcher_case import CASE

    data = copy.deepcopy(CASE)
    data["launch"]["altitude"] = "400 km"  # no aerodynamic moment to speak of
    data["control"] = {"sample_rate": "0 Hz", "errors": "small_angle", "rcs": {"max_torque": limit}}
    data["reference"] = {
        "times": ["0 s", "0.001 s", "8 s"],
        "pitch": ["0 deg", "-20 deg", "-20 deg"],
        "yaw": ["0 deg"] * 3,
    }
    data["phases"] = [
        {
            "name": "pointing",
            "configuration": 3,
            "control": "rcs",
            "events": [{"name": "end", "phase_time": "8 s"}],
        }
    ]
    data["simulation"] = {"output_step": "0.1 s"}
    return validate_case(LauncherCase, data)


def test_rcs_torque_saturates_at_its_limit(monkeypatch):
    """A 20 deg step at 400 km (no air to speak of): the law asks for several kN m; held
    at 300 N m, the pitch rate grows as M t / I_yy while saturated; a limit above the
    peak leaves the flight exactly as without one."""
    from spaceflight.simulate.launcher_build import launcher_mission

    monkeypatch.setenv("SPACEFLIGHT_NO_CODEGEN", "1")  # CasADi's VM: no C build
    limited_case = _rcs_case("300 N*m")
    limited = run_launcher_case(limited_case)
    assert limited.failure is None, limited.failure
    t = limited.trajectory
    torque = t["control_torque_y_Nm"].abs()
    assert torque.max() <= 300.0 * (1.0 + 1e-12) and torque.max() == pytest.approx(300.0)
    body = launcher_mission(limited_case).build("pointing").body
    config = body.mass_properties
    inertia = float(config.numeric(config.full_mass).inertia_cm_B[1, 1])
    early = t[(t["time_s"] > 0.05) & (t["time_s"] <= 1.0)]
    assert len(early) >= 9 and np.allclose(early["control_torque_y_Nm"].abs(), 300.0)
    acceleration = np.diff(early["omega_y_radps"].abs()) / np.diff(early["time_s"])
    assert np.allclose(acceleration, 300.0 / inertia, rtol=1e-7)

    free = run_launcher_case(_rcs_case("0 N*m")).trajectory
    high = run_launcher_case(_rcs_case("1e6 N*m")).trajectory
    assert free["control_torque_y_Nm"].abs().max() > 1000.0  # saturated above
    for column in ("pitch_deg", "omega_y_radps", "control_torque_y_Nm"):
        assert np.array_equal(free[column].to_numpy(), high[column].to_numpy()), column


@pytest.mark.parametrize(("k", "x_cp_min"), [(2, -3.04), (3, -0.69)])
def test_upper_configuration_tables_reach_table_1_centre_of_pressure(k, x_cp_min, tmp_path):
    """Configurations 2 and 3: the centre of pressure moves aft to seed 004 Table 1's
    most aft station ("min") at Mach 3 and stays there; the shipped files are what the
    generator writes; the shipped case reads them."""
    import importlib.util
    from pathlib import Path

    from spaceflight.vehicle.coefficients import aero_from_csv

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location(
        "aero", root / "tools/build_scott_launcher_aero.py"
    )
    assert spec is not None and spec.loader is not None
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    shipped = root / f"src/spaceflight/data/scott_launcher/configuration{k}_aero.csv"
    monkey = tmp_path / "out"
    tool.OUT = monkey
    tool.main()
    assert (monkey / shipped.name).read_text() == shipped.read_text()
    aero = aero_from_csv(shipped, ["CA", "CN_alpha", "x_cp"], axes=["mach"])
    for mach in (3.0, 8.0, 25.0):
        raw = aero.raw_expressions(mach, 0.0)
        assert float(raw["x_cp"]) == pytest.approx(x_cp_min, abs=1e-9)
        assert float(raw["CN_alpha"]) == pytest.approx(2.5, abs=1e-12)
    assert float(aero.raw_expressions(0.5, 0.0)["x_cp"]) > x_cp_min  # forward subsonic
    config = SHIPPED.model.vehicle.configurations[k - 1].aero
    assert config.file is not None and Path(config.file).name == shipped.name


def test_the_same_impulse_jump_on_a_point_mass_mission():
    """The impulse is the mission core's, not the launcher's: on the two-stage sounding
    rocket (spherical point-mass state) a prograde 100 m/s at separation, and a
    retrograde 50 m/s on the spawned spent stage, change the speeds by exactly that."""
    from spaceflight.io.casefile import load_case
    from spaceflight.mission.point_mass import PointMassCase
    from spaceflight.simulate.point_mass import run_point_mass_case

    d = load_case("two-stage-sounding-rocket").model_dump()  # SI
    event = d["phases"][0]["events"][0]
    event["jump"] |= {"delta_v": 100.0, "direction": "prograde"}
    event["spawn"][0]["jump"] = {"delta_v": 50.0, "direction": "retrograde"}
    result = run_point_mass_case(PointMassCase.model_validate(d))
    assert result.failure is None, result.failure
    t = result.trajectory
    before = t[t["phase"] == "stage-1"].iloc[-1]
    after = t[t["phase"] == "stage-2"].iloc[0]
    spent = result.extras["bodies"]["stage-1"].iloc[0]
    assert after["velocity_mps"] == pytest.approx(before["velocity_mps"] + 100.0, abs=1e-9)
    assert spent["velocity_mps"] == pytest.approx(before["velocity_mps"] - 50.0, abs=1e-9)
    assert after["flight_path_angle_deg"] == pytest.approx(before["flight_path_angle_deg"])
