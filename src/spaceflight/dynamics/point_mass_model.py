"""The physical model shared by both point-mass formulations (spherical and Cartesian).

A :class:`PointMassModel` bundles the environment (shape, gravity, atmosphere, rotation)
and the vehicle (aerodynamics, reference area, heating law, optional engine). The helpers
here turn a flight state into flight conditions and forces as CasADi expressions, once,
so that the spherical and the Cartesian equations of motion use the very same
atmosphere, aerodynamics and heating (DESIGN.md principle 1).

Model parameters enter by name (:data:`PARAMETERS`): multiplicative factors on density,
lift and drag coefficients and thrust, and the ignition time of the phase's propulsion.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.environment.gravity import GravityField
from spaceflight.environment.shapes import Spheroid

Expression = Any

#: The model parameters: multiplicative factors (nominal 1, kept positive) and the
#: ignition time [s] from which a propulsion table's time runs.
PARAMETERS = Layout(
    [
        Variable("density_scale", "1", 0.1, 0.0, float("inf"), 1.0),
        Variable("lift_scale", "1", 0.1, 0.0, float("inf"), 1.0),
        Variable("drag_scale", "1", 0.1, 0.0, float("inf"), 1.0),
        Variable("thrust_scale", "1", 0.1, 0.0, float("inf"), 1.0),
        Variable("ignition_time", "s", 10.0, nominal=0.0),
    ]
)
#: Names of the model parameters, in vector order.
PARAMETER_NAMES: tuple[str, ...] = PARAMETERS.names


class Propulsion(Protocol):
    """What the dynamics need of a propulsion model (see ``spaceflight.vehicle``)."""

    def expressions(
        self, throttle: Expression, ambient_pressure: Expression, **flight: Expression
    ) -> tuple[Expression, Expression]: ...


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
    propulsion : Propulsion, optional
        ``expressions(throttle, ambient_pressure, time=..., altitude=...) -> (thrust [N],
        mass_flow [kg/s])``, ``time`` counted from the ignition time; None for unpowered
        flight. Thrust acts along the body x axis.
    """

    gravity: GravityField
    shape: Spheroid
    rotation_rate: float
    atmosphere: Atmosphere
    aero: AeroModel
    reference_area: float
    heat_flux: Callable[[Expression, Expression], Expression]
    propulsion: Propulsion | None = None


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
    parameters : dict of SX
        Model parameters by name (:data:`PARAMETERS`).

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
    density = air["density"] * parameters["density_scale"]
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
    cl = coefficients["CL"] * parameters["lift_scale"]
    cd = coefficients["CD"] * parameters["drag_scale"]
    qs = conditions["dynamic_pressure"] * model.reference_area
    return {"lift": qs * cl, "drag": qs * cd, "lift_coefficient": cl, "drag_coefficient": cd}


def propulsive_force(
    model: PointMassModel,
    conditions: dict[str, Expression],
    throttle: Expression,
    parameters: dict[str, Expression],
) -> tuple[Expression, Expression]:
    """Thrust magnitude [N] and propellant mass flow [kg/s] (zero without an engine).

    The propulsion model is evaluated at the ambient pressure, with its time counted
    from the ``ignition_time`` parameter; both thrust and mass flow are multiplied by
    ``thrust_scale`` (a dispersion of the propellant flow at constant specific impulse).
    """
    if model.propulsion is None:
        return 0.0, 0.0
    thrust, mass_flow = model.propulsion.expressions(
        throttle,
        conditions["pressure"],
        time=conditions["time"] - parameters["ignition_time"],
        altitude=conditions["altitude"],
    )
    k = parameters["thrust_scale"]
    return k * thrust, k * mass_flow
