"""Attitude models as controlled dynamics with laws, on the engine, with singularity events."""

import math

import numpy as np
import pytest

from spaceflight.frames.euler import euler_to_dcm
from spaceflight.frames.quaternion import dcm_to_q
from spaceflight.mission.attitude import (
    AttitudeCase,
    ControlSection,
    EnvironmentSection,
    InitialSection,
    SimulationSection,
)
from spaceflight.simulate.attitude import simulate_attitude_case
from spaceflight.simulate.attitude_build import SINGULARITY_TOLERANCE, build_attitude
from spaceflight.simulate.attitude_integrators import integrator_settings, propagate

SIM = SimulationSection(duration=600.0, output_interval=1.0, step=0.05)
TORQUE_FREE = EnvironmentSection(
    solar_pressure_torque=0.0, gravity_gradient=False, rotating_frame=False
)


def _pid(ki=1.0, **control):
    return AttitudeCase(
        name="pid", control=ControlSection(kp=70.0, ki=ki, kd=1000.0, **control), simulation=SIM
    )


def test_pid_law_declares_its_gains_and_integral_state():
    loop = build_attitude(_pid()).loop
    gains = {v.name: v for v in loop.parameters.variables if v.name.startswith("control.")}
    assert list(gains) == ["control.kp", "control.ki", "control.kd", "control.max_torque"]
    assert gains["control.kp"].unit == "N*m/rad" and gains["control.kp"].nominal == 70.0
    assert gains["control.ki"].lower == 0.0 and gains["control.kd"].nominal == 1000.0
    names = loop.dynamics.state.names
    assert names[:7] == ("q1", "q2", "q3", "q4", "omega_x", "omega_y", "omega_z")
    assert names[7:] == ("pid_integral_x", "pid_integral_y", "pid_integral_z")
    assert loop.dynamics.state.variable("pid_integral_x").unit == "rad*s"
    # the case's 1 deg 2-1-3 start, as a quaternion, and a zero integral
    x0 = loop.dynamics.state.split(build_attitude(_pid()).x0)
    q = dcm_to_q(np.asarray(euler_to_dcm(np.radians([1.0, 1.0, 1.0]), "2-1-3")))
    assert [x0[f"q{k}"] for k in range(1, 5)] == pytest.approx(q, abs=1e-15)
    assert x0["pid_integral_z"] == 0.0


def test_gain_is_freed_by_its_key_path():
    # the same closed loop with ki changed through P by key path, not by rebuilding
    b = build_attitude(_pid())
    settings = integrator_settings("rk4", 0.05, 1e-11, 1.0)
    p_ki = b.p0.copy()
    p_ki[b.loop.vector_layout.index("control.ki")] = 30.0
    run = propagate(b.loop.system, b.x0, p_ki, 600.0, 1.0, settings)
    direct = simulate_attitude_case(_pid(ki=30.0))
    assert run.failure == direct.failure and run.failure is not None
    assert run.times[-1] == pytest.approx(direct.trajectory["time_s"].iloc[-1], abs=1e-9)


def test_diverging_loop_fails_at_the_located_singularity_event():
    # Routh (Ogata 2010 Sec. 5-6): ki = 30 > kp kd / I = 5.2 diverges; the run ends during
    # the run where |theta2| of the 2-1-3 angles reaches 85 deg, located inside the step
    # (1 us), not at an output sample
    r = simulate_attitude_case(_pid(ki=30.0))
    assert r.failure is not None and "2-1-3 Euler angles reached the singularity" in r.failure
    (event,) = r.summary["events"]
    assert event["name"] == "euler_213_limit"
    last = r.trajectory.iloc[-1]
    assert last["time_s"] == pytest.approx(event["time_s"], abs=1e-12)
    assert abs(last["theta2_deg"]) == pytest.approx(85.0, abs=1e-6)
    assert event["time_s"] % 1.0 > 1e-3  # between two output samples
    assert r.summary["stable"] is False


def test_accelerated_and_engine_runs_locate_the_same_event():
    b = build_attitude(_pid(ki=30.0))
    settings = integrator_settings("rk4", 0.05, 1e-11, 1.0)
    fast = propagate(b.loop.system, b.x0, b.p0, 600.0, 1.0, settings, accelerate=True)
    slow = propagate(b.loop.system, b.x0, b.p0, 600.0, 1.0, settings, accelerate=False)
    assert [e.name for e in fast.events] == [e.name for e in slow.events] == ["euler_213_limit"]
    assert fast.events[0].time_s == pytest.approx(slow.events[0].time_s, abs=1e-6)
    assert fast.failure == slow.failure


def _turning(initial):
    return AttitudeCase(
        name="turning",
        environment=TORQUE_FREE,
        initial=initial,
        simulation=SimulationSection(duration=20.0, output_interval=1.0, step=0.01),
    )


def test_euler_313_singularity_is_an_event_at_the_analytic_time():
    # a torque-free body turning about body axis 1 at w from a nutation theta0: the
    # nutation is |theta0 - w t| (exact rigid rotation), and the 3-1-3 angles enter their
    # singular band where sin(nutation) = tol, at t = (theta0 - asin(tol)) / w
    theta0, w = 1e-6, 1e-7
    r = simulate_attitude_case(
        _turning(InitialSection(euler_313=[0.0, theta0, 0.0], omega_BI_B=[-w, 0.0, 0.0]))
    )
    assert r.failure is None
    (event,) = r.summary["events"]
    assert event["name"] == "euler_313_singular"
    expected = (theta0 - math.asin(SINGULARITY_TOLERANCE)) / w
    assert event["time_s"] == pytest.approx(expected, abs=1e-6)
    nutation = r.trajectory["nutation_angle_deg"].to_numpy()
    exact = np.degrees(np.abs(theta0 - w * r.trajectory["time_s"].to_numpy()))
    assert np.max(np.abs(nutation - exact)) < 1e-12
    # at the crossing of zero (t = 10 s) the output takes the convention: precession 0
    row = r.trajectory[np.isclose(r.trajectory["time_s"], 10.0)].iloc[0]
    assert row["precession_angle_deg"] == 0.0


def test_euler_213_singularity_is_an_event_at_the_analytic_time():
    # the same slow turn through the 2-1-3 gimbal lock: theta2 = 90 deg - 1e-6 rad + w t
    # enters the singular band where cos(theta2) = tol
    theta0, w = math.pi / 2 - 1e-6, 1e-7
    q0 = dcm_to_q(np.asarray(euler_to_dcm([0.0, theta0, 0.0], "2-1-3")))
    r = simulate_attitude_case(
        _turning(InitialSection(quaternion=q0.tolist(), omega_BI_B=[w, 0.0, 0.0]))
    )
    names = [e["name"] for e in r.summary["events"]]
    assert names == ["euler_213_singular"]
    expected = (math.acos(SINGULARITY_TOLERANCE) - theta0) / w
    assert r.summary["events"][0]["time_s"] == pytest.approx(expected, abs=1e-6)


@pytest.mark.parametrize("sequence", ["3-1-3", "2-1-3", "1-2-1", "3-2-1"])
def test_symbolic_euler_angles_match_the_frames_extraction(sequence):
    # dynamics.attitude.euler_angles (CasADi, in the outputs) against the numeric
    # frames.euler.dcm_to_euler (Schaub & Junkins App. B) on random attitudes, and on
    # exactly singular ones, where both take theta1 = 0 (1e-12 rad)
    import casadi as ca

    from spaceflight.dynamics.attitude import SINGULARITY_TOLERANCE, euler_angles
    from spaceflight.frames.euler import dcm_to_euler

    m = ca.SX.sym("m", 3, 3)
    f = ca.Function("angles", [m], [euler_angles(m, sequence)[0]])
    rng = np.random.default_rng(7)
    symmetric = sequence[0] == sequence[-1]
    singular_theta2 = [0.0, math.pi] if symmetric else [math.pi / 2, -math.pi / 2]
    angles = [rng.uniform(-3, 3, 3) for _ in range(50)]
    angles += [np.array([0.3, t2, -1.1]) for t2 in singular_theta2]
    for a in angles:
        dcm = np.asarray(euler_to_dcm(a, sequence))
        ours = np.asarray(f(dcm)).ravel()
        ref = dcm_to_euler(
            dcm, sequence, singularity_tolerance=SINGULARITY_TOLERANCE, allow_singular=True
        )
        assert np.allclose(np.exp(1j * ours), np.exp(1j * ref), atol=1e-12), (a, ours, ref)


def test_accelerated_run_resumes_after_a_record_event_as_the_engine_does():
    # a record event mid-run (the 3-1-3 band at t = 9.9 s of the slow turn): the run
    # resumes after the engine's interval in power-of-two blocks, then the engine's tail;
    # events, grid and states equal to the engine-only run (1e-12 rad, rad/s)
    theta0, w = 1e-6, 1e-7
    case = _turning(InitialSection(euler_313=[0.0, theta0, 0.0], omega_BI_B=[-w, 0.0, 0.0]))
    b = build_attitude(case)
    settings = integrator_settings("rk4", 0.01, 1e-11, 1.0)
    fast = propagate(b.loop.system, b.x0, b.p0, 20.0, 1.0, settings, accelerate=True)
    slow = propagate(b.loop.system, b.x0, b.p0, 20.0, 1.0, settings, accelerate=False)
    assert [e.name for e in fast.events] == [e.name for e in slow.events]
    assert fast.events[0].time_s == pytest.approx(slow.events[0].time_s, abs=1e-9)
    assert fast.times == pytest.approx(slow.times, abs=1e-9)
    assert np.max(np.abs(fast.states - slow.states)) < 1e-12
