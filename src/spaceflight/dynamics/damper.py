"""Rigid body carrying a spring-mass-damper, in Hughes' momentum form.

A particle of mass :math:`m_d` moves along the body-fixed unit vector
:math:`\\mathbf n` through the neutral point :math:`\\mathbf s` (position
:math:`\\mathbf r = \\mathbf s + \\xi\\mathbf n` from the body-frame origin O), held by
a spring :math:`k` and a dashpot :math:`c`. With :math:`\\mathbf v` the inertial
velocity of O and :math:`\\boldsymbol\\omega = \\boldsymbol\\omega^{b,i}` (both in B),
the momenta of the whole system are (seed eqs. 20-22, derived in the docstring of
:func:`damper_mass_matrix`)

.. math::
    \\mathbf p = m\\mathbf v - \\mathbf c^\\times\\boldsymbol\\omega + m_d\\dot\\xi\\mathbf n,
    \\quad
    \\mathbf h = \\mathbf c^\\times\\mathbf v + \\mathbf J\\boldsymbol\\omega
       + m_d\\dot\\xi\\,\\mathbf s^\\times\\mathbf n,
    \\quad
    p_n = m_d(\\mathbf n^T\\mathbf v - \\mathbf n^T\\mathbf s^\\times\\boldsymbol\\omega
       + \\dot\\xi)

with :math:`\\mathbf c, \\mathbf J` the first and second moments of the whole system
about O at the current :math:`\\xi`. Their rates (body-frame derivatives, seed eqs.
23, 25, 26):

.. math::
    \\dot{\\mathbf p} = -\\boldsymbol\\omega^\\times\\mathbf p + \\mathbf f, \\quad
    \\dot{\\mathbf h} = -\\boldsymbol\\omega^\\times\\mathbf h - \\mathbf v^\\times\\mathbf p
       + \\mathbf g, \\quad
    \\dot p_n = m_d\\boldsymbol\\omega^T\\mathbf n^\\times(\\mathbf v - \\mathbf r^\\times
       \\boldsymbol\\omega) - c\\dot\\xi - k\\xi

and :math:`\\mathbf v, \\boldsymbol\\omega, \\dot\\xi` come from the linear solve of the
symmetric positive-definite mass matrix. State (``DAMPER_STATE``, 12):
``[q_BR (4), p (3), h (3), p_n, xi]``. The orbit is not propagated: the uniform part of
the primaries' gravity accelerates every mass element alike and drops out of the relative
motion, so ``f = 0`` here (the seed propagates it; the effect on the attitude is the
gravity gradient, kept as a torque).

References
----------
.. [1] Hughes, P. C., *Spacecraft Attitude Dynamics*, Wiley, 1986, Sec. 6.1-6.2
   (rigid body with a moving particle; momentum form of the equations).
.. [2] Langone, K., "Investigation of the Attitude Dynamics of the ISEE-3 Spacecraft",
   2003, eqs. (20)-(27).
"""

from __future__ import annotations

import functools
from typing import Any

import casadi as ca

from spaceflight.dynamics.attitude import omega_relative_to_rotating_frame
from spaceflight.dynamics.layout import StateLayout
from spaceflight.dynamics.torques import (
    body_fixed_torque,
    gravity_gradient_torque,
    rotating_frame_fixed_torque,
)
from spaceflight.frames.quaternion import q_dot, q_to_dcm

__all__ = [
    "DAMPER_PARAMETER_SLICES",
    "DAMPER_STATE",
    "damper_function",
    "damper_mass_matrix",
    "damper_outputs_function",
    "damper_rhs",
    "damper_velocities",
]

DAMPER_STATE = StateLayout(
    names=("q1", "q2", "q3", "q4", "p_x", "p_y", "p_z", "h_x", "h_y", "h_z", "p_n", "xi"),
    units=("1", "1", "1", "1", "N*s", "N*s", "N*s", "N*m*s", "N*m*s", "N*m*s", "N*s", "m"),
)

DAMPER_PARAMETER_SLICES: dict[str, slice] = {
    "body_inertia_O": slice(0, 9),  # kg m^2: rigid part (no particle) about O, col-major
    "body_first_moment": slice(9, 12),  # kg m: rigid part, about O
    "total_mass": slice(12, 13),  # kg (rigid part + particle)
    "damper_mass": slice(13, 14),  # kg
    "damper_position": slice(14, 17),  # m: neutral point s
    "damper_axis": slice(17, 20),  # unit vector n
    "damping": slice(20, 21),  # N s/m
    "stiffness": slice(21, 22),  # N/m
    "rlp_rate": slice(22, 23),  # rad/s
    "mu_sun": slice(23, 24),
    "mu_earth": slice(24, 25),
    "r_to_sun_R": slice(25, 28),
    "r_to_earth_R": slice(28, 31),
    "srp_torque_R": slice(31, 34),
    "body_torque_B": slice(34, 37),
}
DAMPER_PARAMETER_SIZE = 37


def _param(p: Any, name: str) -> Any:
    return p[DAMPER_PARAMETER_SLICES[name]]


def _system_moments(xi: Any, p: Any) -> tuple[Any, Any, Any]:
    """First moment c, second moment J (about O) and particle position r, all in B."""
    m_d = _param(p, "damper_mass")
    s = _param(p, "damper_position")
    n = _param(p, "damper_axis")
    r = s + xi * n
    c = _param(p, "body_first_moment") + m_d * r
    J = ca.reshape(_param(p, "body_inertia_O"), 3, 3) + m_d * (
        ca.dot(r, r) * ca.DM.eye(3) - ca.mtimes(r, r.T)
    )
    return c, J, r


def damper_mass_matrix(xi: Any, p: Any) -> Any:
    """The 7x7 matrix M with ``[p; h; p_n] = M [v; omega; xi_dot]``.

    Derivation (Hughes 1986, Sec. 6.1): the particle's inertial velocity is
    :math:`\\mathbf v + \\boldsymbol\\omega\\times\\mathbf r + \\dot\\xi\\mathbf n`, a rigid
    element's :math:`\\mathbf v + \\boldsymbol\\omega\\times\\boldsymbol\\rho`. Summing
    mass times velocity gives :math:`\\mathbf p`; summing
    :math:`\\boldsymbol\\rho\\times` (mass times velocity) gives :math:`\\mathbf h`, with
    :math:`\\mathbf r\\times\\mathbf n = \\mathbf s\\times\\mathbf n`; projecting the
    particle's momentum on :math:`\\mathbf n` gives :math:`p_n`
    (:math:`\\mathbf n\\cdot(\\boldsymbol\\omega\\times\\mathbf r) =
    -\\mathbf n^T\\mathbf s^\\times\\boldsymbol\\omega`). Kinetic energy is
    :math:`\\tfrac12 y^T M y`, so M is symmetric positive definite:

    .. math::
        M = \\begin{bmatrix} m\\mathbf 1 & -\\mathbf c^\\times & m_d\\mathbf n \\\\
        \\mathbf c^\\times & \\mathbf J & m_d\\mathbf s^\\times\\mathbf n \\\\
        m_d\\mathbf n^T & -m_d\\mathbf n^T\\mathbf s^\\times & m_d \\end{bmatrix}

    References
    ----------
    Hughes (1986), Sec. 6.1; Langone (2003), eqs. (20)-(22).
    """
    c, J, _ = _system_moments(xi, p)
    m = _param(p, "total_mass")
    m_d = _param(p, "damper_mass")
    s = _param(p, "damper_position")
    n = _param(p, "damper_axis")
    c_x = ca.skew(c)
    s_x = ca.skew(s)
    row1 = ca.horzcat(m * ca.DM.eye(3), -c_x, m_d * n)
    row2 = ca.horzcat(c_x, J, m_d * ca.mtimes(s_x, n))
    row3 = ca.horzcat(m_d * n.T, -m_d * ca.mtimes(n.T, s_x), m_d)
    return ca.vertcat(row1, row2, row3)


def damper_velocities(x: Any, p: Any) -> tuple[Any, Any, Any]:
    """Solve the momenta for ``v`` [m/s], ``omega_BI_B`` [rad/s] and ``xi_dot`` [m/s]."""
    momenta = x[4:11]
    y = ca.solve(damper_mass_matrix(x[11], p), momenta)
    return y[0:3], y[3:6], y[6]


def _torques(x: Any, omega: Any, p: Any) -> dict[str, Any]:
    dcm_BR = q_to_dcm(x[0:4])
    c, J, _ = _system_moments(x[11], p)
    m = _param(p, "total_mass")
    # inertia about the instantaneous system centre of mass (parallel-axis theorem)
    r_cm = c / m
    J_cm = J - m * (ca.dot(r_cm, r_cm) * ca.DM.eye(3) - ca.mtimes(r_cm, r_cm.T))
    return {
        "gravity_gradient_sun": gravity_gradient_torque(
            J_cm, ca.mtimes(dcm_BR, _param(p, "r_to_sun_R")), _param(p, "mu_sun")
        ),
        "gravity_gradient_earth": gravity_gradient_torque(
            J_cm, ca.mtimes(dcm_BR, _param(p, "r_to_earth_R")), _param(p, "mu_earth")
        ),
        "solar_pressure": rotating_frame_fixed_torque(dcm_BR, _param(p, "srp_torque_R")),
        "body_fixed": body_fixed_torque(_param(p, "body_torque_B")),
    }


def damper_rhs(x: Any, p: Any) -> Any:
    """State derivative of body + spring-mass-damper (seed eqs. 15, 23, 25, 26).

    Parameters
    ----------
    x : casadi 12x1
        ``[q_BR, p [N s], h [N m s], p_n [N s], xi [m]]``, momenta in body axes.
    p : casadi 37x1
        Parameters (:data:`DAMPER_PARAMETER_SLICES`).

    Returns
    -------
    casadi 12x1

    References
    ----------
    Hughes (1986), Sec. 6.1-6.2; Langone (2003), eqs. (23)-(26).
    """
    q = x[0:4]
    lin = x[4:7]
    ang = x[7:10]
    xi = x[11]
    v, omega, xi_dot = damper_velocities(x, p)
    m_d = _param(p, "damper_mass")
    n = _param(p, "damper_axis")
    _, _, r = _system_moments(xi, p)
    torque = sum(_torques(x, omega, p).values(), ca.SX.zeros(3, 1))
    p_dot = -ca.cross(omega, lin)
    h_dot = -ca.cross(omega, ang) - ca.cross(v, lin) + torque
    pn_dot = (
        m_d * ca.dot(ca.cross(omega, n), v + ca.cross(omega, r))
        - _param(p, "damping") * xi_dot
        - _param(p, "stiffness") * xi
    )
    dcm_BR = q_to_dcm(q)
    omega_BR = omega_relative_to_rotating_frame(omega, dcm_BR, _param(p, "rlp_rate"))
    return ca.vertcat(q_dot(q, omega_BR), p_dot, h_dot, pn_dot, xi_dot)


@functools.lru_cache(maxsize=2)
def damper_function() -> ca.Function:
    """Cached ``casadi.Function`` ``f(t, x, u, p) -> x_dot`` (``u`` unused, size 3)."""
    t = ca.SX.sym("t")
    x = ca.SX.sym("x", 12)
    u = ca.SX.sym("u", 3)
    p = ca.SX.sym("p", DAMPER_PARAMETER_SIZE)
    return ca.Function(
        "damper_attitude",
        [t, x, u, p],
        [damper_rhs(x, p) + 0 * ca.sum1(u)],
        ["t", "x", "u", "p"],
        ["x_dot"],
    )


@functools.lru_cache(maxsize=2)
def damper_outputs_function() -> ca.Function:
    """Cached Function ``(x, p) -> (dcm_BR, omega_BI_B, v, xi_dot, energy, h_R)``.

    ``energy`` = kinetic + spring energy :math:`\\tfrac12 y^T M y + \\tfrac12 k\\xi^2` [J];
    ``h_R`` the angular momentum about O in R axes [N m s].
    """
    x = ca.SX.sym("x", 12)
    p = ca.SX.sym("p", DAMPER_PARAMETER_SIZE)
    v, omega, xi_dot = damper_velocities(x, p)
    y = ca.vertcat(v, omega, xi_dot)
    energy = 0.5 * ca.dot(x[4:11], y) + 0.5 * _param(p, "stiffness") * x[11] ** 2
    dcm_BR = q_to_dcm(x[0:4])
    return ca.Function(
        "damper_outputs",
        [x, p],
        [dcm_BR, omega, v, xi_dot, energy, ca.mtimes(dcm_BR.T, x[7:10])],
        ["x", "p"],
        ["dcm_BR", "omega_BI_B", "v", "xi_dot", "energy", "h_R"],
    )
