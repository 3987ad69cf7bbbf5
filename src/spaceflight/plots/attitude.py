"""Figures of the ISEE-3 attitude study (seed 002, Figs. 5-10, 12, 13)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from spaceflight.plots.attitude_history import (
    plot_angle_history,
    plot_body_rates,
    plot_pid_response,
)
from spaceflight.plots.style import (
    SECOND_COLOR,
    TRAJECTORY_COLOR,
    figure_style,
    new_figure,
    save_figure,
)

if TYPE_CHECKING:
    from spaceflight.simulate.result import Result

__all__ = ["plot_attitude"]


def _history(result: Result, plots: Path) -> list[Path]:
    with figure_style():
        if "control_x_Nm" in result.trajectory:  # PID run
            return [plot_pid_response(result, plots / "pid_response.png")]
        return [
            plot_angle_history(result, plots / "attitude_angles.png"),
            plot_body_rates(result, plots / "body_rates.png"),
        ]


def _spin_sweep(result: Result, plots: Path) -> list[Path]:
    table = result.extras["spin_sweep"]
    with figure_style():
        fig, ax = new_figure()
        reached = table.dropna(subset=["time_to_threshold_s"])
        ax.plot(
            reached["spin_rate_rpm"],
            reached["time_to_threshold_s"],
            "o-",
            color=TRAJECTORY_COLOR,
            label="threshold reached",
        )
        missed = table[table["time_to_threshold_s"].isna()]
        ymax = float(result.summary.get("duration_s", 9000.0))
        ax.plot(
            missed["spin_rate_rpm"],
            np.full(len(missed), ymax),
            "v",
            color=SECOND_COLOR,
            label="not reached within the run",
        )
        ax.set_xscale("symlog", linthresh=1e-3)
        ax.set_xlabel("Spin rate [rpm]")
        ax.set_ylabel("Time to 0.01° [s]")
        ax.set_title("Time for the spin axis to leave the ecliptic normal (Fig. 7)")
        ax.legend()
        return [save_figure(fig, plots / "spin_rate_sweep.png")]


def _pid_sweep(result: Result, plots: Path) -> list[Path]:
    grid = result.extras["pid_grid"]
    boundary = result.extras["pid_boundary"]
    paths = []
    with figure_style():
        for column, name, label in (
            ("time_to_tenth_amplitude_s", "pid_time_to_tenth.png", "Time to 1/10 amplitude [s]"),
            ("control_effort_to_tenth_Nms", "pid_control_effort.png", "Control effort [N m s]"),
        ):
            fig, ax = new_figure()
            table = grid.pivot(index="ki", columns="kd", values=column).astype(float)
            mesh = ax.pcolormesh(table.columns, table.index, table.to_numpy(), shading="nearest")
            fig.colorbar(mesh, ax=ax, label=label)
            ax.set_xlabel(r"$k_d$ [N m s/rad]")
            ax.set_ylabel(r"$k_i$ [N m/(rad s)]")
            ax.set_title(f"{label} (blank: unstable or not settled)")
            paths.append(save_figure(fig, plots / name))
        fig, ax = new_figure()
        ax.plot(
            boundary["kd"],
            boundary["largest_stable_ki"],
            "o",
            color=TRAJECTORY_COLOR,
            label="simulated (bisection)",
        )
        ax.plot(
            boundary["kd"],
            boundary["routh_largest_stable_ki"],
            "-",
            color=SECOND_COLOR,
            label=r"Routh: $k_p k_d / I_3$",
        )
        ax.set_xlabel(r"$k_d$ [N m s/rad]")
        ax.set_ylabel(r"Largest stable $k_i$ [N m/(rad s)]")
        ax.set_title("PID stability boundary (Fig. 9)")
        ax.legend()
        paths.append(save_figure(fig, plots / "pid_stability_boundary.png"))
    return paths


def _damper_sweep(result: Result, plots: Path) -> list[Path]:
    table = result.extras["damper_sweep"]
    with figure_style():
        fig, ax = new_figure()
        ax.plot(
            table["damper_angle_deg"], table["final_nutation_deg"], "o-", color=TRAJECTORY_COLOR
        )
        ax.set_xlabel("Damper axis angle from body 2-axis [deg]")
        ax.set_ylabel("Final nutation [deg]")
        ax.set_title("Final nutation against damper orientation (Fig. 13)")
        return [save_figure(fig, plots / "damper_orientation.png")]


def plot_attitude(result: Result, out_dir: Path) -> list[Path]:
    """Write the figures of a ``kind = "attitude"`` result to ``out_dir/plots/``.

    Time histories (Figs. 5, 6, 12, PID response) or the sweep figures (Figs. 7, 8-10,
    13), chosen by what the result holds.
    """
    plots = Path(out_dir) / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    extras = result.extras
    if "spin_sweep" in extras:
        return _spin_sweep(result, plots)
    if "pid_grid" in extras:
        return _pid_sweep(result, plots)
    if "damper_sweep" in extras:
        return _damper_sweep(result, plots)
    return _history(result, plots)
