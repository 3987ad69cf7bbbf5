"""Mission semantics found by an independent review (issue 6): each defect's repro, now
behaving as a mission analyst expects. Cases are the shipped two-stage rocket with one
change, validated from its SI dump (data paths already absolute)."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from spaceflight.io.casefile import load_case
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.point_mass import run_point_mass_case

ROCKET = "two-stage-sounding-rocket"


def _rocket() -> dict:
    return copy.deepcopy(load_case(ROCKET).model_dump())


def _event(**fields) -> dict:
    base = dict(
        name="x", altitude=None, speed=None, mach=None, mass=None, phase_time=None, time=None,
        flight_path_angle=None, dynamic_pressure=None, burnout=False, apogee=False,
        direction=None, action="stop", target=None, message="", jump=None, spawn=None,
    )
    return base | fields


def test_a_rising_fail_limit_fires_when_crossed_not_at_the_phase_start() -> None:
    d = _rocket()
    d["phases"][2]["events"].append(
        _event(name="overtime", time=600.0, action="fail", message="flight longer than 600 s")
    )
    result = run_point_mass_case(PointMassCase.model_validate(d))
    assert result.failure is not None and "flight longer than 600 s" in result.failure
    assert result.failure.startswith("t = 600.000 s"), result.failure


@pytest.mark.parametrize("name", ["impact", "time_limit", "propellant_exhausted"])
def test_event_names_of_the_engine_are_reserved(name: str) -> None:
    d = _rocket()
    d["phases"][2]["events"].append(_event(name=name, flight_path_angle=-1.5))
    with pytest.raises(ValueError, match="reserved"):
        PointMassCase.model_validate(d)


def test_burning_past_the_propellant_is_a_named_failure() -> None:
    d = _rocket()
    # stage 2 burns on a timer longer than its 13.5 s of propellant
    d["phases"][1]["events"] = [_event(name="timer", phase_time=30.0, action="goto",
                                       target="coast")]
    result = run_point_mass_case(PointMassCase.model_validate(d))
    assert result.failure is not None and "propellant_mass (70 kg)" in result.failure
    final = result.trajectory.iloc[-1]
    assert final["mass_kg"] == pytest.approx(80.0, abs=1e-2)  # stopped at the dry mass


def test_an_engine_without_propellant_and_a_partial_phase_vehicle_are_refused() -> None:
    d = _rocket()
    d["phases"][1]["vehicle"]["propellant_mass"] = 0.0
    with pytest.raises(ValueError, match="propellant"):
        PointMassCase.model_validate(d)
    raw = load_case(ROCKET).model_dump()
    partial = {k: v for k, v in raw.items() if k != "phases"}
    partial["phases"] = [dict(name="only", vehicle={"mass": 80.0})]
    with pytest.raises(ValueError, match="replaces the case's"):
        PointMassCase.model_validate(partial)


def test_bodies_that_do_not_reach_the_ground_have_no_impact_point() -> None:
    d = _rocket()
    d["phases"][3]["max_duration"] = 20.0
    result = run_point_mass_case(PointMassCase.model_validate(d))
    (body,) = result.summary["bodies"]
    assert body["end_event"] == "time_limit"
    assert body["impact_downrange_km"] is None and body["impact_latitude_deg"] is None
    assert [e["name"] for e in body["events"]][-1] == "time_limit"


def test_a_declared_mass_that_differs_from_the_arriving_one_is_reported() -> None:
    d = _rocket()
    d["phases"][1]["vehicle"]["mass"] = 200.0
    result = run_point_mass_case(PointMassCase.model_validate(d))
    assert any("phases[1].vehicle.mass" in w for w in result.summary["warnings"])


def _reversals(result) -> list[float]:
    return [e["time_s"] for e in result.summary["events"] if e["name"] == "bank_reversal"]


def test_a_phase_change_without_a_jump_leaves_the_bank_sign_alone() -> None:
    """Hermes with bank reversals, split in two phases at 917 s: the same flight."""
    base = load_case("hermes-aoa-bank").model_dump()
    base["guidance"]["bank"] |= dict(
        reversal_deadband=math.radians(3.0),
        reversal_target_latitude=math.radians(10.0),
        reversal_target_longitude=math.radians(-65.0),
    )
    base["targeting"] = None
    one = run_point_mass_case(PointMassCase.model_validate(base))
    split = copy.deepcopy(base)
    split["phases"] = [
        dict(name="a", events=[_event(name="split", time=917.0, action="goto", target="b")]),
        dict(name="b"),
    ]
    two = run_point_mass_case(PointMassCase.model_validate(split))
    assert _reversals(one) and np.allclose(_reversals(one), _reversals(two), atol=1e-3)
    assert two.summary["final"]["longitude_deg"] == pytest.approx(
        one.summary["final"]["longitude_deg"], abs=1e-5
    )


def test_output_step_too_small_for_the_time_span_is_a_case_error() -> None:
    d = _rocket()
    d["simulation"]["output_step"] = 1e-9
    with pytest.raises(ValueError, match="samples"):
        PointMassCase.model_validate(d)
