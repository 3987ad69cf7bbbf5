"""Figures of a Monte Carlo dispersion: end points on the map and peak distributions."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from spaceflight.plots.groundtrack import draw_coastlines
from spaceflight.plots.style import (
    LIMIT_COLOR,
    add_footnote,
    figure_style,
    new_figure,
    save_figure,
)

#: Histogram panels: per-run column, axis label, display unit, factor from SI, and the
#: constraint (attribute of the case's ``constraints`` section, SI) drawn as a limit.
PEAK_PANELS: tuple[tuple[str, str, str, float, str | None], ...] = (
    ("end_time_s", "End time [s]", "s", 1.0, None),
    ("max_heat_flux_W_m2", r"Peak heat flux [kW/m$^2$]", r"kW/m$^2$", 1e-3, "heat_flux"),
    ("max_dynamic_pressure_Pa", "Peak dynamic pressure [kPa]", "kPa", 1e-3, "dynamic_pressure"),
)


def _limit(constraints: Any, name: str | None) -> float | None:
    """The SI limit ``name`` of a constraints section (object or mapping), or None."""
    if constraints is None or name is None:
        return None
    value = (
        constraints.get(name) if isinstance(constraints, dict) else getattr(constraints, name, None)
    )
    if isinstance(value, (int, float)) and np.isfinite(value):
        return float(value)
    return None


def plot_dispersion(
    runs: pd.DataFrame, case_name: str, out_dir: Path, constraints: Any = None
) -> list[Path]:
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
    constraints : object or dict, optional
        The case's ``constraints`` section (attributes or keys ``heat_flux`` [W/m^2] and
        ``dynamic_pressure`` [Pa], None when not set); each limit given is drawn on its
        peak histogram, with the number of runs above it.

    Returns
    -------
    list of pathlib.Path
        The PNG files written.
    """
    from matplotlib.ticker import MaxNLocator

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

        figure, axes = new_figure(1, 3, figsize=(11.0, 4.0), margins=None)
        for ax, (column, label, unit, scale, constraint) in zip(axes, PEAK_PANELS, strict=True):
            shown = runs[column].to_numpy(dtype=float) * scale
            ax.hist(shown[np.isfinite(shown)], bins=30, color="tab:blue", alpha=0.8)
            ax.axvline(shown[0], color="tab:red", ls="--", label="nominal")
            limit = _limit(constraints, constraint)
            if limit is not None:
                above = int(np.sum(shown > limit * scale))
                ax.axvline(limit * scale, color=LIMIT_COLOR, lw=1.6, label="constraint limit")
                low, high = ax.get_xlim()  # keep the limit off the frame
                pad = 0.08 * (max(high, limit * scale) - min(low, limit * scale))
                ax.set_xlim(min(low, limit * scale - pad), max(high, limit * scale + pad))
                ax.set_title(
                    f"limit {limit * scale:.4g} {unit}: {above} of {len(shown)} runs above",
                    fontsize=9.0,
                )
            ax.set_xlabel(label)
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        axes[0].set_ylabel("Runs")
        handles, labels = axes[-1].get_legend_handles_labels()
        if len(handles) < 2:
            handles, labels = axes[0].get_legend_handles_labels()
        figure.legend(handles, labels, loc="outside lower center", ncols=len(handles))
        figure.suptitle(f"{case_name}: {len(runs)} dispersed runs")
        written.append(save_figure(figure, plots / "dispersion_peaks.png"))
    return written
