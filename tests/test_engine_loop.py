"""The compiled driver and the Python loop (the fallback without a C compiler) are one
loop: on the same Functions they take the same steps and report the same events and
failures (issue 6 item 5). Also: first-same-as-last and the PI controller cut rejected
steps, and nothing is computed after a stop event."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from spaceflight.io.casefile import load_case
from spaceflight.mission.initial_state import initial_state
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate import cloop
from spaceflight.simulate.batch import integrate_batch
from spaceflight.simulate.engine import Integration, compile_system, integrate, loop_config, peak
from spaceflight.simulate.point_mass import settings_of
from spaceflight.simulate.point_mass_build import build_system


def _setup(case: PointMassCase):
    system = build_system(case)
    fns, settings = system.functions, settings_of(case)
    x0 = initial_state(case, system.model).state_vector(case.simulation.formulation)
    return fns, settings, x0, system.nominal_parameters()


def _both(fns, settings, x0, p, t_max) -> tuple[Integration, Integration]:
    return tuple(
        integrate(fns, x0, p, t_max, settings,
                  compiled=compile_system(fns, settings, driver=driver))
        for driver in (True, False)
    )


def _same(a: Integration, b: Integration) -> None:
    assert a.events == b.events
    assert a.failure == b.failure
    np.testing.assert_array_equal(a.times, b.times)
    np.testing.assert_array_equal(a.states, b.states)
    np.testing.assert_array_equal(a.segment, b.segment)
    assert a.steps_rejected == b.steps_rejected
    assert a.steps_attempted == b.steps_attempted


def test_bank_reversals_same_in_both_loops() -> None:
    d = load_case("hermes-aoa-bank").model_dump()
    d["guidance"]["bank"].update(
        reversal_deadband=math.radians(10.0),
        reversal_target_latitude=math.radians(-12.0),
        reversal_target_longitude=math.radians(-60.0),
    )
    case = PointMassCase.model_validate(d)
    fns, settings, x0, p = _setup(case)
    c_run, py_run = _both(fns, settings, x0, p, case.events.max_time)
    _same(c_run, py_run)
    flips = [e for e in c_run.events if e.name == "bank_reversal"]
    assert len(flips) >= 3
    assert len(c_run.parameters) == len(flips) + 1
    for before, after in zip(c_run.parameters[:-1], c_run.parameters[1:], strict=True):
        assert not np.array_equal(before, after)  # each reversal flips the bank sign


def test_time_limit_and_step_budget_same_in_both_loops() -> None:
    case = load_case("hermes-aoa-bank")
    fns, settings, x0, p = _setup(case)
    limited = _both(fns, settings, x0, p, 300.0)
    _same(*limited)
    assert limited[0].events[-1].name == "time_limit"
    assert limited[0].times[-1] == pytest.approx(300.0, abs=1e-9)
    budget = replace(settings, max_steps=40)
    short = _both(fns, budget, x0, p, case.events.max_time)
    _same(*short)
    assert "step budget of 40 steps exceeded" in short[0].failure
    assert short[0].steps_attempted == 40


def test_non_finite_state_is_a_failure_at_the_last_finite_point() -> None:
    case = load_case("hermes-aoa-bank")
    fns, settings, x0, p = _setup(case)
    x_bad = x0.copy()
    x_bad[3] = math.nan
    runs = _both(fns, settings, x_bad, p, case.events.max_time)
    _same(*runs)
    assert "initial state is not finite" in runs[0].failure


def test_fewer_rejected_steps_and_none_after_the_stop_event() -> None:
    # hermes-aoa-bank: 160 accepted, 115 rejected before first-same-as-last and the PI
    # controller (docs/benchmarks); the tabulated aerodynamics make rejections unavoidable
    case = load_case("hermes-aoa-bank")
    fns, settings, x0, p = _setup(case)
    run = integrate(fns, x0, p, case.events.max_time, settings)
    assert run.events[-1].name == "target_reached"
    assert run.steps_rejected <= 60
    assert run.steps_rejected < 0.25 * run.steps_attempted
    # every attempt is accounted for: the accepted points, the rejections, the event
    # point (the step that crossed it is discarded) and nothing after it
    assert run.steps_attempted == (run.times.size - 2) + run.steps_rejected + 1
    assert run.times[-1] == run.events[-1].time_s


def test_paused_and_resumed_driver_gives_the_same_run() -> None:
    # a history buffer of 16 points pauses the driver about every 13 steps; progress()
    # pauses it every 1024 attempts: the run must not notice
    case = load_case("hermes-aoa-only")
    fns, settings, x0, p = _setup(case)
    compiled = compile_system(fns, settings)
    if compiled.backend != "c":
        pytest.skip("no C compiler: the driver is not built")
    cfg = loop_config(fns, compiled, settings, case.events.max_time)
    whole = compiled.loop.run(cfg, x0, p, 0.0)
    seen: list[float] = []
    pieces = compiled.loop.run(cfg, x0, p, 0.0, progress=seen.append, capacity=16)
    np.testing.assert_array_equal(whole.times, pieces.times)
    np.testing.assert_array_equal(whole.states, pieces.states)
    assert whole.events == pieces.events
    assert seen == sorted(seen) and len(seen) >= whole.times.size // 16


def test_batch_runs_with_more_events_than_slots_are_repeated_singly(monkeypatch) -> None:
    d = load_case("hermes-aoa-bank").model_dump()
    d["guidance"]["bank"].update(
        reversal_deadband=math.radians(10.0),
        reversal_target_latitude=math.radians(-12.0),
        reversal_target_longitude=math.radians(-60.0),
    )
    case = PointMassCase.model_validate(d)
    fns, settings, x0, p = _setup(case)
    compiled = compile_system(fns, settings)
    x, pp = np.tile(x0, (2, 1)), np.tile(p, (2, 1))
    full = integrate_batch(fns, x, pp, case.events.max_time, settings, compiled)
    monkeypatch.setattr(cloop, "BATCH_EVENT_SLOTS", 3)
    few = integrate_batch(fns, x, pp, case.events.max_time, settings, compiled)
    assert len(full.events[0]) > 3
    assert few.events == full.events
    np.testing.assert_array_equal(few.end_state, full.end_state)
    np.testing.assert_array_equal(few.peak_outputs, full.peak_outputs)


@pytest.mark.parametrize("driver", [True, False])
def test_peaks_refined_in_the_loop_are_engine_peaks(driver: bool) -> None:
    case = load_case("hermes-aoa-bank")
    fns, settings, x0, p = _setup(case)
    compiled = compile_system(fns, settings, driver=driver)
    names = ("heat_flux_W_m2", "dynamic_pressure_Pa")
    tracked = integrate(fns, x0, p, case.events.max_time, settings, compiled=compiled,
                        refine=names)
    plain = integrate(fns, x0, p, case.events.max_time, settings, compiled=compiled)
    np.testing.assert_array_equal(tracked.times, plain.times)  # tracking changes no step
    for name in names:
        value, time = peak(fns, plain, name, compiled)
        assert tracked.peaks[name][0] == pytest.approx(value, rel=1e-12)
        assert tracked.peaks[name][1] == pytest.approx(time, rel=1e-12)
        assert peak(fns, tracked, name, compiled) == tracked.peaks[name]
