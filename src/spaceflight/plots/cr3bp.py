"""Figures of ``kind = "cr3bp"`` results: orthographic views of an orbit near L1/L2.

Seed 002, Fig. 4: the x-y, x-z and y-z projections and a 3-D view, in km, in the rotating
frame R with its origin at the libration point. When the result holds both the linear
and the nonlinear propagation (columns ``x_km`` and ``nonlinear_x_km``), both are drawn.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from spaceflight.plots.style import (
    SECOND_COLOR,
    TRAJECTORY_COLOR,
    figure_style,
    new_figure,
    save_figure,
)

if TYPE_CHECKING:
    from spaceflight.simulate.result import Result

__all__ = ["plot_cr3bp"]


def _series(trajectory, prefix: str) -> tuple | None:  # type: ignore[no-untyped-def]
    cols = [f"{prefix}{axis}_km" for axis in "xyz"]
    if not all(c in trajectory for c in cols):
        return None
    return tuple(trajectory[c].to_numpy() / 1e3 for c in cols)  # thousands of km


def plot_cr3bp(result: Result, out_dir: Path) -> list[Path]:
    """Write ``orbit_views.png`` (seed Fig. 4; first model only) and, with two models,
    ``orbit_views_linear_vs_nonlinear.png`` to ``out_dir/plots/``.

    Parameters
    ----------
    result : Result
        A ``kind = "cr3bp"`` result (propagation or halo).
    out_dir : pathlib.Path
        Run output directory.

    Returns
    -------
    list of pathlib.Path
        The written files.
    """
    traj = result.trajectory
    curves = []
    linear = _series(traj, "")
    label_main = (
        "halo (CR3BP)"
        if result.extras.get("model") == "halo"
        else ("linear model" if "nonlinear_x_km" in traj else str(result.extras.get("model", "")))
    )
    if linear is not None:
        curves.append((linear, label_main, TRAJECTORY_COLOR, "-"))
    nonlinear = _series(traj, "nonlinear_")
    if nonlinear is not None:
        curves.append((nonlinear, "nonlinear CR3BP", SECOND_COLOR, "--"))
    paths = [_draw(result, curves[:1], Path(out_dir) / "plots" / "orbit_views.png")]
    if len(curves) > 1:
        paths.append(
            _draw(result, curves, Path(out_dir) / "plots" / "orbit_views_linear_vs_nonlinear.png")
        )
    return paths


def _draw(result: Result, curves: list, path: Path) -> Path:  # type: ignore[type-arg]
    from matplotlib.ticker import MaxNLocator

    traj = result.trajectory
    point = result.summary.get("libration_point", "L")
    with figure_style():
        figure, _ = new_figure(2, 2, figsize=(9.0, 8.0), margins=None)
        axes = figure.axes
        figure.delaxes(axes[3])
        ax3d = figure.add_subplot(2, 2, 4, projection="3d")
        views = ((0, 1, axes[0]), (0, 2, axes[1]), (1, 2, axes[2]))
        names = "xyz"
        for i, j, ax in views:
            for data, label, color, style in curves:
                ax.plot(data[i], data[j], style, color=color, label=label, linewidth=1.2)
                ax.plot(data[i][0], data[j][0], "o", color=color, markersize=4)
            ax.plot(0.0, 0.0, "k+", markersize=8)
            ax.set_xlabel(f"{names[i]} [1000 km]")
            ax.set_ylabel(f"{names[j]} [1000 km]")
            ax.set_title(f"{names[i]}-{names[j]} view")
            ax.set_aspect("equal", adjustable="datalim")
        for data, label, color, style in curves:
            ax3d.plot(data[0], data[1], data[2], style, color=color, label=label, linewidth=1.0)
        # shrink the box inside its cell so the tick and axis labels (the z label on the
        # right especially) stay inside the figure; three ticks per axis stay legible
        ax3d.set_box_aspect(None, zoom=0.8)
        for axis in (ax3d.xaxis, ax3d.yaxis, ax3d.zaxis):
            axis.set_major_locator(MaxNLocator(3))
        ax3d.set_xlabel("x [1000 km]")
        ax3d.set_ylabel("y [1000 km]")
        ax3d.set_zlabel("z [1000 km]")
        ax3d.set_title("3-D view")
        if len(curves) > 1:
            axes[0].legend(loc="best")
        days = traj["time_s"].iloc[-1] / 86400.0
        figure.suptitle(f"{result.case_name}: rotating frame, origin at {point}, {days:.0f} days")
        save_figure(figure, path)
    return path
