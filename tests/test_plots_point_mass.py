"""Point-mass figures, ground-track geometry (antimeridian), globe views, dispatch."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.plots import PLOTTERS, plot_result
from spaceflight.plots.groundtrack import load_coastlines, split_antimeridian, wrap_longitude_deg
from spaceflight.plots.point_mass import plot_point_mass
from spaceflight.plots.style import DPI, FIGSIZE
from spaceflight.plots.view3d import (
    direction_basis,
    plot_view3d,
    sphere_points,
    visible,
)
from spaceflight.simulate.result import ConstraintReport, Event, Result, make_summary

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
POINT_MASS_FILES = {
    "altitude.png",
    "mach.png",
    "lift.png",
    "drag.png",
    "heat_flux.png",
    "dynamic_pressure.png",
    "aoa_bank.png",
    "groundtrack.png",
    "view3d.png",
    "satellite.png",
}


def _synthetic_result(
    rows: int = 400, failure: str | None = None, longitude_start_deg: float = 150.0
) -> Result:
    """A made-up descending glide crossing the antimeridian (plotting test data, not physics)."""
    time_s = np.linspace(0.0, 1800.0, rows)
    s = time_s / time_s[-1]
    wave = np.sin(np.pi * s)
    trajectory = pd.DataFrame(
        {
            "time_s": time_s,
            "altitude_m": 120e3 * (1.0 - s) ** 1.5 + 10e3 * s,
            "latitude_deg": -20.0 + 45.0 * s,
            "longitude_deg": longitude_start_deg + 60.0 * s,
            "velocity_mps": 7500.0 * (1.0 - s) + 250.0,
            "mach": 25.0 * (1.0 - s) + 0.85,
            "flight_path_angle_deg": np.full(rows, -1.0),
            "heading_deg": np.full(rows, 60.0),
            "angle_of_attack_deg": 40.0 - 25.0 * s,
            "bank_angle_deg": 70.0 + 10.0 * s,
            "lift_N": 1e5 * wave,
            "drag_N": 8e4 * wave,
            "dynamic_pressure_Pa": 14e3 * wave**2,
            "heat_flux_W_m2": 4.3e5 * np.exp(-(((s - 0.3) / 0.15) ** 2)),
            "load_factor_g": 1.5 * wave,
            "mass_kg": np.full(rows, 15e3),
        }
    )
    summary = make_summary(
        "synthetic-glide",
        trajectory,
        events=[Event("bank_reversal", 600.0), Event("target_reached", 1800.0)],
        constraints=[
            ConstraintReport("heat_flux", 440e3, float(trajectory.heat_flux_W_m2.max()), 540.0),
            ConstraintReport("dynamic_pressure", 14.4e3, 14e3, 900.0),
        ],
        failure=failure,
    )
    return Result("synthetic-glide", "point-mass", trajectory, summary, failure=failure)


def _png_size(path: Path) -> tuple[int, int]:
    """Width and height in pixels from a PNG's IHDR chunk."""
    header = path.read_bytes()[:24]
    assert header[:8] == PNG_SIGNATURE, f"{path.name} is not a PNG"
    return struct.unpack(">II", header[16:24])


@pytest.fixture(scope="module")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[Path]]:
    """One full figure set through the public dispatch, shared by the tests below."""
    out_dir = tmp_path_factory.mktemp("point_mass")
    return out_dir, plot_result(_synthetic_result(), out_dir)


def test_plot_result_dispatches_point_mass_to_plot_point_mass() -> None:
    assert PLOTTERS["point-mass"] is plot_point_mass


def test_plot_point_mass_writes_every_figure_as_a_png(
    rendered: tuple[Path, list[Path]],
) -> None:
    out_dir, paths = rendered
    assert {p.name for p in paths} == POINT_MASS_FILES
    assert all(p.parent == out_dir / "plots" for p in paths)
    for path in paths:
        assert path.stat().st_size > 10_000, f"{path.name} is (nearly) empty"
        width, height = _png_size(path)
        assert width >= 700 and height >= 500
    # Single-panel figures: 6.4 in x 4.0 in at the style's DPI.
    assert _png_size(out_dir / "plots" / "altitude.png") == (
        round(FIGSIZE[0] * DPI),
        round(FIGSIZE[1] * DPI),
    )


def test_time_series_figures_differ(rendered: tuple[Path, list[Path]]) -> None:
    # The time-series figures share one reused matplotlib figure: each file must
    # still show its own quantity.
    out_dir, _ = rendered
    contents = {
        name: (out_dir / "plots" / name).read_bytes()
        for name in ("altitude.png", "mach.png", "lift.png", "drag.png", "heat_flux.png")
    }
    assert len(set(contents.values())) == len(contents)


def test_unknown_kind_gives_no_plots(tmp_path: Path) -> None:
    result = _synthetic_result()
    unknown = Result(result.case_name, "no-such-kind", result.trajectory, result.summary)
    assert plot_result(unknown, tmp_path) == []
    assert not (tmp_path / "plots").exists()


def test_failed_result_is_plotted_up_to_the_failure(tmp_path: Path) -> None:
    result = _synthetic_result(rows=50, failure="t = 612.0 s: NaN in the drag coefficient")
    paths = plot_point_mass(result, tmp_path)
    assert {p.name for p in paths} == POINT_MASS_FILES


def test_missing_columns_skip_only_their_figures(tmp_path: Path) -> None:
    result = _synthetic_result()
    reduced = result.trajectory.drop(columns=["lift_N", "bank_angle_deg"])
    partial = Result(result.case_name, result.kind, reduced, result.summary)
    names = {p.name for p in plot_point_mass(partial, tmp_path)}
    assert names == POINT_MASS_FILES - {"lift.png", "aoa_bank.png"}


def test_empty_trajectory_gives_no_plots(tmp_path: Path) -> None:
    empty = Result("e", "point-mass", pd.DataFrame({"time_s": []}), {"case": "e"})
    assert plot_point_mass(empty, tmp_path) == []


def test_view3d_rejects_a_non_positive_altitude_exaggeration(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="altitude_exaggeration=0"):
        plot_view3d(_synthetic_result().trajectory, tmp_path / "v.png", altitude_exaggeration=0)


# --- ground-track geometry -----------------------------------------------------------


def test_wrap_longitude() -> None:
    wrapped = wrap_longitude_deg([190.0, -190.0, 180.0, -180.0, 540.0, 10.0])
    np.testing.assert_allclose(wrapped, [-170.0, 170.0, -180.0, -180.0, -180.0, 10.0])


def test_track_crossing_the_antimeridian_eastward_is_split_at_the_edge() -> None:
    # 170 E -> 190 E (= 170 W) in 10-deg steps, latitude rising 1 deg per step: the
    # crossing lies halfway between the samples at 170 and 190, so at latitude 1.0 deg.
    longitude = np.array([160.0, 170.0, 190.0, 200.0])
    latitude = np.array([0.0, 0.5, 1.5, 2.0])
    segments = split_antimeridian(longitude, latitude)
    assert len(segments) == 2
    (lon_a, lat_a), (lon_b, lat_b) = segments
    np.testing.assert_allclose(lon_a, [160.0, 170.0, 180.0])
    np.testing.assert_allclose(lat_a, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(lon_b, [-180.0, -170.0, -160.0])
    np.testing.assert_allclose(lat_b, [1.0, 1.5, 2.0])


def test_track_crossing_westward_and_twice() -> None:
    westward = split_antimeridian([-170.0, 175.0], [10.0, 10.0])
    assert len(westward) == 2
    assert westward[0][0][-1] == -180.0 and westward[1][0][0] == 180.0
    # Two full revolutions eastward: the 180-deg meridian is crossed twice -> 3 pieces.
    longitude = np.arange(0.0, 720.0, 5.0)
    pieces = split_antimeridian(longitude, np.zeros_like(longitude), close_at_edge=False)
    assert len(pieces) == 3
    assert sum(piece[0].size for piece in pieces) == longitude.size


def test_track_without_crossing_is_one_segment() -> None:
    segments = split_antimeridian([-10.0, 0.0, 10.0], [0.0, 1.0, 2.0])
    assert len(segments) == 1
    np.testing.assert_allclose(segments[0][0], [-10.0, 0.0, 10.0])


def test_split_antimeridian_rejects_mismatched_inputs() -> None:
    with pytest.raises(ValueError, match="equal length"):
        split_antimeridian([0.0, 1.0], [0.0])


@settings(max_examples=60, deadline=None)
@given(
    start=st.floats(-720.0, 720.0),
    steps=st.lists(st.floats(-170.0, 170.0), min_size=1, max_size=40),
)
def test_split_segments_never_jump_across_the_map(start: float, steps: list[float]) -> None:
    # Property: whatever the track (steps < 180 deg), no drawn segment has a step of more
    # than 180 deg, all points lie on the map, and no sample is lost.
    longitude = start + np.cumsum([0.0, *steps])
    latitude = np.linspace(-60.0, 60.0, longitude.size)
    segments = split_antimeridian(longitude, latitude, close_at_edge=False)
    assert sum(lon.size for lon, _ in segments) == longitude.size
    for lon, lat in segments:
        assert np.all((lon >= -180.0) & (lon <= 180.0))
        assert np.all(np.abs(np.diff(lon)) <= 180.0)
        assert lat.size == lon.size
    closed = split_antimeridian(longitude, latitude, close_at_edge=True)
    assert len(closed) == len(segments)
    for lon, _ in closed:
        assert np.all(np.abs(np.diff(lon)) <= 180.0)


def test_natural_earth_coastline_is_shipped_and_loaded() -> None:
    # Natural Earth 1:110m coastline: 134 LineString features.
    lines = load_coastlines()
    assert len(lines) == 134
    for line in lines:
        assert line.shape[1] == 2
        assert np.all(np.abs(line[:, 0]) <= 180.0) and np.all(np.abs(line[:, 1]) <= 90.0)


# --- globe geometry --------------------------------------------------------------------


def test_orthographic_projection_matches_snyder_worked_example() -> None:
    # Snyder (1987), Map Projections - A Working Manual, USGS PP 1395, orthographic
    # projection numerical example (p. 311): R = 1, centre 40 N 100 W, point 30 N 110 W
    # -> x = -0.1503837, y = -0.1651911 (eqs. 20-3, 20-4). Tolerance 1e-7 R.
    _, east, north = direction_basis(40.0, -100.0)
    point = sphere_points(30.0, -110.0, radius_m=1.0)[0]
    assert point @ east == pytest.approx(-0.1503837, abs=1e-7)
    assert point @ north == pytest.approx(-0.1651911, abs=1e-7)


def test_visibility_hides_the_far_side_only() -> None:
    radius = 6_371_008.8
    toward, _, _ = direction_basis(0.0, 0.0)
    points = np.array(
        [
            [radius, 0.0, 0.0],  # sub-viewer point: visible
            [-radius, 0.0, 0.0],  # antipode: hidden
            [-0.5 * radius, 0.0, 1.2 * radius],  # behind, but outside the silhouette
            [-0.1 * radius, 0.9 * radius, 0.0],  # just behind the limb, inside it
        ]
    )
    np.testing.assert_array_equal(visible(points, toward, radius), [True, False, True, False])
