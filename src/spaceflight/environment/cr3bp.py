"""The circular restricted three-body system: canonical units, libration points, Jacobi.

Conventions (Szebehely 1967, ch. 1; Koon, Lo, Marsden & Ross 2011, ch. 2)
-----------------------------------------------------------------------
The rotating frame ``R`` has its origin at the barycentre, x from the larger primary
(mass :math:`1-\\mu`, at :math:`x=-\\mu`) towards the smaller one (mass :math:`\\mu`, at
:math:`x=1-\\mu`), z along the orbital angular momentum of the primaries and y completing
the right-handed set. Canonical units: the mass unit is :math:`m_1+m_2`, the length unit
the primaries' distance :math:`a`, the time unit :math:`1/n` with the mean motion
:math:`n = \\sqrt{G(m_1+m_2)/a^3}` (so the frame turns at 1 rad per time unit and the
primaries' period is :math:`2\\pi`).

The default system is Sun-(Earth+Moon) with Richardson's (1980) constants:
:math:`\\mu = 3.040357143\\times10^{-6}`, :math:`a = 1.495978714\\times10^{8}` km and
:math:`n = 1.990986606\\times10^{-7}` rad/s.

The pseudo-potential (here written with the centrifugal term, no constant)

.. math::

    \\Omega(x, y, z) = \\tfrac12 (x^2 + y^2) + \\frac{1-\\mu}{r_1} + \\frac{\\mu}{r_2},
    \\quad r_1 = |\\mathbf r - (-\\mu, 0, 0)|, \\; r_2 = |\\mathbf r - (1-\\mu, 0, 0)|

is written once, as a CasADi expression. The equations of motion
(:mod:`spaceflight.dynamics.cr3bp`) are its gradient, the Jacobi constant is
:math:`C = 2\\Omega - v^2` and the libration points are the zeros of its gradient.

References
----------
Szebehely, V., *Theory of Orbits*, Academic Press, 1967, sections 1.4, 4.2-4.5.
Richardson, D. L., "Analytic construction of periodic orbits about the collinear points",
Celestial Mechanics 22, 241-253, 1980 (Sun-Earth+Moon constants).
Koon, W. S., Lo, M. W., Marsden, J. E., Ross, S. D., *Dynamical Systems, the Three-Body
Problem and Space Mission Design*, 2011, sections 2.3-2.5.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal

import casadi as ca
import numpy as np
import numpy.typing as npt
from scipy.optimize import brentq

__all__ = [
    "Cr3bpSystem",
    "LibrationPoint",
    "SUN_EARTH_MOON_MASS_PARAMETER",
    "SUN_EARTH_MOON_DISTANCE",
    "SUN_EARTH_MOON_MEAN_MOTION",
    "sun_earth_moon_system",
    "system_from_gm",
    "pseudo_potential",
    "pseudo_potential_function",
    "jacobi_constant",
    "jacobi_constant_expr",
    "jacobi_constant_function",
    "libration_point",
    "libration_points",
]

Expression = Any  # casadi.SX, casadi.MX or casadi.DM
LibrationPoint = Literal["L1", "L2", "L3", "L4", "L5"]

#: Sun-(Earth+Moon) mass parameter used by Richardson (1980) and by Gomez, Jorba,
#: Masdemont & Simo (2001); the package default.
SUN_EARTH_MOON_MASS_PARAMETER = 3.040357143e-6
#: Richardson (1980) Sun-Earth distance, [m].
SUN_EARTH_MOON_DISTANCE = 1.495978714e11
#: Richardson (1980) mean motion of the Sun-(Earth+Moon) system, [rad/s].
SUN_EARTH_MOON_MEAN_MOTION = 1.990986606e-7


@dataclass(frozen=True)
class Cr3bpSystem:
    """Two primaries in circular orbit and the canonical units they define.

    Parameters
    ----------
    mass_parameter : float
        :math:`\\mu = m_2/(m_1+m_2)`, [-], in (0, 0.5].
    length_unit : float
        Distance between the primaries :math:`a`, [m], > 0.
    time_unit : float
        :math:`1/n`, the inverse mean motion of the primaries, [s], > 0.
    name : str
        Label, for example ``"Sun-(Earth+Moon)"``.
    """

    mass_parameter: float
    length_unit: float
    time_unit: float
    name: str = "custom"

    def __post_init__(self) -> None:
        if not (0.0 < self.mass_parameter <= 0.5):
            raise ValueError(
                f"mass_parameter must be in (0, 0.5], got {self.mass_parameter!r}"
            )
        if not (self.length_unit > 0.0 and math.isfinite(self.length_unit)):
            raise ValueError(
                f"length_unit must be a positive length in m, got {self.length_unit!r}")
        if not (self.time_unit > 0.0 and math.isfinite(self.time_unit)):
            raise ValueError(f"time_unit must be a positive time in s, got {self.time_unit!r}")

    @property
    def velocity_unit(self) -> float:
        """Canonical velocity unit :math:`a n`, [m/s]."""
        return self.length_unit / self.time_unit

    @property
    def mean_motion(self) -> float:
        """Angular rate of the rotating frame :math:`n`, [rad/s]."""
        return 1.0 / self.time_unit

    def state_to_canonical(self, state_si: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Convert ``[x, y, z, vx, vy, vz]`` (frame R, [m], [m/s]) to canonical units."""
        s = np.asarray(state_si, dtype=float)
        scale = np.array([self.length_unit] * 3 + [self.velocity_unit] * 3)
        return s / scale

    def state_to_si(self, state: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Convert a canonical ``[x, y, z, vx, vy, vz]`` (frame R) to [m] and [m/s]."""
        s = np.asarray(state, dtype=float)
        scale = np.array([self.length_unit] * 3 + [self.velocity_unit] * 3)
        return s * scale


def system_from_gm(
    gm_primary: float, gm_secondary: float, distance: float, name: str = "custom"
) -> Cr3bpSystem:
    """Canonical system of two primaries given their gravitational parameters.

    .. math::

        \\mu = \\frac{GM_2}{GM_1 + GM_2}, \\qquad
        t^* = \\sqrt{\\frac{a^3}{GM_1 + GM_2}}

    Parameters
    ----------
    gm_primary, gm_secondary : float
        Gravitational parameters of the larger and smaller primary, [m^3/s^2], > 0,
        with ``gm_secondary <= gm_primary``.
    distance : float
        Distance between the primaries (circular orbit radius), [m], > 0.
    name : str
        Label.

    Returns
    -------
    Cr3bpSystem

    References
    ----------
    Szebehely (1967), section 1.4; Koon et al. (2011), section 2.3.
    """
    if not gm_primary > 0.0:
        raise ValueError(f"gm_primary must be > 0 m^3/s^2, got {gm_primary!r}")
    if not gm_secondary > 0.0:
        raise ValueError(f"gm_secondary must be > 0 m^3/s^2, got {gm_secondary!r}")
    if gm_secondary > gm_primary:
        raise ValueError(
            f"gm_secondary ({gm_secondary!r}) must not exceed gm_primary ({gm_primary!r})"
        )
    if not distance > 0.0:
        raise ValueError(f"distance must be > 0 m, got {distance!r}")
    total = gm_primary + gm_secondary
    return Cr3bpSystem(
        mass_parameter=gm_secondary / total,
        length_unit=distance,
        time_unit=math.sqrt(distance**3 / total),
        name=name,
    )


def sun_earth_moon_system() -> Cr3bpSystem:
    """The default Sun-(Earth+Moon) system with Richardson's (1980) constants.

    :math:`\\mu = 3.040357143\\times10^{-6}`, :math:`a = 1.495978714\\times10^{11}` m,
    :math:`1/n = 1/(1.990986606\\times10^{-7}\\ \\mathrm{rad/s}) = 5.0226\\times10^{6}` s.

    References
    ----------
    Richardson, D. L., Celestial Mechanics 22, 241-253, 1980, section 4.
    """
    return Cr3bpSystem(
        mass_parameter=SUN_EARTH_MOON_MASS_PARAMETER,
        length_unit=SUN_EARTH_MOON_DISTANCE,
        time_unit=1.0 / SUN_EARTH_MOON_MEAN_MOTION,
        name="Sun-(Earth+Moon)",
    )


def pseudo_potential(position: Expression, mass_parameter: Expression) -> Expression:
    """Pseudo-potential :math:`\\Omega` of the rotating frame (canonical units).

    .. math::

        \\Omega = \\tfrac12 (x^2+y^2) + \\frac{1-\\mu}{r_1} + \\frac{\\mu}{r_2}

    Parameters
    ----------
    position : casadi SX/MX, shape (3,)
        Position in frame R from the barycentre, canonical length units.
    mass_parameter : casadi SX/MX or float
        :math:`\\mu`, [-].

    Returns
    -------
    casadi expression
        :math:`\\Omega`, canonical units (length^2/time^2).

    References
    ----------
    Szebehely (1967), eq. (1.4-1); Koon et al. (2011), eq. (2.3.9).
    """
    x, y, z = position[0], position[1], position[2]
    mu = mass_parameter
    r1 = ca.sqrt((x + mu) ** 2 + y**2 + z**2)
    r2 = ca.sqrt((x - 1 + mu) ** 2 + y**2 + z**2)
    return 0.5 * (x**2 + y**2) + (1 - mu) / r1 + mu / r2


@lru_cache(maxsize=1)
def pseudo_potential_function() -> ca.Function:
    """Cached ``casadi.Function`` ``(position[3], mu) -> (Omega, grad Omega[3], hess[3x3])``."""
    r = ca.SX.sym("position", 3)
    mu = ca.SX.sym("mass_parameter")
    omega = pseudo_potential(r, mu)
    hess, grad = ca.hessian(omega, r)
    return ca.Function(
        "cr3bp_pseudo_potential", [r, mu], [omega, grad, hess],
        ["position", "mass_parameter"], ["potential", "gradient", "hessian"],
    )


def jacobi_constant_expr(state: Expression, mass_parameter: Expression) -> Expression:
    """Jacobi constant :math:`C = 2\\Omega - (\\dot x^2+\\dot y^2+\\dot z^2)` (expression).

    Parameters
    ----------
    state : casadi SX/MX, shape (6,)
        ``[x, y, z, vx, vy, vz]`` in frame R, canonical units.
    mass_parameter : casadi SX/MX or float
        :math:`\\mu`, [-].

    References
    ----------
    Szebehely (1967), eq. (1.4-6); Koon et al. (2011), eq. (2.3.13).
    """
    v = state[3:6]
    return 2.0 * pseudo_potential(state[0:3], mass_parameter) - ca.dot(v, v)


@lru_cache(maxsize=1)
def jacobi_constant_function() -> ca.Function:
    """Cached ``casadi.Function`` ``(state[6], mu) -> C``."""
    s = ca.SX.sym("state", 6)
    mu = ca.SX.sym("mass_parameter")
    return ca.Function(
        "cr3bp_jacobi_constant", [s, mu], [jacobi_constant_expr(s, mu)],
        ["state", "mass_parameter"], ["jacobi_constant"],
    )


def jacobi_constant(state: npt.ArrayLike, mass_parameter: float) -> float | npt.NDArray[np.float64]:
    """Numeric Jacobi constant of one state (shape (6,)) or many (shape (N, 6)).

    Parameters
    ----------
    state : array_like
        ``[x, y, z, vx, vy, vz]`` in frame R, canonical units; shape (6,) or (N, 6).
    mass_parameter : float
        :math:`\\mu`, [-].

    Returns
    -------
    float or ndarray
        :math:`C`, canonical units (length^2/time^2).
    """
    s = np.asarray(state, dtype=float)
    f = jacobi_constant_function()
    if s.ndim == 1:
        return float(f(s, mass_parameter))
    out = f.map(s.shape[0])(s.T, mass_parameter)
    return np.asarray(out).ravel()


def _axis_gradient(x: float, mass_parameter: float) -> float:
    grad = pseudo_potential_function()(ca.DM([x, 0.0, 0.0]), mass_parameter)[1]
    return float(grad[0])


def libration_point(mass_parameter: float, point: LibrationPoint) -> npt.NDArray[np.float64]:
    """Position of a libration point in frame R (canonical units), found by root finding.

    Collinear points: the unique zero of :math:`\\partial\\Omega/\\partial x` on the x-axis
    in each interval :math:`(-\\infty,-\\mu)`, :math:`(-\\mu,1-\\mu)`,
    :math:`(1-\\mu,\\infty)`, found by Brent's method (the derivative is monotonic there
    because :math:`\\Omega_{xx} = 1 + 2(1-\\mu)/r_1^3 + 2\\mu/r_2^3 > 0`).
    Triangular points: Newton's method on :math:`\\nabla\\Omega = 0` from the
    equilateral configuration.

    Parameters
    ----------
    mass_parameter : float
        :math:`\\mu`, [-], in (0, 0.5].
    point : {"L1", "L2", "L3", "L4", "L5"}
        L1 between the primaries, L2 beyond the smaller one, L3 beyond the larger one,
        L4 leading (y > 0), L5 trailing.

    Returns
    -------
    ndarray, shape (3,)
        Position from the barycentre, canonical length units.

    References
    ----------
    Szebehely (1967), sections 4.2-4.5.
    """
    mu = float(mass_parameter)
    if not (0.0 < mu <= 0.5):
        raise ValueError(f"mass_parameter must be in (0, 0.5], got {mass_parameter!r}")
    if point in ("L1", "L2", "L3"):
        gap = 1e-9 * min(mu, 1.0 - mu) ** (1.0 / 3.0)
        brackets = {
            "L1": (-mu + gap, 1.0 - mu - gap),
            "L2": (1.0 - mu + gap, 2.5),
            "L3": (-2.5, -mu - gap),
        }
        lo, hi = brackets[point]
        x = brentq(_axis_gradient, lo, hi, args=(mu,), xtol=1e-16, rtol=1e-15, maxiter=500)
        return np.array([x, 0.0, 0.0])
    if point in ("L4", "L5"):
        sign = 1.0 if point == "L4" else -1.0
        xy = ca.SX.sym("xy", 2)
        grad = pseudo_potential_function()(ca.vertcat(xy, 0.0), mu)[1][0:2]
        solver = ca.rootfinder("triangular_point", "newton", ca.Function("g", [xy], [grad]),
                               {"abstol": 1e-15})
        guess = [0.5 - mu, sign * math.sqrt(3.0) / 2.0]
        sol = np.asarray(solver(guess)).ravel()
        return np.array([sol[0], sol[1], 0.0])
    raise ValueError(f"point must be one of 'L1'..'L5', got {point!r}")


def libration_points(mass_parameter: float) -> dict[str, npt.NDArray[np.float64]]:
    """All five libration points ``{"L1": r, ..., "L5": r}`` (frame R, canonical units)."""
    names: tuple[LibrationPoint, ...] = ("L1", "L2", "L3", "L4", "L5")
    return {name: libration_point(mass_parameter, name) for name in names}
