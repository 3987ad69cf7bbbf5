"""The two-stage sounding rocket (issue 6): a multi-phase case from TOML and CSV only.

Checked against hand calculations, not against itself:
- the burnout speed of each stage in vacuum over a non-rotating spherical Earth with
  point-mass gravity, where the speed equation is exactly
  :math:`\\dot V = T/m - g\\sin\\gamma` (Vinh et al. 1980, eq. 2.19 with
  :math:`\\Omega = 0`, :math:`D = 0`), so that
  :math:`V_{bo} = V_0 + g_0 I_{sp}\\ln(m_0/m_f) - \\int g\\sin\\gamma\\,dt` (Tsiolkovsky
  with the gravity loss; Sutton & Biblarz 2017, eq. 4-19);
- the phase chain against the same vehicle flown as separate single-phase cases whose
  start states are joined by hand (the mass dropped at separation), for the upper stage
  and for the spent stage flown to impact.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from spaceflight.io.casefile import load_case
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.point_mass import run_point_mass_case

G0 = 9.80665  # m/s^2, the standard gravity in the definition of Isp
CASE = "two-stage-sounding-rocket"


@pytest.fixture(scope="module")
def nominal():
    return run_point_mass_case(load_case(CASE))


def _variant(**changes) -> PointMassCase:
    d = load_case(CASE).model_dump()  # SI, data-file paths already absolute
    for key, value in changes.items():
        node = d
        *path, last = key.split(".")
        for k in path:
            node = node[int(k)] if k.isdigit() else node[k]
        node[last] = value
    return PointMassCase.model_validate(d)


def test_phases_events_and_bodies(nominal) -> None:
    s = nominal.summary
    assert nominal.failure is None
    names = [e["name"] for e in s["events"]]
    assert names == ["stage-1 burnout", "stage-2 burnout", "apogee", "impact"]
    phases = [p["name"] for p in s["phases"]]
    assert phases == ["stage-1", "stage-2", "coast"]
    # the motor curve ends at 17.5 s, when its 293.474 kg are burnt (mass 538.474 -> 245)
    stage1 = s["phases"][0]
    assert stage1["end_time_s"] == pytest.approx(17.5, abs=0.01)
    assert stage1["final"]["mass_kg"] == pytest.approx(245.0, abs=1e-3)
    # separation drops the 95 kg stage; stage 2 burns its 70 kg
    assert s["phases"][1]["final"]["mass_kg"] == pytest.approx(80.0, abs=1e-3)
    assert s["phases"][1]["end_time_s"] - s["phases"][1]["start_time_s"] == pytest.approx(
        70.0 / (14e3 / (G0 * 275.0)), rel=1e-6
    )
    (body,) = s["bodies"]
    assert body["name"] == "stage-1" and body["parent_phase"] == "stage-1"
    assert body["end_event"] == "impact"
    assert body["spawn_time_s"] == pytest.approx(stage1["end_time_s"])
    assert 0.0 < body["impact_downrange_km"] < s["downrange_km"]
    assert body["impact_azimuth_deg"] == pytest.approx(330.0, abs=2.0)  # launch heading
    assert body["apogee_altitude_m"] < s["max"]["altitude_m"]
    # the trajectory contract: a phase column, time never decreasing
    t = nominal.trajectory
    assert list(t["phase"].unique()) == phases
    assert np.all(np.diff(t["time_s"].to_numpy()) >= 0.0)
    assert set(nominal.extras["bodies"]) == {"stage-1"}
    assert nominal.extras["bodies"]["stage-1"]["altitude_m"].iloc[-1] == pytest.approx(0, abs=1e-3)


def _gravity_loss(trajectory, mu: float) -> float:
    g = mu / trajectory["radius_m"].to_numpy() ** 2
    integrand = g * np.sin(np.radians(trajectory["flight_path_angle_deg"].to_numpy()))
    return float(np.trapezoid(integrand, trajectory["time_s"].to_numpy()))


def test_burnout_speeds_match_tsiolkovsky_with_gravity_loss() -> None:
    case = _variant(
        **{
            "environment.body": "sphere",
            "environment.gravity": "point-mass",
            "environment.atmosphere": "vacuum",
            "environment.rotation_rate": 0.0,
            "simulation.output_step": 0.01,
        }
    )
    result = run_point_mass_case(case)
    assert result.failure is None
    mu = 3.986004418e14  # WGS-84 GM (NIMA TR8350.2, 2000), the sphere's gravity
    t = result.trajectory
    v0 = 30.0
    stages = [("stage-1", 538.47433, 245.0, 250.0, v0), ("stage-2", 150.0, 80.0, 275.0, None)]
    for name, m0, mf, isp, v_start in stages:
        part = t[t["phase"] == name]
        start = v_start if v_start is not None else float(part["velocity_mps"].iloc[0])
        expected = start + G0 * isp * math.log(m0 / mf) - _gravity_loss(part, mu)
        assert float(part["velocity_mps"].iloc[-1]) == pytest.approx(expected, abs=0.05), name


def _start_from(final: dict) -> dict:
    return {
        "type": "spherical",
        "altitude": final["altitude_m"],
        "latitude": math.radians(final["latitude_deg"]),
        "longitude": math.radians(final["longitude_deg"]),
        "speed": final["velocity_mps"],
        "flight_path_angle": math.radians(final["flight_path_angle_deg"]),
        "heading": math.radians(final["heading_deg"]),
    }


def test_phase_chain_equals_single_phase_cases_joined_by_hand(nominal) -> None:
    full = load_case(CASE).model_dump()
    stage1, stage2, _coast, spent = full["phases"]
    # case A: the stage-1 burn alone, stopping at burnout
    a = dict(
        full,
        phases=[
            dict(
                stage1,
                events=[
                    dict(stage1["events"][0], action="stop", target=None, jump=None, spawn=None)
                ],
            )
        ],
    )
    run_a = run_point_mass_case(PointMassCase.model_validate(a))
    final_a = run_a.summary["final"]
    assert final_a["time_s"] == pytest.approx(nominal.summary["phases"][0]["end_time_s"], abs=1e-9)
    for joined_phase, phase_index in ((stage2, 1), (spent, None)):
        events = [
            dict(e, action="stop", target=None, jump=None, spawn=None)
            for e in joined_phase["events"]
            if e["burnout"]
        ]
        vehicle = dict(joined_phase["vehicle"])
        if phase_index is not None:  # the upper stage: what is left after dropping 95 kg
            vehicle["mass"] = final_a["mass_kg"] - 95.0
        b = dict(
            full,
            vehicle=vehicle,
            initial=_start_from(final_a),
            phases=[dict(joined_phase, vehicle=None, events=events)],
        )
        run_b = run_point_mass_case(PointMassCase.model_validate(b))
        assert run_b.failure is None
        if phase_index is not None:  # stage 2 to burnout
            reference = nominal.summary["phases"][phase_index]["final"]
        else:  # the spent stage to impact
            reference = nominal.extras["bodies"]["stage-1"].iloc[-1].to_dict()
        got = run_b.summary["final"]
        assert got["velocity_mps"] == pytest.approx(reference["velocity_mps"], rel=1e-6)
        assert got["altitude_m"] == pytest.approx(reference["altitude_m"], abs=0.05)
        assert got["latitude_deg"] == pytest.approx(reference["latitude_deg"], abs=1e-7)
        assert got["longitude_deg"] == pytest.approx(reference["longitude_deg"], abs=1e-7)
        assert got["mass_kg"] == pytest.approx(reference["mass_kg"], rel=1e-9)
        duration = got["time_s"]
        expected = reference["time_s"] - nominal.summary["phases"][0]["end_time_s"]
        assert duration == pytest.approx(expected, abs=1e-3)
