"""Tests of spaceflight.frames.quaternion (scalar-last, passive, natural-order product)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.frames.dcm import check_dcm, rot1, rot2, rot3
from spaceflight.frames.quaternion import (
    check_unit_quaternion,
    dcm_to_q,
    q_conjugate,
    q_dot,
    q_from_axis_angle,
    q_kinematics_matrix,
    q_multiply,
    q_normalize,
    q_rotate_vector,
    q_to_axis_angle,
    q_to_dcm,
)

finite = st.floats(-1.0, 1.0, allow_nan=False)
vector4 = st.tuples(finite, finite, finite, finite).filter(lambda v: np.linalg.norm(v) > 1e-3)
vector3 = st.tuples(finite, finite, finite).filter(lambda v: np.linalg.norm(v) > 1e-3)


def _unit(v: tuple[float, ...]) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    return a / np.linalg.norm(a)


def _same_rotation(q1: np.ndarray, q2: np.ndarray, atol: float) -> bool:
    return bool(np.allclose(q1, q2, atol=atol) or np.allclose(q1, -q2, atol=atol))


# ------------------------------------------------------------------ DCM of a quaternion
def test_q_to_dcm_120_deg_about_diagonal_is_axis_permutation():
    # Analytic: a frame rotation of 120 deg about (1,1,1)/sqrt(3) maps x->y->z, so the
    # passive DCM is the cyclic permutation (x_B = y_I component), q = [1/2]*4.
    q = np.array([0.5, 0.5, 0.5, 0.5])
    expected = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    np.testing.assert_allclose(q_to_dcm(q), expected, atol=1e-15)
    np.testing.assert_allclose(
        q_to_dcm(q_from_axis_angle([1, 1, 1], 2 * np.pi / 3)), expected, atol=1e-15
    )


@pytest.mark.parametrize(("axis", "rot"), [(0, rot1), (1, rot2), (2, rot3)])
def test_axis_angle_matches_elementary_rotations(axis, rot):
    # Wertz (1978) App. E elementary passive rotations, angle 0.7 rad.
    e = np.zeros(3)
    e[axis] = 1.0
    np.testing.assert_allclose(q_to_dcm(q_from_axis_angle(e, 0.7)), rot(0.7), atol=1e-15)


@settings(max_examples=200, deadline=None)
@given(vector4)
def test_dcm_of_unit_quaternion_is_a_rotation(v):
    dcm = q_to_dcm(_unit(v))
    check_dcm(dcm, tolerance=1e-14)


@settings(max_examples=300, deadline=None)
@given(vector4)
def test_quaternion_dcm_round_trip(v):
    q = _unit(v)
    assert _same_rotation(dcm_to_q(q_to_dcm(q)), q, atol=1e-14)


@settings(max_examples=200, deadline=None)
@given(vector3, st.floats(0.0, 1e-7), st.sampled_from([1.0, -1.0]))
def test_round_trip_near_180_deg(axis, q4, sign):
    # q4 in [0, 1e-7]: rotation angles within 2e-7 rad of 180 deg (and exactly 180).
    e = _unit(axis)
    q = np.concatenate([e * np.sqrt(1.0 - q4**2), [sign * q4]])
    assert _same_rotation(dcm_to_q(q_to_dcm(q)), q, atol=1e-14)


def test_dcm_to_q_exact_180_deg_where_seed_eq14_divides_by_zero():
    # 180 deg about x: dcm = diag(1, -1, -1). trace = -1, so the ISEE-3 study's eq. 14
    # gives q4 = 0 and divides by 4 q4 = 0. Shepperd's branch on A11 gives q = [1,0,0,0].
    dcm = np.diag([1.0, -1.0, -1.0])
    assert 0.5 * np.sqrt(1.0 + np.trace(dcm)) == 0.0
    np.testing.assert_allclose(dcm_to_q(dcm), [1.0, 0.0, 0.0, 0.0], atol=1e-15)
    q = q_from_axis_angle([1.0, -2.0, 0.5], np.pi)
    assert _same_rotation(dcm_to_q(q_to_dcm(q)), q, atol=1e-15)


def test_dcm_to_q_rejects_non_rotations():
    with pytest.raises(ValueError, match="dcm_BI"):
        dcm_to_q(np.diag([1.0, 1.0, -1.0]))  # reflection
    with pytest.raises(ValueError, match="dcm_BI"):
        dcm_to_q(2.0 * np.eye(3))
    with pytest.raises(ValueError, match="shape"):
        dcm_to_q(np.eye(2))


# --------------------------------------------------------------------- composition
@settings(max_examples=200, deadline=None)
@given(vector4, vector4)
def test_product_order_matches_dcm_order(v1, v2):
    q_CB, q_BA = _unit(v1), _unit(v2)
    q_CA = q_multiply(q_CB, q_BA)
    np.testing.assert_allclose(q_to_dcm(q_CA), q_to_dcm(q_CB) @ q_to_dcm(q_BA), atol=1e-14)
    assert abs(np.linalg.norm(q_CA) - 1.0) < 1e-15 * 10


@settings(max_examples=100, deadline=None)
@given(vector4, vector3)
def test_conjugate_is_inverse_and_rotation_preserves_length(v, x):
    q = _unit(v)
    np.testing.assert_allclose(q_multiply(q, q_conjugate(q)), [0, 0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(q_to_dcm(q_conjugate(q)), q_to_dcm(q).T, atol=1e-15)
    x = np.asarray(x)
    x_B = q_rotate_vector(q, x)
    np.testing.assert_allclose(x_B, q_to_dcm(q) @ x, atol=1e-15)
    assert abs(np.linalg.norm(x_B) - np.linalg.norm(x)) < 1e-14


# ---------------------------------------------------------------------- kinematics
@settings(max_examples=100, deadline=None)
@given(vector4, vector3, st.floats(0.01, 3.0))
def test_q_dot_matches_exact_constant_rate_solution(v, w_dir, w_mag):
    # Analytic: constant omega_BI_B gives dcm_BI(t) = R(e, |w| t) dcm_BI(0) with
    # e = omega/|omega|, i.e. q(t) = q_axis_angle(e, |w| t) (x) q0. Central difference
    # of that exact solution (h = 1e-5 s, truncation ~1e-10) vs 1/2 Xi(q) omega.
    q0 = _unit(v)
    omega = _unit(w_dir) * w_mag
    e = omega / w_mag
    h = 1e-5

    def q_at(t: float) -> np.ndarray:
        return q_multiply(q_from_axis_angle(e, w_mag * t), q0)

    derivative = (q_at(h) - q_at(-h)) / (2 * h)
    np.testing.assert_allclose(q_dot(q0, omega), derivative, atol=1e-9)
    # Poisson's equation for the passive DCM: d(dcm)/dt = -[omega x] dcm.
    xi = q_kinematics_matrix(q0)
    assert xi.shape == (4, 3)
    np.testing.assert_allclose(xi.T @ q0, np.zeros(3), atol=1e-15)  # Xi^T q = 0
    np.testing.assert_allclose(xi.T @ xi, np.eye(3), atol=1e-14)  # Xi^T Xi = I for |q|=1
    assert abs(q0 @ q_dot(q0, omega)) < 1e-15 * 10  # norm preserved: q . q_dot = 0


def test_q_dot_of_identity_matches_small_angle():
    # At q = [0,0,0,1], q_dot = [omega/2, 0] (small-angle quaternion, Markley Sec. 3.1).
    omega = np.array([0.1, -0.2, 0.3])
    np.testing.assert_allclose(q_dot([0, 0, 0, 1], omega), [0.05, -0.1, 0.15, 0.0])


# ------------------------------------------------------------------ casadi and numpy
@pytest.mark.parametrize("symbol", [ca.SX, ca.MX])
def test_symbolic_and_numeric_give_the_same_numbers(symbol):
    q = symbol.sym("q", 4)
    p = symbol.sym("p", 4)
    w = symbol.sym("w", 3)
    f = ca.Function("f", [p, q, w], [q_multiply(p, q), q_to_dcm(q), q_dot(q, w)])
    p0 = _unit((0.1, -0.4, 0.3, 0.8))
    q0 = _unit((0.5, 0.2, -0.7, 0.1))
    w0 = np.array([0.3, -0.1, 0.2])
    prod, dcm, qd = f(p0, q0, w0)
    np.testing.assert_allclose(np.array(prod).ravel(), q_multiply(p0, q0), atol=1e-15)
    np.testing.assert_allclose(np.array(dcm), q_to_dcm(q0), atol=1e-15)
    np.testing.assert_allclose(np.array(qd).ravel(), q_dot(q0, w0), atol=1e-15)
    jac = ca.Function("j", [q, w], [ca.jacobian(q_dot(q, w), w)])
    np.testing.assert_allclose(np.array(jac(q0, w0)), 0.5 * q_kinematics_matrix(q0))


def test_normalize_and_unit_check():
    np.testing.assert_allclose(q_normalize([0, 0, 0, 2.0]), [0, 0, 0, 1.0])
    with pytest.raises(ValueError, match="non-zero"):
        q_normalize([0, 0, 0, 0])
    with pytest.raises(ValueError, match="unit quaternion"):
        check_unit_quaternion([1.0, 1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="shape"):
        check_unit_quaternion([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="finite"):
        check_unit_quaternion([np.nan, 0.0, 0.0, 1.0])
    q = check_unit_quaternion([0.0, 0.0, 0.0, 1.0 + 1e-9])
    assert q.shape == (4,)
    with pytest.raises(ValueError, match="shape"):
        q_to_dcm([1.0, 0.0, 0.0])


@settings(max_examples=100, deadline=None)
@given(vector3, st.floats(1e-6, np.pi))
def test_axis_angle_round_trip(axis, angle):
    e = _unit(axis)
    e_back, angle_back = q_to_axis_angle(q_from_axis_angle(e, angle))
    assert abs(angle_back - angle) < 1e-12
    np.testing.assert_allclose(e_back, e, atol=1e-9)


def test_stacked_numeric_inputs_match_single_calls():
    # Stacks of N quaternions evaluate the same cached Function mapped over N.
    rng = np.random.default_rng(3)
    q = rng.normal(size=(7, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    w = rng.normal(size=(7, 3))
    dcm = q_to_dcm(q)
    assert dcm.shape == (7, 3, 3)
    rates = q_dot(q, w)
    broadcast = q_dot(q, w[0])
    products = q_multiply(q, q[0])
    for k in range(7):
        np.testing.assert_array_equal(dcm[k], q_to_dcm(q[k]))
        np.testing.assert_array_equal(rates[k], q_dot(q[k], w[k]))
        np.testing.assert_array_equal(broadcast[k], q_dot(q[k], w[0]))
        np.testing.assert_array_equal(products[k], q_multiply(q[k], q[0]))
    back = dcm_to_q(dcm)
    assert back.shape == (7, 4)
    assert all(_same_rotation(back[k], q[k], atol=1e-14) for k in range(7))
    with pytest.raises(ValueError, match="same length"):
        q_dot(q, w[:3])
