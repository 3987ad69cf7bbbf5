"""External torques on a rigid spacecraft, as CasADi expression builders.

Each builder takes CasADi matrices (``SX``/``MX``/``DM``) and returns a 3x1 torque in
body axes ``B`` [N m] built with CasADi operations only; the equations of motion in
:mod:`spaceflight.dynamics.attitude` and :mod:`spaceflight.dynamics.damper` sum them as
named terms. Numeric wrappers call the same expressions through a cached Function.

References
----------
.. [1] Hughes, P. C., *Spacecraft Attitude Dynamics*, Wiley, 1986, Sec. 8.1
   (gravity-gradient torque, eq. 8.1.9 in its body-frame form).
.. [2] Wie, B., *Space Vehicle Dynamics and Control*, AIAA, 2nd ed., 2008, Sec. 6.3.
.. [3] Langone, K., "Investigation of the Attitude Dynamics of the ISEE-3 Spacecraft",
   2003, eqs. (12) and (13).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from spaceflight.dynamics.layout import Layout, Variable


def _vector_variables(prefix: str, unit: str, scale: float) -> list[Variable]:
    return [Variable(f"{prefix}_{a}", unit, scale) for a in "xyz"]


#: The torque environment at a fixed point of the rotating frame R (SI): ``rlp_rate``
#: [rad/s], the primaries' ``mu_sun``, ``mu_earth`` [m^3/s^2] and the vectors from the
#: spacecraft to them ``r_to_sun_R_x..z``, ``r_to_earth_R_x..z`` [m, R axes], the
#: solar-pressure torque ``srp_torque_R_x..z`` [N m, R axes] and a user torque
#: ``body_torque_B_x..z`` [N m, body axes].
ENVIRONMENT_PARAMETERS = Layout(
    [
        Variable("rlp_rate", "rad/s", 2e-7),
        Variable("mu_sun", "m**3/s**2", 1.3e20, 0.0),
        Variable("mu_earth", "m**3/s**2", 4e14, 0.0),
        *_vector_variables("r_to_sun_R", "m", 1.5e11),
        *_vector_variables("r_to_earth_R", "m", 1.5e9),
        *_vector_variables("srp_torque_R", "N*m", 1e-7),
        *_vector_variables("body_torque_B", "N*m", 1e-7),
    ]
)


def vector(values: Mapping[str, Any], prefix: str) -> Any:
    """The 3x1 column ``[prefix_x, prefix_y, prefix_z]`` of named components."""
    return ca.vertcat(*(values[f"{prefix}_{a}"] for a in "xyz"))


def environment_torques(inertia_B: Any, dcm_BR: Any, p: Mapping[str, Any]) -> dict[str, Any]:
    """The named environment torques, each 3x1 in body axes [N m].

    Terms: ``gravity_gradient_sun``, ``gravity_gradient_earth`` (seed eq. 12,
    :func:`gravity_gradient_torque`), ``solar_pressure`` (constant in R, seed eq. 13,
    :func:`rotating_frame_fixed_torque`) and ``body_fixed`` (the user torque in B).

    Parameters
    ----------
    inertia_B : casadi 3x3
        Inertia tensor about the centre of mass, body axes, [kg m^2].
    dcm_BR : casadi 3x3
        DCM taking R components to B components.
    p : mapping
        :data:`ENVIRONMENT_PARAMETERS` by name, SI.

    References
    ----------
    Langone (2003), eqs. (12)-(13); Hughes (1986), Sec. 8.1.
    """
    return {
        "gravity_gradient_sun": gravity_gradient_torque(
            inertia_B, ca.mtimes(dcm_BR, vector(p, "r_to_sun_R")), p["mu_sun"]
        ),
        "gravity_gradient_earth": gravity_gradient_torque(
            inertia_B, ca.mtimes(dcm_BR, vector(p, "r_to_earth_R")), p["mu_earth"]
        ),
        "solar_pressure": rotating_frame_fixed_torque(dcm_BR, vector(p, "srp_torque_R")),
        "body_fixed": body_fixed_torque(vector(p, "body_torque_B")),
    }


__all__ = [
    "ENVIRONMENT_PARAMETERS",
    "body_fixed_torque",
    "environment_torques",
    "vector",
    "gravity_gradient_torque",
    "gravity_gradient_torque_numeric",
    "rotating_frame_fixed_torque",
]


def gravity_gradient_torque(inertia_B: Any, r_to_primary_B: Any, mu: Any) -> Any:
    """Gravity-gradient torque of one point-mass primary about the centre of mass.

    Derivation (Hughes 1986, Sec. 8.1): the force on mass element :math:`dm` at
    :math:`\\boldsymbol\\rho` from a primary at :math:`\\mathbf d = r\\hat a` is
    :math:`\\mu\\,dm\\,(\\mathbf d-\\boldsymbol\\rho)/|\\mathbf d-\\boldsymbol\\rho|^3`;
    expanding to first order in :math:`\\rho/r` and using :math:`\\int\\boldsymbol\\rho\\,dm=0`
    gives

    .. math:: \\mathbf g_{gg} = \\frac{3\\mu}{r^3}\\,\\hat a \\times (\\mathbf I \\hat a)

    (seed eq. 12, with :math:`\\mu = GM`).

    Parameters
    ----------
    inertia_B : casadi 3x3
        Inertia tensor about the centre of mass, body axes, [kg m^2].
    r_to_primary_B : casadi 3x1
        Vector from the spacecraft centre of mass to the primary, body axes, [m].
    mu : casadi scalar
        Gravitational parameter of the primary, [m^3/s^2].

    Returns
    -------
    casadi 3x1
        Torque in body axes, [N m].

    References
    ----------
    Hughes (1986), eq. (8.1.9); Wie (2008), eq. (6.57); Langone (2003), eq. (12).
    """
    r = ca.norm_2(r_to_primary_B)
    a_hat = r_to_primary_B / r
    return 3.0 * mu / r**3 * ca.cross(a_hat, ca.mtimes(inertia_B, a_hat))


def rotating_frame_fixed_torque(dcm_BR: Any, torque_R: Any) -> Any:
    """A torque constant in the rotating frame R, expressed in body axes.

    .. math:: \\mathbf g_B = \\mathbf R^{b,rlp}\\,\\mathbf g_R

    The ISEE-3 solar-pressure model (seed eq. 13) is ``torque_R = [0, 1e-7, 0]`` N m:
    constant, about the rlp 2-axis (Wertz & Larson 1999 give the magnitude).

    Parameters
    ----------
    dcm_BR : casadi 3x3
        DCM taking R components to B components.
    torque_R : casadi 3x1
        Torque in R axes, [N m].

    Returns
    -------
    casadi 3x1
        [N m], body axes.

    References
    ----------
    Langone (2003), eq. (13); Wertz & Larson, *SMAD*, 3rd ed., 1999, Sec. 11.1.
    """
    return ca.mtimes(dcm_BR, torque_R)


def body_fixed_torque(torque_B: Any) -> Any:
    """A user-defined torque constant in body axes, [N m] (returned as a 3x1 expression)."""
    return ca.reshape(torque_B, 3, 1)


@functools.lru_cache(maxsize=1)
def _gravity_gradient_function() -> ca.Function:
    inertia = ca.SX.sym("inertia_B", 3, 3)
    r = ca.SX.sym("r_to_primary_B", 3)
    mu = ca.SX.sym("mu")
    return ca.Function(
        "gravity_gradient_torque",
        [inertia, r, mu],
        [gravity_gradient_torque(inertia, r, mu)],
        ["inertia_B", "r_to_primary_B", "mu"],
        ["torque_B"],
    )


def gravity_gradient_torque_numeric(
    inertia_B: ArrayLike, r_to_primary_B: ArrayLike, mu: float
) -> np.ndarray:
    """Numeric wrapper of :func:`gravity_gradient_torque`: returns a (3,) array [N m]."""
    inertia = np.asarray(inertia_B, dtype=float)
    if inertia.shape == (3,):
        inertia = np.diag(inertia)
    out = _gravity_gradient_function()(inertia, np.asarray(r_to_primary_B, dtype=float), mu)
    return np.asarray(out).reshape(3)
