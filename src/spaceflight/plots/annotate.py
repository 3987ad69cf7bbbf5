"""Labels placed so that they neither hide the data nor run off the figure.

- :func:`add_events`: event names above the top of a time axis (outside the data area,
  no background box), events close in time merged into one label, labels that would
  still touch stacked into rows;
- :func:`annotate_peak`: the "max ... at ... s" label on the side of the peak that has
  room;
- :func:`format_latitude`, :func:`format_longitude`: ``6.9° N``, ``70.7° W``.

Label extents are measured with the figure's own renderer
(:meth:`matplotlib.text.Text.get_window_extent`), so the placement holds for any font.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from spaceflight.plots.style import EVENT_COLOR

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.text import Annotation
    from matplotlib.transforms import Bbox

__all__ = [
    "EVENT_FONT_SIZE",
    "add_events",
    "annotate_clear",
    "annotate_peak",
    "event_groups",
    "format_latitude",
    "format_longitude",
]

#: Font size of event labels, [pt].
EVENT_FONT_SIZE = 7.5
#: Height of one row of event labels above the axes, [pt].
EVENT_ROW_HEIGHT_PT = 10.0
#: Gap between two labels of one row, [px at the figure dpi].
_LABEL_GAP_PX = 4.0


def event_groups(events: Sequence[Mapping[str, Any]], close: float) -> list[tuple[float, str]]:
    """Merge events nearer in time than ``close`` into one ``(time, "a, b")`` label.

    Parameters
    ----------
    events : sequence of mapping
        The summary's ``"events"``: ``{"name": str, "time_s": float}`` each; entries
        without a finite ``time_s`` are skipped.
    close : float
        Events within this time of the first event of a group join the group, [s].

    Returns
    -------
    list of tuple
        ``(time_s of the group's first event, names joined by ", ")``, in time order.
    """
    timed = sorted(
        (float(e["time_s"]), str(e.get("name", "")))
        for e in events
        if isinstance(e.get("time_s"), (int, float)) and np.isfinite(e["time_s"])
    )
    groups: list[tuple[float, list[str]]] = []
    for time_s, name in timed:
        if groups and time_s - groups[-1][0] <= close:
            if name not in groups[-1][1]:
                groups[-1][1].append(name)
        else:
            groups.append((time_s, [name]))
    return [(time_s, ", ".join(names)) for time_s, names in groups]


def add_events(axes: Axes, events: Sequence[Mapping[str, Any]], label: bool = True) -> float:
    """Mark events as dotted vertical lines, named above the top of the axes.

    Call it after the x limits are final (the labels are placed in data coordinates).
    The names sit in rows above the axes, clear of the curves; reserve the returned
    height above the axes (title ``pad``, figure top margin).

    Parameters
    ----------
    axes : matplotlib.axes.Axes
        Axes whose x axis is time, [s].
    events : sequence of mapping
        The summary's ``"events"`` list: ``{"name": str, "time_s": float}`` each. Entries
        without a finite ``time_s`` are skipped.
    label : bool
        Write the event names (False draws the lines only).

    Returns
    -------
    float
        Height the labels take above the axes, [pt]; 0 without labels.
    """
    from matplotlib.transforms import offset_copy

    x_min, x_max = sorted(axes.get_xlim())
    groups = event_groups(events, 0.01 * (x_max - x_min))
    drawn = [
        float(e["time_s"])
        for e in events
        if isinstance(e.get("time_s"), (int, float)) and np.isfinite(e["time_s"])
    ]
    for time_s in drawn:
        axes.axvline(time_s, color=EVENT_COLOR, linestyle=":", linewidth=1.0, zorder=1)
    if not label or not groups:
        return 0.0
    figure = axes.figure
    renderer = figure.canvas.get_renderer()
    base = axes.get_xaxis_transform()  # x in data, y in axes fraction
    rows: list[list[tuple[float, float]]] = []  # per row: occupied pixel spans
    for time_s, text in groups:
        if not x_min <= time_s <= x_max:
            continue
        right_half = (time_s - x_min) > 0.5 * (x_max - x_min)
        for row_index in range(len(groups)):
            if row_index == len(rows):
                rows.append([])
            transform = offset_copy(
                base,
                fig=figure,
                x=-2.0 if right_half else 2.0,
                y=2.0 + EVENT_ROW_HEIGHT_PT * row_index,
                units="points",
            )
            artist = axes.text(
                time_s,
                1.0,
                text,
                transform=transform,
                ha="right" if right_half else "left",
                va="bottom",
                fontsize=EVENT_FONT_SIZE,
                color="0.3",
                clip_on=False,
            )
            extent = artist.get_window_extent(renderer)
            span = (extent.x0 - _LABEL_GAP_PX, extent.x1 + _LABEL_GAP_PX)
            if all(span[1] <= a or span[0] >= b for a, b in rows[row_index]):
                rows[row_index].append(span)
                break
            artist.remove()
    used = sum(1 for row in rows if row)
    return 2.0 + EVENT_ROW_HEIGHT_PT * used


def annotate_peak(
    axes: Axes, time_s: float, value: float, text: str, fontsize: float = 8.0
) -> Annotation:
    """Label a maximum on the side of the point that has room inside the axes.

    Parameters
    ----------
    axes : matplotlib.axes.Axes
        Axes of the curve; its limits should be final.
    time_s, value : float
        The peak in data coordinates.
    text : str
        The label.
    fontsize : float
        Font size, [pt].

    Returns
    -------
    matplotlib.text.Annotation
        The label: left of the point when the point is in the right half of the axes,
        right of it otherwise; below the point (a maximum has the curve beneath it on
        both sides, but the axes' top margin above it is narrow).
    """
    x_min, x_max = sorted(axes.get_xlim())
    right_half = (time_s - x_min) > 0.5 * (x_max - x_min)
    return axes.annotate(
        text,
        (time_s, value),
        xytext=(-7.0 if right_half else 7.0, -4.0),
        textcoords="offset points",
        ha="right" if right_half else "left",
        va="top",
        fontsize=fontsize,
    )


def _clear_offsets(step_pt: float = 9.0, rings: int = 5) -> list[tuple[float, float, str, str]]:
    """Label offsets to try, nearest first: the four corners, then further up and down."""
    offsets = []
    for ring in range(rings):
        lift = 3.0 + step_pt * ring
        for dx, ha in ((3.0, "left"), (-3.0, "right")):
            offsets.append((dx, lift, ha, "bottom"))
            offsets.append((dx, -lift, ha, "top"))
    return offsets


def annotate_clear(
    axes: Axes, text: str, xy: tuple[float, float], taken: list[Bbox], **style: Any
) -> Annotation:
    """Label a point where the label touches no label in ``taken`` and stays in the axes.

    Offsets are tried nearest first (the four corners of the point, then rows further
    up and down); the first one clear of the labels already placed wins and its extent
    is appended to ``taken``. Call it after the axes limits and aspect are final.

    Parameters
    ----------
    axes : matplotlib.axes.Axes
        The axes.
    text : str
        The label.
    xy : tuple of float
        The point, in data coordinates.
    taken : list of matplotlib.transforms.Bbox
        Extents of the labels placed so far, [px]; updated.
    **style
        Text properties (``fontsize``, ``color``...).

    Returns
    -------
    matplotlib.text.Annotation
        The label (at the nearest offset when none is clear).
    """
    renderer = axes.figure.canvas.get_renderer()
    inside = axes.get_window_extent(renderer)
    for dx, dy, ha, va in _clear_offsets():
        label = axes.annotate(
            text, xy, xytext=(dx, dy), textcoords="offset points", ha=ha, va=va, **style
        )
        box = label.get_window_extent(renderer)
        fits = (
            box.x0 >= inside.x0
            and box.x1 <= inside.x1
            and box.y0 >= inside.y0
            and box.y1 <= inside.y1
        )
        if fits and not any(box.overlaps(other) for other in taken):
            taken.append(box)
            return label
        label.remove()
    label = axes.annotate(
        text, xy, xytext=(3.0, 3.0), textcoords="offset points", ha="left", va="bottom", **style
    )
    taken.append(label.get_window_extent(renderer))
    return label


def format_latitude(latitude_deg: float, decimals: int = 1) -> str:
    """``"6.9° N"`` or ``"12.0° S"`` for a latitude in degrees (north positive)."""
    hemisphere = "N" if latitude_deg >= 0.0 else "S"
    return f"{abs(latitude_deg):.{decimals}f}° {hemisphere}"


def format_longitude(longitude_deg: float, decimals: int = 1) -> str:
    """``"70.7° W"`` or ``"12.0° E"`` for an east longitude in degrees (any range)."""
    wrapped = float(np.mod(longitude_deg + 180.0, 360.0) - 180.0)
    rounded = round(wrapped, decimals)
    if abs(rounded) in (0.0, 180.0):
        return f"{abs(rounded):.{decimals}f}°"
    hemisphere = "E" if rounded > 0.0 else "W"
    return f"{abs(rounded):.{decimals}f}° {hemisphere}"
