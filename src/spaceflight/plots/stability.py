"""Figures of ``kind = "attitude-stability"`` results: the stability charts.

Seed 002, Fig. 2 (non-spinning body, stable regions I and II over :math:`J_1, J_2`) and
Fig. 3 (axisymmetric spinner over inertia ratio and spin ratio). Stable grid points (the
Routh conditions, confirmed by eigenvalues) are shaded; points where the two verdicts
disagree (none expected) are marked with red crosses.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from spaceflight.plots.style import figure_style, new_figure, save_figure

if TYPE_CHECKING:
    from spaceflight.simulate.result import Result

__all__ = ["plot_attitude_stability"]


def plot_attitude_stability(result: Result, out_dir: Path) -> list[Path]:
    """Write ``stability_chart.png`` to ``out_dir/plots/``.

    Parameters
    ----------
    result : Result
        A ``kind = "attitude-stability"`` result; ``result.extras["chart"]`` is a
        :class:`spaceflight.analysis.attitude_stability.StabilityChart`.
    out_dir : pathlib.Path
        Run output directory.

    Returns
    -------
    list of pathlib.Path
    """
    from matplotlib.colors import ListedColormap

    chart = result.extras["chart"]
    with figure_style():
        figure, ax = new_figure(figsize=(6.4, 5.2), margins=None)
        if chart.body == "non-spinning":
            colors = ListedColormap(["white", "#9ecae1", "#fdae6b", "#c7e9c0"])
            ax.pcolormesh(
                chart.x, chart.y, chart.region, cmap=colors, vmin=-0.5, vmax=3.5, shading="nearest"
            )
            ax.set_xlabel(r"$J_1 = (I_2 - I_3)/I_1$")
            ax.set_ylabel(r"$J_2 = (I_3 - I_1)/I_2$")
            for label, mask in (("I", chart.region == 1), ("II", chart.region == 2)):
                if mask.any():
                    gx, gy = np.meshgrid(chart.x, chart.y)
                    ax.text(
                        gx[mask].mean(),
                        gy[mask].mean(),
                        label,
                        fontsize=16,
                        ha="center",
                        va="center",
                        weight="bold",
                    )
            ax.axhline(0.0, color="0.3", linewidth=0.6)
            ax.axvline(0.0, color="0.3", linewidth=0.6)
            ax.plot(chart.x, -chart.x, color="0.3", linewidth=0.6, linestyle=":")
            ax.set_xlim(chart.x[0], chart.x[-1])
            ax.set_ylim(chart.y[0], chart.y[-1])
            title = f"Non-spinning body at L1, k = {chart.k:.3f}: stable regions shaded"
        else:
            colors = ListedColormap(["white", "#9ecae1"])
            ax.pcolormesh(
                chart.x, chart.y, chart.region, cmap=colors, vmin=-0.5, vmax=1.5, shading="nearest"
            )
            ax.set_xlabel(r"Inertia ratio $I = I_3/I_1$")
            ax.set_ylabel(r"Spin ratio $r = \eta/\Omega$")
            ax.axhline(0.0, color="0.3", linewidth=0.6)
            ax.axvline(1.0, color="0.3", linewidth=0.6)
            title = f"Axisymmetric spinner at L1, k = {chart.k:.3f}: stable shaded"
        bad = chart.routh_stable != chart.eigen_stable
        if bad.any():
            gx, gy = np.meshgrid(chart.x, chart.y)
            ax.plot(gx[bad], gy[bad], "rx", markersize=4, label="Routh != eigenvalues")
            ax.legend(loc="best")
        ax.set_title(title)
        ax.grid(False)
        path = save_figure(figure, Path(out_dir) / "plots" / "stability_chart.png")
    return [path]
