"""Events of point-mass runs: located by root finding to 1 ms, not by the output step.

Issue 2, sec. 6: target altitude and Mach, ground impact, skip-out (back above the
interface after entering), time limit; sec. 5: bank reversals that hold a heading.
Tolerances are physical: an event time known to 1 ms puts the event variable within
(1 ms x its rate of change) of its threshold.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from spaceflight.io.casefile import load_case
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.point_mass import run_point_mass_case

EVENT_TIME_TOLERANCE = 1e-3  # s, issue 2 sec. 6
# Seed 001, Table 5: angle of attack vs Mach (deg) -- the paper's schedule before targeting
TABLE5_MACH = [2.0, 2.5, 8.0, 10.0, 12.0, 40.0]
TABLE5_AOA = [math.radians(a) for a in (23.0, 23.0, 31.0, 34.0, 35.0, 35.0)]


def _modified(**sections: dict) -> PointMassCase:
    data = copy.deepcopy(load_case("hermes-aoa-bank").model_dump())
    for name, changes in sections.items():
        if name == "bank":
            data["guidance"]["bank"].update(changes)
        elif name == "angle_of_attack":
            data["guidance"]["angle_of_attack"].update(changes)
        else:
            data[name].update(changes)
    return PointMassCase.model_validate(data)


def _events(result) -> dict[str, list[float]]:
    out: dict[str, list[float]] = {}
    for e in result.summary["events"]:
        out.setdefault(e["name"], []).append(e["time_s"])
    return out


def _row_at(result, t: float):
    tr = result.trajectory
    k = int(np.argmin(np.abs(tr["time_s"].to_numpy() - t)))
    assert abs(tr["time_s"].iloc[k] - t) < 1e-9, "event time must be a trajectory sample"
    return tr.iloc[k]


def _vertical_speed(row) -> float:
    return abs(row["velocity_mps"] * math.sin(math.radians(row["flight_path_angle_deg"])))


def _mach_rate(result, t: float) -> float:
    tr = result.trajectory
    k = int(np.argmin(np.abs(tr["time_s"].to_numpy() - t)))
    k0, k1 = max(k - 2, 0), min(k + 2, len(tr) - 1)
    return abs((tr["mach"].iloc[k1] - tr["mach"].iloc[k0])
               / (tr["time_s"].iloc[k1] - tr["time_s"].iloc[k0]))


# ------------------------------------------------------------------ target events
@pytest.fixture(scope="module")
def nominal():
    return run_point_mass_case(load_case("hermes-aoa-bank"))


def test_target_altitude_event_is_located_to_one_millisecond(nominal) -> None:
    """hermes-aoa-bank ends at the 10 km target (seed 001 sec. 3): the final altitude is
    10 km within 1 ms x |vertical speed| (~0.1 m), and the event is the last sample."""
    assert nominal.failure is None
    events = _events(nominal)
    assert "target_reached" in events
    t_target = events["target_reached"][0]
    assert nominal.summary["events"][-1]["name"] == "target_reached"
    final = nominal.trajectory.iloc[-1]
    assert final["time_s"] == pytest.approx(t_target, abs=1e-9)
    assert abs(final["altitude_m"] - 10e3) <= EVENT_TIME_TOLERANCE * _vertical_speed(final)


def test_target_mach_event_is_located_to_one_millisecond() -> None:
    """The Mach 0.85 event (recorded, the run goes on) has Mach 0.85 within
    1 ms x |dMach/dt| at its time. Flown to the ground so that Mach 0.85 is crossed
    whatever the targeted guidance values are."""
    result = run_point_mass_case(_modified(events=dict(target_altitude=None)))
    events = _events(result)
    assert "target_mach_reached" in events
    t = events["target_mach_reached"][0]
    row = _row_at(result, t)
    assert abs(row["mach"] - 0.85) <= EVENT_TIME_TOLERANCE * _mach_rate(result, t) + 1e-9
    assert result.trajectory["time_s"].iloc[-1] > t  # recorded, not stopped


def test_event_time_does_not_depend_on_the_tolerance() -> None:
    """The target time changes by less than 1 ms between rtol = atol = 1e-8 and 1e-10."""
    times = []
    for tol in (1e-8, 1e-10):
        result = run_point_mass_case(_modified(simulation=dict(rtol=tol, atol=tol)))
        assert result.failure is None
        times.append(_events(result)["target_reached"][0])
    assert abs(times[0] - times[1]) < EVENT_TIME_TOLERANCE, times


def test_ground_impact_event() -> None:
    """Without a target altitude the glide ends at ground impact: altitude 0 within
    1 ms x |vertical speed|, and 'impact' is the last event."""
    result = run_point_mass_case(_modified(events=dict(target_altitude=None)))
    assert result.failure is None
    assert result.summary["events"][-1]["name"] == "impact"
    final = result.trajectory.iloc[-1]
    assert final["time_s"] == pytest.approx(_events(result)["impact"][0], abs=1e-9)
    assert abs(final["altitude_m"]) <= EVENT_TIME_TOLERANCE * _vertical_speed(final)
    assert result.trajectory["altitude_m"].min() > -EVENT_TIME_TOLERANCE * _vertical_speed(final)


def test_time_limit_event() -> None:
    """max_time = 500 s: the run ends exactly at 500 s with a 'time_limit' event."""
    result = run_point_mass_case(_modified(events=dict(max_time=500.0)))
    assert result.failure is None
    expected = [{"name": "time_limit", "time_s": pytest.approx(500.0, abs=1e-9)}]
    assert result.summary["events"] == expected
    assert result.trajectory["time_s"].iloc[-1] == pytest.approx(500.0, abs=1e-9)
    assert result.trajectory["altitude_m"].iloc[-1] > 10e3


# ---------------------------------------------------------------------- skip-out
def _aoa_only(stop: bool) -> PointMassCase:
    """Seed 001 case 1: Table 5 angle of attack, no bank ('the shuttle is rejected by the
    atmosphere'), built from hermes-aoa-bank."""
    return _modified(
        angle_of_attack=dict(mach=TABLE5_MACH, angle_of_attack=TABLE5_AOA, offset=0.0, scale=1.0),
        bank=dict(start_value=0.0, end_value=0.0, reversal_deadband=None, reversal_heading=None,
                  reversal_target_latitude=None, reversal_target_longitude=None),
        events=dict(stop_at_skip_out=stop, max_time=12000.0),
    )


@pytest.mark.parametrize("stop", [False, True])
def test_skip_out_event_of_the_angle_of_attack_only_entry(stop: bool) -> None:
    """Seed 001 sec. 5: with the angle of attack only, the vehicle does not have a direct
    entry and is rejected by the atmosphere. The skip-out event fires when the altitude
    climbs back through the 120 km interface after having entered (below 119 km): the
    altitude at the event is 120 km within 1 ms x |vertical speed|, the flight-path
    angle is positive. With stop_at_skip_out the run ends there; without, it goes on."""
    result = run_point_mass_case(_aoa_only(stop))
    assert result.failure is None
    events = _events(result)
    assert "skip_out" in events
    t_skip = events["skip_out"][0]
    row = _row_at(result, t_skip)
    assert abs(row["altitude_m"] - 120e3) <= EVENT_TIME_TOLERANCE * _vertical_speed(row) + 1e-6
    assert row["flight_path_angle_deg"] > 0.0
    before = result.trajectory[result.trajectory["time_s"] < t_skip]
    assert before["altitude_m"].min() < 119e3
    if stop:
        assert result.summary["events"][-1]["name"] == "skip_out"
        assert result.trajectory["time_s"].iloc[-1] == pytest.approx(t_skip, abs=1e-9)
    else:
        assert result.trajectory["time_s"].iloc[-1] > t_skip + 100.0
        assert result.trajectory["altitude_m"].max() > 120e3


def test_direct_entry_with_bank_has_no_skip_out(nominal) -> None:
    """Seed 001 sec. 5: with the bank law the entry is direct: no skip-out event."""
    assert "skip_out" not in _events(nominal)


# --------------------------------------------------------------------- reversals
DEADBAND_DEG = 5.0


def _reversal_case(max_step: float | None = None) -> tuple[PointMassCase, float]:
    heading0 = run_point_mass_case(_modified(events=dict(max_time=1.0))).summary[
        "initial_state"]["heading_deg"]
    sim = {} if max_step is None else dict(max_step=max_step)
    case = _modified(bank=dict(reversal_deadband=math.radians(DEADBAND_DEG),
                               reversal_heading=math.radians(heading0)),
                     simulation=sim)
    return case, heading0


def _check_reversals(case: PointMassCase, heading0: float) -> None:
    result = run_point_mass_case(case)
    assert result.failure is None
    tr = result.trajectory
    reversals = _events(result).get("bank_reversal", [])
    assert len(reversals) >= 3
    # the bank sign flips at every reversal (the sample before vs the event sample, which
    # carries the flipped sign)
    t = tr["time_s"].to_numpy()
    bank = tr["bank_angle_deg"].to_numpy()
    for t_rev in reversals:
        k = int(np.argmin(np.abs(t - t_rev)))
        assert abs(t[k] - t_rev) < 1e-9, "the reversal time is a trajectory sample"
        assert np.sign(bank[k - 1]) != np.sign(bank[k])
    error = (tr["heading_deg"] - heading0 + 180.0) % 360.0 - 180.0
    after_first = tr["time_s"] >= reversals[0]
    # Thin air (q < 1 kPa) the lift cannot reverse the great-circle drift of the heading
    # at once: overshoot up to 1 deg. In dense air the reversed lift turns the heading
    # back at once: within the deadband to 0.01 deg.
    assert error[after_first].abs().max() <= DEADBAND_DEG + 1.0, error[after_first].abs().max()
    dense = after_first & (tr["dynamic_pressure_Pa"] > 1e3)
    assert dense.sum() > 100
    assert error[dense].abs().max() <= DEADBAND_DEG + 0.01, error[dense].abs().max()


def test_bank_reversals_hold_the_heading_with_small_steps() -> None:
    """Reversals about a fixed heading (the interface heading), deadband 5 deg, with the
    integrator's largest step limited to 0.2 s."""
    _check_reversals(*_reversal_case(max_step=0.2))


def test_bank_reversals_hold_the_heading_with_the_case_step() -> None:
    """The same with the case's own max_step (20 s): the result must not depend on it."""
    _check_reversals(*_reversal_case())
