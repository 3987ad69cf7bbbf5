"""Targeting of the Hermes re-entry (issue 2 sec. 7): from the re-entry study's own
guidance (Table 5 schedule, bank 70 -> 80 deg) IPOPT finds parameters that meet 10 km and
Mach 0.85 together within 440 kW/m^2 and 14.4 kPa; the re-simulation confirms it."""

from __future__ import annotations

import math

import pytest

from spaceflight.io.casefile import load_case
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.optimize.targeting import target_case

TABLE5_DEG = [23.0, 23.0, 31.0, 34.0, 35.0, 35.0]  # seed 001 Table 5


def _paper_guidance() -> PointMassCase:
    d = load_case("hermes-aoa-bank").model_dump()
    d["guidance"]["angle_of_attack"]["angle_of_attack"] = [math.radians(a) for a in TABLE5_DEG]
    d["guidance"]["bank"]["start_value"] = math.radians(70.0)
    d["guidance"]["bank"]["end_value"] = math.radians(80.0)
    return PointMassCase.model_validate(d)


@pytest.mark.slow
def test_targeting_from_the_papers_guidance_converges() -> None:
    solution = target_case(_paper_guidance())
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


def test_targeting_refuses_a_multi_phase_case() -> None:
    with pytest.raises(ValueError, match="phases"):
        target_case(load_case("two-stage-sounding-rocket"))


def test_targeting_and_monte_carlo_name_the_kind_they_apply_to() -> None:
    from spaceflight.analysis.dispersion import monte_carlo

    for function in (target_case, monte_carlo):
        with pytest.raises(TypeError, match="point-mass cases, not 'attitude'"):
            function(load_case("isee3-nominal-spin"))
