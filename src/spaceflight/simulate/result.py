"""The immutable result of a run, and the builder of its ``summary.json`` dictionary."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import pandas as pd


@dataclass(frozen=True)
class Event:
    """An event located during a run.

    Parameters
    ----------
    name : str
        Event name (``"target_reached"``, ``"skip_out"``, ``"impact"``, ...).
    time_s : float
        Time of the event since the start of the run, [s].
    """

    name: str
    time_s: float


@dataclass(frozen=True)
class ConstraintReport:
    """A monitored path constraint: its limit, the peak value reached and when."""

    name: str
    limit: float
    max: float
    time_of_max_s: float

    @property
    def satisfied(self) -> bool:
        """True when the peak stays at or below the limit."""
        return bool(self.max <= self.limit)

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "limit": float(self.limit),
            "max": float(self.max),
            "time_of_max_s": float(self.time_of_max_s),
            "satisfied": self.satisfied,
        }


@dataclass(frozen=True)
class Result:
    """What a run returns: plain data, no behaviour beyond accessors.

    Attributes
    ----------
    case_name : str
        Name of the case that produced it.
    kind : str
        The case kind (``"point-mass"``, ``"attitude"``, ``"cr3bp"``, ...), used by the
        plotting layer to pick the figures.
    trajectory : pandas.DataFrame
        Time history; every column name carries its unit (``altitude_m``).
    summary : dict
        The dictionary written to ``summary.json`` (see :func:`make_summary`).
    failure : str or None
        When the run stopped on a physics failure: the time and the cause. The
        trajectory then holds what was computed up to the failure.
    extras : dict
        Study-specific data for plots (sweep tables, charts) that are not time series.
    """

    case_name: str
    kind: str
    trajectory: pd.DataFrame
    summary: dict[str, Any]
    failure: str | None = None
    extras: Mapping[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when the run finished without a physics failure."""
        return self.failure is None


def _clean(value: Any) -> Any:
    """Convert NumPy scalars to plain floats for JSON; NaN becomes None."""
    try:
        f = float(value)
    except (TypeError, ValueError):
        return value
    return None if math.isnan(f) else f


def make_summary(
    case_name: str,
    trajectory: pd.DataFrame,
    events: Iterable[Event] = (),
    constraints: Sequence[ConstraintReport] = (),
    extra: Mapping[str, Any] | None = None,
    failure: str | None = None,
) -> dict[str, Any]:
    """Build the ``summary.json`` dictionary of the DESIGN.md contract.

    Parameters
    ----------
    case_name : str
        Case name.
    trajectory : pandas.DataFrame
        Time history with unit-suffixed columns; its numeric columns give
        ``final``, ``max`` and ``min``.
    events : iterable of Event
        Events in the order they occurred.
    constraints : sequence of ConstraintReport
        Monitored path constraints.
    extra : mapping, optional
        Study-specific keys merged at the top level.
    failure : str, optional
        Physics-failure message, stored under ``"failure"``.

    Returns
    -------
    dict
        ``{"case", "events", "final", "max", "min", "constraints", ...}``.
    """
    numeric = trajectory.select_dtypes("number")
    summary: dict[str, Any] = {
        "case": case_name,
        "events": [{"name": e.name, "time_s": float(e.time_s)} for e in events],
        "final": {c: _clean(v) for c, v in numeric.iloc[-1].items()} if len(numeric) else {},
        "max": {c: _clean(v) for c, v in numeric.max().items()} if len(numeric) else {},
        "min": {c: _clean(v) for c, v in numeric.min().items()} if len(numeric) else {},
        "constraints": [c.as_dict() for c in constraints],
    }
    if failure is not None:
        summary["failure"] = failure
    if extra:
        summary.update(extra)
    return summary
