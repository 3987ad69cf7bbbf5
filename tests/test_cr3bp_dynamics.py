"""The CR3BP in the f(t, x, u, p) form (Cr3bpDynamics): layouts by name, equations,
variational equations against finite differences, outputs."""

from __future__ import annotations

import numpy as np
import pytest

from spaceflight.analysis.halo import stm_matrix
from spaceflight.dynamics.cr3bp import (
    STATE,
    STM_STATE,
    Cr3bpDynamics,
    collinear_coefficient,
    cr3bp_rhs,
    linear_collinear_matrix,
    stm_names,
)
from spaceflight.environment.cr3bp import (
    jacobi_constant,
    libration_point,
    libration_points,
    sun_earth_moon_system,
)
from spaceflight.simulate.cr3bp import cr3bp_parameters, propagate

SYSTEM = sun_earth_moon_system()
MU = SYSTEM.mass_parameter
T = SYSTEM.time_unit
STATE0 = np.array([0.9888370271153459, 0.0, 0.0008021504509187823, 0.0, 0.008937173288776528,
                   0.0])  # the isee3-halo orbit at its largest |z|


def test_layouts_by_name():
    assert STATE.names == ("x", "y", "z", "vx", "vy", "vz")
    assert STM_STATE.size == 42 and STM_STATE.names[6:] == stm_names()
    # column-major: phi_21 is the second entry, phi_12 the seventh
    assert stm_names()[1] == "phi_21" and stm_names()[6] == "phi_12"
    d = Cr3bpDynamics()
    assert d.parameters.names == ("mass_parameter", "time_unit", "length_unit", "origin_x")
    assert d.parameters.variable("mass_parameter").nominal == MU
    assert Cr3bpDynamics("linear").parameters.names[0] == "b_coefficient"
    assert d.control.size == 0
    with pytest.raises(ValueError, match="model"):
        Cr3bpDynamics("elliptic")  # type: ignore[arg-type]
    with pytest.raises(KeyError, match="mass_parameter"):
        Cr3bpDynamics().parameters.pack({"time_unit": 1.0})


def test_rhs_is_eq1_per_second_and_libration_points_are_equilibria():
    # d x / dt = f(x, mu) / T (t in s, state canonical; Szebehely 1967 eq. 1.4-3)
    rhs = Cr3bpDynamics().rhs_function()
    p = cr3bp_parameters(SYSTEM)
    x = STATE0 + np.array([1e-3, 2e-3, -1e-3, 1e-4, -2e-4, 3e-4])
    xdot = np.asarray(rhs(0.0, x, [], p)).ravel()
    assert np.allclose(xdot * T, cr3bp_rhs(x, MU), rtol=1e-14, atol=1e-18)
    for point in libration_points(MU).values():
        still = np.concatenate([point, np.zeros(3)])
        assert np.max(np.abs(np.asarray(rhs(0.0, still, [], p)) * T)) < 1e-11


def test_linear_model_is_eq4():
    b = collinear_coefficient(MU, "L1")
    rhs = Cr3bpDynamics("linear").rhs_function()
    p = cr3bp_parameters(SYSTEM, "linear", b_coefficient=b)
    rel = np.array([1e-3, -2e-3, 5e-4, 1e-5, 3e-5, -2e-5])
    xdot = np.asarray(rhs(0.0, rel, [], p)).ravel() * T
    assert np.allclose(xdot, linear_collinear_matrix(b) @ rel, rtol=1e-14, atol=1e-20)
    with pytest.raises(ValueError, match="b_coefficient"):
        cr3bp_parameters(SYSTEM, "linear")


def test_outputs_are_named_by_unit_from_the_libration_point():
    d = Cr3bpDynamics()
    assert d.output_names == ("x_km", "y_km", "z_km", "vx_mps", "vy_mps", "vz_mps",
                              "jacobi_constant")
    x_l1 = libration_point(MU, "L1")[0]
    y = np.asarray(d.outputs_function()(0.0, STATE0, [], cr3bp_parameters(
        SYSTEM, origin_x=x_l1))).ravel()
    expected = SYSTEM.state_to_si(STATE0 - np.array([x_l1, 0, 0, 0, 0, 0]))
    assert np.allclose(y[:3], expected[:3] / 1e3, rtol=1e-14)
    assert np.allclose(y[3:6], expected[3:], rtol=1e-14)
    assert y[6] == pytest.approx(jacobi_constant(STATE0, MU), rel=1e-15)
    # the isee3-halo state is 171,892 km sunward of L1 at 120,000 km above the ecliptic
    assert y[0] == pytest.approx(-171892.109, abs=1e-3) and y[2] == pytest.approx(120000.0)


def test_variational_equations_match_central_differences():
    # Eq. (2) integrated on the engine against central differences of the flow over 0.5
    # canonical time units (29 d): truncation ~ delta^2 and round-off ~ 1e-13 / delta, so
    # agreement to 1e-6 of the largest entry with delta = 1e-6.
    duration, delta = 0.5, 1e-6
    phi = stm_matrix(propagate(SYSTEM, STATE0, duration, "stm").final_state)
    columns = []
    for j in range(6):
        step = np.zeros(6)
        step[j] = delta
        plus = propagate(SYSTEM, STATE0 + step, duration).final_state
        minus = propagate(SYSTEM, STATE0 - step, duration).final_state
        columns.append((plus - minus) / (2 * delta))
    assert np.max(np.abs(phi - np.array(columns).T)) < 1e-6 * np.max(np.abs(phi))
    # the flow conserves phase-space volume (Liouville; the CR3BP is Hamiltonian):
    # det(Phi) = 1 (Koon et al. 2011, sec. 4.4)
    assert np.linalg.det(phi) == pytest.approx(1.0, abs=1e-9)
