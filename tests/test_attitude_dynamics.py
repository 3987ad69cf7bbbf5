"""Rigid-body attitude: conservation, analytic torque-free solution, torques, bad input."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.dynamics.attitude import RigidBodyAttitude
from spaceflight.dynamics.torques import gravity_gradient_torque_numeric
from spaceflight.mission.attitude import (
    AttitudeCase,
    EnvironmentSection,
    InitialSection,
    SimulationSection,
    SpacecraftSection,
)
from spaceflight.simulate.attitude import run_built, simulate_attitude_case
from spaceflight.simulate.attitude_build import build_attitude, rigid_body_parameters
from spaceflight.simulate.attitude_integrators import integrator_settings, propagate

RPM = 2 * math.pi / 60


def _torque_free_case(integrator="rk4", duration=9000.0, tolerance=1e-13, **initial):
    return AttitudeCase(
        name="torque-free",
        environment=EnvironmentSection(
            solar_pressure_torque=0.0, gravity_gradient=False, rotating_frame=False
        ),
        initial=InitialSection(**initial),
        simulation=SimulationSection(
            duration=duration,
            output_interval=10.0,
            step=0.005,
            integrator=integrator,
            tolerance=tolerance,
        ),
    )


@pytest.fixture(scope="module")
def torque_free_run():
    # a nutating body: omega has a transverse component, so nothing is trivially constant
    case = _torque_free_case(omega_BI_B=[0.05, -0.03, 20 * RPM])
    return simulate_attitude_case(case)


@pytest.fixture(scope="module")
def torque_free_adaptive_run():
    # the engine's adaptive Dormand-Prince 5(4) at 1e-12 (the "cvodes" reference setting)
    case = _torque_free_case(
        "cvodes", duration=900.0, tolerance=1e-12, omega_BI_B=[0.05, -0.03, 20 * RPM]
    )
    return simulate_attitude_case(case)


@pytest.mark.parametrize("run", ["torque_free_run", "torque_free_adaptive_run"])
def test_torque_free_conserves_energy_and_momentum(run, request):
    # Hughes (1986) Sec. 4.1: T, |h| and h in inertial axes are integrals of torque-free
    # motion; issue 3 §6: 1e-9 relative (RK4 h = 5 ms over 9000 s; dopri5 1e-12 over
    # 900 s). Here R is inertial (rlp_rate = 0), so h_R is constant as a vector.
    tr = request.getfixturevalue(run).trajectory
    energy = tr["kinetic_energy_J"].to_numpy()
    momentum = tr["angular_momentum_Nms"].to_numpy()
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-9
    assert np.max(np.abs(momentum / momentum[0] - 1)) < 1e-9


@pytest.mark.parametrize("gain", [0.0, 0.1])
def test_quaternion_norm_preserved(gain):
    # the kinematics q_dot = Xi(q) w / 2 conserve |q| exactly (q^T Xi(q) = 0, Hughes 1986
    # eq. 2.5.27); nothing renormalises the state, so with the norm term off (k = 0) this
    # checks the model and the integrator, and with it on (k = 0.1 /s) the attraction
    # to the unit sphere: 1e-9 over 9000 s of a nutating body, RK4 h = 5 ms
    case = _torque_free_case(omega_BI_B=[0.05, -0.03, 20 * RPM])
    b = build_attitude(case)
    p0 = b.loop.nominal_vector(rigid_body_parameters(case) | {"quaternion_norm_gain": gain})
    sim = case.simulation
    settings = integrator_settings("rk4", sim.step, sim.tolerance, sim.output_interval)
    run = propagate(b.loop.system, b.x0, p0, sim.duration, sim.output_interval, settings)
    q = b.loop.dynamics.state.split(run.states)
    norm = np.sqrt(q["q1"] ** 2 + q["q2"] ** 2 + q["q3"] ** 2 + q["q4"] ** 2)
    assert np.max(np.abs(norm - 1)) < 1e-9


@settings(max_examples=50, deadline=None)
@given(
    q=st.lists(st.floats(-1.2, 1.2), min_size=4, max_size=4).filter(
        lambda v: 0.25 < sum(c * c for c in v) < 2.0
    ),
    omega=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    gain=st.floats(0.0, 1.0),
)
def test_quaternion_norm_rate_property(q, omega, gain):
    # d|q|^2/dt = 2 q . q_dot = 2 k (1 - |q|^2) |q|^2 for any q and omega: the rotation
    # part never changes the norm (Baumgarte 1972 stabilisation, dynamics.attitude)
    d = RigidBodyAttitude()
    p = d.parameters.nominal
    p[d.parameters.index("quaternion_norm_gain")] = gain
    for name, value in zip(
        ("inertia_B_xx", "inertia_B_yy", "inertia_B_zz"), (7e3, 7e3, 1.35e4), strict=True
    ):
        p[d.parameters.index(name)] = value
    x = np.array([*q, *omega])
    xdot = np.asarray(d.rhs_function()(0.0, x, np.zeros(3), p)).ravel()
    qv, qdot = np.array(q), xdot[:4]
    n2 = qv @ qv
    assert 2 * qv @ qdot == pytest.approx(2 * gain * (1 - n2) * n2, abs=1e-12)


def test_axisymmetric_torque_free_analytic_solution():
    # Wie (2008) Sec. 6.2 / Hughes (1986) Sec. 4.2: an axisymmetric body (I1 = I2) with
    # its angular momentum along the inertial 3-axis keeps a constant nutation angle
    # theta and precesses at  Omega_p = I3 w3 / (I1 cos theta)  (the inertial
    # precession rate of the body axis about h). Tolerances: nutation 1e-9 deg,
    # precession rate 1e-8 relative.
    i1, i3 = 7000.0, 13500.0
    theta = math.radians(5.0)
    w = 20 * RPM
    case = AttitudeCase(
        name="analytic",
        spacecraft=SpacecraftSection(model="principal", inertia=[i1, i1, i3]),
        environment=EnvironmentSection(
            solar_pressure_torque=0.0, gravity_gradient=False, rotating_frame=False
        ),
        initial=InitialSection(euler_313=[0.0, theta, 0.0], spin_rate=w, spin_reference="momentum"),
        simulation=SimulationSection(duration=600.0, output_interval=0.5, step=0.002),
    )
    tr = simulate_attitude_case(case).trajectory
    nut = tr["nutation_angle_deg"].to_numpy()
    assert np.max(np.abs(nut - 5.0)) < 1e-9
    omega3 = tr["omega_z_radps"].to_numpy()
    assert np.max(np.abs(omega3 / omega3[0] - 1)) < 1e-12
    precession = np.unwrap(np.radians(tr["precession_angle_deg"].to_numpy()))
    rate = np.polyfit(tr["time_s"], precession, 1)[0]
    expected = i3 * omega3[0] / (i1 * math.cos(theta))
    assert rate == pytest.approx(expected, rel=1e-8)


def test_gravity_gradient_torque_analytic():
    # Hughes (1986) eq. 8.1.9: 3 mu / r^3 a x (I a); for a at 45 deg in the 1-3 plane:
    # |g_2| = 3 mu / r^3 (I1 - I3) / 2 ... sign: a x (I a) with a = (1, 0, 1)/sqrt2
    mu, r = 1.327e20, 1.48e11
    i = np.diag([7000.0, 7000.0, 13500.0])
    a = np.array([1.0, 0.0, 1.0]) / math.sqrt(2)
    g = gravity_gradient_torque_numeric(i, r * a, mu)
    expected_y = 3 * mu / r**3 * 0.5 * (7000.0 - 13500.0)
    assert g[1] == pytest.approx(expected_y, rel=1e-12)
    assert abs(g[0]) < 1e-25 and abs(g[2]) < 1e-25
    # seed Sec. 6.2: "approximately 1e-9 N m" at L1 for ISEE-3-sized inertia: order check
    assert 1e-10 < abs(g[1]) < 1e-8


def test_solar_pressure_nonspinning_quadratic_growth():
    # constant 1e-7 N m about the rlp 2-axis on a non-spinning body: theta = T t^2 / (2 I1)
    # (exact rigid-body solution for small angles); 0.5 % tolerance (gravity gradient
    # and rotating frame are on)
    case = AttitudeCase(
        name="nonspin",
        simulation=SimulationSection(duration=9000.0, output_interval=10.0, step=0.1),
    )
    r = simulate_attitude_case(case)
    i1 = r.summary["inertia_kg_m2"][0]
    expected = math.degrees(0.5 * 1e-7 / i1 * 9000.0**2)
    assert r.summary["final"]["nutation_angle_deg"] == pytest.approx(expected, rel=5e-3)


def _agreement_case(integrator="rk4"):
    return AttitudeCase(
        name="x",
        initial=InitialSection(omega_BI_B=[0.01, 0.0, 20 * RPM]),
        simulation=SimulationSection(
            duration=100.0,
            output_interval=1.0,
            step=0.005,
            integrator=integrator,
            tolerance=1e-12,
        ),
    )


def test_rk4_and_adaptive_agree():
    # fixed-step RK4 (5 ms) and the engine's dopri5 (1e-12) on the same closed loop
    case = _agreement_case()
    a = run_built(case)
    b = run_built(_agreement_case("cvodes"))
    assert np.max(np.abs(a.states - b.states)) < 1e-8
    rlp_rate = rigid_body_parameters(case)["rlp_rate"]
    assert rlp_rate == pytest.approx(2 * math.pi / 365.25 / 86400, rel=2e-4)


def test_accelerated_rk4_is_the_engine_run():
    # the compiled RK4 run over output intervals and the engine's own loop take the same
    # steps of the same Functions: equal to round-off accumulated over 20,000 steps (the
    # engine lands on each interval end with a step that differs from h in its last bits):
    # 1e-10 on unit quaternions and rad/s
    case = _agreement_case()
    b = build_attitude(case)
    settings = integrator_settings("rk4", 0.005, 1e-12, 1.0)
    fast = propagate(b.loop.system, b.x0, b.p0, 100.0, 1.0, settings, accelerate=True)
    slow = propagate(b.loop.system, b.x0, b.p0, 100.0, 1.0, settings, accelerate=False)
    assert fast.times == pytest.approx(slow.times, abs=1e-9)
    assert np.max(np.abs(fast.states - slow.states)) < 1e-10
    assert fast.events == slow.events == []


def test_non_unit_quaternion_input_raises():
    with pytest.raises(ValueError, match="unit quaternion"):
        InitialSection(quaternion=[0.0, 0.0, 0.1, 1.0])


def test_non_physical_inertia_in_case_raises():
    with pytest.raises(ValueError, match="triangle"):
        SpacecraftSection(model="principal", inertia=[1000.0, 1000.0, 5000.0])
    with pytest.raises(ValueError, match="positive"):
        SpacecraftSection(model="principal", inertia=[-1.0, 1000.0, 1000.0])
