"""Sampled (zero-order-hold) control in the engine, against the exact discrete solution.

A double integrator :math:`\\ddot y = u` under the state feedback :math:`u = -k_1 y -
k_2\\dot y`, sampled every T and held: at the instants :math:`t_k = kT` the state follows
:math:`x_{k+1} = \\Phi x_k + \\Gamma u_k`, :math:`u_k = -K x_k`, with
:math:`\\Phi = e^{AT}`, :math:`\\Gamma = \\int_0^T e^{As}ds\\,B`, both from the matrix
exponential of :math:`[[A, B], [0, 0]]\\,T` (Franklin, Powell & Workman, *Digital
Control of Dynamic Systems*, 3rd ed., 1998, Ch. 4: the zero-order-hold equivalent).
Checked on both drivers (the compiled C loop and the Python loop): the samples and the
states between them to integration tolerance, an event between samples at its analytic
time, and the sampled loop tending to the continuous one as T -> 0 (the error falls
with T).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.linalg import expm

from spaceflight.dynamics.base import ControlledDynamics, Named
from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.guidance.base import SampledLaw
from spaceflight.simulate.cloop import sample_keeps_events
from spaceflight.simulate.closed_loop import close_loop
from spaceflight.simulate.codegen import compiler
from spaceflight.simulate.engine import compile_system, integrate, states_at
from spaceflight.simulate.events import EventSpec
from spaceflight.simulate.integrators import IntegratorSettings

SETTINGS = IntegratorSettings("dop853", rtol=1e-12, atol=1e-12, step=0.01, max_step=1.0)
K1, K2 = 4.0, 1.5  # 1/s^2, 1/s: a well-damped continuous loop (poles -0.75 +- 1.85 i)
X0 = (1.0, 0.0)  # m, m/s


class DoubleIntegrator(ControlledDynamics):
    """:math:`\\dot y = v, \\dot v = u`."""

    name = "double_integrator"

    @property
    def state(self) -> Layout:
        return Layout([Variable("y", "m"), Variable("v", "m/s")])

    @property
    def control(self) -> Layout:
        return Layout([Variable("u", "m/s**2")])

    @property
    def parameters(self) -> Layout:
        return Layout()

    def signals(self, t, x: Named, p: Named) -> Named:
        return {"time": t, **x}

    def derivative(self, signals: Named, u: Named, p: Named):
        return {"y": signals["v"], "v": u["u"]}, {"y_m": signals["y"], "u_mps2": u["u"]}


@dataclass(frozen=True)
class Feedback:
    key: str = "control.feedback"
    controls: tuple[str, ...] = ("u",)

    def parameter_layout(self) -> Layout:
        return Layout([Variable("k1", "1/s**2", 1.0, nominal=K1),
                       Variable("k2", "1/s", 1.0, nominal=K2)])  # fmt: skip

    def command(self, signals, g):
        return {"u": -g["k1"] * signals["y"] - g["k2"] * signals["v"]}


def _crossing(context):
    return [(EventSpec("y_zero", -1, "record"), context["y"])]


DRIVERS = ["python"] + (["c"] if compiler() is not None else [])


def _run(period, driver="python", t_end=3.0, settings=SETTINGS, events=_crossing):
    law = Feedback() if period is None else SampledLaw(Feedback(), period)
    loop = close_loop(DoubleIntegrator(), [law], events=events, name="zoh")
    compiled = compile_system(loop.system, settings, codegen=driver == "c")
    assert compiled.backend.startswith("c") == (driver == "c")
    x0 = loop.state.pack({"y": X0[0], "v": X0[1]} | {n: 0.0 for n in loop.held.names})
    run = integrate(loop.system, x0, loop.nominal_vector(), t_end, settings, compiled=compiled)
    assert run.failure is None
    return loop, run, compiled


def _discrete(period, n):
    a = np.array([[0.0, 1.0], [0.0, 0.0]])
    b = np.array([[0.0], [1.0]])
    m = expm(np.block([[a, b], [np.zeros((1, 3))]]) * period)
    phi, gamma = m[:2, :2], m[:2, 2:]
    k = np.array([[K1, K2]])
    x = np.array(X0, float).reshape(2, 1)
    out = [x.ravel()]
    for _ in range(n):
        x = phi @ x + gamma @ (-k @ x)
        out.append(x.ravel())
    return np.array(out)


@pytest.mark.parametrize("driver", DRIVERS)
def test_samples_match_the_exact_discrete_solution(driver):
    period = 0.1  # s
    loop, run, compiled = _run(period, driver)
    n = 30
    exact = _discrete(period, n)
    instants = np.arange(n + 1) * period
    # every instant is an accepted point (landed, not interpolated), one per instant
    on = [np.flatnonzero(np.abs(run.times - t) < 1e-12) for t in instants]
    assert all(len(i) >= 1 for i in on)
    xs, _ = states_at(loop.system, run, instants, compiled)
    assert np.max(np.abs(xs[:2].T - exact)) < 1e-10  # m, m/s (measured ~1e-14)
    # the held command is the law at the sample: u_k = -K x_k, in force from t_k on
    held = xs[loop.state.index("u_held")]
    assert held == pytest.approx(-(K1 * exact[:, 0] + K2 * exact[:, 1]), abs=1e-10)
    # between samples the plant integrates the held command exactly (a parabola)
    mid = instants[:-1] + 0.37 * period
    x_mid, _ = states_at(loop.system, run, mid, compiled)
    tau = 0.37 * period
    u_k = -(K1 * exact[:-1, 0] + K2 * exact[:-1, 1])
    y_mid = exact[:-1, 0] + exact[:-1, 1] * tau + 0.5 * u_k * tau**2
    assert np.max(np.abs(x_mid[0] - y_mid)) < 1e-10


@pytest.mark.parametrize("driver", DRIVERS)
def test_event_between_samples_at_its_analytic_time(driver):
    period = 0.1
    _, run, _ = _run(period, driver)
    exact = _discrete(period, 30)
    # the first downward zero of y, inside the interval [t_k, t_k + T) where it falls:
    # y_k + v_k tau + u_k tau^2 / 2 = 0 (constant u_k between samples)
    k = int(np.flatnonzero(exact[1:, 0] <= 0.0)[0])
    y, v = exact[k]
    u = -(K1 * y + K2 * v)
    tau = (-v - math.sqrt(v * v - 2.0 * u * y)) / u
    if not 0.0 <= tau <= period:
        tau = (-v + math.sqrt(v * v - 2.0 * u * y)) / u
    first = next(e for e in run.events if e.name == "y_zero")
    assert first.time_s == pytest.approx(k * period + tau, abs=2e-6)  # location tolerance


def test_sampled_loop_tends_to_the_continuous_one():
    """The zero-order hold delays the command by about T/2: the difference to the
    continuous loop at t = 3 s falls in proportion to T."""
    _, cont, _ = _run(None)
    errors = []
    for period in (0.1, 0.01, 0.001):
        _, run, _ = _run(period)
        errors.append(abs(run.states[-1][0] - cont.states[-1][0]))
    assert errors[0] > errors[1] > errors[2]
    assert 5.0 < errors[0] / errors[1] < 20.0 and 5.0 < errors[1] / errors[2] < 20.0
    assert errors[2] < 1e-3  # m


def test_continuous_law_adds_no_state_and_no_sample():
    loop = close_loop(DoubleIntegrator(), [Feedback()])
    assert loop.held.size == 0 and loop.system.sample is None
    assert loop.system.sample_period == 0.0 and loop.state.names == ("y", "v")


def test_sample_period_must_be_positive():
    with pytest.raises(ValueError, match="period: must be > 0 s"):
        SampledLaw(Feedback(), 0.0)


@pytest.mark.parametrize("driver", DRIVERS)
def test_batch_runs_sample_as_single_runs(driver):
    """The batch loop (C blocks or Python) holds and samples as a single run does."""
    from spaceflight.simulate.batch import integrate_batch

    loop, run, compiled = _run(0.1, driver)
    x0 = np.tile(run.states[0], (3, 1))
    x0[:, 0] = [1.0, 0.5, -2.0]  # y0 [m]
    p = np.tile(loop.nominal_vector(), (3, 1))
    batch = integrate_batch(loop.system, x0, p, 3.0, SETTINGS, compiled=compiled, threads=1)
    for i, y0 in enumerate((1.0, 0.5, -2.0)):
        exact = _discrete(0.1, 30) * y0  # linear in the initial state (v0 = 0)
        assert batch.end_state[i][:2] == pytest.approx(exact[-1], abs=1e-10)


def _held_crossing(context):  # an event on the held command itself
    return [(EventSpec("u_zero", 1, "record"), context["u"])]


def test_events_re_evaluated_after_sampling_only_where_they_depend_on_it():
    for events, keeps in ((_crossing, True), (_held_crossing, False)):
        loop = close_loop(DoubleIntegrator(), [SampledLaw(Feedback(), 0.1)], events=events)
        assert sample_keeps_events(loop.system.sample, loop.system.events) is keeps


@pytest.mark.parametrize("driver", DRIVERS)
def test_a_sample_is_not_a_crossing_of_an_event_on_the_held_command(driver):
    # u_k = -K x_k changes sign only at sample instants, where the event function jumps:
    # the loop re-evaluates it after the sampling (its state changed), so the jump is no
    # crossing (loop.py); skipping that re-evaluation would report one
    period = 0.1
    _, run, _ = _run(period, driver, events=_held_crossing)
    exact = _discrete(period, 30)
    assert np.any(np.diff(np.sign(-(K1 * exact[:, 0] + K2 * exact[:, 1]))) > 0)
    assert [e for e in run.events if e.name == "u_zero"] == []


@pytest.mark.parametrize("driver", DRIVERS)
def test_rk4_over_each_hold_interval_is_the_exact_discrete_solution(driver):
    # constant control over a hold interval: the double integrator's solution is a
    # parabola, which the classical RK4 step (order 4) integrates exactly
    period = 0.1
    rk4 = IntegratorSettings("rk4", step=period, max_step=period)
    loop, run, compiled = _run(period, driver, settings=rk4)
    n = 30
    instants = np.arange(n + 1) * period
    on = [int(np.argmin(np.abs(run.times - t))) for t in instants]
    assert np.max(np.abs(run.times[on] - instants)) < 1e-12
    states = np.asarray(run.states)[on][:, :2]
    assert np.max(np.abs(states - _discrete(period, n))) < 1e-12  # m, m/s
