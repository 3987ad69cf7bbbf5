"""Quantity annotations for case models.

Case models (pydantic, frozen) hold SI floats only. A field that carries a physical
dimension is annotated with the SI unit it is stored in, for example
``altitude: Length`` or ``angle: Annotated[float, Unit("rad")]``. The ``io`` layer reads
the annotation, parses the case file's quantity (``"120 km"``, ``"51.5 deg"``) with pint
and converts it to that unit before validation; this module itself knows nothing of pint.
A number without a unit for a dimensional field is an error ("missing unit").

Every float of a case model must be finite (NaN and infinity are rejected), and a
check that concerns one key of a section raises :class:`FieldError` naming that key,
so that the message gives its full key path (``initial.quaternion``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict

__all__ = [
    "Angle",
    "AngleList",
    "AngularRate",
    "Area",
    "CaseModel",
    "Dimensionless",
    "FieldError",
    "Force",
    "HeatFlux",
    "Inertia",
    "Length",
    "LengthList",
    "Mass",
    "Pressure",
    "Speed",
    "Time",
    "TimeList",
    "Torque",
    "Unit",
    "UnitsOf",
]


@dataclass(frozen=True)
class Unit:
    """Marks a float (or list of floats) field with the SI unit it is stored in.

    Parameters
    ----------
    si : str
        The SI unit, in pint syntax (``"m"``, ``"rad"``, ``"kg*m**2"``, ``"W/m**2"``).
    """

    si: str


@dataclass(frozen=True)
class UnitsOf:
    """Marks a list of floats whose i-th value has the unit of the case key named by the
    i-th entry of a sibling list (for example bounds of free parameters).

    ``lower: Annotated[list[float], UnitsOf("free")]`` with ``free =
    ["guidance.bank.end_value", "guidance.angle_of_attack.scale"]`` reads ``lower =
    ["60 deg", 0.9]``: the first value is an angle (stored in rad), the second is
    dimensionless (a bare number). The ``io`` layer converts them before validation.

    Parameters
    ----------
    sibling : str
        The field of the same section that holds the key paths.
    resolve : callable, optional
        Maps an entry of the sibling list to a dotted key path from the case's top
        level (for short aliases); the identity when omitted.
    """

    sibling: str
    resolve: Callable[[str], str] | None = None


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


class FieldError(ValueError):
    """A section-level check that fails on one key of the section.

    Raise it from a ``model_validator`` of a case section; the case-file reader appends
    ``key`` to the section's key path and quotes the value written in the file.

    Parameters
    ----------
    key : str
        The key inside the section (``"quaternion"``); dotted for deeper keys.
    expected : str
        What is allowed (``"give euler_313 or quaternion, not both"``).
    value : Any, optional
        The (SI) value, used only when the file's own value cannot be found.
    """

    def __init__(self, key: str, expected: str, value: Any = None) -> None:
        self.key = key
        self.expected = expected
        self.value = value
        super().__init__(expected)


class CaseModel(BaseModel):
    """Base of every case-file section: unknown keys are errors, instances are frozen,
    and every float is finite (NaN and infinity are rejected)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
