"""Rigid-body attitude: conservation, analytic torque-free solution, torques, bad input."""

import math

import numpy as np
import pytest

from spaceflight.dynamics.attitude import PARAMETER_SLICES, rigid_body_function
from spaceflight.dynamics.torques import gravity_gradient_torque_numeric
from spaceflight.mission.attitude import (
    AttitudeCase,
    EnvironmentSection,
    InitialSection,
    SimulationSection,
    SpacecraftSection,
)
from spaceflight.simulate.attitude import propagate, rigid_body_parameters, simulate_attitude_case

RPM = 2 * math.pi / 60


def _torque_free_case(integrator="rk4", **initial):
    return AttitudeCase(
        name="torque-free",
        environment=EnvironmentSection(
            solar_pressure_torque=0.0, gravity_gradient=False, rotating_frame=False
        ),
        initial=InitialSection(**initial),
        simulation=SimulationSection(
            duration=9000.0,
            output_interval=10.0,
            step=0.005,
            integrator=integrator,
            tolerance=1e-13,
        ),
    )


@pytest.fixture(scope="module")
def torque_free_run():
    # a nutating body: omega has a transverse component, so nothing is trivially constant
    case = _torque_free_case(omega_BI_B=[0.05, -0.03, 20 * RPM])
    return simulate_attitude_case(case)


@pytest.fixture(scope="module")
def torque_free_cvodes_run():
    # CVODES (Adams, tol 1e-13) does not renormalise the quaternion
    case = _torque_free_case("cvodes", omega_BI_B=[0.05, -0.03, 20 * RPM])
    return simulate_attitude_case(case)


@pytest.mark.parametrize("run", ["torque_free_run", "torque_free_cvodes_run"])
def test_torque_free_conserves_energy_and_momentum(run, request):
    # Hughes (1986) Sec. 4.1: T and |h| are integrals of torque-free motion; issue 3 §6:
    # 1e-9 relative over 9000 s (RK4 h = 5 ms and CVODES Adams 1e-13)
    tr = request.getfixturevalue(run).trajectory
    energy = tr["kinetic_energy_J"].to_numpy()
    momentum = tr["angular_momentum_Nms"].to_numpy()
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-9
    assert np.max(np.abs(momentum / momentum[0] - 1)) < 1e-9


def test_quaternion_norm_preserved(torque_free_cvodes_run):
    # the kinematics q_dot = Xi(q) w / 2 conserve |q| exactly (Markley & Crassidis 2014,
    # Sec. 3.1); CVODES is not renormalised, so this checks the model, 1e-9 over 9000 s
    tr = torque_free_cvodes_run.trajectory
    norm = np.sqrt(tr["q1"] ** 2 + tr["q2"] ** 2 + tr["q3"] ** 2 + tr["q4"] ** 2)
    assert np.max(np.abs(norm - 1)) < 1e-9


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


def test_rk4_and_cvodes_agree():
    case = AttitudeCase(
        name="x",
        initial=InitialSection(spin_rate=20 * RPM, omega_BI_B=[0.01, 0.0, 20 * RPM]),
        simulation=SimulationSection(duration=100.0, output_interval=1.0),
    )
    p = rigid_body_parameters(case)
    x0 = np.array([0, 0, 0, 1, 0.01, 0, 20 * RPM])
    a = propagate(rigid_body_function(), x0, p, 100.0, 1.0, 0.005, "rk4")
    b = propagate(rigid_body_function(), x0, p, 100.0, 1.0, 0.005, "cvodes", tolerance=1e-13)
    assert np.max(np.abs(a.states - b.states)) < 1e-8
    assert p[PARAMETER_SLICES["rlp_rate"]][0] == pytest.approx(
        2 * math.pi / 365.25 / 86400, rel=2e-4
    )


def test_non_unit_quaternion_input_raises():
    with pytest.raises(ValueError, match="unit quaternion"):
        InitialSection(quaternion=[0.0, 0.0, 0.1, 1.0])


def test_non_physical_inertia_in_case_raises():
    with pytest.raises(ValueError, match="triangle"):
        SpacecraftSection(model="principal", inertia=[1000.0, 1000.0, 5000.0])
    with pytest.raises(ValueError, match="positive"):
        SpacecraftSection(model="principal", inertia=[-1.0, 1000.0, 1000.0])
