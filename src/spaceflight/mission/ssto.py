"""The physical models of the SSTO payload study's phases (seed 003), ready to fly.

One call per propulsion mode returns the :class:`~spaceflight.dynamics.point_mass_model.
PointMassModel` that the simulator and the optimiser share (the phase's
:class:`~spaceflight.dynamics.point_mass.PointMassDynamics` wraps it):

``"air-breathing"``
    phase 1: SABRE-like air-breathing law, Lazarus-like aerodynamics;
``"rocket"``
    phase 2: the rocket mode (450 s, 2 x 2 MN, nozzle loss), same aerodynamics;
``"upper-stage"``
    phases 3-4 of sec. IV.III: the 4.9 kN, 250 s orbital-manoeuvring engine with a 1 m
    exit diameter; no aerodynamic force (the seed gives no upper-stage aerodynamics; its
    phases fly above 50 km and mostly above the ISA cut-off, where the density is zero).

Environment (sec. II.IV): WGS-84 spheroid, zonal gravity J2-J4 (EGM96 coefficients with
the WGS-84 GM and a), Earth rotation 7.292115e-5 rad/s, the ISA with the study's cut-off
above 84.852 km'. Heating: Sutton-Graves (k = 1.7415e-4) with the radiative-equilibrium
wall temperature (eps = 0.8), so the outputs carry ``heat_flux_W_m2``,
``wall_temperature_K``, ``axial_load_factor_g`` and ``normal_load_factor_g`` for the
path constraints of sec. III.II (2,000 K, 6 g).

References
----------
Toso, F., Maddock, C. A., IAC-16, 2016 (seed 003), sec. II, III.II, IV.III and Tables 1-2.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import casadi as ca

from spaceflight.dynamics.point_mass import PointMassDynamics
from spaceflight.dynamics.point_mass_model import PointMassModel
from spaceflight.environment.gravity import EARTH_EGM96_J2_J4, GravityField
from spaceflight.environment.isa import ISA
from spaceflight.environment.shapes import WGS84, Spheroid
from spaceflight.vehicle.coefficients import AeroCoefficients
from spaceflight.vehicle.heating import sutton_graves_heat_flux
from spaceflight.vehicle.propulsion import RocketEngine
from spaceflight.vehicle.ssto import SSTO, SSTOVehicle, ssto_aero, ssto_engines

__all__ = ["SSTO_MODES", "EARTH_ROTATION_RATE", "UPPER_STAGE_ENGINE", "ssto_model",
           "ssto_dynamics"]

SSTOMode = Literal["air-breathing", "rocket", "upper-stage"]
#: The propulsion modes of the study's phases.
SSTO_MODES: tuple[str, ...] = ("air-breathing", "rocket", "upper-stage")

#: Density floor inside Sutton-Graves' square root, [kg/m^3]: above the ISA cut-off the
#: density is 0, where d sqrt(rho)/d rho is infinite and the NLP's Jacobian would hold
#: NaN (0 x inf); the floor changes the heat flux by < 1e-7 W/m^2 at orbital speed.
DENSITY_FLOOR: float = 1e-30

#: Earth rotation rate of the study, [rad/s] (seed 003 sec. II.IV; WGS-84).
EARTH_ROTATION_RATE: float = 7.292115e-5

#: The upper stage's engine (sec. II.III): 4.9 kN, Isp 250 s, exit diameter 1 m.
UPPER_STAGE_ENGINE = RocketEngine(
    vacuum_thrust=4.9e3,
    vacuum_specific_impulse=250.0,
    nozzle_exit_area=math.pi / 4.0 * 1.0**2,
    name="upper stage OMS (seed 003)",
)


def ssto_model(
    mode: SSTOMode,
    vehicle: SSTOVehicle = SSTO,
    interpolation: Literal["linear", "smooth"] = "smooth",
    gravity: GravityField = EARTH_EGM96_J2_J4,
    shape: Spheroid = WGS84,
    **air_breathing: Any,
) -> PointMassModel:
    """The point-mass model of one phase of the study.

    Parameters
    ----------
    mode : {"air-breathing", "rocket", "upper-stage"}
        Propulsion mode of the phase.
    vehicle : SSTOVehicle
        Reference area [m^2], nose radius [m], emissivity, thrust offset [rad].
    interpolation : {"linear", "smooth"}
        Of the aerodynamic table and the atmosphere's layers; ``"smooth"`` (twice
        differentiable: B-splines, ``ISA(smooth=True)``) for IPOPT.
    gravity, shape
        Environment (defaults: the study's).
    **air_breathing
        Overrides of the air-breathing law's fields (``AirBreathingEngine.sabre_like``).

    Returns
    -------
    PointMassModel
        The force scale is the model parameter ``force_scale`` (1 nominal), applied to
        the reference area and the engine alike.

    Raises
    ------
    ValueError
        On an unknown mode.
    """
    if mode not in SSTO_MODES:
        raise ValueError(f"mode: got {mode!r}, allowed {SSTO_MODES}")
    air, rocket = ssto_engines(**air_breathing)
    if mode == "upper-stage":
        engine: Any = UPPER_STAGE_ENGINE
        aero = AeroCoefficients.constant(
            description="upper stage: no aerodynamic force (seed 003 gives none)",
            CL=0.0, CD=0.0,
        )
    else:
        engine = air if mode == "air-breathing" else rocket
        aero = ssto_aero(interpolation=interpolation)
    nose_radius = vehicle.nose_radius

    def heat_flux(rho: Any, v: Any) -> Any:
        # the square root's derivative is infinite at rho = 0 (above the ISA cut-off):
        # a floor keeps the NLP's derivatives finite (q < 1e-7 W/m^2 at orbital speed)
        return sutton_graves_heat_flux(ca.fmax(rho, DENSITY_FLOOR), v, nose_radius)

    return PointMassModel(
        gravity=gravity,
        shape=shape,
        rotation_rate=EARTH_ROTATION_RATE,
        atmosphere=ISA(smooth=interpolation == "smooth"),
        aero=aero,
        reference_area=vehicle.reference_area,
        heat_flux=heat_flux,
        propulsion=engine,
        thrust_offset_angle=vehicle.thrust_offset_angle,
        wall_emissivity=vehicle.emissivity,
    )


def ssto_dynamics(
    mode: SSTOMode,
    formulation: Literal["spherical", "cartesian"] = "spherical",
    **kwargs: Any,
) -> PointMassDynamics:
    """``PointMassDynamics(ssto_model(mode, **kwargs), formulation)``: the phase's
    ``rhs(t, x, u, p)`` and ``outputs(t, x, u, p)`` as CasADi Functions."""
    return PointMassDynamics(ssto_model(mode, **kwargs), formulation)
