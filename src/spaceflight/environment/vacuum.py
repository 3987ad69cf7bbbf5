"""No atmosphere: zero density and pressure at every altitude.

Flight in vacuum has no aerodynamic force (the dynamic pressure is zero) and rocket
thrust equals its vacuum value. The Mach number is not defined without air; so that
guidance laws and outputs that read it stay finite, the speed of sound is that of the
US76 sea level (340.294 m/s, NOAA-S/T 76-1562 Table I) and the Mach number is reported
as the speed divided by it, a documented convention.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from spaceflight.environment.atmosphere import AtmosphereModel

__all__ = ["VacuumAtmosphere"]

#: US76 sea-level speed of sound, [m/s] (NOAA-S/T 76-1562, Table I).
REFERENCE_SPEED_OF_SOUND = 340.294


@dataclass(frozen=True)
class VacuumAtmosphere(AtmosphereModel):
    """Zero density and pressure; a reference speed of sound for Mach (module doc)."""

    @property
    def limits(self) -> tuple[float, float]:
        """Altitude range [m]: everywhere."""
        return (-math.inf, math.inf)

    def expressions(self, altitude: Any) -> dict[str, Any]:
        """Temperature 0 K, pressure 0 Pa, density 0 kg/m^3, speed_of_sound [m/s]."""
        zero = 0.0 * altitude
        return {
            "temperature": zero,
            "pressure": zero,
            "density": zero,
            "speed_of_sound": REFERENCE_SPEED_OF_SOUND + zero,
        }
