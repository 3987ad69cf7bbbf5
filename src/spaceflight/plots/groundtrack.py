"""Ground track on an equirectangular world map with Natural Earth coastlines.

The coastlines are the public-domain Natural Earth 1:110m coastline
(``src/spaceflight/data/ne_110m_coastline.geojson``, 134 LineStrings, WGS-84 lon/lat);
figures using them carry the credit "Made with Natural Earth". No map library and no
download are needed.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.axes import Axes

    from spaceflight.plots.mission import Body

COASTLINE_RESOURCE = "ne_110m_coastline.geojson"
NATURAL_EARTH_CREDIT = "Made with Natural Earth (naturalearthdata.com), 1:110m coastline."

FloatArray = npt.NDArray[np.float64]
Segment = tuple[FloatArray, FloatArray]


@lru_cache(maxsize=1)
def load_coastlines() -> tuple[FloatArray, ...]:
    """Read the shipped Natural Earth 1:110m coastline.

    Returns
    -------
    tuple of numpy.ndarray
        One read-only ``(n, 2)`` array per line: columns longitude and latitude, [deg]
        (WGS-84 geodetic, longitude in [-180, 180]).

    References
    ----------
    Natural Earth, "1:110m Physical Vectors: Coastline", version 5,
    https://www.naturalearthdata.com (public domain).
    """
    data_file = Path(__file__).resolve().parent.parent / "data" / COASTLINE_RESOURCE
    text = data_file.read_text(encoding="utf-8")
    lines: list[FloatArray] = []
    for feature in json.loads(text)["features"]:
        geometry = feature["geometry"]
        if geometry["type"] == "LineString":
            parts = [geometry["coordinates"]]
        elif geometry["type"] == "MultiLineString":
            parts = geometry["coordinates"]
        else:
            continue
        for part in parts:
            array = np.asarray(part, dtype=float)[:, :2]
            array.setflags(write=False)
            lines.append(array)
    return tuple(lines)


def wrap_longitude_deg(longitude_deg: npt.ArrayLike) -> FloatArray:
    """Wrap longitudes to the interval [-180, 180).

    Parameters
    ----------
    longitude_deg : array_like
        Longitudes, [deg], any range.

    Returns
    -------
    numpy.ndarray
        The same meridians with longitude in [-180, 180), [deg].

    Notes
    -----
    .. math:: \\lambda_w = ((\\lambda + 180) \\bmod 360) - 180
    """
    return np.mod(np.asarray(longitude_deg, dtype=float) + 180.0, 360.0) - 180.0


def split_antimeridian(
    longitude_deg: npt.ArrayLike, latitude_deg: npt.ArrayLike, close_at_edge: bool = True
) -> list[Segment]:
    """Split a lon/lat polyline where it crosses the 180-degree meridian.

    After wrapping to [-180, 180), a step of more than 180 deg in longitude between two
    consecutive samples is read as the short way round across the antimeridian, and the
    line is cut there so that a map does not draw a stroke across the whole world.

    Parameters
    ----------
    longitude_deg : array_like
        Longitudes of the samples, [deg], any range (wrapped here).
    latitude_deg : array_like
        Latitudes of the samples, [deg], same length.
    close_at_edge : bool
        Add, at each cut, the point where the line meets the map edge (latitude linearly
        interpolated in longitude), so both pieces reach +/-180 deg.

    Returns
    -------
    list of tuple of numpy.ndarray
        ``[(longitude_deg, latitude_deg), ...]`` segments in the order of the samples;
        non-finite samples are dropped.

    Raises
    ------
    ValueError
        If the two inputs differ in shape or are not one-dimensional.
    """
    longitude = wrap_longitude_deg(longitude_deg)
    latitude = np.asarray(latitude_deg, dtype=float)
    if longitude.ndim != 1 or longitude.shape != latitude.shape:
        raise ValueError(
            f"longitude_deg and latitude_deg must be 1-D of equal length; got shapes "
            f"{longitude.shape} and {latitude.shape}"
        )
    finite = np.isfinite(longitude) & np.isfinite(latitude)
    longitude, latitude = longitude[finite], latitude[finite]
    if longitude.size == 0:
        return []
    step = np.diff(longitude)
    cuts = np.flatnonzero(np.abs(step) > 180.0)
    segments: list[Segment] = []
    start = 0
    entry: tuple[float, float] | None = None
    for cut in cuts:
        seg_lon = longitude[start : cut + 1]
        seg_lat = latitude[start : cut + 1]
        true_step = step[cut] - 360.0 * np.sign(step[cut])  # short way round
        edge = 180.0 if true_step > 0.0 else -180.0
        fraction = (edge - longitude[cut]) / true_step
        edge_lat = latitude[cut] + fraction * (latitude[cut + 1] - latitude[cut])
        if entry is not None and close_at_edge:
            seg_lon = np.concatenate(([entry[0]], seg_lon))
            seg_lat = np.concatenate(([entry[1]], seg_lat))
        if close_at_edge:
            seg_lon = np.concatenate((seg_lon, [edge]))
            seg_lat = np.concatenate((seg_lat, [edge_lat]))
        segments.append((seg_lon, seg_lat))
        entry = (-edge, float(edge_lat))
        start = cut + 1
    seg_lon, seg_lat = longitude[start:], latitude[start:]
    if entry is not None and close_at_edge:
        seg_lon = np.concatenate(([entry[0]], seg_lon))
        seg_lat = np.concatenate(([entry[1]], seg_lat))
    segments.append((seg_lon, seg_lat))
    return segments


def draw_coastlines(axes: Axes, color: str = "0.55", linewidth: float = 0.5) -> None:
    """Draw the Natural Earth coastlines on lon/lat axes as one line collection.

    Parameters
    ----------
    axes : matplotlib.axes.Axes
        Axes with x = longitude, [deg], y = latitude, [deg].
    color : str
        Line colour.
    linewidth : float
        Line width, [pt].
    """
    from matplotlib.collections import LineCollection

    pieces: list[FloatArray] = []
    for line in load_coastlines():
        for lon, lat in split_antimeridian(line[:, 0], line[:, 1], close_at_edge=False):
            if lon.size > 1:
                pieces.append(np.column_stack((lon, lat)))
    axes.add_collection(LineCollection(pieces, colors=color, linewidths=linewidth, zorder=1))


def plot_groundtrack(
    trajectory: pd.DataFrame,
    path: Path,
    title: str = "Ground track",
    events: Sequence[Mapping[str, Any]] = (),
    zoom: bool = False,
    bodies: Sequence[Body] = (),
) -> Path:
    """Write the ground track of a trajectory on a world map.

    Parameters
    ----------
    trajectory : pandas.DataFrame
        Needs ``longitude_deg`` and ``latitude_deg`` [deg] (geodetic or geocentric, as
        the run wrote them); ``time_s`` [s] is used to place event markers.
    path : pathlib.Path
        Destination PNG.
    title : str
        Figure title.
    events : sequence of mapping
        The summary's events (``{"name", "time_s"}``), marked on the track.
    zoom : bool
        Frame the tracks (with a margin) instead of the whole world; the zoomed map keeps
        distances true along the mid-latitude parallel (aspect :math:`1/\\cos\\phi_m`).
    bodies : sequence of spaceflight.plots.mission.Body
        Spawned bodies, drawn dashed with their last point marked and labelled
        (``"stage-1 impact, 27.6 km"``). The main track is drawn by phase when its
        ``phase`` column names more than one.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        If the longitude or latitude column is missing.
    """
    from spaceflight.plots.mission import phase_pieces
    from spaceflight.plots.style import (
        add_footnote,
        figure_style,
        new_figure,
        save_figure,
    )

    for column in ("longitude_deg", "latitude_deg"):
        if column not in trajectory.columns:
            raise ValueError(f"trajectory has no column {column!r}; the ground track needs it")
    longitude = trajectory["longitude_deg"].to_numpy(dtype=float)
    latitude = trajectory["latitude_deg"].to_numpy(dtype=float)
    with figure_style():
        figure, axes = new_figure(
            figsize=(7.2, 4.0),
            margins={"left": 0.085, "right": 0.985, "bottom": 0.13, "top": 0.92},
        )
        draw_coastlines(axes)
        for piece in phase_pieces(trajectory, "Ground track"):
            _draw_track(
                axes,
                longitude[piece.rows],
                latitude[piece.rows],
                label=piece.label,
                color=piece.color,
                zorder=3,
            )
        for body in bodies:
            _draw_body(axes, body)
        wrapped = wrap_longitude_deg(longitude)
        finite = np.flatnonzero(np.isfinite(wrapped) & np.isfinite(latitude))
        if finite.size:
            first, last = finite[0], finite[-1]
            axes.plot(
                wrapped[first], latitude[first], "o", color="#27ae60", ms=6, zorder=4, label="Start"
            )
            axes.plot(
                wrapped[last], latitude[last], "s", color="#c0392b", ms=6, zorder=4, label="End"
            )
        framed = False
        if zoom and finite.size:
            framed_lon, framed_lat = [wrapped[finite]], [latitude[finite]]
            for body in bodies:
                framed_lon.append(wrap_longitude_deg(body.trajectory["longitude_deg"]))
                framed_lat.append(body.trajectory["latitude_deg"].to_numpy(dtype=float))
            framed = _frame_track(axes, *_finite_pair(framed_lon, framed_lat))
        if not framed:
            axes.set_xlim(-180.0, 180.0)
            axes.set_ylim(-90.0, 90.0)
            axes.set_xticks(np.arange(-180.0, 181.0, 60.0))
            axes.set_yticks(np.arange(-90.0, 91.0, 30.0))
            axes.set_aspect("equal")
        axes.apply_aspect()  # final axes box: the event labels are placed in pixels
        taken = _mark_events(axes, trajectory, events)
        for body in bodies:
            _mark_body_end(axes, body, taken)
        axes.set_xlabel("Longitude [deg]")
        axes.set_ylabel("Latitude [deg]")
        axes.set_title(title)
        # a zoomed map has the track anywhere: the legend goes where it hides least; on
        # the world map in the lower left corner, else the first corner clear of labels
        if framed:
            axes.legend(loc="best", framealpha=0.9)
        else:
            _legend_clear_of(axes, taken)
        add_footnote(figure, NATURAL_EARTH_CREDIT)
        return save_figure(figure, path)


def _legend_clear_of(axes: Axes, taken: Sequence[Any]) -> None:
    """The world map's legend in the lower left corner, or the first other corner where
    it covers none of the labels ``taken`` ([px] extents); the lower left when none is."""
    renderer = axes.figure.canvas.get_renderer()
    for loc in ("lower left", "lower right", "upper left", "upper right"):
        legend = axes.legend(loc=loc, framealpha=0.9)
        box = legend.get_window_extent(renderer)
        if not any(box.overlaps(label) for label in taken):
            return
    axes.legend(loc="lower left", framealpha=0.9)


def _draw_track(
    axes: Axes, longitude: FloatArray, latitude: FloatArray, label: str | None, **style: Any
) -> None:
    """Draw a lon/lat polyline cut at the antimeridian, labelled once."""
    for index, (lon, lat) in enumerate(split_antimeridian(longitude, latitude)):
        axes.plot(lon, lat, label=label if index == 0 else None, **style)


def _draw_body(axes: Axes, body: Body) -> None:
    """Draw a spawned body's ground track dashed in its colour."""
    from spaceflight.plots.mission import BODY_LINESTYLE

    frame = body.trajectory
    if not {"longitude_deg", "latitude_deg"} <= set(frame.columns):
        return
    _draw_track(
        axes,
        frame["longitude_deg"].to_numpy(dtype=float),
        frame["latitude_deg"].to_numpy(dtype=float),
        label=body.label,
        color=body.color,
        linestyle=BODY_LINESTYLE,
        linewidth=1.3,
        zorder=3,
    )


def _mark_body_end(axes: Axes, body: Body, taken: list[Any]) -> None:
    """Mark a spawned body's last point with an ``x`` and its end label."""
    from spaceflight.plots.annotate import annotate_clear

    frame = body.trajectory
    if body.end_label is None or not {"longitude_deg", "latitude_deg"} <= set(frame.columns):
        return
    longitude = wrap_longitude_deg(frame["longitude_deg"].to_numpy(dtype=float))
    latitude = frame["latitude_deg"].to_numpy(dtype=float)
    finite = np.flatnonzero(np.isfinite(longitude) & np.isfinite(latitude))
    if not finite.size:
        return
    end = (float(longitude[finite[-1]]), float(latitude[finite[-1]]))
    axes.plot(*end, "X", color=body.color, ms=7, zorder=4)
    annotate_clear(axes, body.end_label, end, taken, fontsize=7.5, color=body.color)


def _finite_pair(
    longitudes: Sequence[FloatArray], latitudes: Sequence[FloatArray]
) -> tuple[FloatArray, FloatArray]:
    """Join lon/lat arrays and keep the finite pairs."""
    longitude = np.concatenate(longitudes)
    latitude = np.concatenate(latitudes)
    finite = np.isfinite(longitude) & np.isfinite(latitude)
    return longitude[finite], latitude[finite]


def _mark_events(
    axes: Axes, trajectory: pd.DataFrame, events: Sequence[Mapping[str, Any]]
) -> list[Any]:
    """Put a small labelled marker on the track at each event time; returns the extents
    of the labels placed, [px]."""
    taken: list[Any] = []
    if "time_s" not in trajectory.columns or not len(trajectory):
        return taken
    from spaceflight.plots.annotate import annotate_clear, event_groups

    time_s = trajectory["time_s"].to_numpy(dtype=float)
    longitude = trajectory["longitude_deg"].to_numpy(dtype=float)
    latitude = trajectory["latitude_deg"].to_numpy(dtype=float)
    # events close in time share a point on the map: one marker, one label; labels of
    # different points are moved until they touch no other label
    for event_time, name in event_groups(events, 0.01 * float(time_s[-1] - time_s[0])):
        if not time_s[0] <= event_time <= time_s[-1]:
            continue
        index = int(np.clip(np.searchsorted(time_s, event_time), 0, time_s.size - 1))
        lon = float(wrap_longitude_deg(longitude[index]))
        axes.plot(lon, latitude[index], "^", color="0.2", ms=5, zorder=4)
        annotate_clear(axes, name, (lon, latitude[index]), taken, fontsize=7, color="0.2")
    return taken


#: Smallest half-height of a zoomed map, [deg of latitude] (about 55 km).
ZOOM_MIN_HALF_SPAN_DEG = 0.5
#: Zoomed maps show the tracks' box enlarged by this factor.
ZOOM_MARGIN = 1.3


def _frame_track(axes: Axes, longitude: FloatArray, latitude: FloatArray) -> bool:
    """Frame the tracks' box plus a margin, filling the axes box at true local scale.

    One degree of longitude is drawn :math:`\\cos\\phi_m` times as long as one of
    latitude (:math:`\\phi_m` the mid-latitude of the box), so that distances along the
    mid-latitude parallel are true; the box is widened in longitude or latitude to the
    axes' shape. Returns False, framing nothing, for tracks that cross the antimeridian
    (they get the world map).
    """
    if np.any(np.abs(np.diff(longitude)) > 180.0) or np.ptp(longitude) > 180.0:
        return False
    middle_lon = 0.5 * (longitude.min() + longitude.max())
    middle_lat = 0.5 * (latitude.min() + latitude.max())
    shrink = max(float(np.cos(np.radians(middle_lat))), 0.05)
    half_x = ZOOM_MARGIN * 0.5 * float(np.ptp(longitude)) * shrink  # in degrees of latitude
    half_y = max(ZOOM_MARGIN * 0.5 * float(np.ptp(latitude)), ZOOM_MIN_HALF_SPAN_DEG)
    box = axes.get_position()
    box_ratio = box.width * axes.figure.get_figwidth() / (box.height * axes.figure.get_figheight())
    if half_x < half_y * box_ratio:
        half_x = half_y * box_ratio
    else:
        half_y = half_x / box_ratio
    axes.set_xlim(middle_lon - half_x / shrink, middle_lon + half_x / shrink)
    axes.set_ylim(middle_lat - half_y, middle_lat + half_y)
    axes.set_aspect(1.0 / shrink)
    return True
