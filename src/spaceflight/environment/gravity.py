"""Gravity of an axially symmetric Earth: point mass plus zonal harmonics J2, J3, J4.

One implementation, written with CasADi operations, serves every use:

* ``GravityField.potential``, ``.spherical_components`` and ``.acceleration`` build
  expressions from ``casadi.SX``/``MX`` symbols (or evaluate directly on floats);
* ``spherical_function(field)`` and ``cartesian_function(field)`` return cached
  ``casadi.Function`` objects of those expressions (for the simulator, the optimiser and
  ``Function.map`` batches);
* ``GravityField.evaluate_spherical`` and ``.evaluate_cartesian`` are numeric wrappers
  that call the cached Functions and return NumPy arrays.

The potential (Vallado 2013, eq. 8-20; Montenbruck & Gill 2000, eq. 3.9 with only the
zonal terms) is

.. math::

    U(r, \\delta) = \\frac{\\mu}{r}\\left[1 - \\sum_{n=2}^{4} J_n
        \\left(\\frac{R_e}{r}\\right)^n P_n(\\sin\\delta)\\right]

with geocentric latitude (declination) :math:`\\delta` and the Legendre polynomials
:math:`P_2 = (3s^2-1)/2`, :math:`P_3 = (5s^3-3s)/2`, :math:`P_4 = (35s^4-30s^2+3)/8`.
The acceleration is its gradient, :math:`\\mathbf g = \\nabla U` (re-entry study, seed 001,
eq. 2). There is no longitude dependence, so the east component is zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import casadi as ca
import numpy as np
import numpy.typing as npt

__all__ = [
    "GravityField",
    "EARTH_EGM96_J2_J4",
    "EARTH_REENTRY_TABLE1",
    "EARTH_WGS84_J2",
    "spherical_function",
    "cartesian_function",
    "potential_function",
]

Expression = Any  # casadi.SX, casadi.MX, casadi.DM or float


def _legendre(s: Expression) -> tuple[tuple[Expression, ...], tuple[Expression, ...]]:
    """Legendre polynomials P2..P4 of ``s`` and their derivatives dPn/ds.

    References
    ----------
    Abramowitz & Stegun (1964), Table 22.9.
    """
    s2 = s * s
    p = (
        0.5 * (3.0 * s2 - 1.0),
        0.5 * (5.0 * s2 - 3.0) * s,
        (35.0 * s2 * s2 - 30.0 * s2 + 3.0) / 8.0,
    )
    dp = (3.0 * s, 0.5 * (15.0 * s2 - 3.0), 0.5 * (35.0 * s2 - 15.0) * s)
    return p, dp


@dataclass(frozen=True)
class GravityField:
    """Zonal gravity field (point mass + J2, J3, J4) of an axially symmetric body.

    Parameters
    ----------
    mu : float
        Gravitational parameter :math:`GM`, [m^3/s^2], > 0.
    equatorial_radius : float
        Reference radius :math:`R_e` of the harmonic expansion, [m], > 0.
    j2, j3, j4 : float
        Unnormalised zonal coefficients :math:`J_n = -C_{n0}`, [-]. Zero by default
        (point mass).

    References
    ----------
    Vallado, D. A., *Fundamentals of Astrodynamics and Applications*, 4th ed., 2013,
    sec. 8.6.1 (eq. 8-20 potential, eq. 8-21 J2 acceleration).
    Montenbruck, O. & Gill, E., *Satellite Orbits*, Springer 2000, sec. 3.2.
    """

    mu: float
    equatorial_radius: float
    j2: float = 0.0
    j3: float = 0.0
    j4: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mu", "equatorial_radius"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
                raise ValueError(f"GravityField.{name} must be a finite number > 0, got {value!r}")
        for name in ("j2", "j3", "j4"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value)):
                raise ValueError(f"GravityField.{name} must be a finite number, got {value!r}")

    # ------------------------------------------------------------------ expressions
    def _coefficients(self) -> tuple[float, float, float]:
        return (self.j2, self.j3, self.j4)

    def potential(self, radius: Expression, geocentric_latitude: Expression) -> Expression:
        """Gravitational potential (positive convention, :math:`\\mathbf g = \\nabla U`).

        Parameters
        ----------
        radius : casadi.SX | casadi.MX | float
            Distance from the body's centre, [m].
        geocentric_latitude : casadi.SX | casadi.MX | float
            Geocentric latitude (declination) :math:`\\delta`, [rad].

        Returns
        -------
        casadi.SX | casadi.MX | float
            :math:`U`, [m^2/s^2].

        .. math::

            U = \\frac{\\mu}{r}\\Big[1 - \\sum_{n=2}^{4} J_n (R_e/r)^n P_n(\\sin\\delta)\\Big]

        References
        ----------
        Vallado (2013), eq. 8-20 (zonal terms only).
        """
        s = ca.sin(geocentric_latitude)
        p, _ = _legendre(s)
        ratio = self.equatorial_radius / radius
        series = 0.0
        for n, (jn, pn) in enumerate(zip(self._coefficients(), p, strict=True), start=2):
            if jn != 0.0:
                series = series + jn * ratio**n * pn
        return self.mu / radius * (1.0 - series)

    def _partials(self, radius: Expression, s: Expression) -> tuple[Expression, Expression]:
        """Return (dU/dr, dU/ds) with s = sin(geocentric latitude)."""
        p, dp = _legendre(s)
        ratio = self.equatorial_radius / radius
        radial_series = 0.0
        latitude_series = 0.0
        for n, (jn, pn, dpn) in enumerate(zip(self._coefficients(), p, dp, strict=True), start=2):
            if jn != 0.0:
                radial_series = radial_series + (n + 1) * jn * ratio**n * pn
                latitude_series = latitude_series + jn * ratio**n * dpn
        d_u_d_r = -self.mu / radius**2 * (1.0 - radial_series)
        d_u_d_s = -self.mu / radius * latitude_series
        return d_u_d_r, d_u_d_s

    def spherical_components(
        self, radius: Expression, geocentric_latitude: Expression
    ) -> tuple[Expression, Expression]:
        """Gravitational acceleration in local spherical components (radial, north).

        Parameters
        ----------
        radius : casadi.SX | casadi.MX | float
            Distance from the body's centre, [m].
        geocentric_latitude : casadi.SX | casadi.MX | float
            Geocentric latitude (declination) :math:`\\delta`, [rad].

        Returns
        -------
        g_radial : casadi.SX | casadi.MX | float
            :math:`g_r = \\partial U/\\partial r`, positive outwards (negative for an
            attracting body), [m/s^2].
        g_north : casadi.SX | casadi.MX | float
            :math:`g_\\delta = (1/r)\\,\\partial U/\\partial\\delta`, positive towards
            increasing latitude (north), [m/s^2]. The east component is zero.

        .. math::

            g_r = -\\frac{\\mu}{r^2}\\Big[1 - \\sum_n (n+1) J_n (R_e/r)^n P_n(\\sin\\delta)\\Big],
            \\qquad
            g_\\delta = -\\frac{\\mu}{r^2}\\cos\\delta \\sum_n J_n (R_e/r)^n P_n'(\\sin\\delta)

        For J2 alone: :math:`g_r = -\\mu/r^2[1 - \\tfrac32 J_2 (R_e/r)^2(3\\sin^2\\delta-1)]`,
        :math:`g_\\delta = -3\\mu/r^2 J_2 (R_e/r)^2 \\sin\\delta\\cos\\delta`.

        References
        ----------
        Re-entry study (seed 001), eq. 2 (gradient of U in the local frame), derived here
        from Vallado (2013), eq. 8-20; Tewari, *Atmospheric and Space Flight Dynamics*,
        2007, eq. 3.83 (J2 components).
        """
        d_u_d_r, d_u_d_s = self._partials(radius, ca.sin(geocentric_latitude))
        cos_lat = ca.cos(geocentric_latitude)
        # dU/d(delta) = dU/ds * cos(delta)
        return d_u_d_r, d_u_d_s * cos_lat / radius

    def acceleration(self, position: Expression) -> Expression:
        """Gravitational acceleration vector in Cartesian components.

        Parameters
        ----------
        position : casadi.SX | casadi.MX | casadi.DM | array-like, shape (3,)
            Position ``r`` from the body's centre in a frame whose z axis is the body's
            symmetry (rotation) axis: Earth-fixed ``r_E`` or inertial ``r_I``, [m].

        Returns
        -------
        casadi.SX | casadi.MX | casadi.DM, shape (3, 1)
            Acceleration in the same frame as ``position``, [m/s^2].

        .. math::

            \\mathbf a = \\nabla U = \\frac{\\partial U}{\\partial r}\\frac{\\mathbf r}{r}
              + \\frac{\\partial U}{\\partial s}\\Big(\\frac{\\hat{\\mathbf z}}{r}
              - \\frac{z\\,\\mathbf r}{r^3}\\Big), \\qquad s = z/r

        which for J2 alone reduces to Vallado (2013) eq. 8-21 (and the corrected form of
        eq. 2 of the launcher study, seed 004). Regular at the poles.

        References
        ----------
        Vallado (2013), eqs. 8-20, 8-21; Montenbruck & Gill (2000), sec. 3.2.
        """
        if not isinstance(position, ca.SX | ca.MX | ca.DM):
            position = ca.DM(np.asarray(position, dtype=float).reshape(3))
        x, y, z = position[0], position[1], position[2]
        radius = ca.sqrt(x * x + y * y + z * z)
        s = z / radius
        d_u_d_r, d_u_d_s = self._partials(radius, s)
        radial = d_u_d_r / radius - d_u_d_s * z / radius**3
        return ca.vertcat(radial * x, radial * y, radial * z + d_u_d_s / radius)

    # ------------------------------------------------------------------ numeric wrappers
    def evaluate_spherical(
        self, radius: npt.ArrayLike, geocentric_latitude: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Numeric (g_radial, g_north) [m/s^2] for radius [m] and geocentric latitude [rad].

        Calls :func:`spherical_function`; inputs broadcast against each other.
        """
        r, lat = np.broadcast_arrays(
            np.asarray(radius, float), np.asarray(geocentric_latitude, float)
        )
        if np.any(~np.isfinite(r)) or np.any(r <= 0.0):
            raise ValueError(f"radius must be finite and > 0 m, got {radius!r}")
        out = spherical_function(self).map(r.size)(r.reshape(1, -1), lat.reshape(1, -1))
        return (np.asarray(out[0]).reshape(r.shape), np.asarray(out[1]).reshape(r.shape))

    def evaluate_cartesian(self, position: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Numeric acceleration [m/s^2], shape (..., 3), for positions [m] of shape (..., 3)."""
        r = np.asarray(position, dtype=float)
        if r.shape[-1:] != (3,):
            raise ValueError(f"position must have shape (..., 3), got shape {r.shape}")
        flat = r.reshape(-1, 3)
        norms = np.linalg.norm(flat, axis=1)
        if np.any(~np.isfinite(norms)) or np.any(norms <= 0.0):
            raise ValueError("position must be finite and not at the centre of the body")
        out = cartesian_function(self).map(flat.shape[0])(flat.T)
        return np.asarray(out).T.reshape(r.shape)


@lru_cache(maxsize=32)
def spherical_function(field: GravityField) -> ca.Function:
    """Cached ``casadi.Function`` ``gravity_spherical(radius, geocentric_latitude) ->
    (g_radial, g_north)``; units as in :meth:`GravityField.spherical_components`."""
    radius = ca.SX.sym("radius")
    latitude = ca.SX.sym("geocentric_latitude")
    g_r, g_n = field.spherical_components(radius, latitude)
    return ca.Function(
        "gravity_spherical",
        [radius, latitude],
        [g_r, g_n],
        ["radius", "geocentric_latitude"],
        ["g_radial", "g_north"],
    )


@lru_cache(maxsize=32)
def cartesian_function(field: GravityField) -> ca.Function:
    """Cached ``casadi.Function`` ``gravity_cartesian(position[3]) -> acceleration[3]``;
    units and frames as in :meth:`GravityField.acceleration`."""
    position = ca.SX.sym("position", 3)
    return ca.Function(
        "gravity_cartesian",
        [position],
        [field.acceleration(position)],
        ["position"],
        ["acceleration"],
    )


@lru_cache(maxsize=32)
def potential_function(field: GravityField) -> ca.Function:
    """Cached ``casadi.Function`` ``gravity_potential(radius, geocentric_latitude) -> U``."""
    radius = ca.SX.sym("radius")
    latitude = ca.SX.sym("geocentric_latitude")
    return ca.Function(
        "gravity_potential",
        [radius, latitude],
        [field.potential(radius, latitude)],
        ["radius", "geocentric_latitude"],
        ["potential"],
    )


#: Central body of the re-entry study (seed 001, Table 1): mu = 398602 km^3/s^2,
#: equatorial radius 6378.135 km, J2 = 0.0010827.
EARTH_REENTRY_TABLE1 = GravityField(mu=398602.0e9, equatorial_radius=6378135.0, j2=0.0010827)

#: WGS-84 / EGM96 mu and a with J2 only, as in the launcher study (seed 004, eq. 1):
#: GM = 3.986004418e14 m^3/s^2, a = 6378137 m, J2 = 1.0826267e-3.
EARTH_WGS84_J2 = GravityField(mu=3.986004418e14, equatorial_radius=6378137.0, j2=1.0826267e-3)

#: EGM96 unnormalised zonal coefficients J2..J4 (J_n = -sqrt(2n+1) * Cbar_n0; Lemoine et
#: al. 1998, NASA/TP-1998-206861; Vallado 2013, Table D-1) with the WGS-84 mu and a.
EARTH_EGM96_J2_J4 = GravityField(
    mu=3.986004418e14,
    equatorial_radius=6378137.0,
    j2=1.08262668355e-3,
    j3=-2.53265648533e-6,
    j4=-1.61962159137e-6,
)
