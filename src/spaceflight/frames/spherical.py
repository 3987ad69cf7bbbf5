"""Earth-relative spherical state <-> Earth-fixed Cartesian state.

The spherical state is (radius, longitude, geocentric latitude, Earth-relative speed,
flight-path angle, heading): the flight-path angle is the elevation of the
Earth-relative velocity above the local horizontal plane (positive up) and the heading
its azimuth from north, positive towards east, both in the geocentric NED frame
(:func:`spaceflight.frames.earth.dcm_LE` at the geocentric latitude).
"""

from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from spaceflight.frames._dispatch import evaluate
from spaceflight.frames.earth import _dcm_LE

__all__ = ["earth_fixed_to_spherical", "spherical_to_earth_fixed"]


def _spherical_to_earth_fixed(
    radius: Any, longitude: Any, latitude: Any, speed: Any, flight_path_angle: Any,
    heading: Any,
) -> tuple[Any, Any]:  # fmt: skip
    cp, sp = ca.cos(latitude), ca.sin(latitude)
    cl, sl = ca.cos(longitude), ca.sin(longitude)
    r_E = radius * ca.vertcat(cp * cl, cp * sl, sp)
    cg, sg = ca.cos(flight_path_angle), ca.sin(flight_path_angle)
    v_L = speed * ca.vertcat(cg * ca.cos(heading), cg * ca.sin(heading), -sg)
    return r_E, _dcm_LE(latitude, longitude).T @ v_L


def spherical_to_earth_fixed(
    radius: Any,
    longitude: Any,
    latitude: Any,
    speed: Any,
    flight_path_angle: Any,
    heading: Any,
) -> tuple[Any, Any]:
    """Earth-fixed position and Earth-relative velocity from the spherical state.

    Parameters
    ----------
    radius : float or casadi
        Distance from the Earth's centre [m].
    longitude : float or casadi
        East longitude [rad].
    latitude : float or casadi
        Geocentric latitude [rad].
    speed : float or casadi
        Earth-relative speed [m/s].
    flight_path_angle : float or casadi
        Elevation of the Earth-relative velocity above the local horizontal [rad].
    heading : float or casadi
        Azimuth of the Earth-relative velocity from north, towards east [rad].

    Returns
    -------
    r_E, v_E : numpy.ndarray (3,) or casadi expressions
        Position [m] and Earth-relative velocity [m/s], in E.

    Notes
    -----
    .. math::
        r_E = r[c_\\phi c_\\lambda, c_\\phi s_\\lambda, s_\\phi]^T,\\qquad
        v_E = A_{LE}^T\\, V [c_\\gamma c_\\psi,\\ c_\\gamma s_\\psi,\\ -s_\\gamma]^T

    References
    ----------
    Vinh, Busemann & Culp, *Hypersonic and Planetary Entry Flight Mechanics*, 1980,
    Ch. 2; Zipfel, *Modeling and Simulation of Aerospace Vehicle Dynamics*, 2nd ed.,
    Sec. 3.2.
    """
    return evaluate(
        _spherical_to_earth_fixed,
        [(radius, (1, 1), "radius"), (longitude, (1, 1), "longitude"),
         (latitude, (1, 1), "latitude"), (speed, (1, 1), "speed"),
         (flight_path_angle, (1, 1), "flight_path_angle"), (heading, (1, 1), "heading")],
    )  # fmt: skip


def earth_fixed_to_spherical(
    r_E: ArrayLike,
    v_E: ArrayLike,
    pole_tolerance: float = 1e-12,
    horizontal_speed_tolerance: float = 1e-9,
    heading_when_undefined: float | None = None,
) -> tuple[float, float, float, float, float, float]:
    """Spherical Earth-relative state from Earth-fixed position and velocity.

    Parameters
    ----------
    r_E : array_like (3,)
        Position in E [m].
    v_E : array_like (3,)
        Earth-relative velocity in E [m/s].
    pole_tolerance : float
        Distance from the polar axis below ``pole_tolerance * radius`` counts as at a
        pole, where longitude and heading are undefined (ValueError) [-].
    horizontal_speed_tolerance : float
        Horizontal Earth-relative speed below this [m/s] makes the heading undefined
        (vertical flight or at rest): ValueError unless ``heading_when_undefined``.
    heading_when_undefined : float or None
        Heading [rad] to return when it is undefined (for example the launch azimuth
        of a vehicle at rest on the pad); the flight-path angle is then
        ``atan2(-v_down, v_horizontal)``: +-pi/2 for vertical flight, 0 at rest.

    Returns
    -------
    tuple of float
        ``(radius [m], longitude [rad] in (-pi, pi], latitude [rad],
        speed [m/s], flight_path_angle [rad], heading [rad] in [0, 2 pi))``.

    Raises
    ------
    ValueError
        Non-finite or wrong-shape input, zero radius, at a pole, or undefined heading.

    References
    ----------
    Vinh, Busemann & Culp (1980), Ch. 2; Vallado (2013), Algorithm 12 (ECEF to
    latitude/longitude, spherical case).
    """
    r = np.asarray(r_E, dtype=float)
    v = np.asarray(v_E, dtype=float)
    for name, value in (("r_E", r), ("v_E", v)):
        if value.shape != (3,) or not np.all(np.isfinite(value)):
            raise ValueError(f"{name} must be a finite 3-vector; got {value!r}")
    radius = float(np.linalg.norm(r))
    if radius == 0.0:
        raise ValueError("r_E must be non-zero (position at the Earth's centre)")
    equatorial_distance = math.hypot(r[0], r[1])
    if equatorial_distance < pole_tolerance * radius:
        raise ValueError(
            f"r_E = {r.tolist()} m is on the polar axis: longitude and heading are "
            "undefined at a pole"
        )
    longitude = math.atan2(r[1], r[0])
    latitude = math.atan2(r[2], equatorial_distance)
    v_L = np.asarray(evaluate(_dcm_LE, [(latitude, (1, 1), "latitude"),
                                         (longitude, (1, 1), "longitude")])) @ v  # fmt: skip
    speed = float(np.linalg.norm(v))
    horizontal = math.hypot(v_L[0], v_L[1])
    flight_path_angle = math.atan2(-v_L[2], horizontal)
    if horizontal < horizontal_speed_tolerance:
        if heading_when_undefined is None:
            raise ValueError(
                f"heading is undefined: horizontal Earth-relative speed {horizontal:.3e} "
                f"m/s < {horizontal_speed_tolerance} m/s (vertical flight or at rest); "
                "pass heading_when_undefined"
            )
        heading = float(heading_when_undefined)
    else:
        heading = math.atan2(v_L[1], v_L[0]) % (2.0 * math.pi)
    return radius, longitude, latitude, speed, flight_path_angle, heading
