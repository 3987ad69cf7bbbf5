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
        Frame the track (with a margin) instead of the whole world.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        If the longitude or latitude column is missing.
    """
    from spaceflight.plots.style import (
        TRAJECTORY_COLOR,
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
        for index, (lon, lat) in enumerate(split_antimeridian(longitude, latitude)):
            axes.plot(
                lon,
                lat,
                color=TRAJECTORY_COLOR,
                zorder=3,
                label="Ground track" if index == 0 else None,
            )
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
        if zoom and finite.size:
            _frame_track(axes, wrapped[finite], latitude[finite])
        else:
            axes.set_xlim(-180.0, 180.0)
            axes.set_ylim(-90.0, 90.0)
            axes.set_xticks(np.arange(-180.0, 181.0, 60.0))
            axes.set_yticks(np.arange(-90.0, 91.0, 30.0))
        axes.set_aspect("equal")
        axes.apply_aspect()  # final axes box: the event labels are placed in pixels
        _mark_events(axes, trajectory, events)
        axes.set_xlabel("Longitude [deg]")
        axes.set_ylabel("Latitude [deg]")
        axes.set_title(title)
        axes.legend(loc="lower left", framealpha=0.9)
        add_footnote(figure, NATURAL_EARTH_CREDIT)
        return save_figure(figure, path)


def _mark_events(axes: Axes, trajectory: pd.DataFrame, events: Sequence[Mapping[str, Any]]) -> None:
    """Put a small labelled marker on the track at each event time."""
    if "time_s" not in trajectory.columns or not len(trajectory):
        return
    from spaceflight.plots.annotate import annotate_clear, event_groups

    time_s = trajectory["time_s"].to_numpy(dtype=float)
    longitude = trajectory["longitude_deg"].to_numpy(dtype=float)
    latitude = trajectory["latitude_deg"].to_numpy(dtype=float)
    # events close in time share a point on the map: one marker, one label; labels of
    # different points are moved until they touch no other label
    taken: list[Any] = []
    for event_time, name in event_groups(events, 0.01 * float(time_s[-1] - time_s[0])):
        if not time_s[0] <= event_time <= time_s[-1]:
            continue
        index = int(np.clip(np.searchsorted(time_s, event_time), 0, time_s.size - 1))
        lon = float(wrap_longitude_deg(longitude[index]))
        axes.plot(lon, latitude[index], "^", color="0.2", ms=5, zorder=4)
        annotate_clear(axes, name, (lon, latitude[index]), taken, fontsize=7, color="0.2")


def _frame_track(axes: Axes, longitude: FloatArray, latitude: FloatArray) -> None:
    """Set the axes limits to the track's box plus a margin (whole world if it wraps)."""
    if np.any(np.abs(np.diff(longitude)) > 180.0):
        axes.set_xlim(-180.0, 180.0)
    else:
        span = max(float(np.ptp(longitude)), 5.0)
        axes.set_xlim(
            max(longitude.min() - 0.2 * span, -180.0), min(longitude.max() + 0.2 * span, 180.0)
        )
    span = max(float(np.ptp(latitude)), 5.0)
    axes.set_ylim(max(latitude.min() - 0.3 * span, -90.0), min(latitude.max() + 0.3 * span, 90.0))
