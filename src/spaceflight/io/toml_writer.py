"""A small TOML 1.0 writer for case files (the standard library only reads TOML).

:func:`dumps` writes nested tables as ``[section]`` headers, arrays of tables as
``[[section]]``, small flat tables (such as ``{ values = [...], unit = "deg" }``) inline,
and strings, booleans, integers, floats, dates and arrays as TOML values. What it writes
reads back with :mod:`tomllib` to an equal dictionary. Comments of the original file are
not kept.

References
----------
.. [1] TOML v1.0.0 specification, https://toml.io/en/v1.0.0
"""

from __future__ import annotations

import datetime as _dt
import math
import re
from collections.abc import Mapping
from typing import Any

__all__ = ["dumps"]

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")
_INLINE_MAX = 88
_ESCAPES = {
    '"': '\\"',
    "\\": "\\\\",
    "\b": "\\b",
    "\t": "\\t",
    "\n": "\\n",
    "\f": "\\f",
    "\r": "\\r",
}


def _key(key: str) -> str:
    if not isinstance(key, str):
        raise ValueError(f"TOML keys must be strings, got {key!r}")
    return key if _BARE_KEY.fullmatch(key) else _string(key)


def _string(text: str) -> str:
    out = []
    for char in text:
        if char in _ESCAPES:
            out.append(_ESCAPES[char])
        elif ord(char) < 0x20 or ord(char) == 0x7F:
            out.append(f"\\u{ord(char):04x}")
        else:
            out.append(char)
    return '"' + "".join(out) + '"'


def _float(value: float) -> str:
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    text = repr(value)
    return text if any(c in text for c in ".en") else text + ".0"


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return _float(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, (_dt.datetime, _dt.date, _dt.time)):
        return value.isoformat()
    if isinstance(value, Mapping):
        items = ", ".join(f"{_key(k)} = {_value(v)}" for k, v in value.items())
        return "{ " + items + " }" if items else "{}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    if hasattr(value, "item"):  # NumPy scalar
        return _value(value.item())
    raise ValueError(f"cannot write {value!r} (type {type(value).__name__}) as a TOML value")


def _is_table_array(value: Any) -> bool:
    return (
        isinstance(value, (list, tuple))
        and bool(value)
        and all(isinstance(v, Mapping) for v in value)
    )


def _inline_ok(key: str, value: Mapping[str, Any]) -> bool:
    """Small tables with no nested tables are written inline."""
    if any(isinstance(v, Mapping) or _is_table_array(v) for v in value.values()):
        return False
    return len(f"{key} = {_value(value)}") <= _INLINE_MAX


def _table(data: Mapping[str, Any], prefix: str, lines: list[str]) -> None:
    subtables: list[tuple[str, Any]] = []
    for key, value in data.items():
        if isinstance(value, Mapping) and not _inline_ok(key, value):
            subtables.append((key, value))
        elif _is_table_array(value):
            subtables.append((key, value))
        else:
            lines.append(f"{_key(key)} = {_value(value)}")
    for key, value in subtables:
        name = f"{prefix}.{_key(key)}" if prefix else _key(key)
        if isinstance(value, Mapping):
            if lines:
                lines.append("")
            lines.append(f"[{name}]")
            _table(value, name, lines)
        else:
            for item in value:
                if lines:
                    lines.append("")
                lines.append(f"[[{name}]]")
                _table(item, name, lines)


def dumps(data: Mapping[str, Any]) -> str:
    """Write a dictionary as a TOML document.

    Parameters
    ----------
    data : mapping
        Nested dictionaries (tables), lists (arrays; a list of dictionaries becomes an
        array of tables), strings, booleans, integers, floats and dates.

    Returns
    -------
    str
        The TOML text, ending with a newline.

    Raises
    ------
    ValueError
        If a key is not a string or a value has no TOML form.
    """
    if not isinstance(data, Mapping):
        raise ValueError(f"data must be a mapping (a TOML table), got {type(data).__name__}")
    lines: list[str] = []
    _table(data, "", lines)
    return "\n".join(lines) + "\n"
