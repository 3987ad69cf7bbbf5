"""Walk a case model's field annotations and turn case-file quantity strings into SI floats.

A case model (:class:`spaceflight.mission.quantity.CaseModel`) marks each dimensional
field with :class:`spaceflight.mission.quantity.Unit`. :func:`convert_case_data` walks the
raw TOML dictionary alongside the model class and converts, before pydantic validation:

- ``Annotated[float, Unit("m")]``: ``"120 km"`` -> ``120000.0``;
- ``Annotated[list[float], Unit("rad")]``: ``["10 deg", "20 deg"]`` or the table form
  ``{ values = [10, 20], unit = "deg" }`` -> a list of floats in radians;

and recurses into nested models, ``Optional[...]``, ``list[...]``, ``tuple[...]``,
``dict[str, Model]`` and discriminated unions (the member whose ``Literal`` discriminator
field, usually ``type``, ``kind`` or ``mode``, equals the raw value). Unknown keys and
bad values are collected as :class:`~spaceflight.io.errors.CaseIssue` entries so that all
problems of a file are reported together.
"""

from __future__ import annotations

import difflib
import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import BaseModel
from pydantic.fields import FieldInfo

from spaceflight.io.errors import NO_VALUE, CaseError, CaseIssue, format_key_path
from spaceflight.io.units import to_si
from spaceflight.mission.quantity import Unit

__all__ = ["Conversion", "convert_case_data", "field_keys", "is_unit_table"]

Path = tuple[str | int, ...]

_PREFERRED_DISCRIMINATORS = ("type", "kind", "mode", "law", "model", "shape")
_LIST_ORIGINS = (list, tuple, set, frozenset, Sequence, typing.Sequence)
_DICT_ORIGINS = (dict, Mapping, typing.Mapping)
_UNION_ORIGINS = (Union, types.UnionType)


@dataclass
class Conversion:
    """What a conversion produced: converted data, issues, and the SI unit of each value."""

    data: Any = None
    issues: list[CaseIssue] = field(default_factory=list)
    si_units: dict[str, str] = field(default_factory=dict)


def is_unit_table(value: Any) -> bool:
    """True for the list-with-unit table form ``{ values = [...], unit = "deg" }``."""
    return isinstance(value, Mapping) and set(value) == {"values", "unit"}


def field_keys(model: type[BaseModel]) -> dict[str, str]:
    """Map each key a case file may use (field alias or name) to the field name."""
    keys: dict[str, str] = {}
    for name, info in model.model_fields.items():
        keys[info.alias or name] = name
        keys.setdefault(name, name)
    return keys


def _allowed_keys(model: type[BaseModel]) -> list[str]:
    """The key each field is written under in a case file (its alias, else its name)."""
    return [info.alias or name for name, info in model.model_fields.items()]


def _unwrap(tp: Any, metadata: list[Any]) -> tuple[Any, list[Any]]:
    """Strip ``Annotated`` layers, collecting their metadata."""
    while get_origin(tp) is Annotated:
        metadata = [*metadata, *tp.__metadata__]
        tp = tp.__origin__
    return tp, metadata


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _unit_of(metadata: list[Any]) -> Unit | None:
    for item in metadata:
        if isinstance(item, Unit):
            return item
    return None


def _discriminator_of(metadata: list[Any]) -> str | None:
    for item in metadata:
        if isinstance(item, FieldInfo) and isinstance(item.discriminator, str):
            return item.discriminator
    return None


def _literal_values(model: type[BaseModel], name: str) -> tuple[Any, ...] | None:
    info = model.model_fields.get(name)
    if info is None:
        return None
    tp, _ = _unwrap(info.annotation, [])
    return get_args(tp) if get_origin(tp) is Literal else None


class _Walker:
    """Carries the issue list and unit map through one conversion."""

    def __init__(self) -> None:
        self.issues: list[CaseIssue] = []
        self.si_units: dict[str, str] = {}

    def issue(self, path: Path, value: Any, expected: str) -> None:
        self.issues.append(CaseIssue(format_key_path(path), value, expected))

    # -- models -----------------------------------------------------------------------

    def model(self, model: type[BaseModel], raw: Mapping[str, Any], path: Path) -> dict:
        keys = field_keys(model)
        out: dict[str, Any] = {}
        for key, value in raw.items():
            name = keys.get(key)
            if name is None:
                allowed = ", ".join(sorted(_allowed_keys(model))) or "(none)"
                close = difflib.get_close_matches(str(key), _allowed_keys(model), n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                self.issue(
                    (*path, key), NO_VALUE, f"unknown key {key!r}{hint}; allowed keys: {allowed}"
                )
                continue
            info = model.model_fields[name]
            metadata = list(info.metadata)
            if isinstance(info.discriminator, str):
                metadata.append(FieldInfo(discriminator=info.discriminator))
            out[key] = self.value(info.annotation, metadata, value, (*path, key))
        return out

    # -- any annotated value ----------------------------------------------------------

    def value(self, tp: Any, metadata: list[Any], value: Any, path: Path) -> Any:
        tp, metadata = _unwrap(tp, metadata)
        if value is None:
            return None
        origin = get_origin(tp)
        if origin in _UNION_ORIGINS:
            return self.union(tp, metadata, value, path)
        if origin is Literal:
            return value
        if _is_model(tp):
            return self.model(tp, value, path) if isinstance(value, Mapping) else value
        unit = _unit_of(metadata)
        if unit is not None:
            return self.quantity(tp, unit.si, value, path)
        if origin in _LIST_ORIGINS and isinstance(value, list):
            return self.sequence(tp, value, path, unit=None)
        if origin in _DICT_ORIGINS and isinstance(value, Mapping):
            args = get_args(tp)
            item_tp = args[1] if len(args) == 2 else Any
            return {k: self.value(item_tp, [], v, (*path, k)) for k, v in value.items()}
        return value

    def sequence(self, tp: Any, value: list[Any], path: Path, unit: str | None) -> list[Any]:
        args = [a for a in get_args(tp) if a is not Ellipsis]
        out = []
        for index, item in enumerate(value):
            if not args:
                item_tp: Any = Any
            elif get_origin(tp) is tuple and len(args) > 1:
                item_tp = args[index] if index < len(args) else Any
            else:
                item_tp = args[0]
            if unit is None:
                out.append(self.value(item_tp, [], item, (*path, index)))
            else:
                out.append(self.quantity(item_tp, unit, item, (*path, index)))
        return out

    # -- quantities -------------------------------------------------------------------

    def quantity(self, tp: Any, si_unit: str, value: Any, path: Path) -> Any:
        tp, _ = _unwrap(tp, [])
        if get_origin(tp) in _UNION_ORIGINS:
            members = [a for a in get_args(tp) if a is not type(None)]
            tp = members[0] if len(members) == 1 else tp
        is_list = get_origin(tp) in _LIST_ORIGINS
        if is_unit_table(value):
            return self.unit_table(tp, si_unit, value, path)
        if isinstance(value, list):
            return self.sequence(tp if is_list else list[Any], value, path, unit=si_unit)
        if is_list:
            self.issue(
                path,
                value,
                f'expected a list of quantities, e.g. ["10 deg", "20 deg"] or '
                f'{{ values = [10, 20], unit = "deg" }} (stored in {si_unit})',
            )
            return value
        key = format_key_path(path)
        try:
            converted = to_si(value, si_unit, key)
        except CaseError as error:
            self.issues.extend(error.issues)
            return value
        self.si_units[key] = si_unit
        return converted

    def unit_table(self, tp: Any, si_unit: str, value: Mapping[str, Any], path: Path) -> Any:
        unit, values = value["unit"], value["values"]
        if not isinstance(unit, str):
            self.issue((*path, "unit"), unit, f'expected a unit string, e.g. "deg" ({si_unit})')
            return value
        if not isinstance(values, list):
            self.issue((*path, "values"), values, "expected an array of numbers")
            return value
        return self._numbers_with_unit(values, unit, si_unit, (*path, "values"))

    def _numbers_with_unit(self, values: list[Any], unit: str, si_unit: str, path: Path) -> Any:
        out: list[Any] = []
        for index, item in enumerate(values):
            item_path = (*path, index)
            if isinstance(item, list):
                out.append(self._numbers_with_unit(item, unit, si_unit, item_path))
            elif isinstance(item, (int, float)) and not isinstance(item, bool):
                key = format_key_path(item_path)
                try:
                    out.append(to_si(f"{float(item)!r} {unit}", si_unit, key))
                    self.si_units[key] = si_unit
                except CaseError as error:
                    self.issues.extend(error.issues)
                    out.append(item)
            else:
                self.issue(item_path, item, f"expected a number (in the table's unit {unit!r})")
                out.append(item)
        return out

    # -- unions -----------------------------------------------------------------------

    def union(self, tp: Any, metadata: list[Any], value: Any, path: Path) -> Any:
        members = [a for a in get_args(tp) if a is not type(None)]
        if len(members) == 1:
            return self.value(members[0], metadata, value, path)
        unwrapped = [_unwrap(m, [])[0] for m in members]
        if all(_is_model(m) for m in unwrapped):
            return self.model_union(unwrapped, _discriminator_of(metadata), value, path)
        return self.first_fitting(members, metadata, value, path)

    def first_fitting(self, members: list[Any], metadata: list[Any], value: Any, path: Path) -> Any:
        """Convert with the first union member that takes ``value`` without an issue."""
        first: _Walker | None = None
        for member in members:
            tp, _ = _unwrap(member, [])
            if get_origin(tp) is Literal:
                if value in get_args(tp):
                    return value
                continue
            trial = _Walker()
            converted = trial.value(member, metadata, value, path)
            if not trial.issues:
                self.si_units.update(trial.si_units)
                return converted
            first = first or trial
        if first is not None:
            self.issues.extend(first.issues)
        return value

    def model_union(
        self, models: list[type[BaseModel]], discriminator: str | None, value: Any, path: Path
    ) -> Any:
        if not isinstance(value, Mapping):
            return value
        if discriminator is None:
            common = [
                name
                for name in models[0].model_fields
                if all(_literal_values(m, name) is not None for m in models)
            ]
            ranked = [n for n in _PREFERRED_DISCRIMINATORS if n in common] + common
            discriminator = ranked[0] if ranked else None
        if discriminator is None:
            return self.first_fitting(list(models), [], value, path)
        choices = {v: m for m in models for v in (_literal_values(m, discriminator) or ())}
        allowed = ", ".join(repr(v) for v in choices)
        if discriminator not in value:
            expected = f"required key is missing; allowed values: {allowed}"
            self.issue((*path, discriminator), NO_VALUE, expected)
            return value
        tag = value[discriminator]
        if tag not in choices:
            self.issue(
                (*path, discriminator), tag, f"unknown {discriminator}; allowed values: {allowed}"
            )
            return value
        return self.model(choices[tag], value, path)


def convert_case_data(model: type[BaseModel], raw: Mapping[str, Any]) -> Conversion:
    """Convert the quantity strings of a raw case dictionary to SI floats.

    Parameters
    ----------
    model : type of pydantic.BaseModel
        The case model class (usually a :class:`~spaceflight.mission.quantity.CaseModel`).
    raw : mapping
        The dictionary read from the TOML file.

    Returns
    -------
    Conversion
        ``data``: the dictionary to validate with pydantic; ``issues``: every problem
        found (unknown keys, missing units, wrong dimensions, unknown union tags);
        ``si_units``: the SI unit of each converted key path.
    """
    walker = _Walker()
    data = walker.model(model, raw, ())
    return Conversion(data=data, issues=walker.issues, si_units=walker.si_units)
