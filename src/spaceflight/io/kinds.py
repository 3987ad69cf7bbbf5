"""Case kinds: the top-level ``kind = "..."`` of a case file selects its schema.

The kinds themselves are declared once, in :data:`spaceflight.runners.registry.KINDS`;
this module turns a missing or unknown ``kind`` into a :class:`CaseError` that lists
the allowed kinds.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from spaceflight.io.errors import NO_VALUE, CaseError
from spaceflight.runners.registry import find_kind, kind_names

if TYPE_CHECKING:
    from pydantic import BaseModel

__all__ = ["allowed_kinds", "model_class_for"]


def allowed_kinds() -> list[str]:
    """The case kinds a case file may declare, in documentation order."""
    return kind_names()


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
    allowed = ", ".join(repr(k) for k in kind_names())
    if kind is NO_VALUE:
        raise CaseError("kind", NO_VALUE, f"required key is missing; allowed kinds: {allowed}")
    entry = find_kind(kind)
    if entry is None:
        raise CaseError("kind", kind, f"unknown kind; allowed kinds: {allowed}")
    return entry.schema()
