"""Bounds on the summed duration of several phases (:class:`DurationLimit`).

The minimum-energy rest-to-rest transfer of a double integrator, ``x'' = u`` from
``x = 0`` to ``x = D`` in the time ``T``, minimising ``int u^2 dt``: the optimal control
is linear in time, ``u = 6 D / T^2 - 12 D t / T^3``, and the cost is ``12 D^2 / T^3``
(Bryson, A. E. & Ho, Y.-C., *Applied Optimal Control*, Hemisphere, 1975, sec. 5.2; the
Euler-Lagrange equations give ``u`` linear, the four boundary values fix it). Flown as
two phases with free durations, the cost falls with the total time, so only the
summed-duration row holds the total at ``T``; without it the optimum runs to the
duration bounds.
"""

from __future__ import annotations

import pytest

from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.optimize.ocp import (
    DurationLimit,
    ExpressionDynamics,
    HermiteSimpson,
    Lagrange,
    Objective,
    Phase,
    Problem,
    Radau,
    solve,
)
from spaceflight.optimize.ocp.errors import ProblemError

D, T = 1.0, 2.0  # distance [m], total time [s]


def _double_integrator() -> ExpressionDynamics:
    state = Layout([Variable("x", "m", 1.0, -10.0, 10.0), Variable("v", "m/s", 1.0, -10.0, 10.0)])
    control = Layout([Variable("u", "m/s^2", 1.0, -10.0, 10.0)])
    return ExpressionDynamics(
        state, control, Layout(), lambda t, x, u, p: {"x": x["v"], "v": u["u"]}, "double"
    )


TOTAL = (DurationLimit("total", ("first", "second"), T),)


def _problem(
    method: HermiteSimpson | Radau, durations: tuple[DurationLimit, ...] = TOTAL
) -> Problem:
    dyn = _double_integrator()
    first = Phase("first", dyn, (0.2, 5.0), initial={"x": 0.0, "v": 0.0}, method=method,
                  duration_guess=0.8)  # fmt: skip
    second = Phase("second", dyn, (0.2, 5.0), final={"x": D, "v": 0.0}, method=method,
                   duration_guess=1.5)  # fmt: skip
    def energy(q):
        return q["u"] ** 2

    objective = Objective((Lagrange("first", energy), Lagrange("second", energy)))
    return Problem((first, second), objective, durations=durations, name="double")


@pytest.mark.parametrize("method", [HermiteSimpson(10), Radau(5, 3)], ids=["hs", "radau"])
def test_summed_duration_fixes_the_total_time(method) -> None:
    sol = solve(_problem(method))
    assert sol.success, sol.status
    total = sum(p.end_time - p.start_time for p in sol.phases)
    assert total == pytest.approx(T, abs=1e-8)
    # the published optimum 12 D^2 / T^3 = 1.5 (u linear: both transcriptions exact)
    assert sol.objective == pytest.approx(12.0 * D**2 / T**3, rel=1e-6)
    assert sol.violations["durations.total"] < 1e-8


def test_an_upper_bound_on_the_total_is_active_and_without_it_time_runs_out() -> None:
    limit = DurationLimit("total", ("first", "second"), (0.0, T))
    bounded = solve(_problem(HermiteSimpson(10), (limit,)))
    assert bounded.success, bounded.status
    assert bounded.objective == pytest.approx(1.5, rel=1e-6)
    free = solve(_problem(HermiteSimpson(10), ()))
    assert free.success, free.status
    # both phases at their 5 s bounds (to IPOPT's interior-point distance from a bound,
    # measured 1.7e-6 s): 12 / 10^3
    for phase in free.phases:
        assert phase.end_time - phase.start_time == pytest.approx(5.0, abs=1e-5)
    assert free.objective == pytest.approx(12.0 * D**2 / 10.0**3, rel=1e-5)


@pytest.mark.parametrize(
    ("limits", "key"),
    [
        ((DurationLimit("total", ("first", "third"), T),), r"durations\[0\]\.phases"),
        ((DurationLimit("total", ("first", "first"), T),), r"durations\[0\]\.phases"),
        (TOTAL + TOTAL, r"durations\[1\]\.name"),
        ((DurationLimit("total", ("first",), (-float("inf"), float("inf"))),),
         r"durations\[0\]\.duration"),
        ((DurationLimit("total", ("first",), (3.0, 1.0)),), r"durations\[0\]\.duration"),
    ],
    ids=["unknown phase", "phase twice", "name twice", "unbounded", "lower above upper"],
)  # fmt: skip
def test_a_bad_limit_is_named(limits: tuple[DurationLimit, ...], key: str) -> None:
    with pytest.raises(ProblemError, match=key):
        solve(_problem(HermiteSimpson(4), limits))
