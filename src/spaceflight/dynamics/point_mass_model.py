"""The physical model shared by both point-mass formulations (spherical and Cartesian).

A :class:`PointMassModel` bundles the environment (shape, gravity, atmosphere, rotation)
and the vehicle (aerodynamics, reference area, heating law, optional engine). The helpers
here turn a flight state into flight conditions and forces as CasADi expressions, once,
so that the spherical and the Cartesian equations of motion use the very same
atmosphere, aerodynamics and heating (DESIGN.md principle 1).

Dispersion / targeting parameters enter as a symbolic vector ``p`` laid out by
:data:`PARAMETER_NAMES`: multiplicative factors on density, lift and drag coefficients.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from spaceflight.environment.gravity import GravityField
from spaceflight.environment.shapes import Spheroid

Expression = Any

#: Names of the model parameters vector ``p`` (all multiplicative, nominal 1).
PARAMETER_NAMES: tuple[str, ...] = ("density_scale", "lift_scale", "drag_scale")


class Atmosphere(Protocol):
    """What the dynamics need of an atmosphere (see ``spaceflight.environment``)."""

    def expressions(self, altitude: Expression) -> dict[str, Expression]: ...


class AeroModel(Protocol):
    """What the dynamics need of an aerodynamic database (see ``spaceflight.vehicle``)."""

    def expressions(
        self, mach: Expression, angle_of_attack: Expression
    ) -> dict[str, Expression]: ...


@dataclass(frozen=True)
class PointMassModel:
    """Environment and vehicle of a 3-DoF point-mass flight.

    Parameters
    ----------
    gravity : GravityField
        Zonal gravity field (point mass, J2..J4).
    shape : Spheroid
        Reference spheroid; altitude is the geodetic height above it.
    rotation_rate : float
        Earth rotation rate :math:`\\Omega_E` about the z axis, [rad/s].
    atmosphere : Atmosphere
        Object with ``expressions(altitude) -> {"density", "speed_of_sound", ...}``.
    aero : AeroModel
        Object with ``expressions(mach, angle_of_attack) -> {"CL", "CD"}``.
    reference_area : float
        Aerodynamic reference area :math:`A_{ref}`, [m^2].
    heat_flux : callable
        ``heat_flux(density [kg/m^3], speed [m/s]) -> q [W/m^2]`` CasADi expression.
    thrust : callable, optional
        ``thrust(time, ambient_pressure) -> (thrust [N], mass_flow [kg/s])``; None for
        unpowered flight. Thrust acts along the body x axis.
    """

    gravity: GravityField
    shape: Spheroid
    rotation_rate: float
    atmosphere: Atmosphere
    aero: AeroModel
    reference_area: float
    heat_flux: Callable[[Expression, Expression], Expression]
    thrust: Callable[[Expression, Expression], tuple[Expression, Expression]] | None = None


def flight_conditions(
    model: PointMassModel,
    radius: Expression,
    geocentric_latitude: Expression,
    speed: Expression,
    parameters: Expression,
) -> dict[str, Expression]:
    """Altitude, atmosphere, Mach and dynamic pressure at a point-mass state.

    Parameters
    ----------
    model : PointMassModel
    radius : SX
        Geocentric radius, [m].
    geocentric_latitude : SX
        Geocentric latitude :math:`\\delta`, [rad].
    speed : SX
        Earth-relative speed (= airspeed, atmosphere co-rotating), [m/s].
    parameters : SX
        Model parameters laid out by :data:`PARAMETER_NAMES`.

    Returns
    -------
    dict of SX
        ``altitude`` [m] (geodetic height above the spheroid), ``density`` [kg/m^3]
        (scaled), ``pressure`` [Pa], ``speed_of_sound``
        [m/s], ``mach`` [-], ``dynamic_pressure`` [Pa] (:math:`\\tfrac12\\rho V^2`),
        ``specific_energy`` [J/kg] (:math:`V^2/2 - \\mu/r`).
    """
    altitude = model.shape.altitude(radius, geocentric_latitude)
    air = model.atmosphere.expressions(altitude)
    density = air["density"] * parameters[0]
    mach = speed / air["speed_of_sound"]
    return {
        "altitude": altitude,
        "density": density,
        "pressure": air["pressure"],
        "speed_of_sound": air["speed_of_sound"],
        "mach": mach,
        "dynamic_pressure": 0.5 * density * speed * speed,
        "specific_energy": 0.5 * speed * speed - model.gravity.mu / radius,
        "speed": speed,
    }


def aerodynamic_forces(
    model: PointMassModel,
    conditions: dict[str, Expression],
    angle_of_attack: Expression,
    parameters: Expression,
) -> dict[str, Expression]:
    """Lift and drag magnitudes, seed 001 eq. 3.

    .. math::

        L = \\bar q A_{ref} k_L C_L(M, \\alpha), \\qquad D = \\bar q A_{ref} k_D C_D(M, \\alpha)

    with the dispersion factors :math:`k_L, k_D` from ``parameters``.

    Returns
    -------
    dict of SX
        ``lift`` [N], ``drag`` [N], ``lift_coefficient``, ``drag_coefficient`` [-].
    """
    coefficients = model.aero.expressions(conditions["mach"], angle_of_attack)
    cl = coefficients["CL"] * parameters[1]
    cd = coefficients["CD"] * parameters[2]
    qs = conditions["dynamic_pressure"] * model.reference_area
    return {"lift": qs * cl, "drag": qs * cd, "lift_coefficient": cl, "drag_coefficient": cd}


def propulsive_force(
    model: PointMassModel, time: Expression, conditions: dict[str, Expression]
) -> tuple[Expression, Expression]:
    """Thrust magnitude [N] and propellant mass flow [kg/s] (zero without an engine)."""
    if model.thrust is None:
        return 0.0, 0.0
    return model.thrust(time, conditions["pressure"])
