"""Quantities with units at the edge: parse case-file strings to SI floats and back.

This is the only place (with the CLI) that knows the units library, pint. Case files
write dimensional values as strings, ``"120 km"``, ``"51.5 deg"``, ``"20 rpm"``,
``"440 kW/m**2"``, ``"1e-7 N*m"``, ``"170 day"``; :func:`to_si` converts them to the SI
unit a case-model field is stored in.

Angles are checked more strictly than pint does by itself: pint treats the radian as
dimensionless, so it would convert ``"3 Hz"`` to ``3 rad/s`` and ``"0.5"`` to
``0.5 rad``. Here a value converts only when its angle exponent (radian, degree,
revolution, ...) matches that of the target unit, so an angular rate must be written with
an angle unit (``"20 rpm"``, ``"2 deg/s"``, ``"0.1 rad/s"``).

References
----------
.. [1] BIPM, *The International System of Units (SI)*, 9th ed., 2019 (the radian and
   steradian as coherent derived units of dimension one).
.. [2] pint documentation, https://pint.readthedocs.io (unit definitions and syntax).
"""

from __future__ import annotations

import functools
import math
import re
from typing import TYPE_CHECKING, Any

from spaceflight.io.errors import CaseError

if TYPE_CHECKING:
    import pint

__all__ = [
    "describe_unit",
    "format_quantity",
    "from_si",
    "registry",
    "split_quantity",
    "to_si",
]

#: SI unit (pint syntax) -> (what it measures, an example display unit).
_KNOWN_DIMENSIONS: tuple[tuple[str, str, str], ...] = (
    ("m", "a length", "km"),
    ("rad", "an angle", "deg"),
    ("kg", "a mass", "kg"),
    ("s", "a time", "s"),
    ("m/s", "a speed", "km/s"),
    ("rad/s", "an angular rate", "deg/s"),
    ("rad/s**2", "an angular acceleration", "deg/s**2"),
    ("m/s**2", "an acceleration", "m/s**2"),
    ("m**2", "an area", "m**2"),
    ("m**3", "a volume", "m**3"),
    ("Pa", "a pressure", "kPa"),
    ("W/m**2", "a heat flux", "kW/m**2"),
    ("N", "a force", "kN"),
    ("N*m", "a torque", "N*m"),
    ("kg*m**2", "a moment of inertia", "kg*m**2"),
    ("kg/s", "a mass flow rate", "kg/s"),
    ("kg/m**3", "a density", "kg/m**3"),
    ("K", "a temperature", "K"),
    ("W", "a power", "kW"),
    ("J", "an energy", "kJ"),
    ("N/m", "a spring stiffness", "N/m"),
    ("N*s/m", "a damping coefficient", "N*s/m"),
    ("m**3/s**2", "a gravitational parameter", "km**3/s**2"),
)

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_QUANTITY_RE = re.compile(rf"^\s*({_NUMBER})\s*(.*?)\s*$")


@functools.lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The one pint unit registry of ``spaceflight``, created on first use and cached.

    Returns
    -------
    pint.UnitRegistry
        The default pint registry (definitions cached on disk by pint when possible),
        with ``rpm = revolution / minute`` defined when the installed pint lacks it.
    """
    import pint

    try:
        # pint's parsed-definitions cache (in the user cache folder) cuts the start-up of
        # every command from about 1 s to 0.1 s; without a writable cache, parse afresh.
        reg = pint.UnitRegistry(cache_folder=":auto:")
    except Exception:
        reg = pint.UnitRegistry()
    if "rpm" not in reg:
        reg.define("rpm = revolution / minute")
    return reg


def _angle_exponent(quantity: pint.Quantity) -> float:
    """Exponent of the radian in ``quantity``'s root units (deg, rev, rpm all count)."""
    return float(dict(quantity.to_root_units().unit_items()).get("radian", 0.0))


@functools.lru_cache(maxsize=256)
def describe_unit(si_unit: str) -> tuple[str, str]:
    """Say what an SI unit measures, for error messages.

    Parameters
    ----------
    si_unit : str
        SI unit in pint syntax (``"rad"``, ``"W/m**2"``).

    Returns
    -------
    tuple of str
        ``(what, example_unit)``, for example ``("an angle", "deg")``; for a unit not in
        the known list, ``("a quantity", si_unit)``.
    """
    reg = registry()
    target = reg.Quantity(1.0, si_unit)
    for known, what, example in _KNOWN_DIMENSIONS:
        candidate = reg.Quantity(1.0, known)
        if candidate.dimensionality == target.dimensionality and _angle_exponent(
            candidate
        ) == _angle_exponent(target):
            return what, example
    return "a quantity", si_unit


def _is_dimensionless(si_unit: str) -> bool:
    reg = registry()
    quantity = reg.Quantity(1.0, si_unit)
    return bool(quantity.dimensionless) and _angle_exponent(quantity) == 0.0


def _expected(si_unit: str, magnitude: float | None) -> str:
    what, example = describe_unit(si_unit)
    number = f"{magnitude:g}" if magnitude is not None else "1"
    return f'expected {what} (unit convertible to {si_unit}), e.g. "{number} {example}"'


def split_quantity(text: str) -> tuple[float, str] | None:
    """Split ``"120 km"`` into ``(120.0, "km")``; ``None`` when it does not start with a number.

    Parameters
    ----------
    text : str
        A quantity string.

    Returns
    -------
    tuple of (float, str) or None
        The magnitude and the unit text (``""`` for a bare number).
    """
    match = _QUANTITY_RE.match(text)
    if match is None:
        return None
    return float(match.group(1)), match.group(2)


def to_si(value: Any, si_unit: str, key_path: str) -> float:
    """Convert a case-file quantity string to a float in ``si_unit``.

    Parameters
    ----------
    value : Any
        The case-file value: a quantity string (``"120 km"``, ``"20 rpm"``). A bare
        number is accepted only when ``si_unit`` is dimensionless.
    si_unit : str
        SI unit the field is stored in, pint syntax (``"m"``, ``"rad/s"``).
    key_path : str
        Dotted key path of the value, for error messages.

    Returns
    -------
    float
        The value in ``si_unit``.

    Raises
    ------
    CaseError
        For a bare number where a unit is needed ("missing unit"), a unit of the wrong
        dimension, or a string pint cannot parse.
    """
    reg = registry()
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise CaseError(key_path, value, _expected(si_unit, None))
    if not isinstance(value, str):
        if _is_dimensionless(si_unit):
            return float(reg.Quantity(float(value), "").to(si_unit).magnitude)
        raise CaseError(key_path, value, "missing unit; " + _expected(si_unit, float(value)))
    parts = split_quantity(value)
    if parts is None:
        raise CaseError(
            key_path, value, "not a quantity (a number then a unit); " + _expected(si_unit, None)
        )
    magnitude, unit_text = parts
    if not unit_text and not _is_dimensionless(si_unit):
        raise CaseError(key_path, value, "missing unit; " + _expected(si_unit, magnitude))
    try:
        quantity = reg.Quantity(magnitude, unit_text)
    except Exception as error:  # pint raises several unrelated types for bad syntax
        expected = f"unknown unit {unit_text!r} ({error}); " + _expected(si_unit, magnitude)
        raise CaseError(key_path, value, expected) from None
    target = reg.Quantity(1.0, si_unit)
    if _angle_exponent(quantity) != _angle_exponent(target):
        raise CaseError(key_path, value, _expected(si_unit, magnitude))
    try:
        converted = float(quantity.to(si_unit).magnitude)
    except Exception:
        raise CaseError(key_path, value, _expected(si_unit, magnitude)) from None
    if not math.isfinite(converted):
        raise CaseError(key_path, value, "expected a finite value")
    return converted


def from_si(value: float, si_unit: str, unit: str) -> float:
    """Convert a float in ``si_unit`` to ``unit`` (the inverse of :func:`to_si`).

    Parameters
    ----------
    value : float
        Value in ``si_unit``.
    si_unit : str
        Its SI unit, pint syntax.
    unit : str
        Display unit, pint syntax (``"deg"``, ``"km"``).

    Returns
    -------
    float
        The value in ``unit``.

    Raises
    ------
    ValueError
        If ``unit`` is not convertible to ``si_unit``.
    """
    reg = registry()
    try:
        return float(reg.Quantity(float(value), si_unit).to(unit).magnitude)
    except Exception as error:
        raise ValueError(
            f"unit={unit!r} is not convertible to si_unit={si_unit!r}: {error}"
        ) from None


def format_quantity(value: float, si_unit: str, unit: str, digits: int = 12) -> str:
    """Write an SI float as a case-file quantity string in ``unit``: ``"78.5 deg"``.

    Parameters
    ----------
    value : float
        Value in ``si_unit``.
    si_unit : str
        Its SI unit, pint syntax.
    unit : str
        Unit to write it in; ``""`` for a dimensionless number.
    digits : int, optional
        Significant digits (12 keeps far more than any case needs).

    Returns
    -------
    str
        ``f"{magnitude} {unit}"`` with ``magnitude`` in ``%g`` form.
    """
    magnitude = from_si(value, si_unit, unit) if unit else float(value)
    text = f"{magnitude:.{digits}g}"
    return f"{text} {unit}" if unit else text
