"""Equations of motion of the circular restricted three-body problem (frame R).

State layout (canonical units, frame R of :mod:`spaceflight.environment.cr3bp`):
``[x, y, z, vx, vy, vz]``; for the variational equations the 36 entries of the state
transition matrix :math:`\\Phi` follow, column-major (``Phi.reshape(6, 6, order="F")``).

Everything here is derived from the one pseudo-potential
:func:`spaceflight.environment.cr3bp.pseudo_potential` with CasADi's automatic
differentiation:

.. math::

    \\ddot x - 2\\dot y = \\Omega_x, \\quad \\ddot y + 2\\dot x = \\Omega_y, \\quad
    \\ddot z = \\Omega_z                                   \\qquad (1)

    \\dot\\Phi = A(t)\\,\\Phi, \\quad A = \\partial f/\\partial \\mathbf x, \\quad
    \\Phi(0) = I                                            \\qquad (2)

About a collinear point the Hessian of :math:`\\Omega` is
:math:`\\mathrm{diag}(1+2B, 1-B, -B)` with

.. math::

    B = \\frac{1-\\mu}{|x_L+\\mu|^3} + \\frac{\\mu}{|x_L-1+\\mu|^3}     \\qquad (3)

so the linear equations are (seed 002, eq. 1; Farquhar et al. 1979; Richardson's
:math:`c_2`):

.. math::

    \\ddot x - 2\\dot y - (2B+1)x = 0, \\quad \\ddot y + 2\\dot x + (B-1)y = 0, \\quad
    \\ddot z + Bz = 0                                      \\qquad (4)

with characteristic equations :math:`\\lambda^4 + (2-B)\\lambda^2 + (1+B-2B^2) = 0`
(in-plane) and :math:`\\lambda^2 + B = 0` (out-of-plane).

References
----------
Szebehely, V., *Theory of Orbits*, 1967, sections 1.4 and 5.3.
Koon, Lo, Marsden & Ross, *Dynamical Systems, the Three-Body Problem and Space Mission
Design*, 2011, sections 2.3 and 2.6 (eqs. 2.6.3-2.6.5).
Farquhar, Muhonen & Richardson, "Mission design for a halo orbiter of the Earth",
J. Spacecraft and Rockets 14(3), 1977/1979.
Richardson, D. L., Celestial Mechanics 22, 241-253, 1980, eq. (2)-(4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal

import casadi as ca
import numpy as np
import numpy.typing as npt

from spaceflight.dynamics.base import ControlledDynamics, Named
from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.environment.cr3bp import (
    SUN_EARTH_MOON_DISTANCE,
    SUN_EARTH_MOON_MASS_PARAMETER,
    SUN_EARTH_MOON_MEAN_MOTION,
    LibrationPoint,
    jacobi_constant_expr,
    libration_point,
    pseudo_potential,
    pseudo_potential_function,
)

__all__ = [
    "STATE",
    "STM_STATE",
    "Cr3bpDynamics",
    "stm_names",
    "cr3bp_rhs_expr",
    "cr3bp_rhs_function",
    "cr3bp_rhs",
    "cr3bp_stm_rhs_function",
    "collinear_coefficient",
    "linear_collinear_matrix_expr",
    "linear_collinear_rhs_function",
    "linear_collinear_matrix",
    "linear_collinear_eigenvalues",
]

Expression = Any


def cr3bp_rhs_expr(state: Expression, mass_parameter: Expression) -> Expression:
    """Right-hand side of eq. (1): the state derivative in frame R (canonical units).

    Parameters
    ----------
    state : casadi SX/MX, shape (6,)
        ``[x, y, z, vx, vy, vz]`` from the barycentre, frame R, canonical units.
    mass_parameter : casadi SX/MX or float
        :math:`\\mu`, [-].

    Returns
    -------
    casadi expression, shape (6,)
        ``[vx, vy, vz, ax, ay, az]``, canonical units.

    References
    ----------
    Szebehely (1967), eq. (1.4-3); Koon et al. (2011), eq. (2.3.8).
    """
    r = state[0:3]
    v = state[3:6]
    grad = ca.gradient(pseudo_potential(r, mass_parameter), r)
    ax = grad[0] + 2.0 * v[1]
    ay = grad[1] - 2.0 * v[0]
    az = grad[2]
    return ca.vertcat(v, ax, ay, az)


@lru_cache(maxsize=1)
def cr3bp_rhs_function() -> ca.Function:
    """Cached ``casadi.Function`` ``(state[6], mu) -> state_dot[6]`` of eq. (1)."""
    s = ca.SX.sym("state", 6)
    mu = ca.SX.sym("mass_parameter")
    return ca.Function("cr3bp_rhs", [s, mu], [cr3bp_rhs_expr(s, mu)],
                       ["state", "mass_parameter"], ["state_dot"])


def cr3bp_rhs(state: npt.ArrayLike, mass_parameter: float) -> npt.NDArray[np.float64]:
    """Numeric eq. (1): ``state_dot`` (shape (6,)) of a canonical state in frame R."""
    return np.asarray(cr3bp_rhs_function()(np.asarray(state, float), mass_parameter)).ravel()


@lru_cache(maxsize=1)
def cr3bp_stm_rhs_function() -> ca.Function:
    """Cached ``casadi.Function`` ``(state_and_stm[42], mu) -> derivative[42]``, eq. (2).

    The extended state is ``[x(6), vec(Phi)(36)]`` with :math:`\\Phi` column-major; the
    Jacobian :math:`A = \\partial f/\\partial\\mathbf x` is CasADi's exact derivative of
    :func:`cr3bp_rhs_expr`.

    References
    ----------
    Koon et al. (2011), section 4.4 (state transition matrix); Howell, K. C.,
    Celestial Mechanics 32, 53-71, 1984, eq. (7).
    """
    ext = ca.SX.sym("state_and_stm", 42)
    mu = ca.SX.sym("mass_parameter")
    s = ext[0:6]
    phi = ca.reshape(ext[6:42], 6, 6)
    f = cr3bp_rhs_expr(s, mu)
    a = ca.jacobian(f, s)
    return ca.Function("cr3bp_stm_rhs", [ext, mu], [ca.vertcat(f, ca.vec(a @ phi))],
                       ["state_and_stm", "mass_parameter"], ["derivative"])


def collinear_coefficient(mass_parameter: float, point: LibrationPoint = "L1") -> float:
    """Coefficient :math:`B` (Richardson's :math:`c_2`) of a collinear point, eq. (3).

    Computed as :math:`-\\Omega_{zz}` at the point, from CasADi's exact Hessian of the
    pseudo-potential, which equals eq. (3).

    Parameters
    ----------
    mass_parameter : float
        :math:`\\mu`, [-], in (0, 0.5].
    point : {"L1", "L2", "L3"}
        The collinear point.

    Returns
    -------
    float
        :math:`B`, [-] (4.0610735 at Sun-(Earth+Moon) L1).

    References
    ----------
    Richardson (1980), eq. (3) with n = 2; Koon et al. (2011), eq. (2.6.4).
    """
    if point not in ("L1", "L2", "L3"):
        raise ValueError(f"point must be a collinear point 'L1', 'L2' or 'L3', got {point!r}")
    r = libration_point(mass_parameter, point)
    hess = np.asarray(pseudo_potential_function()(r, mass_parameter)[2])
    return float(-hess[2, 2])


def linear_collinear_matrix_expr(b_coefficient: Expression) -> Expression:
    """System matrix :math:`A(B)` of eq. (4), state ``[x, y, z, vx, vy, vz]`` from L.

    Parameters
    ----------
    b_coefficient : casadi SX/MX or float
        :math:`B`, [-].

    Returns
    -------
    casadi expression, shape (6, 6)

    References
    ----------
    Seed 002, eq. (1) (there in the order x, vx, y, vy, z, vz); Koon et al. (2011),
    eq. (2.6.5).
    """
    b = b_coefficient
    zero = ca.DM.zeros(3, 3)
    eye = ca.DM.eye(3)
    hess = ca.diag(ca.vertcat(2 * b + 1, 1 - b, -b))
    coriolis = ca.DM([[0, 2, 0], [-2, 0, 0], [0, 0, 0]])
    return ca.vertcat(ca.horzcat(zero, eye), ca.horzcat(hess, coriolis))


@lru_cache(maxsize=1)
def linear_collinear_rhs_function() -> ca.Function:
    """Cached ``casadi.Function`` ``(state[6], B) -> state_dot[6]`` of eq. (4)."""
    s = ca.SX.sym("state", 6)
    b = ca.SX.sym("b_coefficient")
    return ca.Function("cr3bp_linear_rhs", [s, b], [linear_collinear_matrix_expr(b) @ s],
                       ["state", "b_coefficient"], ["state_dot"])


def linear_collinear_matrix(b_coefficient: float) -> npt.NDArray[np.float64]:
    """Numeric :math:`A(B)` of eq. (4), shape (6, 6)."""
    return np.asarray(linear_collinear_matrix_expr(ca.DM(float(b_coefficient))), dtype=float)


def linear_collinear_eigenvalues(b_coefficient: float) -> npt.NDArray[np.complex128]:
    """Eigenvalues of eq. (4) in closed form: ``[+lam, -lam, +i w, -i w, +i nu, -i nu]``.

    .. math::

        \\lambda^2 = \\frac{B - 2 \\pm \\sqrt{9B^2 - 8B}}{2}, \\qquad
        \\nu = \\sqrt{B}

    from :math:`\\lambda^4 + (2-B)\\lambda^2 + (1+B-2B^2) = 0` (its discriminant
    :math:`(2-B)^2 - 4(1+B-2B^2) = 9B^2 - 8B`) and :math:`\\lambda^2 + B = 0`.

    Parameters
    ----------
    b_coefficient : float
        :math:`B`, [-], > 1 (true at every collinear point).

    Returns
    -------
    ndarray of complex, shape (6,)
        Real saddle pair, in-plane centre pair, out-of-plane centre pair, [1/time unit].

    References
    ----------
    Koon et al. (2011), eq. (2.6.7); Richardson (1980), eq. (6).
    """
    b = float(b_coefficient)
    if not b > 1.0:
        raise ValueError(f"b_coefficient must be > 1 (collinear point), got {b_coefficient!r}")
    root = math.sqrt(9.0 * b * b - 8.0 * b)
    saddle = math.sqrt((b - 2.0 + root) / 2.0)
    in_plane = math.sqrt(-(b - 2.0 - root) / 2.0)
    out_of_plane = math.sqrt(b)
    return np.array([saddle, -saddle, 1j * in_plane, -1j * in_plane,
                     1j * out_of_plane, -1j * out_of_plane], dtype=complex)


# ---------------------------------------------------------------- f(t, x, u, p) form
_AXES = ("x", "y", "z")
#: Position and velocity in frame R, canonical units (lengths in ``length_unit``,
#: velocities in ``length_unit / time_unit``).
STATE = Layout(
    [Variable(a, "1", 1.0) for a in _AXES] + [Variable("v" + a, "1", 0.01) for a in _AXES]
)


def stm_names() -> tuple[str, ...]:
    """Names ``phi_ij`` of the STM entries, column-major (``phi_11, phi_21, ..., phi_66``)."""
    return tuple(f"phi_{i}{j}" for j in range(1, 7) for i in range(1, 7))


#: :data:`STATE` followed by :math:`\\Phi` (eq. 2), column-major, identity at the start.
STM_STATE = STATE + Layout(Variable(n, "1") for n in stm_names())

_OUTPUT_UNITS = ("km", "km", "km", "mps", "mps", "mps")
Cr3bpModel = Literal["full", "stm", "linear"]


@dataclass(frozen=True, eq=False)
class Cr3bpDynamics(ControlledDynamics):
    """The CR3BP (eq. 1), with its STM (eq. 2), or its linearisation (eq. 4), as
    ``xdot = f(t, x, u, p)``.

    Time ``t`` is in seconds and the state in canonical units, so that

    .. math:: \\frac{d\\mathbf x}{dt} = \\frac{1}{T} f(\\mathbf x, \\mu)

    with :math:`T` the time unit. State layout: :data:`STATE` (``x, y, z, vx, vy, vz``,
    barycentric frame R; relative to the collinear point for ``model="linear"``), or
    :data:`STM_STATE` for ``model="stm"``. No controls. Parameters (by name):
    ``mass_parameter`` :math:`\\mu` [-] (``b_coefficient`` :math:`B` [-] for the linear
    model), ``time_unit`` [s], ``length_unit`` [m] and ``origin_x`` (canonical x of the
    origin of the output columns, the libration point); nominal values: the
    Sun-(Earth+Moon) system of Richardson (1980).

    Outputs: ``x_km, y_km, z_km, vx_mps, vy_mps, vz_mps`` (frame R, from ``origin_x``) and,
    except for the linear model, ``jacobi_constant`` (Szebehely 1967, eq. 1.4-6).

    Parameters
    ----------
    model : {"full", "stm", "linear"}
    """

    model: Cr3bpModel = "full"
    name: str = "cr3bp"

    def __post_init__(self) -> None:
        if self.model not in ("full", "stm", "linear"):
            raise ValueError(f"model must be 'full', 'stm' or 'linear', got {self.model!r}")

    @property
    def state(self) -> Layout:
        """:data:`STATE`, or :data:`STM_STATE` for the STM model."""
        return STM_STATE if self.model == "stm" else STATE

    @property
    def control(self) -> Layout:
        """No controls (ballistic motion)."""
        return Layout()

    @property
    def parameters(self) -> Layout:
        """``mass_parameter`` (or ``b_coefficient``), ``time_unit``, ``length_unit``,
        ``origin_x``."""
        if self.model == "linear":
            first = Variable("b_coefficient", "1", 4.0, 1.0, math.inf,
                             collinear_coefficient(SUN_EARTH_MOON_MASS_PARAMETER, "L1"))
        else:
            first = Variable("mass_parameter", "1", 1e-2, 0.0, 0.5,
                             SUN_EARTH_MOON_MASS_PARAMETER)
        return Layout([
            first,
            Variable("time_unit", "s", 1e6, 0.0, math.inf, 1.0 / SUN_EARTH_MOON_MEAN_MOTION),
            Variable("length_unit", "m", 1e11, 0.0, math.inf, SUN_EARTH_MOON_DISTANCE),
            Variable("origin_x", "1", 1.0, -math.inf, math.inf, 0.0),
        ])

    def signals(self, t: Any, x: Named, p: Named) -> Named:
        """The state components by name, the time and (not linear) the Jacobi constant."""
        out = dict(x) | {"time": t}
        if self.model != "linear":
            state = ca.vertcat(*[x[n] for n in STATE.names])
            out["jacobi_constant"] = jacobi_constant_expr(state, p["mass_parameter"])
        return out

    def derivative(self, signals: Named, u: Named, p: Named) -> tuple[Named, Named]:
        """Eq. (1), (1)-(2) or (4) divided by the time unit; the output columns."""
        state = ca.vertcat(*[signals[n] for n in STATE.names])
        if self.model == "linear":
            f = linear_collinear_matrix_expr(p["b_coefficient"]) @ state
        else:
            f = cr3bp_rhs_expr(state, p["mass_parameter"])
        xdot = {n: f[i] / p["time_unit"] for i, n in enumerate(STATE.names)}
        if self.model == "stm":
            phi = ca.reshape(ca.vertcat(*[signals[n] for n in stm_names()]), 6, 6)
            dphi = ca.vec(ca.jacobian(f, state) @ phi) / p["time_unit"]
            xdot |= {n: dphi[k] for k, n in enumerate(stm_names())}
        scale = {"km": p["length_unit"] / 1e3, "mps": p["length_unit"] / p["time_unit"]}
        origin = {"x": p["origin_x"]}
        outputs = {
            f"{n}_{unit}": (signals[n] - origin.get(n, 0.0)) * scale[unit]
            for n, unit in zip(STATE.names, _OUTPUT_UNITS, strict=True)
        }
        if self.model != "linear":
            outputs["jacobi_constant"] = signals["jacobi_constant"]
        return xdot, outputs
