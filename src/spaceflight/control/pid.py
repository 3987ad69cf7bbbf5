"""Three-axis PID attitude control on the 2-1-3 Euler angles (ISEE-3 study, Sec. 6.3).

The attitude of B relative to the rotating frame R is described by the 2-1-3 Euler
angles :math:`\\theta = [\\theta_1, \\theta_2, \\theta_3]` (rotation about B2, then B1,
then B3) integrated directly with the Euler-angle kinematics (seed eq. 19), which are
singular at :math:`\\theta_2 = \\pm 90°`. Each body axis gets a PID torque on the angle
that rotates about it (for small angles :math:`\\omega \\approx
[\\dot\\theta_2, \\dot\\theta_1, \\dot\\theta_3]`):

.. math:: g_{c,a} = -\\left(k_p e_a + k_d \\dot e_a + k_i \\textstyle\\int e_a\\,dt\\right),
          \\qquad e = [\\theta_2, \\theta_1, \\theta_3]

optionally saturated at ``max_torque`` per axis (actuator limit). Per axis the linear
closed loop is :math:`I s^3 + k_d s^2 + k_p s + k_i = 0`, which Routh's criterion makes
stable iff :math:`k_p, k_d, k_i > 0` and :math:`k_i < k_p k_d / I`: the largest stable
integral gain is exactly linear in :math:`k_d` (the seed's Fig. 9 finding).

State of the closed loop (``PID_STATE``, 9): ``[theta (2-1-3) [rad], omega_BI_B [rad/s],
integral of e [rad s]]``.

References
----------
.. [1] Langone, K., "Investigation of the Attitude Dynamics of the ISEE-3 Spacecraft",
   2003, Sec. 6.3 and eqs. (18)-(19).
.. [2] Wie, B., *Space Vehicle Dynamics and Control*, 2nd ed., AIAA, 2008, Sec. 7.2
   (PID attitude control) and Sec. 2.8 (Routh-Hurwitz criterion).
.. [3] Ogata, K., *Modern Control Engineering*, 5th ed., 2010, Sec. 5-6 (Routh).
"""

from __future__ import annotations

import functools
from typing import Any

import casadi as ca

from spaceflight.dynamics.attitude import (
    PARAMETER_SIZE,
    PARAMETER_SLICES,
    euler_equations,
    omega_relative_to_rotating_frame,
    torques_from_dcm,
)
from spaceflight.dynamics.layout import StateLayout
from spaceflight.frames.euler import euler_angle_rates, euler_to_dcm

__all__ = [
    "PID_STATE",
    "largest_stable_integral_gain",
    "pid_closed_loop_function",
    "pid_closed_loop_rhs",
    "pid_torque",
]

PID_STATE = StateLayout(
    names=("theta1", "theta2", "theta3", "omega_x", "omega_y", "omega_z",
           "integral_x", "integral_y", "integral_z"),
    units=("rad", "rad", "rad", "rad/s", "rad/s", "rad/s", "rad*s", "rad*s", "rad*s"),
)  # fmt: skip

#: gains vector appended to the rigid-body parameters: kp [N m/rad], ki [N m/(rad s)],
#: kd [N m s/rad], max_torque [N m] (<= 0: no limit).
PID_GAIN_SIZE = 4


def axis_errors(theta_213: Any) -> Any:
    """Map 2-1-3 angles to the body axis each rotates about: ``[theta2, theta1, theta3]``."""
    return ca.vertcat(theta_213[1], theta_213[0], theta_213[2])


def pid_torque(
    error: Any,
    error_rate: Any,
    error_integral: Any,
    kp: Any,
    ki: Any,
    kd: Any,
    max_torque: Any = None,
) -> Any:
    """PID control torque per body axis [N m], optionally saturated.

    .. math:: g_c = -(k_p e + k_d \\dot e + k_i \\textstyle\\int e\\,dt),\\quad
              |g_{c,a}| \\le g_{max}

    Parameters
    ----------
    error, error_rate, error_integral : casadi 3x1
        Attitude error per body axis [rad], its rate [rad/s] and integral [rad s].
    kp, ki, kd : casadi scalar
        Gains [N m/rad], [N m/(rad s)], [N m s/rad].
    max_torque : casadi scalar, optional
        Per-axis actuator limit [N m]; a value <= 0 means no limit.

    References
    ----------
    Wie (2008), Sec. 7.2; Langone (2003), Sec. 6.3.
    """
    torque = -(kp * error + kd * error_rate + ki * error_integral)
    if max_torque is None:
        return torque
    limited = ca.fmin(ca.fmax(torque, -max_torque), max_torque)
    return ca.if_else(max_torque > 0, limited, torque)


def pid_closed_loop_rhs(x: Any, p: Any) -> Any:
    """Closed-loop derivative of ``[theta_213, omega_BI_B, integral]`` (seed eqs. 11, 19).

    Parameters
    ----------
    x : casadi 9x1
        :data:`PID_STATE`.
    p : casadi (24+4)x1
        Rigid-body parameters (:data:`spaceflight.dynamics.attitude.PARAMETER_SLICES`)
        then ``[kp, ki, kd, max_torque]``.

    References
    ----------
    Langone (2003), eqs. (11), (18), (19); Schaub & Junkins, App. B (2-1-3 kinematics).
    """
    theta = x[0:3]
    omega = x[3:6]
    integral = x[6:9]
    rb = p[0:PARAMETER_SIZE]
    kp, ki, kd, max_torque = (p[PARAMETER_SIZE + k] for k in range(PID_GAIN_SIZE))
    dcm_BR = euler_to_dcm(theta, "2-1-3")
    omega_BR = omega_relative_to_rotating_frame(omega, dcm_BR, rb[PARAMETER_SLICES["rlp_rate"]])
    theta_dot = euler_angle_rates(theta, omega_BR, "2-1-3")
    error = axis_errors(theta)
    error_rate = axis_errors(theta_dot)
    control = pid_torque(error, error_rate, integral, kp, ki, kd, max_torque)
    inertia = ca.reshape(rb[PARAMETER_SLICES["inertia_B"]], 3, 3)
    torque = sum(torques_from_dcm(dcm_BR, control, rb).values(), ca.SX.zeros(3, 1))
    return ca.vertcat(theta_dot, euler_equations(omega, inertia, torque), error)


@functools.lru_cache(maxsize=2)
def pid_closed_loop_function() -> ca.Function:
    """Cached ``f(t, x, u, p) -> x_dot`` of :func:`pid_closed_loop_rhs` (``u`` unused)
    and, as second output, the control torque [N m] in body axes."""
    t = ca.SX.sym("t")
    x = ca.SX.sym("x", 9)
    u = ca.SX.sym("u", 3)
    p = ca.SX.sym("p", PARAMETER_SIZE + PID_GAIN_SIZE)
    return ca.Function(
        "pid_attitude",
        [t, x, u, p],
        [pid_closed_loop_rhs(x, p) + 0 * ca.sum1(u)],
        ["t", "x", "u", "p"],
        ["x_dot"],
    )


@functools.lru_cache(maxsize=2)
def pid_control_function() -> ca.Function:
    """Cached ``(x, p) -> control torque [N m]`` of the closed loop (for outputs)."""
    x = ca.SX.sym("x", 9)
    p = ca.SX.sym("p", PARAMETER_SIZE + PID_GAIN_SIZE)
    theta = x[0:3]
    rb = p[0:PARAMETER_SIZE]
    kp, ki, kd, max_torque = (p[PARAMETER_SIZE + k] for k in range(PID_GAIN_SIZE))
    dcm_BR = euler_to_dcm(theta, "2-1-3")
    omega_BR = omega_relative_to_rotating_frame(x[3:6], dcm_BR, rb[PARAMETER_SLICES["rlp_rate"]])
    theta_dot = euler_angle_rates(theta, omega_BR, "2-1-3")
    control = pid_torque(axis_errors(theta), axis_errors(theta_dot), x[6:9], kp, ki, kd, max_torque)
    return ca.Function("pid_control", [x, p], [control, dcm_BR], ["x", "p"], ["torque_B", "dcm_BR"])


def largest_stable_integral_gain(kp: float, kd: float, inertia: float) -> float:
    """Routh bound :math:`k_{i,max} = k_p k_d / I` of :math:`I s^3 + k_d s^2 + k_p s + k_i`.

    Parameters
    ----------
    kp : float
        Proportional gain [N m/rad], > 0.
    kd : float
        Derivative gain [N m s/rad], > 0.
    inertia : float
        Moment of inertia about the axis [kg m^2], > 0.

    Returns
    -------
    float
        [N m/(rad s)]. The closed loop is stable for ``0 < ki < kp kd / I``.

    References
    ----------
    Ogata (2010), Sec. 5-6; Wie (2008), Sec. 2.8.
    """
    for name, value in (("kp", kp), ("kd", kd), ("inertia", inertia)):
        if not value > 0.0:
            raise ValueError(f"{name} must be > 0 for the Routh bound, got {value!r}")
    return kp * kd / inertia
