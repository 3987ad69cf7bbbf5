"""Quantity annotations for case models.

Case models (pydantic, frozen) hold SI floats only. A field that carries a physical
dimension is annotated with the SI unit it is stored in, for example
``altitude: Length`` or ``angle: Annotated[float, Unit("rad")]``. The ``io`` layer reads
the annotation, parses the case file's quantity (``"120 km"``, ``"51.5 deg"``) with pint
and converts it to that unit before validation; this module itself knows nothing of pint.
A number without a unit for a dimensional field is an error ("missing unit").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from pydantic import BaseModel, ConfigDict


@dataclass(frozen=True)
class Unit:
    """Marks a float (or list of floats) field with the SI unit it is stored in.

    Parameters
    ----------
    si : str
        The SI unit, in pint syntax (``"m"``, ``"rad"``, ``"kg*m**2"``, ``"W/m**2"``).
    """

    si: str


Length = Annotated[float, Unit("m")]
Angle = Annotated[float, Unit("rad")]
Mass = Annotated[float, Unit("kg")]
Time = Annotated[float, Unit("s")]
Speed = Annotated[float, Unit("m/s")]
AngularRate = Annotated[float, Unit("rad/s")]
Area = Annotated[float, Unit("m**2")]
Pressure = Annotated[float, Unit("Pa")]
HeatFlux = Annotated[float, Unit("W/m**2")]
Force = Annotated[float, Unit("N")]
Torque = Annotated[float, Unit("N*m")]
Inertia = Annotated[float, Unit("kg*m**2")]
Dimensionless = float

LengthList = Annotated[list[float], Unit("m")]
AngleList = Annotated[list[float], Unit("rad")]
TimeList = Annotated[list[float], Unit("s")]


class CaseModel(BaseModel):
    """Base of every case-file section: unknown keys are errors, instances are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)
