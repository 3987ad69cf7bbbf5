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
symmetric positive-definite mass matrix. :class:`DamperAttitude` is the
:class:`~spaceflight.dynamics.base.ControlledDynamics`: state (:data:`DAMPER_STATE`)
``q1 .. q4`` (q_BR), ``p_x .. p_z`` [N s], ``h_x .. h_z`` [N m s] (body axes), ``p_n``
[N s] and ``xi`` [m]; control: the control torque in B (added to :math:`\\mathbf g`);
parameters (:data:`DAMPER_PARAMETERS`) by name, SI. The orbit is not propagated: the uniform part of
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

from dataclasses import dataclass
from typing import Any

import casadi as ca

from spaceflight.dynamics.attitude import (
    CONTROL_TORQUE,
    ORIENTATION_OUTPUTS,
    QUATERNION,
    QUATERNION_NORM_GAIN,
    attitude_signals,
    inertia_parameters,
    inertia_tensor,
    orientation_outputs,
    quaternion_rate,
)
from spaceflight.dynamics.base import ControlledDynamics, Named
from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.dynamics.torques import ENVIRONMENT_PARAMETERS, environment_torques, vector

__all__ = [
    "DAMPER_OUTPUTS",
    "DAMPER_PARAMETERS",
    "DAMPER_STATE",
    "DamperAttitude",
    "damper_mass_matrix",
    "damper_velocities",
]

DAMPER_STATE = QUATERNION + Layout(
    [
        *(Variable(f"p_{a}", "N*s", 1.0) for a in "xyz"),
        *(Variable(f"h_{a}", "N*m*s", 3e3) for a in "xyz"),
        Variable("p_n", "N*s", 1.0),
        Variable("xi", "m", 0.5),
    ]
)


def _vector_variables(prefix: str, unit: str, scale: float) -> list[Variable]:
    return [Variable(f"{prefix}_{a}", unit, scale) for a in "xyz"]


#: Rigid part about the body origin O: ``body_inertia_O_*`` [kg m^2] (no particle) and
#: ``body_first_moment_*`` [kg m]; ``total_mass`` [kg] (rigid part + particle);
#: ``damper_mass`` [kg]; the neutral point ``damper_position_*`` (s) [m] and unit axis
#: ``damper_axis_*`` (n) in B; ``damping`` [N s/m]; ``stiffness`` [N/m]; then the
#: torque environment and the quaternion-norm gain.
DAMPER_PARAMETERS = (
    inertia_parameters("body_inertia_O")
    + Layout(
        [
            *_vector_variables("body_first_moment", "kg*m", 10.0),
            Variable("total_mass", "kg", 500.0, 0.0, nominal=1.0),
            Variable("damper_mass", "kg", 10.0, 0.0, nominal=1.0),
            *_vector_variables("damper_position", "m", 1.0),
            *_vector_variables("damper_axis", "1", 1.0),
            Variable("damping", "N*s/m", 100.0, 0.0),
            Variable("stiffness", "N/m", 1000.0, 0.0),
        ]
    )
    + ENVIRONMENT_PARAMETERS
    + QUATERNION_NORM_GAIN
)

DAMPER_OUTPUTS = (
    *ORIENTATION_OUTPUTS,
    "omega_x_radps",
    "omega_y_radps",
    "omega_z_radps",
    "damper_displacement_m",
    "damper_rate_mps",
    "total_energy_J",
    "angular_momentum_Nms",
    "angular_momentum_R_x_Nms",
    "angular_momentum_R_y_Nms",
    "angular_momentum_R_z_Nms",
    "control_x_Nm",
    "control_y_Nm",
    "control_z_Nm",
)


def _system_moments(xi: Any, p: Named) -> tuple[Any, Any, Any]:
    """First moment c, second moment J (about O) and particle position r, all in B."""
    m_d = p["damper_mass"]
    r = vector(p, "damper_position") + xi * vector(p, "damper_axis")
    c = vector(p, "body_first_moment") + m_d * r
    J = inertia_tensor(p, "body_inertia_O") + m_d * (
        ca.dot(r, r) * ca.DM.eye(3) - ca.mtimes(r, r.T)
    )
    return c, J, r


def damper_mass_matrix(xi: Any, p: Named) -> Any:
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

    Parameters
    ----------
    xi : casadi scalar
        Damper displacement from its neutral point, [m].
    p : mapping
        :data:`DAMPER_PARAMETERS` by name, SI.

    References
    ----------
    Hughes (1986), Sec. 6.1; Langone (2003), eqs. (20)-(22).
    """
    c, J, _ = _system_moments(xi, p)
    m = p["total_mass"]
    m_d = p["damper_mass"]
    s = vector(p, "damper_position")
    n = vector(p, "damper_axis")
    c_x = ca.skew(c)
    s_x = ca.skew(s)
    row1 = ca.horzcat(m * ca.DM.eye(3), -c_x, m_d * n)
    row2 = ca.horzcat(c_x, J, m_d * ca.mtimes(s_x, n))
    row3 = ca.horzcat(m_d * n.T, -m_d * ca.mtimes(n.T, s_x), m_d)
    return ca.vertcat(row1, row2, row3)


def damper_velocities(x: Named, p: Named) -> tuple[Any, Any, Any]:
    """Solve the momenta for ``v`` [m/s], ``omega_BI_B`` [rad/s] and ``xi_dot`` [m/s]."""
    momenta = ca.vertcat(vector(x, "p"), vector(x, "h"), x["p_n"])
    y = ca.solve(damper_mass_matrix(x["xi"], p), momenta)
    return y[0:3], y[3:6], y[6]


@dataclass(frozen=True, eq=False)
class DamperAttitude(ControlledDynamics):
    """Rigid body + spring-mass-damper in Hughes' momentum form (seed eqs. 15, 23-26).

    Signals: those of :func:`~spaceflight.dynamics.attitude.attitude_signals` plus ``v_B``
    (velocity of O [m/s]), ``xi_dot`` [m/s] and the velocity vector ``y = [v; omega;
    xi_dot]``. Outputs: :data:`DAMPER_OUTPUTS`; ``total_energy_J`` is kinetic + spring
    energy :math:`\\tfrac12 y^T M y + \\tfrac12 k\\xi^2` [J], the angular momentum is
    about O (the system centre of mass, held at rest).

    References
    ----------
    Hughes (1986), Sec. 6.1-6.2; Langone (2003), eqs. (23)-(26).
    """

    name: str = "damper_attitude"

    @property
    def state(self) -> Layout:
        """:data:`DAMPER_STATE`."""
        return DAMPER_STATE

    @property
    def control(self) -> Layout:
        """The control torque in B, [N m]."""
        return CONTROL_TORQUE

    @property
    def parameters(self) -> Layout:
        """:data:`DAMPER_PARAMETERS`."""
        return DAMPER_PARAMETERS

    def signals(self, t: Any, x: Named, p: Named) -> Named:
        """Velocities from the momenta, then the attitude signals."""
        v, omega, xi_dot = damper_velocities(x, p)
        sig = attitude_signals(t, x, omega, p["rlp_rate"])
        return sig | {"v_B": v, "xi_dot": xi_dot, "velocities": ca.vertcat(v, omega, xi_dot)}

    def derivative(self, signals: Named, u: Named, p: Named) -> tuple[Named, Named]:
        """Momentum rates (seed eqs. 23, 25, 26), ``xi_dot`` and ``q_dot``."""
        x = signals
        lin, ang = vector(x, "p"), vector(x, "h")
        v, omega, xi_dot = x["v_B"], x["omega_BI_B"], x["xi_dot"]
        m_d = p["damper_mass"]
        n = vector(p, "damper_axis")
        c, J, r = _system_moments(x["xi"], p)
        m = p["total_mass"]
        # inertia about the instantaneous system centre of mass (parallel-axis theorem)
        r_cm = c / m
        J_cm = J - m * (ca.dot(r_cm, r_cm) * ca.DM.eye(3) - ca.mtimes(r_cm, r_cm.T))
        control = vector(u, "control_torque")
        torque = sum(environment_torques(J_cm, x["dcm_BR"], p).values(), control)
        p_dot = -ca.cross(omega, lin)
        h_dot = -ca.cross(omega, ang) - ca.cross(v, lin) + torque
        pn_dot = (
            m_d * ca.dot(ca.cross(omega, n), v + ca.cross(omega, r))
            - p["damping"] * xi_dot
            - p["stiffness"] * x["xi"]
        )
        q_dot = quaternion_rate(x["q_BR"], x["omega_BR_B"], p["quaternion_norm_gain"])
        xdot = {f"q{k + 1}": q_dot[k] for k in range(4)}
        xdot |= {f"p_{a}": p_dot[k] for k, a in enumerate("xyz")}
        xdot |= {f"h_{a}": h_dot[k] for k, a in enumerate("xyz")}
        xdot |= {"p_n": pn_dot, "xi": xi_dot}
        momenta = ca.vertcat(lin, ang, x["p_n"])
        energy = 0.5 * ca.dot(momenta, x["velocities"]) + 0.5 * p["stiffness"] * x["xi"] ** 2
        h_R = ca.mtimes(x["dcm_BR"].T, ang)
        outputs = orientation_outputs(signals)
        outputs |= {f"omega_{a}_radps": omega[k] for k, a in enumerate("xyz")}
        outputs |= {"damper_displacement_m": x["xi"], "damper_rate_mps": xi_dot}
        outputs |= {"total_energy_J": energy, "angular_momentum_Nms": ca.norm_2(ang)}
        outputs |= {f"angular_momentum_R_{a}_Nms": h_R[k] for k, a in enumerate("xyz")}
        outputs |= {f"control_{a}_Nm": control[k] for k, a in enumerate("xyz")}
        return xdot, outputs
