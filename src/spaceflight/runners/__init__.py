"""spaceflight.runners layer: the registry of case kinds.

A case kind (the top-level ``kind = "..."`` of a case file) maps, in the one table
:data:`spaceflight.runners.registry.KINDS`, to its schema (the pydantic case model),
its runner (case -> :class:`~spaceflight.simulate.result.Result`), its plotter
(result -> PNG files) and the commands that apply to it. Nothing is imported until a
kind's part is asked for, so ``import spaceflight`` stays cheap.

To add a kind: write its schema in ``mission``, its runner in ``simulate`` or
``analysis``, its figures in ``plots``, and add one :class:`CaseKind` entry to
:data:`KINDS`.
"""

from __future__ import annotations

from spaceflight.runners.registry import (
    KINDS,
    CaseKind,
    find_kind,
    kind_names,
    kind_of_model,
    kinds_supporting,
    plotter_for_result,
)

__all__ = [
    "KINDS",
    "CaseKind",
    "find_kind",
    "kind_names",
    "kind_of_model",
    "kinds_supporting",
    "plotter_for_result",
]
