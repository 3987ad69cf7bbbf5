"""Phases and spawned bodies of a multi-phase point-mass mission, as the figures draw them.

- the main body's trajectory is cut into its phases (the ``phase`` column, contiguous
  runs of one name) and each phase is drawn in its own colour, named in the legend
  ("stage-2 phase"); a one-phase trajectory is one piece in the usual trajectory colour
  with no phase legend, so single-phase figures look as they always have;
- each spawned body (a jettisoned stage flown on its own, ``result.extras["bodies"]``
  with its row of ``result.summary["bodies"]``) is drawn dashed in its own colour,
  named in the legend ("stage-1 (separated)"), its impact point marked on the maps.

The pieces overlap by one sample (the first sample of the next phase closes the
previous piece), so a phased line has no gaps.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from spaceflight.plots.style import TRAJECTORY_COLOR

if TYPE_CHECKING:
    import pandas as pd

    from spaceflight.simulate.result import Result

__all__ = [
    "BODY_COLORS",
    "BODY_LINESTYLE",
    "PHASE_COLORS",
    "Body",
    "Piece",
    "mission_bodies",
    "phase_pieces",
    "time_extent",
]

#: Colours of successive phases of the main body (the first is the trajectory colour;
#: none is the start green, end red or limit orange of the figures).
PHASE_COLORS: tuple[str, ...] = (TRAJECTORY_COLOR, "#17a2b8", "#7d3c98", "#1e8449", "#b7950b")
#: Colours of spawned bodies, in spawn order.
BODY_COLORS: tuple[str, ...] = ("0.35", "#a04000", "#5d6d7e", "#78281f", "#c71585")
#: Line style of spawned bodies.
BODY_LINESTYLE = "--"


@dataclass(frozen=True)
class Piece:
    """One phase of the main body's trajectory, as drawn.

    Attributes
    ----------
    label : str or None
        Legend entry (``"coast phase"``); the single-phase label when the trajectory has
        one phase; None for a later piece of a phase already named.
    color : str
        Line colour.
    rows : numpy.ndarray
        Positional row indices of the trajectory in this piece (plus the first row of the
        next piece).
    """

    label: str | None
    color: str
    rows: npt.NDArray[np.intp]


@dataclass(frozen=True)
class Body:
    """A spawned body as the figures draw it.

    Attributes
    ----------
    name : str
        The body's name (``summary["bodies"][i]["name"]``).
    trajectory : pandas.DataFrame
        Its samples (same columns as the main trajectory, SI).
    color : str
        Line colour.
    label : str
        Legend entry, ``"<name> (separated)"``.
    end_label : str or None
        Label of its last point on the maps (``"stage-1 impact, 27.6 km"`` with the
        impact's downrange distance from the launch point), None without a summary row.
    """

    name: str
    trajectory: pd.DataFrame
    color: str
    label: str
    end_label: str | None


def phase_pieces(trajectory: pd.DataFrame, single_label: str | None = None) -> list[Piece]:
    """Cut the main trajectory into its phases, one colour and legend entry each.

    Parameters
    ----------
    trajectory : pandas.DataFrame
        The main body's samples; its optional ``phase`` column names each sample's phase.
    single_label : str, optional
        Label of the one piece of a trajectory without phases or with one phase only.

    Returns
    -------
    list of Piece
        In time order; a single piece in :data:`~spaceflight.plots.style.TRAJECTORY_COLOR`
        when there is no more than one phase. A phase met twice keeps its colour and is
        named once.
    """
    rows = len(trajectory)
    if "phase" not in trajectory.columns or rows == 0:
        return [Piece(single_label, TRAJECTORY_COLOR, np.arange(rows))]
    names = trajectory["phase"].astype(str).to_numpy()
    starts = np.concatenate(([0], np.flatnonzero(names[1:] != names[:-1]) + 1))
    if starts.size == 1:
        return [Piece(single_label, TRAJECTORY_COLOR, np.arange(rows))]
    stops = np.concatenate((starts[1:] + 1, [rows]))  # one sample into the next phase
    colors: dict[str, str] = {}
    pieces: list[Piece] = []
    for start, stop in zip(starts, stops, strict=True):
        name = str(names[start])
        label = None if name in colors else f"{name} phase"
        color = colors.setdefault(name, PHASE_COLORS[len(colors) % len(PHASE_COLORS)])
        pieces.append(Piece(label, color, np.arange(start, stop)))
    return pieces


def _end_label(name: str, row: Mapping[str, Any]) -> str:
    event = str(row.get("end_event") or "end")
    downrange = row.get("impact_downrange_km")
    if event == "impact" and isinstance(downrange, (int, float)) and np.isfinite(downrange):
        return f"{name} impact, {downrange:.1f} km"
    return f"{name} {event}"


def _spawn_time(row: Mapping[str, Any]) -> float:
    """A body's spawn time, [s]; infinite when not known (sorted last)."""
    value = row.get("spawn_time_s")
    return float(value) if isinstance(value, (int, float)) and np.isfinite(value) else np.inf


def mission_bodies(result: Result) -> list[Body]:
    """The spawned bodies of a run with samples to draw, in spawn order.

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        The run; bodies come from ``result.extras["bodies"]`` (``{name: DataFrame}``)
        and their summary rows from ``result.summary["bodies"]``.

    Returns
    -------
    list of Body
        Empty for a run without spawned bodies; bodies without a ``time_s`` column or
        rows are left out.
    """
    frames = (result.extras or {}).get("bodies") or {}
    rows = {
        str(row.get("name")): row
        for row in (result.summary or {}).get("bodies", ()) or ()
        if isinstance(row, Mapping)
    }
    order = sorted(frames, key=lambda name: _spawn_time(rows.get(name, {})))
    bodies: list[Body] = []
    for name in order:
        frame = frames[name]
        if frame is None or len(frame) == 0 or "time_s" not in frame.columns:
            continue
        row = rows.get(name)
        bodies.append(
            Body(
                name=name,
                trajectory=frame,
                color=BODY_COLORS[len(bodies) % len(BODY_COLORS)],
                label=f"{name} (separated)",
                end_label=_end_label(name, row) if row is not None else None,
            )
        )
    return bodies


def time_extent(trajectory: pd.DataFrame, bodies: Sequence[Body]) -> npt.NDArray[np.float64]:
    """First and last time of the main body and its spawned bodies, [s].

    Parameters
    ----------
    trajectory : pandas.DataFrame
        The main body's samples (``time_s``, [s]).
    bodies : sequence of Body
        Spawned bodies.

    Returns
    -------
    numpy.ndarray
        ``[t_first, t_last]``, [s] (NaN where no time is finite).
    """
    times = [trajectory["time_s"].to_numpy(dtype=float)]
    times.extend(body.trajectory["time_s"].to_numpy(dtype=float) for body in bodies)
    joined = np.concatenate(times)
    joined = joined[np.isfinite(joined)]
    if joined.size == 0:
        return np.array([np.nan, np.nan])
    return np.array([joined.min(), joined.max()])
