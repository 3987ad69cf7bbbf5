"""Tests of spaceflight.frames.euler: all 12 sequences, extraction, kinematics."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.frames.euler import (
    EULER_SEQUENCES,
    EulerSingularityError,
    dcm_to_euler,
    euler_angle_rates,
    euler_rates_matrix,
    euler_rates_matrix_inverse,
    euler_to_dcm,
    parse_sequence,
    rot1,
    rot2,
    rot3,
)
from spaceflight.frames.quaternion import dcm_to_q, q_multiply, q_to_dcm

angle = st.floats(-np.pi + 1e-9, np.pi, allow_nan=False)
MARGIN = 1e-3  # distance of theta2 from the singularity in the round-trip tests [rad]


def _middle(sequence: str, fraction: float) -> float:
    """theta2 at least MARGIN away from the singularity of ``sequence``."""
    if sequence[0] == sequence[-1]:
        return MARGIN + fraction * (np.pi - 2 * MARGIN)
    return -np.pi / 2 + MARGIN + fraction * (np.pi - 2 * MARGIN)


def _c(x):
    return np.cos(x)


def _s(x):
    return np.sin(x)


# ------------------------------------------------------------------ published matrices
def test_313_matches_isee3_eq10_with_signs_derived():
    # ISEE-3 study (seed 002) eq. 10 (3-1-3, precession/nutation/spin); the text
    # extraction lost minus signs, restored here from R3(t3) R1(t2) R3(t1)
    # (Wertz 1978, App. E, 3-1-3).
    t1, t2, t3 = 0.4, 0.9, -1.3
    c1, c2, c3, s1, s2, s3 = _c(t1), _c(t2), _c(t3), _s(t1), _s(t2), _s(t3)
    expected = np.array(
        [
            [c1 * c3 - s1 * c2 * s3, s1 * c3 + c1 * c2 * s3, s2 * s3],
            [-c1 * s3 - s1 * c2 * c3, -s1 * s3 + c1 * c2 * c3, s2 * c3],
            [s1 * s2, -c1 * s2, c2],
        ]
    )
    np.testing.assert_allclose(euler_to_dcm([t1, t2, t3], "3-1-3"), expected, atol=1e-15)


def test_213_matches_isee3_eq18_and_eq19_with_signs_derived():
    # ISEE-3 study (seed 002) eqs. 18 (2-1-3 DCM) and 19 (theta_dot = S^-1 omega);
    # signs restored from the derivation (Wertz 1978, App. E, 2-1-3).
    t1, t2, t3 = -0.7, 0.5, 2.1
    c1, c2, c3, s1, s2, s3 = _c(t1), _c(t2), _c(t3), _s(t1), _s(t2), _s(t3)
    dcm = np.array(
        [
            [c1 * c3 + s1 * s2 * s3, c2 * s3, -s1 * c3 + c1 * s2 * s3],
            [-c1 * s3 + s1 * s2 * c3, c2 * c3, s1 * s3 + c1 * s2 * c3],
            [s1 * c2, -s2, c1 * c2],
        ]
    )
    s_inverse = np.array(
        [
            [s3 / c2, c3 / c2, 0.0],
            [c3, -s3, 0.0],
            [s3 * s2 / c2, c3 * s2 / c2, 1.0],
        ]
    )
    np.testing.assert_allclose(euler_to_dcm([t1, t2, t3], "213"), dcm, atol=1e-15)
    np.testing.assert_allclose(
        euler_rates_matrix_inverse([t1, t2, t3], "2-1-3"), s_inverse, atol=1e-14
    )


def test_321_matches_aerospace_yaw_pitch_roll_matrix():
    # Stevens, Lewis & Johnson, Aircraft Control and Simulation, 3rd ed., Sec. 1.3
    # (yaw psi, pitch theta, roll phi DCM); Diebel (2006), 3-2-1 sequence.
    psi, theta, phi = 2.9, -1.3, -2.8  # quadrants II/IV: atan2 must recover them
    cps, sps, cth, sth, cph, sph = _c(psi), _s(psi), _c(theta), _s(theta), _c(phi), _s(phi)
    expected = np.array(
        [
            [cth * cps, cth * sps, -sth],
            [sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth],
            [cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth],
        ]
    )
    dcm = euler_to_dcm([psi, theta, phi], "321")
    np.testing.assert_allclose(dcm, expected, atol=1e-15)
    np.testing.assert_allclose(dcm_to_euler(dcm, "321"), [psi, theta, phi], atol=1e-14)
    # 3-2-1 body rates (Stevens, Lewis & Johnson Sec. 1.4): p = phi_dot - psi_dot sin(theta)
    rates = np.array([0.1, -0.2, 0.3])  # [psi_dot, theta_dot, phi_dot]
    p = rates[2] - rates[0] * sth
    q = rates[1] * cph + rates[0] * sph * cth
    r = -rates[1] * sph + rates[0] * cph * cth
    np.testing.assert_allclose(
        euler_rates_matrix([psi, theta, phi], "321") @ rates, [p, q, r], atol=1e-15
    )


# ---------------------------------------------------------------------- round trips
@settings(max_examples=400, deadline=None)
@given(st.sampled_from(EULER_SEQUENCES), angle, st.floats(0.0, 1.0), angle)
def test_all_sequences_round_trip(sequence, theta1, fraction, theta3):
    angles = np.array([theta1, _middle(sequence, fraction), theta3])
    back = dcm_to_euler(euler_to_dcm(angles, sequence), sequence)
    # Error bound ~ eps / MARGIN ~ 2e-13 rad: use 1e-11 rad.
    wrapped = (back - angles + np.pi) % (2 * np.pi) - np.pi
    np.testing.assert_allclose(wrapped, 0.0, atol=1e-11)


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(EULER_SEQUENCES), angle, st.floats(0.0, 1.0), angle)
def test_composition_through_quaternions(sequence, theta1, fraction, theta3):
    # The Euler DCM equals the product of the three elementary rotations composed
    # as quaternions (q_multiply order = DCM order).
    angles = [theta1, _middle(sequence, fraction), theta3]
    axes = parse_sequence(sequence)
    rot = {1: rot1, 2: rot2, 3: rot3}
    q = np.array([0.0, 0.0, 0.0, 1.0])
    for axis, value in zip(axes, angles, strict=True):
        q = q_multiply(dcm_to_q(rot[axis](value)), q)
    np.testing.assert_allclose(q_to_dcm(q), euler_to_dcm(angles, sequence), atol=1e-14)


@settings(max_examples=200, deadline=None)
@given(
    st.sampled_from(EULER_SEQUENCES),
    angle,
    st.floats(0.0, 1.0),
    angle,
    st.tuples(*[st.floats(-1.0, 1.0)] * 3),
)
def test_rates_matrix_matches_poisson_equation(sequence, theta1, fraction, theta3, rates):
    # d(dcm)/dt = -[omega x] dcm (passive DCM). Central difference along theta_dot
    # (h = 1e-6, truncation ~1e-12) gives omega; compare with B(theta) theta_dot.
    angles = np.array([theta1, _middle(sequence, fraction), theta3])
    theta_dot = np.asarray(rates)
    h = 1e-6
    dcm = euler_to_dcm(angles, sequence)
    d_dcm = (
        euler_to_dcm(angles + h * theta_dot, sequence)
        - euler_to_dcm(angles - h * theta_dot, sequence)
    ) / (2 * h)
    omega_cross = -d_dcm @ dcm.T
    omega = np.array([omega_cross[2, 1], omega_cross[0, 2], omega_cross[1, 0]])
    np.testing.assert_allclose(euler_rates_matrix(angles, sequence) @ theta_dot, omega, atol=1e-8)
    np.testing.assert_allclose(
        euler_angle_rates(angles, omega, sequence), theta_dot, atol=1e-8 / MARGIN
    )


# --------------------------------------------------------------------- singularities
@pytest.mark.parametrize("sequence", EULER_SEQUENCES)
def test_singularity_detected_and_folded(sequence):
    symmetric = sequence[0] == sequence[-1]
    angles = np.array([0.3, 0.0 if symmetric else np.pi / 2, 0.5])
    dcm = euler_to_dcm(angles, sequence)
    with pytest.raises(EulerSingularityError, match="singular"):
        dcm_to_euler(dcm, sequence)
    with pytest.raises(EulerSingularityError, match="singular"):
        euler_rates_matrix_inverse(angles, sequence)
    with pytest.raises(ValueError):  # EulerSingularityError is a ValueError
        euler_angle_rates(angles, [0.0, 0.0, 1.0], sequence)
    folded = dcm_to_euler(dcm, sequence, allow_singular=True)
    assert folded[0] == 0.0
    np.testing.assert_allclose(euler_to_dcm(folded, sequence), dcm, atol=1e-14)


def test_isee3_nominal_spin_folds_into_spin_angle():
    # ISEE-3 study Sec. 6.2: with zero nutation (3-1-3, theta2 = 0) precession and spin
    # are not separable; the sum is reported as the spin angle theta3.
    dcm = euler_to_dcm([0.2, 0.0, 0.9], "313")
    np.testing.assert_allclose(
        dcm_to_euler(dcm, "313", allow_singular=True), [0.0, 0.0, 1.1], atol=1e-15
    )


# --------------------------------------------------------------------------- parsing
def test_sequence_parsing():
    assert parse_sequence("2-1-3") == parse_sequence("213") == parse_sequence((2, 1, 3))
    assert len(EULER_SEQUENCES) == 12
    assert len({parse_sequence(s) for s in EULER_SEQUENCES}) == 12
    for bad in ["112", "1-2", "124", "xyz", "3-3-1", "", (1, 2)]:
        with pytest.raises(ValueError, match="sequence must be one of"):
            parse_sequence(bad)
    with pytest.raises(ValueError, match="angles"):
        euler_to_dcm([0.0, 0.0], "313")


def test_symbolic_rates_inverse_and_dcm():
    theta = ca.SX.sym("theta", 3)
    omega = ca.SX.sym("omega", 3)
    f = ca.Function(
        "f",
        [theta, omega],
        [euler_to_dcm(theta, "213"), euler_angle_rates(theta, omega, "213")],
    )
    t0, w0 = np.array([0.1, 0.2, -0.3]), np.array([0.01, -0.02, 0.03])
    dcm, rates = f(t0, w0)
    np.testing.assert_allclose(np.array(dcm), euler_to_dcm(t0, "213"), atol=1e-15)
    np.testing.assert_allclose(
        np.array(rates).ravel(), euler_angle_rates(t0, w0, "213"), atol=1e-15
    )


def test_stacked_angles():
    rng = np.random.default_rng(5)
    angles = rng.uniform(-1.0, 1.0, size=(6, 3))
    dcm = euler_to_dcm(angles, "3-2-1")
    assert dcm.shape == (6, 3, 3)
    np.testing.assert_allclose(dcm_to_euler(dcm, "321"), angles, atol=1e-14)
    omega = rng.normal(size=(6, 3))
    rates = euler_angle_rates(angles, omega, "321")
    for k in range(6):
        np.testing.assert_array_equal(dcm[k], euler_to_dcm(angles[k], "321"))
        np.testing.assert_allclose(rates[k], euler_angle_rates(angles[k], omega[k], "321"))
    angles[2, 1] = np.pi / 2
    with pytest.raises(EulerSingularityError):
        euler_angle_rates(angles, omega, "321")
