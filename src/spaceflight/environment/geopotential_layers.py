"""Geopotential-layer atmosphere below 86 km, shared by US76 and ISA (one implementation).

The U.S. Standard Atmosphere 1976 and the ISO/ICAO International Standard Atmosphere
use the same seven layers of linear molecular-scale temperature in geopotential altitude
up to 84.852 km' with the same constants, so both models call these functions.

Constants are those of NOAA-S/T 76-1562 (U.S. Standard Atmosphere, 1976), Table 3 and
Table 4; ISO 2533:1975 uses the same values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca

Expression = Any  # casadi.SX | casadi.MX | float

STANDARD_GRAVITY = 9.80665  # g0 [m/s^2]
GAS_CONSTANT = 8.31432  # R* [J/(mol K)], US76 value
SEA_LEVEL_MOLAR_MASS = 0.0289644  # M0 [kg/mol]
EFFECTIVE_EARTH_RADIUS = 6356766.0  # r0 [m], for geopotential altitude
SEA_LEVEL_TEMPERATURE = 288.15  # T0 [K]
SEA_LEVEL_PRESSURE = 101325.0  # P0 [Pa]
HEAT_CAPACITY_RATIO = 1.4  # gamma [-]
SUTHERLAND_BETA = 1.458e-6  # beta [kg/(m s K^0.5)], eq. 51
SUTHERLAND_S = 110.4  # S [K], eq. 51

#: base geopotential altitudes H_b [m'] of layers 0..6 and the top 84.852 km'
LAYER_BASES = (0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0)
#: molecular-scale temperature gradients L_M,b [K/m'] of layers 0..6
LAYER_GRADIENTS = (-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002)


def geopotential_altitude(geometric_altitude: Expression) -> Expression:
    """Geopotential altitude from geometric altitude.

    Parameters
    ----------
    geometric_altitude : casadi.SX | casadi.MX | float
        Geometric altitude Z above mean sea level, [m].

    Returns
    -------
    casadi.SX | casadi.MX | float
        Geopotential altitude H, [m'] (geopotential metres).

    .. math:: H = \\frac{r_0 Z}{r_0 + Z}, \\qquad r_0 = 6\\,356\\,766\\ \\mathrm{m}

    References
    ----------
    NOAA-S/T 76-1562 (1976), eq. 18.
    """
    return (
        EFFECTIVE_EARTH_RADIUS * geometric_altitude / (EFFECTIVE_EARTH_RADIUS + geometric_altitude)
    )


@dataclass(frozen=True)
class LayerState:
    """Molecular-scale temperature [K] and ln(pressure / 1 Pa) at a geopotential altitude."""

    molecular_temperature: Expression
    log_pressure: Expression


def _layer_base_values() -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Base temperatures T_M,b [K] and ln p_b of layers 0..7 (eqs. 23, 33a, 33b)."""
    temperatures = [SEA_LEVEL_TEMPERATURE]
    log_pressures = [math.log(SEA_LEVEL_PRESSURE)]
    factor = STANDARD_GRAVITY * SEA_LEVEL_MOLAR_MASS / GAS_CONSTANT
    for i, gradient in enumerate(LAYER_GRADIENTS):
        thickness = LAYER_BASES[i + 1] - LAYER_BASES[i]
        t_base = temperatures[-1]
        t_top = t_base + gradient * thickness
        if gradient == 0.0:
            delta = -factor * thickness / t_base
        else:
            delta = -factor / gradient * math.log(t_top / t_base)
        temperatures.append(t_top)
        log_pressures.append(log_pressures[-1] + delta)
    return tuple(temperatures), tuple(log_pressures)


def layer_state(geopotential: Expression) -> LayerState:
    """Molecular-scale temperature and log-pressure of the seven standard layers.

    Each layer's contribution is evaluated at the altitude clamped into that layer, so
    the expression is finite everywhere, continuous, and has finite one-sided
    derivatives at the layer boundaries (no ``if_else`` branch can produce NaN). Below
    0 m' the lowest layer is extended; above 84.852 km' the top layer is NOT extended
    (the values stay those of 84.852 km'): callers choose what happens there.

    Parameters
    ----------
    geopotential : casadi.SX | casadi.MX | float
        Geopotential altitude H, [m'].

    Returns
    -------
    LayerState
        ``molecular_temperature`` T_M [K] and ``log_pressure`` ln(p/Pa).

    .. math::

        T_M = T_{M,b} + L_{M,b}(H - H_b), \\qquad
        p = p_b \\Big[\\frac{T_{M,b}}{T_M}\\Big]^{g_0 M_0/(R^* L_{M,b})}\\ (L_{M,b}\\ne 0),
        \\qquad p = p_b \\exp\\Big[\\frac{-g_0 M_0 (H-H_b)}{R^* T_{M,b}}\\Big]\\ (L_{M,b}=0)

    References
    ----------
    NOAA-S/T 76-1562 (1976), eqs. 23, 33a, 33b and Table 4.
    """
    temperatures, _ = _layer_base_values()
    factor = STANDARD_GRAVITY * SEA_LEVEL_MOLAR_MASS / GAS_CONSTANT
    molecular_temperature = SEA_LEVEL_TEMPERATURE
    log_pressure = math.log(SEA_LEVEL_PRESSURE)
    for i, gradient in enumerate(LAYER_GRADIENTS):
        base, top = LAYER_BASES[i], LAYER_BASES[i + 1]
        clamped = ca.fmin(geopotential, top)
        if i > 0:
            clamped = ca.fmax(clamped, base)
        depth = clamped - base
        t_base = temperatures[i]
        molecular_temperature = molecular_temperature + gradient * depth
        if gradient == 0.0:
            log_pressure = log_pressure - factor * depth / t_base
        else:
            log_pressure = log_pressure - factor / gradient * ca.log1p(gradient * depth / t_base)
    return LayerState(molecular_temperature, log_pressure)


def density_from_molecular_temperature(
    pressure: Expression, molecular_temperature: Expression
) -> Expression:
    """Mass density [kg/m^3]: :math:`\\rho = p M_0/(R^* T_M)` (NOAA-S/T 76-1562, eq. 42-1)."""
    return pressure * SEA_LEVEL_MOLAR_MASS / (GAS_CONSTANT * molecular_temperature)


def speed_of_sound_from_molecular_temperature(molecular_temperature: Expression) -> Expression:
    """Speed of sound [m/s]: :math:`a = \\sqrt{\\gamma R^* T_M/M_0}` (NOAA-S/T 76-1562, eq. 50)."""
    return ca.sqrt(
        HEAT_CAPACITY_RATIO * GAS_CONSTANT * molecular_temperature / SEA_LEVEL_MOLAR_MASS
    )


def sutherland_viscosity(temperature: Expression) -> Expression:
    """Dynamic viscosity [Pa s]: :math:`\\mu = \\beta T^{3/2}/(T + S)`.

    References
    ----------
    NOAA-S/T 76-1562 (1976), eq. 51.
    """
    return SUTHERLAND_BETA * temperature**1.5 / (temperature + SUTHERLAND_S)
