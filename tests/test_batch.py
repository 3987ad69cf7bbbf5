"""Batches (issue 2 sec. 10): dispersed runs evaluated together through the compiled model
give the same trajectories as single runs, and the Monte Carlo table is well formed."""

from __future__ import annotations

import numpy as np
import pytest

from spaceflight.analysis.dispersion import Dispersions, monte_carlo
from spaceflight.io.casefile import load_case
from spaceflight.mission.initial_state import initial_state
from spaceflight.simulate.engine import integrate
from spaceflight.simulate.point_mass import settings_of
from spaceflight.simulate.point_mass_build import build_system


@pytest.fixture(scope="module")
def mc():
    return monte_carlo(load_case("hermes-aoa-bank"), runs=12, seed=3)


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
        # event located to 1 ms in both paths (bisection vs Brent on the same step)
        assert abs(single.times[-1] - row["end_time_s"]) < 1e-3
        assert abs(single.states[-1][3] - mc.batch.end_state[i][3]) < 1e-3  # speed, m/s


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
