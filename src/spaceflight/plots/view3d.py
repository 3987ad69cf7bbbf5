"""3-D view of a trajectory around the Earth, and a "satellite view" (orthographic globe).

Both views look at the Earth from far away along the direction of the trajectory's mean
position, draw the Natural Earth coastlines and a 30-degree graticule on a sphere, hide
what is behind the globe, and draw the trajectory from its latitude, longitude and
altitude. The sphere is a display device: its radius is the IUGG mean Earth radius,
whatever Earth shape the run used, and the geometry here is plotting-only NumPy.

References
----------
J. P. Snyder, *Map Projections: A Working Manual*, USGS Professional Paper 1395, 1987,
Sec. 20 (orthographic projection), eqs. (20-3), (20-4) and (5-3).
H. Moritz, "Geodetic Reference System 1980", *Journal of Geodesy* 74, 2000 (mean radius
R1 = 6 371 008.8 m).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from spaceflight.plots.annotate import format_latitude, format_longitude
from spaceflight.plots.groundtrack import NATURAL_EARTH_CREDIT, load_coastlines

if TYPE_CHECKING:
    import pandas as pd

    from spaceflight.plots.mission import Body

#: Radius of the display sphere, [m]: IUGG mean Earth radius R1 (Moritz 2000).
DISPLAY_EARTH_RADIUS_M = 6_371_008.8

FloatArray = npt.NDArray[np.float64]


def sphere_points(
    latitude_deg: npt.ArrayLike,
    longitude_deg: npt.ArrayLike,
    altitude_m: npt.ArrayLike = 0.0,
    radius_m: float = DISPLAY_EARTH_RADIUS_M,
) -> FloatArray:
    """Earth-fixed Cartesian positions of points above a sphere (display geometry).

    Parameters
    ----------
    latitude_deg, longitude_deg : array_like
        Latitude and east longitude, [deg].
    altitude_m : array_like
        Height above the sphere, [m].
    radius_m : float
        Sphere radius, [m].

    Returns
    -------
    numpy.ndarray
        ``(n, 3)`` positions in the Earth-fixed frame E (x to 0 deg longitude on the
        equator, z to the north pole), [m].

    Notes
    -----
    .. math::
        \\mathbf r_E = (R + h)\\,[\\cos\\phi\\cos\\lambda,\\ \\cos\\phi\\sin\\lambda,\\ \\sin\\phi]
    """
    latitude = np.radians(np.asarray(latitude_deg, dtype=float))
    longitude = np.radians(np.asarray(longitude_deg, dtype=float))
    radius = radius_m + np.asarray(altitude_m, dtype=float)
    latitude, longitude, radius = np.broadcast_arrays(latitude, longitude, radius)
    return np.column_stack(
        (
            (radius * np.cos(latitude) * np.cos(longitude)).ravel(),
            (radius * np.cos(latitude) * np.sin(longitude)).ravel(),
            (radius * np.sin(latitude)).ravel(),
        )
    )


def view_basis(points_m: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Viewing direction and screen axes looking at the mean direction of ``points_m``.

    Parameters
    ----------
    points_m : numpy.ndarray
        ``(n, 3)`` Earth-fixed positions, [m].

    Returns
    -------
    tuple of numpy.ndarray
        ``(toward_viewer, screen_east, screen_north)`` unit vectors in frame E: the
        direction from the Earth's centre to the (distant) viewer, and the screen's right
        and up directions (local east and north at the sub-viewer point).
    """
    finite = points_m[np.all(np.isfinite(points_m), axis=1)]
    units = finite / np.linalg.norm(finite, axis=1, keepdims=True) if finite.size else finite
    toward = units.mean(axis=0) if units.size else np.array([1.0, 0.0, 0.0])
    if np.linalg.norm(toward) < 1e-6:  # points spread all round the globe
        toward = units[0]
    toward = toward / np.linalg.norm(toward)
    return direction_basis(
        float(np.degrees(np.arcsin(np.clip(toward[2], -1.0, 1.0)))),
        float(np.degrees(np.arctan2(toward[1], toward[0]))),
    )


def direction_basis(
    latitude_deg: float, longitude_deg: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Radial, east and north unit vectors at a latitude and longitude (frame E).

    Parameters
    ----------
    latitude_deg, longitude_deg : float
        Direction of the viewer seen from the Earth's centre, [deg].

    Returns
    -------
    tuple of numpy.ndarray
        ``(radial, east, north)`` unit vectors in the Earth-fixed frame E.
    """
    latitude, longitude = np.radians(latitude_deg), np.radians(longitude_deg)
    radial = np.array(
        [
            np.cos(latitude) * np.cos(longitude),
            np.cos(latitude) * np.sin(longitude),
            np.sin(latitude),
        ]
    )
    east = np.array([-np.sin(longitude), np.cos(longitude), 0.0])
    north = np.array(
        [
            -np.sin(latitude) * np.cos(longitude),
            -np.sin(latitude) * np.sin(longitude),
            np.cos(latitude),
        ]
    )
    return radial, east, north


def visible(
    points_m: FloatArray, toward_viewer: FloatArray, radius_m: float = DISPLAY_EARTH_RADIUS_M
) -> npt.NDArray[np.bool_]:
    """True where a point is not hidden by the sphere for a viewer at infinity.

    A point is hidden when it lies behind the plane through the centre facing the viewer
    and within the sphere's silhouette (orthographic view, Snyder 1987 eq. 5-3 for points
    on the surface: visible where :math:`\\cos c \\ge 0`).

    Parameters
    ----------
    points_m : numpy.ndarray
        ``(n, 3)`` Earth-fixed positions, [m].
    toward_viewer : numpy.ndarray
        Unit vector from the centre to the viewer.
    radius_m : float
        Sphere radius, [m].

    Returns
    -------
    numpy.ndarray of bool
        ``(n,)`` visibility.
    """
    depth = points_m @ toward_viewer
    lateral = np.linalg.norm(points_m - np.outer(depth, toward_viewer), axis=1)
    return (depth >= 0.0) | (lateral > radius_m)


def visible_runs(points: FloatArray, mask: npt.NDArray[np.bool_]) -> list[FloatArray]:
    """Split ``points`` into runs of consecutive visible rows (two or more points each)."""
    runs: list[FloatArray] = []
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        if stop - start > 1:
            runs.append(points[start:stop])
    return runs


def _surface_lines(step_deg: float = 30.0) -> Iterable[FloatArray]:
    """Graticule and coastline polylines on the sphere, Earth-fixed, [m]."""
    for meridian in np.arange(-180.0, 180.0, step_deg):
        latitude = np.linspace(-90.0, 90.0, 61)
        yield sphere_points(latitude, np.full_like(latitude, meridian))
    for parallel in np.arange(-90.0 + step_deg, 90.0, step_deg):
        longitude = np.linspace(-180.0, 180.0, 121)
        yield sphere_points(np.full_like(longitude, parallel), longitude)


def _trajectory_points(trajectory: pd.DataFrame, exaggeration: float) -> FloatArray:
    """Display positions of the trajectory samples, altitude scaled by ``exaggeration``."""
    for column in ("latitude_deg", "longitude_deg", "altitude_m"):
        if column not in trajectory.columns:
            raise ValueError(f"trajectory has no column {column!r}; the 3-D view needs it")
    return sphere_points(
        trajectory["latitude_deg"].to_numpy(dtype=float),
        trajectory["longitude_deg"].to_numpy(dtype=float),
        exaggeration * trajectory["altitude_m"].to_numpy(dtype=float),
    )


def _tracks(
    trajectory: pd.DataFrame, bodies: Sequence[Body], exaggeration: float
) -> list[tuple[str | None, FloatArray, dict[str, object]]]:
    """Display positions of the main trajectory by phase and of each spawned body, with
    their legend labels and line styles: ``[(label, points, style), ...]``."""
    from spaceflight.plots.mission import BODY_LINESTYLE, phase_pieces

    track = _trajectory_points(trajectory, exaggeration)
    tracks: list[tuple[str | None, FloatArray, dict[str, object]]] = [
        (piece.label, track[piece.rows], {"color": piece.color, "linewidth": 1.8})
        for piece in phase_pieces(trajectory, "Trajectory")
    ]
    for body in bodies:
        if {"latitude_deg", "longitude_deg", "altitude_m"} <= set(body.trajectory.columns):
            style: dict[str, object] = {
                "color": body.color,
                "linewidth": 1.3,
                "linestyle": BODY_LINESTYLE,
            }
            tracks.append((body.label, _trajectory_points(body.trajectory, exaggeration), style))
    return tracks


def _check_exaggeration(altitude_exaggeration: float) -> None:
    if not np.isfinite(altitude_exaggeration) or altitude_exaggeration <= 0.0:
        raise ValueError(
            f"altitude_exaggeration={altitude_exaggeration!r}; allowed: a finite number > 0"
        )


def plot_view3d(
    trajectory: pd.DataFrame,
    path: Path,
    title: str = "3-D view",
    altitude_exaggeration: float = 10.0,
    bodies: Sequence[Body] = (),
) -> Path:
    """Write a 3-D view of the trajectory around a wire-frame Earth with coastlines.

    Parameters
    ----------
    trajectory : pandas.DataFrame
        Needs ``latitude_deg``, ``longitude_deg`` [deg] and ``altitude_m`` [m].
    path : pathlib.Path
        Destination PNG.
    title : str
        Figure title; the altitude exaggeration is appended when it is not 1.
    altitude_exaggeration : float
        Factor applied to the altitude so that a few hundred kilometres show against the
        Earth's radius (> 0; 1 draws to scale).
    bodies : sequence of spaceflight.plots.mission.Body
        Spawned bodies, drawn dashed in their colours. The trajectory is drawn by phase
        when its ``phase`` column names more than one.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        If a needed column is missing or ``altitude_exaggeration`` is not > 0.
    """
    from spaceflight.plots.style import (
        add_footnote,
        figure_style,
        new_figure,
        save_figure,
    )

    _check_exaggeration(altitude_exaggeration)
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    track = _trajectory_points(trajectory, altitude_exaggeration)
    ground = _trajectory_points(trajectory, 0.0)
    centre = view_basis(track)[0]
    # Look from 20 deg higher and 30 deg west of the track's centre: an oblique view
    # that shows the altitude profile against the globe.
    elevation = float(np.clip(np.degrees(np.arcsin(centre[2])) + 20.0, -80.0, 80.0))
    azimuth = float(np.degrees(np.arctan2(centre[1], centre[0])) - 30.0)
    toward, east, north = direction_basis(elevation, azimuth)
    scale = 1.0e-6  # plot in 1000 km
    with figure_style():
        figure, axes = new_figure(
            figsize=(5.6, 5.2),
            subplot_kw={"projection": "3d"},
            margins={"left": 0.0, "right": 0.94, "bottom": 0.04, "top": 0.92},
        )
        axes.set_proj_type("ortho")
        axes.view_init(elev=elevation, azim=azimuth)
        radius = DISPLAY_EARTH_RADIUS_M
        angle = np.linspace(0.0, 2.0 * np.pi, 181)
        limb = radius * (np.outer(np.cos(angle), east) + np.outer(np.sin(angle), north))
        axes.plot(*(scale * limb.T), color="0.3", linewidth=0.8)
        graticule = [
            run for line in _surface_lines() for run in visible_runs(line, visible(line, toward))
        ]
        axes.add_collection3d(
            Line3DCollection([scale * g for g in graticule], colors="0.82", linewidths=0.5)
        )
        coast = []
        for line in load_coastlines():
            points = sphere_points(line[:, 1], line[:, 0])
            coast.extend(visible_runs(points, visible(points, toward)))
        axes.add_collection3d(
            Line3DCollection([scale * c for c in coast], colors="0.45", linewidths=0.6)
        )
        for index, run in enumerate(visible_runs(ground, visible(ground, toward))):
            axes.plot(
                *(scale * run.T),
                color="0.25",
                linestyle="--",
                linewidth=0.9,
                label="Ground track" if index == 0 else None,
            )
        for label, rows, style in _tracks(trajectory, bodies, altitude_exaggeration):
            for index, run in enumerate(visible_runs(rows, visible(rows, toward))):
                axes.plot(*(scale * run.T), label=label if index == 0 else None, **style)
        finite = track[np.all(np.isfinite(track), axis=1)]
        if finite.size:
            axes.scatter(
                *(scale * finite[:1].T), color="#27ae60", s=18, label="Start", depthshade=False
            )
            axes.scatter(
                *(scale * finite[-1:].T),
                color="#c0392b",
                s=18,
                marker="s",
                label="End",
                depthshade=False,
            )
        extent = (
            1.05
            * max(
                radius, float(np.nanmax(np.linalg.norm(track, axis=1))) if finite.size else radius
            )
            * scale
        )
        axes.set_xlim(-extent, extent)
        axes.set_ylim(-extent, extent)
        axes.set_zlim(-extent, extent)
        axes.set_box_aspect((1.0, 1.0, 1.0))
        axes.set_xlabel(r"$x_E$ [10$^3$ km]")
        axes.set_ylabel(r"$y_E$ [10$^3$ km]")
        axes.set_zlabel(r"$z_E$ [10$^3$ km]")
        if altitude_exaggeration != 1.0:
            title = f"{title} (altitude x{altitude_exaggeration:g})"
        axes.set_title(title)
        axes.legend(loc="upper left", fontsize=7.5, framealpha=0.9)
        add_footnote(figure, NATURAL_EARTH_CREDIT)
        return save_figure(figure, path)


def plot_satellite_view(
    trajectory: pd.DataFrame,
    path: Path,
    title: str = "Satellite view",
    altitude_exaggeration: float = 1.0,
    bodies: Sequence[Body] = (),
) -> Path:
    """Write an orthographic "satellite view" of the globe centred under the trajectory.

    Parameters
    ----------
    trajectory : pandas.DataFrame
        Needs ``latitude_deg``, ``longitude_deg`` [deg] and ``altitude_m`` [m].
    path : pathlib.Path
        Destination PNG.
    title : str
        Figure title; a second line gives the centre of the view (``6.9° N, 70.7° W``)
        and any altitude exaggeration.
    altitude_exaggeration : float
        Factor on the altitude (> 0; default 1: to scale).
    bodies : sequence of spaceflight.plots.mission.Body
        Spawned bodies, drawn dashed in their colours with their last point marked. The
        trajectory is drawn by phase when its ``phase`` column names more than one.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        If a needed column is missing or ``altitude_exaggeration`` is not > 0.

    Notes
    -----
    Screen coordinates are the components of the position along the local east and
    north unit vectors at the view centre :math:`(\\phi_0, \\lambda_0)`, which is Snyder's
    orthographic projection (eqs. 20-3, 20-4) extended to points above the sphere.
    """
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle

    from spaceflight.plots.style import (
        add_footnote,
        figure_style,
        new_figure,
        save_figure,
    )

    _check_exaggeration(altitude_exaggeration)
    track = _trajectory_points(trajectory, altitude_exaggeration)
    toward, east, north = view_basis(track)
    screen = np.column_stack((east, north))  # (3, 2): project onto east, north
    scale = 1.0e-6
    radius = DISPLAY_EARTH_RADIUS_M
    with figure_style():
        figure, axes = new_figure(
            figsize=(5.0, 5.4),
            margins={"left": 0.02, "right": 0.98, "bottom": 0.035, "top": 0.895},
        )
        axes.add_patch(
            Circle(
                (0.0, 0.0),
                radius * scale,
                facecolor="#eaf2fb",
                edgecolor="0.3",
                linewidth=0.8,
                zorder=0,
            )
        )
        graticule = [
            scale * run @ screen
            for line in _surface_lines()
            for run in visible_runs(line, visible(line, toward))
        ]
        axes.add_collection(LineCollection(graticule, colors="0.82", linewidths=0.5, zorder=1))
        coast = []
        for line in load_coastlines():
            points = sphere_points(line[:, 1], line[:, 0])
            coast.extend(
                scale * run @ screen for run in visible_runs(points, visible(points, toward))
            )
        axes.add_collection(LineCollection(coast, colors="0.4", linewidths=0.6, zorder=2))
        for label, rows, style in _tracks(trajectory, bodies, altitude_exaggeration):
            for index, run in enumerate(visible_runs(rows, visible(rows, toward))):
                xy = scale * run @ screen
                axes.plot(
                    xy[:, 0], xy[:, 1], zorder=3, label=label if index == 0 else None, **style
                )
        for body in bodies:
            end = _trajectory_points(body.trajectory, altitude_exaggeration)
            end = end[np.all(np.isfinite(end), axis=1)][-1:]
            if end.size and visible(end, toward)[0]:
                axes.plot(*(scale * end[0] @ screen), "X", color=body.color, ms=6, zorder=4)
        finite = track[np.all(np.isfinite(track), axis=1)]
        if finite.size:
            start, end = scale * finite[0] @ screen, scale * finite[-1] @ screen
            axes.plot(*start, "o", color="#27ae60", ms=6, zorder=4, label="Start")
            axes.plot(*end, "s", color="#c0392b", ms=6, zorder=4, label="End")
        extent = 1.04 * radius * scale
        axes.set_xlim(-extent, extent)
        axes.set_ylim(-extent, extent)
        axes.set_aspect("equal")
        axes.axis("off")
        latitude_view = float(np.degrees(np.arcsin(np.clip(toward[2], -1.0, 1.0))))
        longitude_view = float(np.degrees(np.arctan2(toward[1], toward[0])))
        centre = f"centred on {format_latitude(latitude_view)}, {format_longitude(longitude_view)}"
        if altitude_exaggeration != 1.0:
            centre += f" (altitude x{altitude_exaggeration:g})"
        axes.set_title(f"{title}\n{centre}", fontsize=10.0)
        axes.legend(loc="lower right", fontsize=7.5, framealpha=0.9)
        add_footnote(figure, NATURAL_EARTH_CREDIT)
        return save_figure(figure, path)
