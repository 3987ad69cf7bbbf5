"""Units found from the schema: the SI unit of a case key, and lists whose values take
the units of the keys named in a sibling list (:class:`~spaceflight.mission.quantity.UnitsOf`).
"""

from __future__ import annotations

import re
import types
import typing
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel

from spaceflight.io.errors import CaseError, CaseIssue, format_key_path
from spaceflight.io.units import to_si
from spaceflight.mission.quantity import Unit, UnitsOf

__all__ = ["convert_units_of", "si_unit_of_key"]

_INDEX = re.compile(r"\[\d+\]")


def _members(annotation: Any) -> list[Any]:
    """The annotation with Annotated, Optional, unions and lists unwrapped."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _members(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType, list):
        return [m for arg in typing.get_args(annotation) for m in _members(arg)]
    return [annotation]


def _unit(metadata: list[Any], annotation: Any) -> str | None:
    for item in metadata:
        if isinstance(item, Unit):
            return item.si
    if typing.get_origin(annotation) is typing.Annotated:
        inner, *extra = typing.get_args(annotation)
        return _unit(list(extra), inner)
    for arg in typing.get_args(annotation):
        found = _unit([], arg)
        if found is not None:
            return found
    return None


def si_unit_of_key(model: type[BaseModel], key_path: str) -> str | None:
    """The SI unit of the case key ``key_path`` of ``model``.

    Parameters
    ----------
    model : type of pydantic.BaseModel
        The case model (top level).
    key_path : str
        Dotted key path; list indices (``[2]``) are allowed and ignored.

    Returns
    -------
    str or None
        The SI unit (``"rad"``), ``""`` for a dimensionless number, None when the path
        names no key of the schema.
    """
    candidates: list[Any] = [model]
    unit: str | None = None
    for part in _INDEX.sub("", key_path).split("."):
        found = None
        for candidate in candidates:
            fields = getattr(candidate, "model_fields", None)
            if isinstance(candidate, type) and fields and part in fields:
                found = fields[part]
                break
        if found is None:
            return None
        unit = _unit(list(found.metadata), found.annotation)
        candidates = _members(found.annotation)
    return "" if unit is None else unit


def _marker(metadata: list[Any], annotation: Any) -> UnitsOf | None:
    """The :class:`UnitsOf` of a field, in its metadata or inside an optional annotation."""
    for item in metadata:
        if isinstance(item, UnitsOf):
            return item
    if typing.get_origin(annotation) is typing.Annotated:
        inner, *extra = typing.get_args(annotation)
        return _marker(list(extra), inner)
    for arg in typing.get_args(annotation):
        if typing.get_origin(arg) is typing.Annotated:
            found = _marker([], arg)
            if found is not None:
                return found
    return None


def _key(info: Any, name: str) -> str:
    return info.alias or name


def convert_units_of(
    model: type[BaseModel], raw: Mapping[str, Any], root: type[BaseModel] | None = None,
    path: tuple[str | int, ...] = (),
) -> tuple[dict[str, Any], list[CaseIssue]]:
    """Convert every :class:`UnitsOf` list in ``raw`` to SI floats.

    Parameters
    ----------
    model : type of pydantic.BaseModel
        The section model ``raw`` is validated against.
    raw : mapping
        The raw (quantity-string) dictionary of that section.
    root : type of pydantic.BaseModel, optional
        The top-level case model the sibling key paths refer to (``model`` itself when
        omitted).
    path : tuple, optional
        Key path of ``raw``, for messages.

    Returns
    -------
    dict, list of CaseIssue
        A copy of ``raw`` with the converted lists, and the problems found.
    """
    root = model if root is None else root
    out = dict(raw)
    issues: list[CaseIssue] = []
    for name, info in model.model_fields.items():
        key = _key(info, name)
        if key not in raw:
            continue
        value = raw[key]
        marker = _marker(list(info.metadata), info.annotation)
        if marker is None:
            models = [
                m for m in _members(info.annotation)
                if isinstance(m, type) and issubclass(m, BaseModel)
            ]
            if models:
                out[key], found = _convert_nested(models, value, root, (*path, key))
                issues += found
            continue
        names = raw.get(marker.sibling)
        if not isinstance(value, list) or not isinstance(names, list):
            continue  # pydantic reports the wrong types
        converted = []
        for i, (item, entry) in enumerate(zip(value, names, strict=False)):
            target = marker.resolve(str(entry)) if marker.resolve else str(entry)
            unit = si_unit_of_key(root, target)
            where = format_key_path((*path, key, i))
            if unit is None:
                converted.append(item)  # the sibling's own check names the unknown key
                continue
            try:
                converted.append(to_si(item, unit, where) if unit else _bare(item, where))
            except CaseError as error:
                issues += error.issues
                converted.append(item)
        out[key] = converted + list(value[len(converted):])
    return out, issues


def _convert_nested(
    models: list[type[BaseModel]], value: Any, root: type[BaseModel],
    path: tuple[str | int, ...],
) -> tuple[Any, list[CaseIssue]]:
    """:func:`convert_units_of` on a sub-table, or on each table of an array of them,
    each against the union member it is meant for."""
    if isinstance(value, Mapping):
        return convert_units_of(_best_fit(models, value), value, root, path)
    if not isinstance(value, list):
        return value, []
    converted, issues = [], []
    for i, item in enumerate(value):
        if isinstance(item, Mapping):
            item, found = convert_units_of(_best_fit(models, item), item, root, (*path, i))
            issues += found
        converted.append(item)
    return converted, issues


def _best_fit(models: list[type[BaseModel]], table: Mapping[str, Any]) -> type[BaseModel]:
    """The union member a raw table is meant for: the first whose keys hold all of the
    table's keys (the first member when none does)."""
    for model in models:
        allowed = {info.alias or name for name, info in model.model_fields.items()}
        if set(table) <= allowed:
            return model
    return models[0]


def _bare(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CaseError(where, value, "expected a bare number (the key is dimensionless)")
    return float(value)
