"""Rigid-body attitude dynamics: Euler's equations with quaternion kinematics.

State (``RIGID_BODY_STATE``): the scalar-last quaternion ``q_BR`` of the body frame B
relative to the rotating libration-point frame R (``rlp``), then ``omega_BI_B``, the
inertial angular velocity of B in body axes [rad/s]. The frame R rotates about its
3-axis (the ecliptic normal) at ``rlp_rate`` [rad/s] relative to inertial space
(2 pi per year: seed eq. 16 in canonical units, where 1 TU = year / 2 pi).

Parameters (``RIGID_BODY_PARAMETERS``, all SI): inertia tensor about the centre of
mass (9 entries, column-major), ``rlp_rate``, the gravitational parameters of the two
primaries and the vectors from the spacecraft to each primary in R (the spacecraft is
held at a fixed point of R: over a 9000 s or 3-day attitude run the orbit moves it by
well under 1 % of its distance to either primary), the solar-pressure torque in R and a
user torque in B. The input ``u`` is a control torque in B [N m].

The torque is a sum of named terms (:func:`rigid_body_torques`).

References
----------
.. [1] Hughes, P. C., *Spacecraft Attitude Dynamics*, Wiley, 1986, Ch. 3-4 (Euler's
   equations, eq. 3.3.19) and Ch. 8 (gravity gradient).
.. [2] Wie, B., *Space Vehicle Dynamics and Control*, 2nd ed., AIAA, 2008, Sec. 5.3.
.. [3] Langone, K., "Investigation of the Attitude Dynamics of the ISEE-3 Spacecraft",
   2003, eqs. (11)-(17).
"""

from __future__ import annotations

import functools
from typing import Any

import casadi as ca

from spaceflight.dynamics.layout import StateLayout
from spaceflight.dynamics.torques import (
    body_fixed_torque,
    gravity_gradient_torque,
    rotating_frame_fixed_torque,
)
from spaceflight.frames.quaternion import q_dot, q_to_dcm

__all__ = [
    "PARAMETER_SLICES",
    "RIGID_BODY_PARAMETERS",
    "RIGID_BODY_STATE",
    "TORQUE_TERMS",
    "omega_relative_to_rotating_frame",
    "rigid_body_function",
    "rigid_body_outputs_function",
    "rigid_body_rhs",
    "rigid_body_torques",
    "rotational_kinetic_energy",
    "torques_from_dcm",
    "euler_equations",
    "PARAMETER_SIZE",
]

RIGID_BODY_STATE = StateLayout(
    names=("q1", "q2", "q3", "q4", "omega_x", "omega_y", "omega_z"),
    units=("1", "1", "1", "1", "rad/s", "rad/s", "rad/s"),
)

#: Named slices of the parameter vector ``p`` (SI units).
PARAMETER_SLICES: dict[str, slice] = {
    "inertia_B": slice(0, 9),  # kg m^2, 3x3 column-major
    "rlp_rate": slice(9, 10),  # rad/s
    "mu_sun": slice(10, 11),  # m^3/s^2
    "mu_earth": slice(11, 12),  # m^3/s^2
    "r_to_sun_R": slice(12, 15),  # m
    "r_to_earth_R": slice(15, 18),  # m
    "srp_torque_R": slice(18, 21),  # N m
    "body_torque_B": slice(21, 24),  # N m
}
RIGID_BODY_PARAMETERS = tuple(PARAMETER_SLICES)
PARAMETER_SIZE = 24

TORQUE_TERMS = (
    "gravity_gradient_sun",
    "gravity_gradient_earth",
    "solar_pressure",
    "body_fixed",
    "control",
)


def _param(p: Any, name: str) -> Any:
    return p[PARAMETER_SLICES[name]]


def omega_relative_to_rotating_frame(omega_BI_B: Any, dcm_BR: Any, rlp_rate: Any) -> Any:
    """Angular velocity of B relative to the rotating frame R, in body axes.

    .. math:: \\boldsymbol\\omega^{b,rlp} = \\boldsymbol\\omega^{b,i} - \\Omega\\,\\hat r_{i3}

    where :math:`\\hat r_{i3}` is the third column of :math:`R^{b,rlp}` (the rlp 3-axis
    in body axes) and :math:`\\Omega` the rate of R relative to inertial space.

    Parameters
    ----------
    omega_BI_B : casadi 3x1
        [rad/s], body axes.
    dcm_BR : casadi 3x3
        DCM taking R components to B components.
    rlp_rate : casadi scalar
        [rad/s] (2 pi / year for the Sun-Earth system).

    References
    ----------
    Langone (2003), eq. (16); Hughes (1986), Sec. 2.3 (addition of angular velocities).
    """
    return omega_BI_B - rlp_rate * dcm_BR[:, 2]


def rigid_body_torques(x: Any, u: Any, p: Any) -> dict[str, Any]:
    """The named external torques on the rigid body, each 3x1 in body axes [N m].

    Terms: ``gravity_gradient_sun``, ``gravity_gradient_earth`` (seed eq. 12, see
    :func:`spaceflight.dynamics.torques.gravity_gradient_torque`), ``solar_pressure``
    (constant in R, seed eq. 13), ``body_fixed`` (user torque in B) and ``control``
    (the input ``u``).

    Parameters
    ----------
    x : casadi 7x1
        State ``[q_BR, omega_BI_B]``.
    u : casadi 3x1
        Control torque in B, [N m].
    p : casadi 24x1
        Parameters, see :data:`PARAMETER_SLICES`.

    References
    ----------
    Langone (2003), eqs. (12)-(13); Hughes (1986), Sec. 8.1.
    """
    return torques_from_dcm(q_to_dcm(x[0:4]), u, p)


def torques_from_dcm(dcm_BR: Any, u: Any, p: Any) -> dict[str, Any]:
    """As :func:`rigid_body_torques`, given the attitude as ``dcm_BR`` (3x3)."""
    inertia = ca.reshape(_param(p, "inertia_B"), 3, 3)
    return {
        "gravity_gradient_sun": gravity_gradient_torque(
            inertia, ca.mtimes(dcm_BR, _param(p, "r_to_sun_R")), _param(p, "mu_sun")
        ),
        "gravity_gradient_earth": gravity_gradient_torque(
            inertia, ca.mtimes(dcm_BR, _param(p, "r_to_earth_R")), _param(p, "mu_earth")
        ),
        "solar_pressure": rotating_frame_fixed_torque(dcm_BR, _param(p, "srp_torque_R")),
        "body_fixed": body_fixed_torque(_param(p, "body_torque_B")),
        "control": body_fixed_torque(u),
    }


def euler_equations(omega_BI_B: Any, inertia_B: Any, torque_B: Any) -> Any:
    """Angular acceleration from Euler's equations, body axes [rad/s^2].

    .. math:: \\dot{\\boldsymbol\\omega} = \\mathbf I^{-1}\\left(\\mathbf g -
              \\boldsymbol\\omega\\times\\mathbf I\\boldsymbol\\omega\\right)

    References
    ----------
    Hughes (1986) eq. (3.3.19); Wie (2008) eq. (5.52); Langone (2003) eq. (11).
    """
    return ca.solve(inertia_B, torque_B - ca.cross(omega_BI_B, ca.mtimes(inertia_B, omega_BI_B)))


def rigid_body_rhs(x: Any, u: Any, p: Any) -> Any:
    """State derivative of the rigid body (Euler's equations + quaternion kinematics).

    .. math::
        \\mathbf I\\dot{\\boldsymbol\\omega} = -\\boldsymbol\\omega\\times\\mathbf I
        \\boldsymbol\\omega + \\sum_k \\mathbf g_k, \\qquad
        \\dot q = \\tfrac12\\,\\Xi(q)\\,\\boldsymbol\\omega^{b,rlp}

    Parameters
    ----------
    x : casadi 7x1
        ``[q_BR (scalar-last), omega_BI_B [rad/s]]``.
    u : casadi 3x1
        Control torque in B, [N m].
    p : casadi 24x1
        Parameters (:data:`PARAMETER_SLICES`).

    Returns
    -------
    casadi 7x1
        ``[q_dot [1/s], omega_dot [rad/s^2]]``.

    References
    ----------
    Euler's equations: Hughes (1986) eq. (3.3.19), Wie (2008) eq. (5.52), seed eq. (11).
    Kinematics: Hughes (1986) eq. (2.5.27), seed eqs. (15)-(16).
    """
    q = x[0:4]
    omega = x[4:7]
    inertia = ca.reshape(_param(p, "inertia_B"), 3, 3)
    dcm_BR = q_to_dcm(q)
    torque = sum(torques_from_dcm(dcm_BR, u, p).values(), ca.SX.zeros(3, 1))
    omega_dot = euler_equations(omega, inertia, torque)
    omega_BR = omega_relative_to_rotating_frame(omega, dcm_BR, _param(p, "rlp_rate"))
    return ca.vertcat(q_dot(q, omega_BR), omega_dot)


def rotational_kinetic_energy(omega_BI_B: Any, inertia_B: Any) -> Any:
    """Rotational kinetic energy [J] (Hughes eq. 3.3.22).

    .. math:: T = \\tfrac12\\boldsymbol\\omega^T\\mathbf I\\boldsymbol\\omega
    """
    return 0.5 * ca.dot(omega_BI_B, ca.mtimes(inertia_B, omega_BI_B))


@functools.lru_cache(maxsize=2)
def rigid_body_function() -> ca.Function:
    """Cached ``casadi.Function`` ``f(t, x, u, p) -> x_dot`` of :func:`rigid_body_rhs`."""
    t = ca.SX.sym("t")
    x = ca.SX.sym("x", 7)
    u = ca.SX.sym("u", 3)
    p = ca.SX.sym("p", PARAMETER_SIZE)
    return ca.Function(
        "rigid_body_attitude",
        [t, x, u, p],
        [rigid_body_rhs(x, u, p)],
        ["t", "x", "u", "p"],
        ["x_dot"],
    )


@functools.lru_cache(maxsize=2)
def rigid_body_outputs_function() -> ca.Function:
    """Cached Function ``(x, u, p) -> (dcm_BR, omega_BR_B, energy, h_B, h_R, torques)``.

    ``energy`` is the rotational kinetic energy [J]; ``h_B``/``h_R`` the angular
    momentum :math:`\\mathbf I\\boldsymbol\\omega` [N m s] in body and in R axes (in R
    it is constant for torque-free motion only at ``rlp_rate = 0``); ``torques`` a 3x5
    matrix whose columns are the :data:`TORQUE_TERMS`.
    """
    x = ca.SX.sym("x", 7)
    u = ca.SX.sym("u", 3)
    p = ca.SX.sym("p", PARAMETER_SIZE)
    inertia = ca.reshape(_param(p, "inertia_B"), 3, 3)
    dcm_BR = q_to_dcm(x[0:4])
    omega = x[4:7]
    h_B = ca.mtimes(inertia, omega)
    terms = rigid_body_torques(x, u, p)
    return ca.Function(
        "rigid_body_outputs",
        [x, u, p],
        [
            dcm_BR,
            omega_relative_to_rotating_frame(omega, dcm_BR, _param(p, "rlp_rate")),
            rotational_kinetic_energy(omega, inertia),
            h_B,
            ca.mtimes(dcm_BR.T, h_B),
            ca.horzcat(*(terms[name] for name in TORQUE_TERMS)),
        ],
        ["x", "u", "p"],
        ["dcm_BR", "omega_BR_B", "energy", "h_B", "h_R", "torques"],
    )
