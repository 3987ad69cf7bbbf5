"""The physical model shared by both point-mass formulations (spherical and Cartesian).

A :class:`PointMassModel` bundles the environment (shape, gravity, atmosphere, rotation)
and the vehicle (aerodynamics, reference area, heating law, optional engine). The helpers
here turn a flight state into flight conditions and forces as CasADi expressions, once,
so that the spherical and the Cartesian equations of motion use the very same
atmosphere, aerodynamics and heating (DESIGN.md principle 1).

Model parameters enter by name (:data:`PARAMETERS`): multiplicative factors on density,
lift and drag coefficients and thrust, the ignition time of the phase's propulsion, and
the force scale of a vehicle scaled in size (reference area and engines together, the
SSTO study's sizing parameter; seed 003, sec. IV.I), and a factor on the vacuum specific
impulse at unchanged propellant flow (``specific_impulse_scale``: which specific impulse
reaches an orbit, issue 8 item 6).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import casadi as ca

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
        Variable("force_scale", "1", 0.1, 0.0, float("inf"), 1.0),
        Variable("specific_impulse_scale", "1", 0.1, 0.0, float("inf"), 1.0),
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
        ``expressions(throttle, ambient_pressure, time=..., altitude=..., mach=...,
        density=...) -> (thrust [N], mass_flow [kg/s])``, ``time`` counted from the
        ignition time; None for unpowered flight.
    thrust_offset_angle : float
        :math:`\varepsilon`, [rad]: the thrust acts in the plane of symmetry at
        :math:`\alpha + \varepsilon` from the velocity (seed 003, eqs. 4d-4f; 0 puts
        it along the body x axis).
    wall_emissivity : float, optional
        Emissivity of the radiative-equilibrium wall temperature output
        ``wall_temperature_K`` (seed 003, eq. 3); None: no such output.
    """

    gravity: GravityField
    shape: Spheroid
    rotation_rate: float
    atmosphere: Atmosphere
    aero: AeroModel
    reference_area: float
    heat_flux: Callable[[Expression, Expression], Expression]
    propulsion: Propulsion | None = None
    thrust_offset_angle: float = 0.0
    wall_emissivity: float | None = None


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
        (scaled), ``pressure`` [Pa], ``temperature`` [K], ``speed_of_sound``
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
        "temperature": air["temperature"],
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

        L = \\bar q k_F A_{ref} k_L C_L(M, \\alpha), \\qquad
        D = \\bar q k_F A_{ref} k_D C_D(M, \\alpha)

    with the dispersion factors :math:`k_L, k_D` and the force scale :math:`k_F`
    (``force_scale``: the reference area of a vehicle scaled in size) from
    ``parameters``.

    Returns
    -------
    dict of SX
        ``lift`` [N], ``drag`` [N], ``lift_coefficient``, ``drag_coefficient`` [-].
    """
    coefficients = model.aero.expressions(conditions["mach"], angle_of_attack)
    cl = coefficients["CL"] * parameters["lift_scale"]
    cd = coefficients["CD"] * parameters["drag_scale"]
    qs = conditions["dynamic_pressure"] * model.reference_area * parameters["force_scale"]
    return {"lift": qs * cl, "drag": qs * cd, "lift_coefficient": cl, "drag_coefficient": cd}


def propulsive_force(
    model: PointMassModel,
    conditions: dict[str, Expression],
    throttle: Expression,
    parameters: dict[str, Expression],
) -> tuple[Expression, Expression]:
    """Thrust magnitude [N] and propellant mass flow [kg/s] (zero without an engine).

    The propulsion model is evaluated at the ambient pressure, with its time counted
    from the ``ignition_time`` parameter, and given the altitude, Mach number and
    density (an air-breathing engine's inputs); both thrust and mass flow are multiplied
    by ``thrust_scale`` (a dispersion of the propellant flow at constant specific
    impulse) and by ``force_scale`` (engines scaled with the vehicle, seed 003).

    ``specific_impulse_scale`` :math:`k_I` multiplies the vacuum specific impulse at
    unchanged mass flow. With the thrust equation :math:`T = \\dot m g_0 I_{sp,vac} -
    p_a A_e` (Sutton & Biblarz, *Rocket Propulsion Elements*, 9th ed., 2017, sec. 2.3;
    :func:`spaceflight.vehicle.propulsion.thrust_equation`), :math:`I_{sp,vac} \\to k_I
    I_{sp,vac}` gives

    .. math:: T' = T + (k_I - 1)\\,T_{vac}, \\qquad T_{vac} = T(p_a = 0)

    (the engine evaluated in vacuum, burn window included; an engine without a pressure
    term, as the air-breathing law, has :math:`T_{vac} = T` and its thrust scales by
    :math:`k_I`).
    """
    if model.propulsion is None:
        return 0.0, 0.0
    thrust, mass_flow = model.propulsion.expressions(
        throttle,
        conditions["pressure"],
        time=conditions["time"] - parameters["ignition_time"],
        altitude=conditions["altitude"],
        mach=conditions["mach"],
        density=conditions["density"],
    )
    vacuum_thrust, _ = model.propulsion.expressions(
        throttle,
        0.0,
        time=conditions["time"] - parameters["ignition_time"],
        altitude=conditions["altitude"],
        mach=conditions["mach"],
        density=conditions["density"],
    )
    thrust = thrust + (parameters["specific_impulse_scale"] - 1.0) * vacuum_thrust
    k = parameters["thrust_scale"] * parameters["force_scale"]
    return k * thrust, k * mass_flow


def body_load_factors(
    lift: Expression,
    drag: Expression,
    thrust: Expression,
    mass: Expression,
    angle_of_attack: Expression,
    thrust_offset_angle: Expression = 0.0,
    standard_gravity: float = 9.80665,
) -> tuple[Expression, Expression]:
    """Axial and normal load factors: the sensed acceleration along the body axes, [g].

    Parameters
    ----------
    lift, drag, thrust : casadi.SX, casadi.MX or float
        Force magnitudes, [N] (lift in the plane of symmetry, drag opposite the
        air-relative velocity, thrust at :math:`\\alpha + \\varepsilon` from it).
    mass : casadi.SX, casadi.MX or float
        [kg].
    angle_of_attack : casadi.SX, casadi.MX or float
        :math:`\\alpha`, [rad].
    thrust_offset_angle : casadi.SX, casadi.MX or float
        :math:`\\varepsilon`, [rad].
    standard_gravity : float
        :math:`g_0`, [m/s^2] (CGPM 1901).

    Returns
    -------
    axial, normal : expression
        :math:`n_x` along the body x axis (positive forward) and :math:`n_z` normal to it
        in the plane of symmetry (positive on the lift side), [g]. Gravity is not sensed.

    Notes
    -----
    Projecting the aerodynamic and thrust forces, written in the velocity frame as
    :math:`(T\\cos(\\alpha+\\varepsilon) - D)\\,\\hat v + (L + T\\sin(\\alpha+\\varepsilon))
    \\,\\hat n`, on the body axes :math:`\\hat x_B = \\cos\\alpha\\,\\hat v + \\sin\\alpha\\,
    \\hat n` and :math:`\\hat z_{up} = -\\sin\\alpha\\,\\hat v + \\cos\\alpha\\,\\hat n`:

    .. math::

        n_x = \\frac{T\\cos\\varepsilon - D\\cos\\alpha + L\\sin\\alpha}{m g_0}, \\qquad
        n_z = \\frac{L\\cos\\alpha + D\\sin\\alpha + T\\sin\\varepsilon}{m g_0}

    (the axial and normal aerodynamic forces of Anderson's eqs. 1.1-1.2 plus the thrust).
    The SSTO study bounds both, :math:`|a_{x,z}| \\le 6 g_0` (seed 003, sec. III.II).

    References
    ----------
    Anderson, J. D., *Fundamentals of Aerodynamics*, 6th ed., McGraw-Hill, 2017, sec. 1.5,
    eqs. (1.1)-(1.2); Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed.,
    Wiley, 2016, sec. 2.3 (wind to body axes).
    """
    ca_, sa = ca.cos(angle_of_attack), ca.sin(angle_of_attack)
    weight = mass * standard_gravity
    axial = (thrust * ca.cos(thrust_offset_angle) - drag * ca_ + lift * sa) / weight
    normal = (lift * ca_ + drag * sa + thrust * ca.sin(thrust_offset_angle)) / weight
    return axial, normal
