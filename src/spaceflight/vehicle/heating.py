"""Stagnation-point convective heating and radiative-equilibrium wall temperature.

Every model is one function building CasADi expressions (it also accepts floats);
:func:`heat_flux_function` and :func:`wall_temperature_function` wrap them in cached
``casadi.Function`` objects, and :func:`evaluate_heat_flux` /
:func:`evaluate_wall_temperature` are numeric wrappers calling those Functions.

Models
------
``power_law_heat_flux``
    :math:`q = C\\rho^n V^m`, the form of the re-entry study (seed 001, sec. 3: C =
    0.000164, n = 0.5, m = 3.0; ASTOS "supersonic convective flux").
``sutton_graves_heat_flux``
    :math:`q = k\\sqrt{\\rho/R_n}\\,V^3`, k = 1.7415e-4 kg^0.5/m for Earth air (Sutton &
    Graves 1971, NASA TR R-376; seed 003, eq. 1).
``chapman_heat_flux``
    Chapman's correlation with the hot-wall factor,
    :math:`q = k_C\\sqrt{\\rho/R_n}\\,V^3 (1 - h_w/h_0)`, k_C = 1.83e-4 kg^0.5/m.
``radiative_equilibrium_wall_temperature``
    :math:`T_w = (T_\\infty^4 + q/(\\varepsilon\\sigma))^{1/4}` (seed 003, eqs. 2-3).

Units of the seed's constant
----------------------------
With q in W/m^2 = kg s^-3, rho in kg m^-3 and V in m/s, :math:`C = q/(\\rho^{1/2}V^3)`
has units kg s^-3 / (kg^0.5 m^-1.5 m^3 s^-3) = **kg^0.5 m^-1.5**. It is a Sutton-Graves
constant divided by the square root of a nose radius, :math:`C = k/\\sqrt{R_n}`
(kg^0.5 m^-1 / m^0.5). The seed's C = 1.64e-4 kg^0.5 m^-1.5 therefore corresponds, with
Earth's k = 1.7415e-4 kg^0.5/m, to :math:`R_n = (k/C)^2 = (1.7415/1.64)^2` m = 1.128 m
(:func:`equivalent_nose_radius`).

References
----------
Sutton, K., Graves, R. A., "A General Stagnation-Point Convective-Heating Equation for
Arbitrary Gas Mixtures", NASA TR R-376, 1971.
Chapman, D. R., "An Approximate Analytical Method for Studying Entry into Planetary
Atmospheres", NACA TN 4276, 1958 (NASA TR R-11, 1959).
Tauber, M. E., "A Review of High-Speed, Convective, Heat-Transfer Computation Methods",
NASA TP-2914, 1989 (the 1.83e-4 constant and the hot-wall factor).
Anderson, J. D., *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed., AIAA, 2006,
ch. 6 (stagnation-point heating scales with sqrt(rho/R_n) V^3).
CODATA 2018: Stefan-Boltzmann constant sigma = 5.670374419e-8 W m^-2 K^-4 (exact).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, Literal

import casadi as ca
import numpy as np
import numpy.typing as npt

__all__ = [
    "STEFAN_BOLTZMANN",
    "SUTTON_GRAVES_EARTH",
    "CHAPMAN_EARTH",
    "AIR_SPECIFIC_HEAT",
    "SEED001_HEAT_FLUX_COEFFICIENT",
    "power_law_heat_flux",
    "sutton_graves_heat_flux",
    "chapman_heat_flux",
    "radiative_equilibrium_wall_temperature",
    "equivalent_nose_radius",
    "power_law_coefficient",
    "heat_flux_function",
    "wall_temperature_function",
    "evaluate_heat_flux",
    "evaluate_wall_temperature",
]

Expression = Any  # casadi.SX, casadi.MX, casadi.DM or float
HeatFluxModel = Literal["power_law", "sutton_graves", "chapman"]

#: Stefan-Boltzmann constant, [W m^-2 K^-4] (CODATA 2018, exact).
STEFAN_BOLTZMANN: float = 5.670374419e-8
#: Sutton-Graves constant for Earth air, [kg^0.5 m^-1] (NASA TR R-376, 1971).
SUTTON_GRAVES_EARTH: float = 1.7415e-4
#: Chapman-correlation constant for Earth air, [kg^0.5 m^-1] (Tauber 1989, NASA TP-2914).
CHAPMAN_EARTH: float = 1.83e-4
#: Specific heat of air at constant pressure for the wall enthalpy, [J kg^-1 K^-1].
AIR_SPECIFIC_HEAT: float = 1004.5
#: Heat-flux constant of the re-entry study, [kg^0.5 m^-1.5] (seed 001, sec. 3).
SEED001_HEAT_FLUX_COEFFICIENT: float = 0.000164


def _positive(name: str, value: float) -> float:
    if not (isinstance(value, int | float) and value > 0.0 and np.isfinite(value)):
        raise ValueError(f"{name}: must be a positive finite number, got {value!r}")
    return float(value)


def power_law_heat_flux(
    density: Expression,
    speed: Expression,
    coefficient: float = SEED001_HEAT_FLUX_COEFFICIENT,
    density_exponent: float = 0.5,
    speed_exponent: float = 3.0,
) -> Expression:
    """Convective heat flux of the power law :math:`q = C \\rho^n V^m`.

    Parameters
    ----------
    density : casadi.SX, casadi.MX or float
        Free-stream density, [kg/m^3], >= 0.
    speed : casadi.SX, casadi.MX or float
        Air-relative speed, [m/s], >= 0.
    coefficient : float
        :math:`C`, [kg^(1-n) m^(3n-m) s^(m-3)]; for n = 0.5, m = 3: [kg^0.5 m^-1.5].
        Default: 0.000164, seed 001.
    density_exponent : float
        :math:`n`, [-].
    speed_exponent : float
        :math:`m`, [-].

    Returns
    -------
    expression
        Heat flux, [W/m^2].

    Notes
    -----
    .. math:: q = C\\,\\rho^{n} V^{m}

    With n = 0.5, m = 3 this is Sutton-Graves with :math:`C = k/\\sqrt{R_n}`.

    References
    ----------
    Seed 001, sec. 3 (heat-flow constant 0.000164, density exponent 0.5, speed exponent 3).
    """
    _positive("coefficient", coefficient)
    return coefficient * density**density_exponent * speed**speed_exponent


def sutton_graves_heat_flux(
    density: Expression,
    speed: Expression,
    nose_radius: float,
    constant: float = SUTTON_GRAVES_EARTH,
) -> Expression:
    """Sutton-Graves stagnation-point convective heat flux (cold, fully catalytic wall).

    Parameters
    ----------
    density : casadi.SX, casadi.MX or float
        Free-stream density, [kg/m^3], >= 0.
    speed : casadi.SX, casadi.MX or float
        Air-relative speed, [m/s].
    nose_radius : float
        Effective nose radius :math:`R_n`, [m], > 0.
    constant : float
        :math:`k`, [kg^0.5/m]; 1.7415e-4 for Earth air.

    Returns
    -------
    expression
        Heat flux, [W/m^2].

    Notes
    -----
    .. math:: \\dot q_s = k \\sqrt{\\frac{\\rho}{R_n}}\\, V^3

    References
    ----------
    Sutton & Graves, NASA TR R-376, 1971 (the correlation and its constant for air);
    seed 003, eq. (1).
    """
    _positive("nose_radius", nose_radius)
    _positive("constant", constant)
    return constant * (density / nose_radius) ** 0.5 * speed**3


def chapman_heat_flux(
    density: Expression,
    speed: Expression,
    nose_radius: float,
    wall_temperature: Expression = 0.0,
    free_stream_temperature: Expression = 0.0,
    constant: float = CHAPMAN_EARTH,
    specific_heat: float = AIR_SPECIFIC_HEAT,
) -> Expression:
    """Chapman's stagnation-point heat-flux correlation with the hot-wall factor.

    Parameters
    ----------
    density : casadi.SX, casadi.MX or float
        Free-stream density, [kg/m^3], >= 0.
    speed : casadi.SX, casadi.MX or float
        Air-relative speed, [m/s]; h_0 must be > 0 (speed or free-stream temperature > 0).
    nose_radius : float
        Nose radius :math:`R_n`, [m], > 0.
    wall_temperature : casadi.SX, casadi.MX or float
        Wall temperature :math:`T_w`, [K]; 0 gives the cold-wall flux.
    free_stream_temperature : casadi.SX, casadi.MX or float
        Static temperature :math:`T_\\infty`, [K], for the total enthalpy.
    constant : float
        :math:`k_C`, [kg^0.5/m]; 1.83e-4 for Earth air.
    specific_heat : float
        :math:`c_p` of air, [J/(kg K)].

    Returns
    -------
    expression
        Heat flux, [W/m^2].

    Notes
    -----
    .. math::

        \\dot q_s = k_C \\sqrt{\\frac{\\rho}{R_n}}\\, V^3
        \\left(1 - \\frac{h_w}{h_0}\\right),\\qquad
        h_w = c_p T_w,\\quad h_0 = c_p T_\\infty + \\tfrac12 V^2

    References
    ----------
    Chapman, NACA TN 4276, 1958; Tauber, NASA TP-2914, 1989 (constant 1.83e-4 and the
    enthalpy factor).
    """
    _positive("specific_heat", specific_heat)
    total_enthalpy = specific_heat * free_stream_temperature + 0.5 * speed**2
    wall_enthalpy = specific_heat * wall_temperature
    # the cold-wall part has the Sutton-Graves form with Chapman's constant
    cold = sutton_graves_heat_flux(density, speed, nose_radius, constant)
    return cold * (1.0 - wall_enthalpy / total_enthalpy)


def radiative_equilibrium_wall_temperature(
    heat_flux: Expression,
    emissivity: float,
    ambient_temperature: Expression = 0.0,
) -> Expression:
    """Wall temperature at which re-radiation balances the convective heat flux.

    Parameters
    ----------
    heat_flux : casadi.SX, casadi.MX or float
        Convective heat flux into the wall, [W/m^2], >= 0.
    emissivity : float
        Total hemispherical emissivity :math:`\\varepsilon`, (0, 1].
    ambient_temperature : casadi.SX, casadi.MX or float
        Temperature :math:`T_\\infty` the wall radiates against, [K].

    Returns
    -------
    expression
        Wall temperature, [K].

    Notes
    -----
    From :math:`q = \\varepsilon\\sigma(T_w^4 - T_\\infty^4)` (insulating TPS, no
    conduction, no ablation):

    .. math:: T_w = \\left(T_\\infty^4 + \\frac{q}{\\varepsilon\\sigma}\\right)^{1/4}

    References
    ----------
    Seed 003, eqs. (2)-(3) (epsilon = 0.8 for a ceramic TPS); Anderson, *Hypersonic and
    High-Temperature Gas Dynamics*, 2nd ed., AIAA, 2006 (radiation-equilibrium wall
    temperature).
    """
    if not (isinstance(emissivity, int | float) and 0.0 < emissivity <= 1.0):
        raise ValueError(f"emissivity: must be in (0, 1], got {emissivity!r}")
    return (ambient_temperature**4 + heat_flux / (emissivity * STEFAN_BOLTZMANN)) ** 0.25


def equivalent_nose_radius(
    coefficient: float = SEED001_HEAT_FLUX_COEFFICIENT,
    constant: float = SUTTON_GRAVES_EARTH,
) -> float:
    """Nose radius implied by a power-law constant, :math:`R_n = (k/C)^2`, [m].

    Parameters
    ----------
    coefficient : float
        Power-law constant :math:`C` (n = 0.5, m = 3), [kg^0.5 m^-1.5].
    constant : float
        Sutton-Graves :math:`k`, [kg^0.5/m].

    Returns
    -------
    float
        [m]; 1.128 m for the seed-001 constant and Earth's k.
    """
    return (_positive("constant", constant) / _positive("coefficient", coefficient)) ** 2


def power_law_coefficient(nose_radius: float, constant: float = SUTTON_GRAVES_EARTH) -> float:
    """Power-law constant :math:`C = k/\\sqrt{R_n}` [kg^0.5 m^-1.5] of a nose radius [m]."""
    return _positive("constant", constant) / _positive("nose_radius", nose_radius) ** 0.5


@lru_cache(maxsize=32)
def heat_flux_function(
    model: HeatFluxModel = "power_law",
    coefficient: float | None = None,
    nose_radius: float = 1.0,
    density_exponent: float = 0.5,
    speed_exponent: float = 3.0,
) -> ca.Function:
    """Cached ``casadi.Function`` ``(density, speed, wall_temperature, T_inf) -> q``.

    Parameters
    ----------
    model : {"power_law", "sutton_graves", "chapman"}
        Correlation.
    coefficient : float, optional
        ``power_law``: :math:`C` (default 0.000164, seed 001); ``sutton_graves``:
        :math:`k` (default 1.7415e-4); ``chapman``: :math:`k_C` (default 1.83e-4); SI.
    nose_radius : float
        [m], used by ``sutton_graves`` and ``chapman``.
    density_exponent, speed_exponent : float
        ``power_law`` exponents.

    Returns
    -------
    casadi.Function
        Inputs ``density`` [kg/m^3], ``speed`` [m/s], ``wall_temperature`` [K],
        ``free_stream_temperature`` [K] (the last two used by ``chapman`` only);
        output ``heat_flux`` [W/m^2].
    """
    rho, v, t_w, t_inf = (ca.SX.sym(n) for n in ("density", "speed", "tw", "tinf"))
    defaults = {
        "power_law": SEED001_HEAT_FLUX_COEFFICIENT,
        "sutton_graves": SUTTON_GRAVES_EARTH,
        "chapman": CHAPMAN_EARTH,
    }
    if model not in defaults:
        raise ValueError(
            f"model: got {model!r}, allowed 'power_law', 'sutton_graves', 'chapman'"
        )
    coefficient = defaults[model] if coefficient is None else coefficient
    if model == "power_law":
        q = power_law_heat_flux(rho, v, coefficient, density_exponent, speed_exponent)
    elif model == "sutton_graves":
        q = sutton_graves_heat_flux(rho, v, nose_radius, coefficient)
    else:
        q = chapman_heat_flux(rho, v, nose_radius, t_w, t_inf, coefficient)
    return ca.Function(
        f"heat_flux_{model}",
        [rho, v, t_w, t_inf],
        [q],
        ["density", "speed", "wall_temperature", "free_stream_temperature"],
        ["heat_flux"],
    )


@lru_cache(maxsize=8)
def wall_temperature_function(emissivity: float) -> ca.Function:
    """Cached ``casadi.Function`` ``(heat_flux [W/m^2], T_inf [K]) -> T_w [K]``."""
    q, t_inf = ca.SX.sym("heat_flux"), ca.SX.sym("ambient_temperature")
    t_w = radiative_equilibrium_wall_temperature(q, emissivity, t_inf)
    return ca.Function(
        "wall_temperature",
        [q, t_inf],
        [t_w],
        ["heat_flux", "ambient_temperature"],
        ["wall_temperature"],
    )


def evaluate_heat_flux(
    density: npt.ArrayLike,
    speed: npt.ArrayLike,
    model: HeatFluxModel = "power_law",
    coefficient: float | None = None,
    nose_radius: float = 1.0,
    wall_temperature: npt.ArrayLike = 0.0,
    free_stream_temperature: npt.ArrayLike = 0.0,
) -> np.ndarray:
    """Numeric heat flux [W/m^2] on broadcast arrays (calls :func:`heat_flux_function`).

    Parameters are those of :func:`heat_flux_function` and its inputs, SI units.
    """
    arrays = np.broadcast_arrays(
        *[np.asarray(x, dtype=float) for x in
          (density, speed, wall_temperature, free_stream_temperature)]
    )
    fun = heat_flux_function(
        model, None if coefficient is None else float(coefficient), float(nose_radius)
    )
    out = fun(*[a.reshape(1, -1) for a in arrays])
    return np.asarray(out, dtype=float).reshape(arrays[0].shape)


def evaluate_wall_temperature(
    heat_flux: npt.ArrayLike,
    emissivity: float,
    ambient_temperature: npt.ArrayLike = 0.0,
) -> np.ndarray:
    """Numeric radiative-equilibrium wall temperature [K] (calls the cached Function)."""
    q, t = np.broadcast_arrays(
        np.asarray(heat_flux, dtype=float), np.asarray(ambient_temperature, dtype=float)
    )
    out = wall_temperature_function(float(emissivity))(q.reshape(1, -1), t.reshape(1, -1))
    return np.asarray(out, dtype=float).reshape(q.shape)
