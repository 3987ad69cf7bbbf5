"""Isothermal exponential atmosphere rho = rho0 exp(-h/H).

.. math::

    \\rho(h) = \\rho_0 e^{-h/H}, \\quad p = \\rho R^* T/M_0, \\quad a = \\sqrt{\\gamma R^* T/M_0}

The pressure follows from the ideal-gas law at the isothermal temperature T (for an
isothermal hydrostatic atmosphere H = R* T/(M0 g0); the defaults are not tied by that
relation, they are the textbook fit values).

Defaults: rho0 = 1.225 kg/m^3 (US76 sea-level density, NOAA-S/T 76-1562 Table I) and
H = 7200 m, the round value commonly used for the Earth in entry analysis (Vinh, Busemann &
Culp, *Hypersonic and Planetary Entry Flight Mechanics*, 1980, ch. 2; Regan &
Anandakrishnan, *Dynamics of Atmospheric Re-Entry*, AIAA 1993, ch. 2). It matches US76
density to within a factor 0.7-1.4 from 0 to 90 km (tests/test_environment_atmosphere.py).
T defaults to 288.15 K (US76 sea level) for pressure and speed of sound.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca

from spaceflight.environment.atmosphere import AtmosphereModel, require_positive
from spaceflight.environment.geopotential_layers import (
    GAS_CONSTANT,
    HEAT_CAPACITY_RATIO,
    SEA_LEVEL_MOLAR_MASS,
)

__all__ = ["ExponentialAtmosphere"]


@dataclass(frozen=True)
class ExponentialAtmosphere(AtmosphereModel):
    """Exponential density with an isothermal temperature.

    Parameters
    ----------
    surface_density : float
        :math:`\\rho_0` at h = 0, [kg/m^3]; default 1.225.
    scale_height : float
        :math:`H`, [m]; default 7200.
    temperature : float
        Isothermal temperature for pressure and speed of sound, [K]; default 288.15.
    molar_mass : float
        Mean molar mass, [kg/mol]; default M0 = 0.0289644.
    heat_capacity_ratio : float
        :math:`\\gamma`, [-]; default 1.4.

    References
    ----------
    Vinh, Busemann & Culp (1980), sec. 2.3; NOAA-S/T 76-1562 (1976) for the sea-level values.
    """

    surface_density: float = 1.225
    scale_height: float = 7200.0
    temperature: float = 288.15
    molar_mass: float = SEA_LEVEL_MOLAR_MASS
    heat_capacity_ratio: float = HEAT_CAPACITY_RATIO

    def __post_init__(self) -> None:
        for name in (
            "surface_density",
            "scale_height",
            "temperature",
            "molar_mass",
            "heat_capacity_ratio",
        ):
            require_positive("ExponentialAtmosphere", name, getattr(self, name))

    @property
    def limits(self) -> tuple[float, float]:
        """Altitude range [m]: -5 km to +infinity."""
        return (-5000.0, math.inf)

    def expressions(self, altitude: Any) -> dict[str, Any]:
        """State at geometric altitude ``altitude`` [m]: temperature [K], pressure [Pa],
        density [kg/m^3], speed_of_sound [m/s]."""
        density = self.surface_density * ca.exp(-altitude / self.scale_height)
        specific_gas_constant = GAS_CONSTANT / self.molar_mass
        return {
            "temperature": self.temperature + 0.0 * altitude,
            "pressure": density * specific_gas_constant * self.temperature,
            "density": density,
            "speed_of_sound": math.sqrt(
                self.heat_capacity_ratio * specific_gas_constant * self.temperature
            )
            + 0.0 * altitude,
        }
