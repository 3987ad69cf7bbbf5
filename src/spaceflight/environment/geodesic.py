"""Distance and azimuth between two points on a spheroid: Vincenty's inverse method.

.. math::

    \\tan U = (1 - f)\\tan\\phi, \\qquad \\lambda \\leftarrow L + (1 - C) f \\sin\\alpha
    [\\sigma + C\\sin\\sigma(\\cos 2\\sigma_m + C\\cos\\sigma(-1 + 2\\cos^2 2\\sigma_m))]

iterated to convergence, then :math:`s = bA(\\sigma - \\Delta\\sigma)` and the forward
azimuth :math:`\\alpha_1 = \\operatorname{atan2}(\\cos U_2\\sin\\lambda,
\\cos U_1\\sin U_2 - \\sin U_1\\cos U_2\\cos\\lambda)` (Vincenty 1975, eqs. 13-19 and the
inverse procedure). Accurate to well under a millimetre on the Earth; it may fail to
converge for nearly antipodal points, which is reported as an error.

References
----------
Vincenty, T., "Direct and inverse solutions of geodesics on the ellipsoid with
application of nested equations", Survey Review 23 (176), 1975, 88-93.
"""

from __future__ import annotations

import math

from spaceflight.environment.shapes import Spheroid

__all__ = ["inverse_geodesic", "geodetic_from_geocentric_latitude"]


def geodetic_from_geocentric_latitude(shape: Spheroid, geocentric_latitude: float) -> float:
    """Geodetic latitude of a point on the surface from its geocentric latitude, [rad].

    .. math:: \\tan\\phi = \\tan\\delta / (1 - f)^2 \\quad (b^2/a^2 = (1 - f)^2)

    exact for a point on the spheroid's surface (Torge & Mueller, *Geodesy*, 4th ed.,
    2012, eq. 4.11).
    """
    ratio = (shape.polar_radius / shape.equatorial_radius) ** 2
    return math.atan2(math.sin(geocentric_latitude), ratio * math.cos(geocentric_latitude))


def inverse_geodesic(
    shape: Spheroid, lat1: float, lon1: float, lat2: float, lon2: float, tol: float = 1e-12
) -> tuple[float, float]:
    """Geodesic distance [m] and forward azimuth [rad, from north, east positive].

    Parameters
    ----------
    shape : Spheroid
        Equatorial and polar radii, [m].
    lat1, lon1, lat2, lon2 : float
        Geodetic latitudes and longitudes of the two points, [rad].
    tol : float
        Convergence tolerance on the auxiliary longitude, [rad].

    Returns
    -------
    distance : float
        [m].
    azimuth : float
        Forward azimuth at point 1, in [0, 2 pi), [rad].

    Raises
    ------
    ValueError
        When the iteration does not converge (nearly antipodal points).
    """
    a, b = shape.equatorial_radius, shape.polar_radius
    f = (a - b) / a
    big_l = lon2 - lon1
    u1 = math.atan((1 - f) * math.tan(lat1))
    u2 = math.atan((1 - f) * math.tan(lat2))
    su1, cu1, su2, cu2 = math.sin(u1), math.cos(u1), math.sin(u2), math.cos(u2)
    lam = big_l
    for _ in range(200):
        sl, cl = math.sin(lam), math.cos(lam)
        sin_sigma = math.hypot(cu2 * sl, cu1 * su2 - su1 * cu2 * cl)
        if sin_sigma == 0.0:
            return 0.0, 0.0
        cos_sigma = su1 * su2 + cu1 * cu2 * cl
        sigma = math.atan2(sin_sigma, cos_sigma)
        sin_alpha = cu1 * cu2 * sl / sin_sigma
        cos2_alpha = 1.0 - sin_alpha**2
        cos_2sm = cos_sigma - 2 * su1 * su2 / cos2_alpha if cos2_alpha != 0.0 else 0.0
        c = f / 16 * cos2_alpha * (4 + f * (4 - 3 * cos2_alpha))
        previous = lam
        lam = big_l + (1 - c) * f * sin_alpha * (
            sigma + c * sin_sigma * (cos_2sm + c * cos_sigma * (-1 + 2 * cos_2sm**2))
        )
        if abs(lam - previous) < tol:
            break
    else:
        raise ValueError("Vincenty inverse: no convergence (nearly antipodal points)")
    u_sq = cos2_alpha * (a * a - b * b) / (b * b)
    big_a = 1 + u_sq / 16384 * (4096 + u_sq * (-768 + u_sq * (320 - 175 * u_sq)))
    big_b = u_sq / 1024 * (256 + u_sq * (-128 + u_sq * (74 - 47 * u_sq)))
    delta_sigma = (
        big_b
        * sin_sigma
        * (
            cos_2sm
            + big_b
            / 4
            * (
                cos_sigma * (-1 + 2 * cos_2sm**2)
                - big_b / 6 * cos_2sm * (-3 + 4 * sin_sigma**2) * (-3 + 4 * cos_2sm**2)
            )
        )
    )
    distance = b * big_a * (sigma - delta_sigma)
    azimuth = math.atan2(cu2 * math.sin(lam), cu1 * su2 - su1 * cu2 * math.cos(lam))
    return distance, azimuth % (2 * math.pi)
