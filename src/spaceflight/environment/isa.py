"""International Standard Atmosphere as the SSTO study uses it (seed 003, sec. II.IV).

Below 84.852 km' geopotential altitude: the seven standard layers, the same
implementation as US76 (:func:`spaceflight.environment.geopotential_layers.layer_state`);
ISO 2533:1975 and US76 share these layers and constants. The reported temperature is the
molecular-scale temperature (ISA has no molecular-weight correction).

Above 84.852 km': pressure and density are zero and the temperature is held at
186.87 K "to limit the speed of sound to a constant value" (Toso & Maddock 2016,
sec. II.IV), giving a = sqrt(1.4 R* 186.87 K / M0) = 274.04 m/s. Pressure and density
therefore jump from 0.3734 Pa / 6.96e-6 kg/m^3 to zero at the top: this discontinuity is
the study's definition, not a defect of the implementation.

``ISA(smooth=True)``: the same atmosphere with the layers' corners rounded for an NLP.
The molecular-scale temperature is piecewise linear, so the speed of sound and the
density have kinks at the layer bases (11, 20, 32, 47, 51, 71 km'); IPOPT parks
collocation nodes on such kinks and cycles there (an SSTO sweep point stalled with a node
at 32.000 km'). The smooth variant interpolates T_M and ln p by cubic B-splines
(``casadi.interpolant(..., "bspline")``, C2, as the US76 model above 86 km) through the
exact values every 100 m' and at every layer base; density from p and T_M (eq. 42). It
departs from the exact layers by at most 0.06 K in temperature, 0.04 m/s in the speed
of sound, 2e-6 in relative pressure and 3e-4 in relative density (next to the corners;
``tests/test_environment_atmosphere.py``); the cut-off at the top is kept.

References
----------
ISO 2533:1975, *Standard Atmosphere*; NOAA-S/T 76-1562 (1976), eqs. 18, 23, 33a, 33b, 50,
51; Toso, F. & Maddock, C. A., "Deployed payload analysis for a single stage to orbit
spaceplane", IAC-16, 2016, sec. II.IV.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import casadi as ca
import numpy as np

from spaceflight.environment.atmosphere import AtmosphereModel, require_positive
from spaceflight.environment.geopotential_layers import (
    LAYER_BASES,
    density_from_molecular_temperature,
    geopotential_altitude,
    layer_state,
    speed_of_sound_from_molecular_temperature,
    sutherland_viscosity,
)

__all__ = ["ISA", "ISA_TOP_GEOPOTENTIAL_ALTITUDE"]

#: top of the ISA layers, geopotential altitude [m']
ISA_TOP_GEOPOTENTIAL_ALTITUDE = LAYER_BASES[-1]


@dataclass(frozen=True)
class ISA(AtmosphereModel):
    """ISA with the SSTO study's continuation above 84.852 km'.

    Parameters
    ----------
    temperature_above_top : float
        Temperature returned above 84.852 km', [K]; default 186.87 K (seed 003).
    geopotential_input : bool
        If False (default) the altitude given to :meth:`expressions` is geometric and is
        converted to geopotential (NOAA-S/T 76-1562 eq. 18). If True it is used directly as
        geopotential altitude, as tools such as MATLAB's ``atmosisa`` are often called
        with the flight altitude (differences: 0.3 % in altitude at 20 km).
    smooth : bool
        Round the layers' corners (cubic B-splines through the exact values; module
        docstring), for gradient-based optimisers.
    """

    temperature_above_top: float = 186.87
    geopotential_input: bool = False
    smooth: bool = False

    output_names = ("temperature", "pressure", "density", "speed_of_sound", "dynamic_viscosity")

    def __post_init__(self) -> None:
        require_positive("ISA", "temperature_above_top", self.temperature_above_top)
        for name in ("geopotential_input", "smooth"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"ISA.{name} must be a bool, got {getattr(self, name)!r}")

    @property
    def limits(self) -> tuple[float, float]:
        """Altitude range [m]: -5 km (lowest layer extended) to +infinity (zero above the top)."""
        return (-5000.0, math.inf)

    def expressions(self, altitude: Any) -> dict[str, Any]:
        """ISA state at ``altitude`` [m] (geometric unless ``geopotential_input``).

        Returns
        -------
        dict
            ``temperature`` [K], ``pressure`` [Pa], ``density`` [kg/m^3],
            ``speed_of_sound`` [m/s], ``dynamic_viscosity`` [Pa s].
        """
        geopotential = altitude if self.geopotential_input else geopotential_altitude(altitude)
        if self.smooth:
            t_spline, log_p_spline = _smooth_layers()
            below = ca.fmax(ca.fmin(geopotential, ISA_TOP_GEOPOTENTIAL_ALTITUDE), SMOOTH_BOTTOM)
            molecular_temperature, log_pressure = t_spline(below), log_p_spline(below)
        else:
            state = layer_state(geopotential)
            molecular_temperature, log_pressure = state.molecular_temperature, state.log_pressure
        inside = geopotential <= ISA_TOP_GEOPOTENTIAL_ALTITUDE
        pressure_inside = ca.exp(log_pressure)
        temperature = ca.if_else(inside, molecular_temperature, self.temperature_above_top)
        pressure = ca.if_else(inside, pressure_inside, 0.0)
        density = ca.if_else(
            inside,
            density_from_molecular_temperature(pressure_inside, molecular_temperature),
            0.0,
        )
        return {
            "temperature": temperature,
            "pressure": pressure,
            "density": density,
            "speed_of_sound": speed_of_sound_from_molecular_temperature(temperature),
            "dynamic_viscosity": sutherland_viscosity(temperature),
        }


#: Spacing of the smooth variant's interpolation nodes, geopotential [m']
SMOOTH_NODE_SPACING = 100.0
#: Lowest node of the smooth variant [m']: below the -5 km geometric limit (-5003.9 m')
SMOOTH_BOTTOM = -6000.0


@lru_cache(maxsize=1)
def _smooth_layers() -> tuple[ca.Function, ca.Function]:
    """Cubic B-splines of T_M [K] and ln(p/Pa) through the exact layers, -6 km' to the top
    (a B-spline is zero outside its nodes: the caller clamps the altitude into them)."""
    nodes = np.unique(
        np.concatenate(
            [
                np.arange(SMOOTH_BOTTOM, ISA_TOP_GEOPOTENTIAL_ALTITUDE, SMOOTH_NODE_SPACING),
                LAYER_BASES,
            ]
        )
    )
    h = ca.SX.sym("h")
    state = layer_state(h)
    exact = ca.Function("isa_layers", [h], [state.molecular_temperature, state.log_pressure])
    t_m, log_p = (np.asarray(v).ravel() for v in exact.map(nodes.size)(nodes))
    return (
        ca.interpolant("isa_smooth_temperature", "bspline", [nodes], t_m),
        ca.interpolant("isa_smooth_log_pressure", "bspline", [nodes], log_p),
    )
