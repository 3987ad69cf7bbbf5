"""Figures of a point-mass (3-DoF) flight: the re-entry set of the Hermes study.

The set follows the seed study's figures (altitude, Mach number, lift, drag, angle of
attack and bank angle against time, a 3-D view, a ground track and a satellite view) and
adds the heat flux and dynamic pressure with their path-constraint limits. Quantities are
converted to display units (km, kN, kW/m^2, kPa) here only; the trajectory stays SI.

A multi-phase mission is drawn with each phase of the main body in its own colour and
each spawned body (a jettisoned stage) dashed, both named in a legend
(:mod:`spaceflight.plots.mission`); a single-phase run has neither.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from spaceflight.plots.mission import Body, Piece
    from spaceflight.simulate.result import Result

__all__ = ["PLOT_DIR", "TimeSeriesFigure", "TIME_SERIES", "plot_point_mass"]

#: Sub-directory of the output directory that receives the PNG files.
PLOT_DIR = "plots"


@dataclass(frozen=True)
class TimeSeriesFigure:
    """One quantity-against-time figure.

    Attributes
    ----------
    file_name : str
        PNG file name.
    column : str
        Trajectory column (SI, unit in the name).
    scale : float
        Factor from the column's SI unit to the display unit.
    label : str
        y-axis label with the display unit.
    unit : str
        Display unit (used in the limit's legend entry).
    title : str
        Figure title (the case name is prefixed).
    constraint : str or None
        Name of the summary constraint whose limit is drawn (same SI unit as ``column``).
    """

    file_name: str
    column: str
    scale: float
    label: str
    unit: str
    title: str
    constraint: str | None = None


TIME_SERIES: tuple[TimeSeriesFigure, ...] = (
    TimeSeriesFigure("altitude.png", "altitude_m", 1e-3, "Altitude [km]", "km", "Altitude"),
    TimeSeriesFigure("mach.png", "mach", 1.0, "Mach number [-]", "", "Mach number"),
    TimeSeriesFigure("lift.png", "lift_N", 1e-3, "Lift [kN]", "kN", "Lift"),
    TimeSeriesFigure("drag.png", "drag_N", 1e-3, "Drag [kN]", "kN", "Drag"),
    TimeSeriesFigure(
        "heat_flux.png",
        "heat_flux_W_m2",
        1e-3,
        r"Heat flux [kW/m$^2$]",
        r"kW/m$^2$",
        "Stagnation-point heat flux",
        "heat_flux",
    ),
    TimeSeriesFigure(
        "dynamic_pressure.png",
        "dynamic_pressure_Pa",
        1e-3,
        "Dynamic pressure [kPa]",
        "kPa",
        "Dynamic pressure",
        "dynamic_pressure",
    ),
)


def _constraint_limit(summary: Mapping[str, Any], name: str) -> float | None:
    """The limit of the summary constraint called ``name`` (SI), or None."""
    for constraint in summary.get("constraints", ()) or ():
        if not isinstance(constraint, Mapping):
            continue
        if constraint.get("name") == name:
            limit = constraint.get("limit")
            if isinstance(limit, (int, float)) and np.isfinite(limit):
                return float(limit)
    return None


def _time_axis(axes: Axes, extent_s: np.ndarray) -> None:
    """Label the time axis and set its limits to ``[first, last]`` time, [s]."""
    axes.set_xlabel("Time [s]")
    if np.all(np.isfinite(extent_s)) and extent_s[1] > extent_s[0]:
        axes.set_xlim(extent_s[0], extent_s[1])


def _draw_mission(
    axes: Axes,
    column: str,
    scale: float,
    pieces: Sequence[Piece],
    bodies: Sequence[Body],
    trajectory: Any,
    single_label: str | None = None,
    single_color: str | None = None,
) -> list[Any]:
    """Draw ``scale * column`` against time: the main body by phase, then each spawned
    body dashed; returns the lines drawn. A single piece is labelled ``single_label``
    and coloured ``single_color`` (when given)."""
    from spaceflight.plots.mission import BODY_LINESTYLE

    time_s = trajectory["time_s"].to_numpy(dtype=float)
    shown = scale * trajectory[column].to_numpy(dtype=float)
    lines: list[Any] = []
    for piece in pieces:
        single = len(pieces) == 1
        lines.extend(
            axes.plot(
                time_s[piece.rows],
                shown[piece.rows],
                color=(single_color or piece.color) if single else piece.color,
                label=single_label if single else piece.label,
            )
        )
    for body in bodies:
        if column in body.trajectory.columns:
            lines.extend(
                axes.plot(
                    body.trajectory["time_s"].to_numpy(dtype=float),
                    scale * body.trajectory[column].to_numpy(dtype=float),
                    color=body.color,
                    linestyle=BODY_LINESTYLE,
                    linewidth=1.3,
                    label=body.label,
                )
            )
    return lines


def _piece_color(pieces: Sequence[Piece], row: int) -> str:
    """Colour of the piece holding trajectory row ``row``."""
    for piece in pieces:
        if piece.rows.size and piece.rows[0] <= row <= piece.rows[-1]:
            return piece.color
    return pieces[0].color


def _plot_time_series(
    specs: Sequence[TimeSeriesFigure],
    trajectory: Any,
    summary: Mapping[str, Any],
    case_name: str,
    events: Sequence[Mapping[str, Any]],
    failure: str | None,
    plot_dir: Path,
    bodies: Sequence[Body] = (),
) -> list[Path]:
    """Write one PNG per spec, reusing one figure (the axes, ticks and event marks are
    built once; only the quantity's artists change), which is ~30 % faster than a new
    figure per quantity."""
    from spaceflight.plots.annotate import add_events, annotate_peak
    from spaceflight.plots.mission import phase_pieces, time_extent
    from spaceflight.plots.style import (
        LIMIT_COLOR,
        TITLE_ROOM_PT,
        add_footnote,
        new_figure,
        reserve_top,
        save_figure,
    )

    time_s = trajectory["time_s"].to_numpy(dtype=float)
    pieces = phase_pieces(trajectory)
    figure, axes = new_figure()
    # first: the event labels are placed on the time axis
    _time_axis(axes, time_extent(trajectory, bodies))
    labels_pt = add_events(axes, events)
    reserve_top(figure, TITLE_ROOM_PT + labels_pt)
    if failure:
        add_footnote(figure, _failure_note(failure))
    written: list[Path] = []
    for spec in specs:
        shown = spec.scale * trajectory[spec.column].to_numpy(dtype=float)
        limit = _constraint_limit(summary, spec.constraint) if spec.constraint else None
        artists: list[Any] = _draw_mission(
            axes, spec.column, spec.scale, pieces, bodies, trajectory, spec.title
        )
        if limit is not None:
            artists.append(
                axes.axhline(
                    spec.scale * limit,
                    color=LIMIT_COLOR,
                    linestyle="--",
                    linewidth=1.3,
                    label=f"Limit {spec.scale * limit:.4g} {spec.unit}",
                )
            )
            if np.any(np.isfinite(shown)):
                peak = int(np.nanargmax(shown))
                artists.extend(
                    axes.plot(
                        time_s[peak], shown[peak], "o", color=_piece_color(pieces, peak), ms=5
                    )
                )
                artists.append(
                    annotate_peak(
                        axes,
                        time_s[peak],
                        shown[peak],
                        f"max {shown[peak]:.4g} {spec.unit} at {time_s[peak]:.0f} s",
                    )
                )
        if limit is not None or len(pieces) > 1 or bodies:
            artists.append(axes.legend(loc="best", framealpha=0.9))
        axes.set_ylabel(spec.label)
        axes.set_title(
            f"{case_name}: {spec.title}" if case_name else spec.title, pad=6.0 + labels_pt
        )
        written.append(save_figure(figure, plot_dir / spec.file_name, release=False))
        for artist in artists:
            artist.remove()
        axes.relim()
        axes.set_autoscaley_on(True)
    figure.clear()
    return written


def _plot_angles(
    trajectory: Any,
    case_name: str,
    events: Sequence[Mapping[str, Any]],
    failure: str | None,
    path: Path,
    bodies: Sequence[Body] = (),
) -> Path:
    from spaceflight.plots.annotate import add_events
    from spaceflight.plots.mission import phase_pieces, time_extent
    from spaceflight.plots.style import (
        SECOND_COLOR,
        TITLE_ROOM_PT,
        TRAJECTORY_COLOR,
        add_footnote,
        new_figure,
        reserve_top,
        save_figure,
    )

    pieces = phase_pieces(trajectory)
    figure, (top, bottom) = new_figure(
        2,
        1,
        figsize=(6.4, 5.0),
        sharex=True,
        margins={"left": 0.115, "right": 0.975, "bottom": 0.1, "top": 0.93, "hspace": 0.1},
    )
    _draw_mission(
        top, "angle_of_attack_deg", 1.0, pieces, bodies, trajectory, None, TRAJECTORY_COLOR
    )
    top.set_ylabel("Angle of attack [deg]")
    _draw_mission(bottom, "bank_angle_deg", 1.0, pieces, bodies, trajectory, None, SECOND_COLOR)
    bottom.set_ylabel("Bank angle [deg]")
    if len(pieces) > 1 or bodies:
        top.legend(loc="best", framealpha=0.9)
    # first: the event labels are placed on the time axis
    _time_axis(bottom, time_extent(trajectory, bodies))
    labels_pt = add_events(top, events)
    add_events(bottom, events, label=False)
    reserve_top(figure, TITLE_ROOM_PT + labels_pt)
    top.set_title(
        f"{case_name}: angle of attack and bank angle"
        if case_name
        else "Angle of attack and bank angle",
        pad=6.0 + labels_pt,
    )
    if failure:
        add_footnote(figure, _failure_note(failure))
    return save_figure(figure, path)


def _failure_note(failure: str) -> str:
    text = " ".join(failure.split())
    return "Run stopped: " + (text if len(text) <= 110 else text[:107] + "...")


def plot_point_mass(result: Result, out_dir: Path) -> list[Path]:
    """Write the point-mass flight figures to ``out_dir/plots/``.

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        A point-mass result. Its trajectory uses the DESIGN.md columns (``time_s``,
        ``altitude_m``, ``latitude_deg``, ``longitude_deg``, ``mach``,
        ``angle_of_attack_deg``, ``bank_angle_deg``, ``lift_N``, ``drag_N``,
        ``dynamic_pressure_Pa``, ``heat_flux_W_m2``, ...); a figure whose columns are
        missing is skipped. Events in ``summary["events"]`` are drawn as labelled dotted
        lines; the limits of the ``"heat_flux"`` and ``"dynamic_pressure"`` constraints
        in ``summary["constraints"]`` (SI: W/m^2, Pa) as dashed lines. A failed run is
        plotted up to its failure, with the message as a footnote. A trajectory whose
        ``phase`` column names several phases is drawn one colour per phase, named in a
        legend; the spawned bodies of ``result.extras["bodies"]`` are drawn dashed on
        every figure whose columns they have, named in the legend, their end points
        labelled on the ground track (``"stage-1 impact, 27.6 km"``), which is then
        zoomed onto the mission.
    out_dir : pathlib.Path
        Run output directory; figures go to ``out_dir / "plots"`` (created).

    Returns
    -------
    list of pathlib.Path
        The PNG files written: ``altitude.png``, ``mach.png``, ``lift.png``,
        ``drag.png``, ``heat_flux.png``, ``dynamic_pressure.png``, ``aoa_bank.png``,
        ``groundtrack.png``, ``view3d.png``, ``satellite.png`` (those whose columns
        exist). Empty when the trajectory has no rows or no ``time_s``.
    """
    from spaceflight.plots.groundtrack import plot_groundtrack
    from spaceflight.plots.mission import mission_bodies, phase_pieces
    from spaceflight.plots.parallel import render_two
    from spaceflight.plots.style import figure_style
    from spaceflight.plots.view3d import plot_satellite_view, plot_view3d

    trajectory = result.trajectory
    if len(trajectory) == 0 or "time_s" not in trajectory.columns:
        return []
    plot_dir = Path(out_dir) / PLOT_DIR
    summary = result.summary or {}
    events = [e for e in summary.get("events", ()) or () if isinstance(e, Mapping)]
    case_name = result.case_name
    failure = result.failure
    columns = set(trajectory.columns)
    bodies = mission_bodies(result)
    prefix = f"{case_name}: " if case_name else ""

    def time_series() -> list[Path]:
        written: list[Path] = []
        with figure_style():
            specs = [spec for spec in TIME_SERIES if spec.column in columns]
            if specs:
                written.extend(
                    _plot_time_series(
                        specs, trajectory, summary, case_name, events, failure, plot_dir, bodies
                    )
                )
        return written

    def angles_and_maps() -> list[Path]:
        written: list[Path] = []
        with figure_style():
            if {"angle_of_attack_deg", "bank_angle_deg"} <= columns:
                written.append(
                    _plot_angles(
                        trajectory,
                        case_name,
                        events,
                        failure,
                        plot_dir / "aoa_bank.png",
                        bodies,
                    )
                )
            if {"latitude_deg", "longitude_deg"} <= columns:
                written.append(
                    plot_groundtrack(
                        trajectory,
                        plot_dir / "groundtrack.png",
                        title=f"{prefix}ground track",
                        events=events,
                        bodies=bodies,
                        zoom=bool(bodies) or len(phase_pieces(trajectory)) > 1,
                    )
                )
            if {"latitude_deg", "longitude_deg", "altitude_m"} <= columns:
                written.append(
                    plot_view3d(
                        trajectory,
                        plot_dir / "view3d.png",
                        title=f"{prefix}3-D view",
                        bodies=bodies,
                    )
                )
                written.append(
                    plot_satellite_view(
                        trajectory,
                        plot_dir / "satellite.png",
                        title=f"{prefix}satellite view",
                        bodies=bodies,
                    )
                )
        return written

    plot_dir.mkdir(parents=True, exist_ok=True)
    return render_two(time_series, angles_and_maps)
