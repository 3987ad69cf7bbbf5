"""Translate pydantic validation errors into case-file issues (key path, value, allowed).

Pydantic reports an error location as a tuple that mixes table keys, array indices and
the tags of union members. :func:`issues_from_validation_error` follows that location
through the dictionary pydantic validated, keeps the parts that are keys or indices, and
reads the value the user wrote from the raw case dictionary, so the message names what
is in the file (``'-5 km'``) rather than the converted SI float.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

from pydantic import ValidationError

from spaceflight.io.case_convert import is_unit_table
from spaceflight.io.errors import NO_VALUE, CaseIssue, format_key_path
from spaceflight.mission.quantity import FieldError

__all__ = ["issues_from_validation_error", "related"]

_TABLE_TYPES = {"model_type", "dict_type", "model_attributes_type", "dataclass_type"}


def _follow(loc: tuple[Any, ...], data: Any) -> tuple[str | int, ...]:
    """Keep the parts of a pydantic location that are keys or indices of ``data``."""
    parts: list[str | int] = []
    current = data
    for position, item in enumerate(loc):
        last = position == len(loc) - 1
        if isinstance(current, Mapping) and item in current:
            current = current[item]
            parts.append(item)
        elif (
            isinstance(current, (list, tuple))
            and isinstance(item, int)
            and 0 <= item < len(current)
        ):
            current = current[item]
            parts.append(item)
        elif last and isinstance(item, (str, int)):
            parts.append(item)
            current = NO_VALUE
        # anything else is a union tag or a validator name: not part of the key path
    return tuple(parts)


def _raw_value(parts: tuple[str | int, ...], raw: Any) -> Any:
    current = raw
    for part in parts:
        if is_unit_table(current) and isinstance(part, int):
            current = current["values"]
        if isinstance(current, Mapping) and part in current:
            current = current[part]
        elif isinstance(current, list) and isinstance(part, int) and 0 <= part < len(current):
            current = current[part]
        else:
            return NO_VALUE
    return NO_VALUE if isinstance(current, Mapping) else current


def _expected(error: Mapping[str, Any], parts: tuple[str | int, ...]) -> str:
    kind = error.get("type", "")
    ctx = error.get("ctx") or {}
    message = str(error.get("msg", "invalid value"))
    last = parts[-1] if parts else ""
    if kind == "missing":
        return "required key is missing"
    if kind == "extra_forbidden":
        return f"unknown key {last!r}"
    if kind == "literal_error" and "expected" in ctx:
        return f"expected one of: {ctx['expected']}"
    if kind == "union_tag_invalid":
        return (
            f"unknown {ctx.get('discriminator', 'tag')} {ctx.get('tag')!r}; "
            f"allowed values: {ctx.get('expected_tags', '?')}"
        )
    if kind == "union_tag_not_found":
        return f"required key {ctx.get('discriminator', 'type')!r} is missing"
    if kind in _TABLE_TYPES:
        return "expected a table (a [section] or an inline table { ... })"
    if kind == "list_type":
        return "expected an array [ ... ]"
    for prefix in ("Value error, ", "Assertion failed, "):
        if message.startswith(prefix):
            return message[len(prefix) :]
    if kind == "finite_number":
        return "expected a finite number (not nan or inf)"
    if message.startswith("Input should be "):
        return "should be " + message[len("Input should be ") :]
    return message


_BOUNDS = {
    "greater_than": ("gt", "greater than"),
    "greater_than_equal": ("ge", "greater than or equal to"),
    "less_than": ("lt", "less than"),
    "less_than_equal": ("le", "less than or equal to"),
}


def _bound(error: Mapping[str, Any], si_unit: str | None) -> str | None:
    """A range error with its bound in the key's unit: ``should be less than or equal to
    90 deg`` (angles in degrees), ``should be greater than 0 s``; None for other errors."""
    kind = error.get("type", "")
    if kind not in _BOUNDS:
        return None
    name, words = _BOUNDS[kind]
    value = (error.get("ctx") or {}).get(name)
    if not isinstance(value, (int, float)):
        return None
    if si_unit == "rad":
        return f"should be {words} {math.degrees(value):.10g} deg"
    unit = f" {si_unit}" if si_unit else ""
    return f"should be {words} {value:.10g}{unit}"


def _split(key: str) -> tuple[str | int, ...]:
    """``"a.b[2]"`` -> ``("a", "b", 2)``."""
    parts: list[str | int] = []
    for piece in key.split("."):
        name, _, rest = piece.partition("[")
        parts.append(name)
        parts += [int(i) for i in rest.replace("]", "[").split("[") if i.isdigit()]
    return tuple(parts)


def issues_from_validation_error(
    error: ValidationError, data: Any, raw: Any, si_units: Mapping[str, str]
) -> list[CaseIssue]:
    """Case issues for the entries of a pydantic :class:`~pydantic.ValidationError`.

    Parameters
    ----------
    error : pydantic.ValidationError
        The error raised by ``model_validate(data)``.
    data : Any
        The (converted) dictionary that was validated.
    raw : Any
        The raw case dictionary the user wrote, for the values quoted in the messages.
    si_units : mapping of str to str
        SI unit of each converted key path; a bound in SI is then marked as such.

    Returns
    -------
    list of CaseIssue
        One issue per error entry, in pydantic's order.
    """
    issues = []
    for entry in error.errors(include_url=False):
        parts = _follow(tuple(entry.get("loc", ())), data)
        cause = (entry.get("ctx") or {}).get("error")
        if isinstance(cause, FieldError):
            parts = (*parts, *_split(cause.key))
        key_path = format_key_path(parts)
        expected = cause.expected if isinstance(cause, FieldError) else _expected(entry, parts)
        bound = _bound(entry, si_units.get(key_path))
        if bound is not None:
            expected = bound
        elif key_path in si_units and entry.get("type") not in ("missing", "extra_forbidden"):
            expected += f" (compared in {si_units[key_path]})"
        value = NO_VALUE if entry.get("type") == "missing" else _raw_value(parts, raw)
        issues.append(CaseIssue(key_path, value, expected))
    return issues


def related(path: str, others: Iterable[str]) -> bool:
    """True when key path ``path`` equals, contains or lies inside one of ``others``."""
    for other in others:
        if path == other or not path or not other:
            return True
        for longer, shorter in ((path, other), (other, path)):
            if longer.startswith(shorter) and longer[len(shorter)] in ".[":
                return True
    return False
