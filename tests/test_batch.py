"""Batches (issue 2 sec. 10, issue 6 item 4): a run of a batch is the single run with the
same inputs: the same events (record, flip and terminal), the same constraint peaks, the
same end; and the Monte Carlo table is well formed."""

from __future__ import annotations

import math

import numpy as np
import pytest

import spaceflight
from spaceflight.analysis.dispersion import Dispersions, monte_carlo
from spaceflight.io.casefile import load_case
from spaceflight.mission.initial_state import initial_state
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.batch import integrate_batch
from spaceflight.simulate.engine import compile_system, integrate, peak
from spaceflight.simulate.point_mass import settings_of
from spaceflight.simulate.point_mass_build import build_system

POINT_MASS_CASES = ("hermes-aoa-bank", "hermes-aoa-only", "hermes-vega-suborbital")
REL = 1e-9


@pytest.fixture(scope="module")
def mc():
    return monte_carlo(load_case("hermes-aoa-bank"), runs=12, seed=3)


@pytest.mark.parametrize("name", POINT_MASS_CASES)
def test_batch_of_one_is_the_single_run(name: str) -> None:
    case = load_case(name)
    single = spaceflight.run(case).summary
    batch = monte_carlo(case, runs=1)
    events = batch.batch.events[0]
    assert [e.name for e in events] == [e["name"] for e in single["events"]]
    for got, want in zip(events, single["events"], strict=True):
        assert got.time_s == pytest.approx(want["time_s"], rel=REL)
    assert single["constraints"]
    for c in single["constraints"]:
        column = {"heat_flux": "heat_flux_W_m2", "dynamic_pressure": "dynamic_pressure_Pa",
                  "load_factor": "load_factor_g"}[c["name"]]
        assert batch.runs["max_" + column].iloc[0] == pytest.approx(c["max"], rel=REL)
    assert batch.runs["end_time_s"].iloc[0] == pytest.approx(events[-1].time_s, rel=REL)


def _reversal_case() -> PointMassCase:
    d = load_case("hermes-aoa-bank").model_dump()
    d["guidance"]["bank"].update(
        reversal_deadband=math.radians(10.0),
        reversal_target_latitude=math.radians(-12.0),
        reversal_target_longitude=math.radians(-60.0),
    )
    return PointMassCase.model_validate(d)


def test_bank_reversals_in_a_batch_are_the_single_runs() -> None:
    case = _reversal_case()
    system = build_system(case)
    fns, settings = system.functions, settings_of(case)
    compiled = compile_system(fns, settings)
    x0 = initial_state(case, system.model).state_vector("spherical")
    p = np.tile(system.nominal_parameters(), (3, 1))
    p[1, system.parameter_names.index("density_scale")] = 1.05
    p[2, system.parameter_names.index("lift_scale")] = 0.97
    x = np.tile(x0, (3, 1))
    batch = integrate_batch(fns, x, p, case.events.max_time, settings, compiled,
                            refine=("heat_flux_W_m2",))
    for i in range(3):
        run = integrate(fns, x[i], p[i], case.events.max_time, settings, compiled=compiled)
        assert sum(e.name == "bank_reversal" for e in run.events) >= 3
        assert [e.name for e in batch.events[i]] == [e.name for e in run.events]
        for got, want in zip(batch.events[i], run.events, strict=True):
            assert got.time_s == pytest.approx(want.time_s, rel=REL)
        np.testing.assert_allclose(batch.end_state[i], run.states[-1], rtol=REL)
        value, time = peak(fns, run, "heat_flux_W_m2", compiled)
        assert batch.refined_peaks["heat_flux_W_m2"][i, 0] == pytest.approx(value, rel=REL)
        assert batch.refined_peaks["heat_flux_W_m2"][i, 1] == pytest.approx(time, rel=REL)


def test_compiled_driver_and_python_loop_agree() -> None:
    # the skip-out case: arming, a record event and a stop event
    case = load_case("hermes-aoa-only")
    system = build_system(case)
    fns, settings = system.functions, settings_of(case)
    x0 = initial_state(case, system.model).state_vector("spherical")
    p = system.nominal_parameters()
    runs = [
        integrate(fns, x0, p, case.events.max_time, settings,
                  compiled=compile_system(fns, settings, driver=driver))
        for driver in (True, False)
    ]
    assert runs[0].events == runs[1].events
    names = [e.name for e in runs[0].events]
    assert names[0] == "skip_out" and names[-1] == "target_reached"
    np.testing.assert_array_equal(runs[0].times, runs[1].times)
    np.testing.assert_array_equal(runs[0].states, runs[1].states)
    assert runs[0].steps_rejected == runs[1].steps_rejected


def test_batch_runs_equal_single_runs(mc) -> None:
    case = load_case("hermes-aoa-bank")
    system = build_system(case)
    x0 = initial_state(case, system.model).state_vector("spherical")
    names = system.parameter_names
    for i in (0, 5, 11):
        row = mc.runs.iloc[i]
        x = x0.copy()
        x[4] += np.radians(row["dfpa_deg"])
        p = system.nominal_parameters()
        p[names.index("density_scale")] = row["density_factor"]
        p[names.index("lift_scale")] = row["lift_factor"]
        single = integrate(system.functions, x, p, case.events.max_time, settings_of(case))
        assert single.times[-1] == pytest.approx(row["end_time_s"], rel=REL)
        np.testing.assert_allclose(single.states[-1], mc.batch.end_state[i], rtol=REL)


def test_monte_carlo_table(mc) -> None:
    runs = mc.runs
    assert len(runs) == 12
    assert set(runs["end_event"]) == {"target_reached"}
    assert np.all(np.abs(runs["altitude_m"] - 10e3) < 1e-3)
    assert np.all(np.abs(runs["dfpa_deg"]) <= 0.1)
    assert np.all(np.abs(runs["density_factor"] - 1) <= 0.1)
    assert np.all(np.abs(runs["lift_factor"] - 1) <= 0.05)
    assert runs.iloc[0]["dfpa_deg"] == 0.0  # run 0 is the nominal case
    stats = mc.statistics()
    assert stats.loc["mach", "min"] > 0.5


def test_monte_carlo_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="runs"):
        monte_carlo(load_case("hermes-aoa-bank"), runs=0, dispersions=Dispersions())
    # a multi-phase case is refused rather than batched over its first phase only
    with pytest.raises(ValueError, match="phases"):
        monte_carlo(load_case("two-stage-sounding-rocket"), runs=2)
