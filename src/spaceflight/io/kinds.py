"""Case kinds: the top-level ``kind = "..."`` of a case file selects its model class.

The mapping is explicit (no registry, no import-time work): each kind names the module
and class of its case model, imported only when a case of that kind is read.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from spaceflight.io.errors import NO_VALUE, CaseError

if TYPE_CHECKING:
    from pydantic import BaseModel

__all__ = ["CASE_KINDS", "allowed_kinds", "model_class_for"]

#: kind -> "module:ClassName" of its case model.
CASE_KINDS: dict[str, str] = {
    "point-mass": "spaceflight.mission.point_mass:PointMassCase",
    "attitude": "spaceflight.mission.attitude:AttitudeCase",
    "cr3bp": "spaceflight.mission.cr3bp:Cr3bpPropagationCase",
    "cr3bp-halo": "spaceflight.mission.cr3bp:Cr3bpHaloCase",
    "attitude-stability": "spaceflight.mission.cr3bp:AttitudeStabilityCase",
}


def allowed_kinds() -> list[str]:
    """The case kinds a case file may declare, in documentation order."""
    return list(CASE_KINDS)


def import_target(target: str) -> object:
    """Import ``"package.module:attribute"`` and return the attribute.

    Parameters
    ----------
    target : str
        Module path and attribute name separated by a colon.

    Returns
    -------
    object
        The attribute.

    Raises
    ------
    ImportError
        If the module or attribute does not exist (a packaging defect, not a case error).
    """
    module_name, _, attribute = target.partition(":")
    module = importlib.import_module(module_name)
    try:
        return getattr(module, attribute)
    except AttributeError:
        raise ImportError(
            f"{module_name} has no attribute {attribute!r} (wanted {target})"
        ) from None


def model_class_for(kind: object) -> type[BaseModel]:
    """The case-model class of a case kind.

    Parameters
    ----------
    kind : object
        The value of the case file's top-level ``kind`` key.

    Returns
    -------
    type of pydantic.BaseModel
        The case model class.

    Raises
    ------
    CaseError
        If ``kind`` is not one of :func:`allowed_kinds` (key path ``kind``).
    """
    allowed = ", ".join(repr(k) for k in CASE_KINDS)
    if kind is NO_VALUE:
        raise CaseError("kind", NO_VALUE, f"required key is missing; allowed kinds: {allowed}")
    if not isinstance(kind, str) or kind not in CASE_KINDS:
        raise CaseError("kind", kind, f"unknown kind; allowed kinds: {allowed}")
    return import_target(CASE_KINDS[kind])  # type: ignore[return-value]
