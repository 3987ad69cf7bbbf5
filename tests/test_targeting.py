"""Targeting of the Hermes re-entry (issue 2 sec. 7): from the re-entry study's own
guidance (Table 5 schedule, bank 70 -> 80 deg) IPOPT finds parameters that meet 10 km and
Mach 0.85 together within 440 kW/m^2 and 14.4 kPa; the re-simulation confirms it."""

from __future__ import annotations

import math

import pytest

from spaceflight.io.casefile import load_case
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.optimize.targeting import TargetingResult, target_case
from spaceflight.simulate.point_mass_build import build_system

TABLE5_DEG = [23.0, 23.0, 31.0, 34.0, 35.0, 35.0]  # seed 001 Table 5


def _paper_guidance() -> PointMassCase:
    d = load_case("hermes-aoa-bank").model_dump()
    d["guidance"]["angle_of_attack"]["angle_of_attack"] = [math.radians(a) for a in TABLE5_DEG]
    d["guidance"]["bank"]["start_value"] = math.radians(70.0)
    d["guidance"]["bank"]["end_value"] = math.radians(80.0)
    return PointMassCase.model_validate(d)


@pytest.fixture(scope="module")
def paper_solution() -> TargetingResult:
    """Targeting from the paper's guidance (computed once for the module)."""
    return target_case(_paper_guidance())


@pytest.mark.slow
def test_targeting_from_the_papers_guidance_converges(paper_solution: TargetingResult) -> None:
    solution = paper_solution
    assert solution.converged, solution.status
    # terminal conditions met together by the adaptive re-simulation
    assert abs(solution.miss["altitude_m"]) < 1e-3  # the stop event: 1 mm
    assert abs(solution.miss["mach"]) < 5e-3
    assert solution.margins["heat_flux"] >= 0.0
    assert solution.margins["dynamic_pressure"] >= 0.0
    # the bank values stay inside the study's 70-80 deg law
    for name in ("guidance.bank.start_value", "guidance.bank.end_value"):
        assert 70.0 - 1e-6 <= math.degrees(solution.parameters[name]) <= 80.0 + 1e-6
    # the NLP's RK4 transcription predicts the adaptive re-simulation's Mach closely
    assert abs(solution.nlp_miss["mach"] - solution.miss["mach"]) < 5e-3


@pytest.mark.slow
def test_shipped_case_is_the_targeted_one() -> None:
    """The shipped hermes-aoa-bank holds the targeted values: re-targeting moves nothing."""
    case = load_case("hermes-aoa-bank")
    solution = target_case(case)
    assert solution.converged
    shipped = {
        "guidance.bank.start_value": case.guidance.bank.start_value,
        "guidance.bank.end_value": case.guidance.bank.end_value,
        "guidance.angle_of_attack.angle_of_attack[0]": (
            case.guidance.angle_of_attack.angle_of_attack[0]
        ),
    }
    for name, value in shipped.items():
        assert abs(solution.parameters[name] - value) < math.radians(0.5)


def test_targeting_rejects_unknown_free_parameter() -> None:
    d = load_case("hermes-aoa-bank").model_dump()
    d["targeting"] = {"free": ["aoa_node_9"]}
    with pytest.raises(ValueError, match=r"angle_of_attack\[9\]"):
        target_case(PointMassCase.model_validate(d))


def _split_in_two(d: dict, at_s: float) -> PointMassCase:
    """The same flight as two phases, the second begun by a phase_time goto event."""
    d["phases"] = [
        {
            "name": "early",
            "events": [{"name": "split", "phase_time": at_s, "action": "goto", "target": "late"}],
        },
        {"name": "late"},
    ]
    return PointMassCase.model_validate(d)


def _change(case: PointMassCase, result: TargetingResult) -> float:
    """Targeting's objective: the scaled squared change of the free parameters."""
    system = build_system(case)
    nominal = dict(zip(system.parameter_names, system.nominal_parameters(), strict=True))
    return sum(
        ((value - nominal[name]) / system.parameters.variable(name).scale) ** 2
        for name, value in result.parameters.items()
    )


@pytest.mark.slow
def test_targeting_a_mission_of_phases_meets_the_target_near_the_single_phase_solution(
    paper_solution: TargetingResult,
) -> None:
    """A mission of phases is targeted on the optimal-control layer, a phase per phase
    flown (each phase's end event a final constraint, its jump the link to the next, its
    start values bound to its start). The same flight split at 400 s meets the target
    within the limits on re-simulation, and its optimum is the single-phase one: the
    minimum change of the six free parameters that meets the two conditions agrees to
    0.1 %. (The minimiser itself is ill-conditioned along that flat valley: the bank
    values differ by up to 0.3 deg between the transcriptions at equal cost, 12.3556 and
    12.3544 as measured.)"""
    split = target_case(_split_in_two(_paper_guidance().model_dump(), 400.0))
    assert split.converged, split.status
    assert split.info["phases"] == ["early", "late"]
    assert abs(split.miss["mach"]) < 5e-3 and abs(split.miss["altitude_m"]) < 1e-3
    assert min(split.margins.values()) >= 0.0
    single, shot = _change(_paper_guidance(), paper_solution), _change(_paper_guidance(), split)
    assert shot == pytest.approx(single, rel=1e-3)


def test_targeting_refuses_a_key_a_phase_replaces() -> None:
    d = _paper_guidance().model_dump()
    case = _split_in_two(d, 400.0)
    d = case.model_dump()
    d["phases"][1]["guidance"] = d["guidance"]
    with pytest.raises(ValueError, match=r"phases\[1\] \('late'\) declares its own guidance"):
        target_case(PointMassCase.model_validate(d))


def test_targeting_and_monte_carlo_name_the_kind_they_apply_to() -> None:
    from spaceflight.analysis.dispersion import monte_carlo

    for function in (target_case, monte_carlo):
        with pytest.raises(TypeError, match="point-mass cases, not 'attitude'"):
            function(load_case("isee3-nominal-spin"))


def test_targeting_refuses_an_impulse_on_the_targeted_chain() -> None:
    from spaceflight.mission.quantity import FieldError

    d = load_case("hermes-aoa-bank").model_dump()
    case = _split_in_two(d, 400.0).model_dump()
    case["phases"][0]["events"][0]["jump"] = {"delta_v": 10.0, "direction": "retrograde"}
    with pytest.raises(FieldError) as info:
        target_case(PointMassCase.model_validate(case))
    assert info.value.key == "phases[0].events[0].jump.delta_v"
    assert "impulsive velocity change" in str(info.value)
