"""Figures of a Monte Carlo dispersion: end points on the map and peak distributions."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from spaceflight.plots.groundtrack import draw_coastlines
from spaceflight.plots.style import add_footnote, figure_style, new_figure, save_figure


def plot_dispersion(runs: pd.DataFrame, case_name: str, out_dir: Path) -> list[Path]:
    """Write ``out_dir/plots/dispersion_endpoints.png`` and ``dispersion_peaks.png``.

    Parameters
    ----------
    runs : pandas.DataFrame
        The per-run table of :func:`spaceflight.analysis.dispersion.monte_carlo`
        (``latitude_deg``, ``longitude_deg``, ``end_time_s``, ``mach``,
        ``max_heat_flux_W_m2``, ``max_dynamic_pressure_Pa``).
    case_name : str
        Used in the titles.
    out_dir : pathlib.Path
        Run folder; the figures go to its ``plots`` sub-folder.

    Returns
    -------
    list of pathlib.Path
        The PNG files written.
    """
    plots = Path(out_dir) / "plots"
    written = []
    with figure_style():
        figure, axes = new_figure(margins=None)
        draw_coastlines(axes)
        points = axes.scatter(
            runs["longitude_deg"], runs["latitude_deg"], c=runs["mach"], s=8, cmap="viridis"
        )
        axes.plot(
            runs["longitude_deg"].iloc[0],
            runs["latitude_deg"].iloc[0],
            "r+",
            ms=12,
            label="nominal",
        )
        span_lon = max(float(runs["longitude_deg"].max() - runs["longitude_deg"].min()), 2.0)
        span_lat = max(float(runs["latitude_deg"].max() - runs["latitude_deg"].min()), 2.0)
        axes.set_xlim(
            runs["longitude_deg"].min() - span_lon, runs["longitude_deg"].max() + span_lon
        )
        axes.set_ylim(runs["latitude_deg"].min() - span_lat, runs["latitude_deg"].max() + span_lat)
        axes.set_xlabel("Longitude [deg]")
        axes.set_ylabel("Latitude [deg]")
        axes.set_title(f"{case_name}: end points of {len(runs)} runs")
        axes.legend(loc="best")
        figure.colorbar(points, ax=axes, label="Mach at the end [-]")
        add_footnote(figure, "Made with Natural Earth.")
        written.append(save_figure(figure, plots / "dispersion_endpoints.png"))

        figure, axes = new_figure(1, 3, figsize=(11.0, 3.6), margins=None)
        for ax, (column, label, scale) in zip(
            axes,
            (
                ("end_time_s", "End time [s]", 1.0),
                ("max_heat_flux_W_m2", "Peak heat flux [kW/m^2]", 1e-3),
                ("max_dynamic_pressure_Pa", "Peak dynamic pressure [kPa]", 1e-3),
            ),
            strict=True,
        ):
            ax.hist(runs[column] * scale, bins=30, color="tab:blue", alpha=0.8)
            ax.axvline(runs[column].iloc[0] * scale, color="tab:red", ls="--", label="nominal")
            ax.set_xlabel(label)
        axes[0].set_ylabel("Runs")
        axes[0].legend(loc="best")
        figure.suptitle(f"{case_name}: {len(runs)} dispersed runs")
        written.append(save_figure(figure, plots / "dispersion_peaks.png"))
    return written
