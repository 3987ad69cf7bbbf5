"""Figures of the ISEE-3 attitude study (seed 002, Figs. 5-10, 12, 13)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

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


def _time_axis(t: np.ndarray) -> tuple[np.ndarray, str]:
    if t[-1] > 20_000:
        return t / 3600.0, "time [h]"
    return t, "time [s]"


def _history(result: Result, plots: Path) -> list[Path]:
    tr = result.trajectory
    t, xlabel = _time_axis(tr["time_s"].to_numpy())
    paths = []
    with figure_style():
        if "control_x_Nm" in tr:  # PID run
            fig, (ax1, ax2) = new_figure(2, 1, figsize=(6.4, 5.6), sharex=True)
            for k, c in zip(range(1, 4), (TRAJECTORY_COLOR, SECOND_COLOR, "0.3"), strict=True):
                ax1.plot(t, tr[f"theta{k}_deg"], color=c, label=f"theta{k} (2-1-3)")
            for axis, c in zip("xyz", (TRAJECTORY_COLOR, SECOND_COLOR, "0.3"), strict=True):
                ax2.plot(t, tr[f"control_{axis}_Nm"], color=c, label=f"torque {axis}")
            ax1.set_ylabel("Euler angle [deg]")
            ax2.set_ylabel("control torque [N m]")
            ax2.set_xlabel(xlabel)
            ax1.legend()
            ax2.legend()
            ax1.set_title(f"{result.case_name}: PID on 2-1-3 Euler angles")
            paths.append(save_figure(fig, plots / "pid_response.png"))
            return paths
        fig, axes = new_figure(3, 1, figsize=(6.4, 6.4), sharex=True)
        axes[0].plot(t, tr["nutation_angle_deg"], color=TRAJECTORY_COLOR)
        axes[0].set_ylabel("nutation [deg]")
        if "precession_angle_deg" in tr:
            axes[1].plot(t, tr["precession_angle_deg"], color=SECOND_COLOR)
            axes[1].set_ylabel("precession [deg]")
            axes[2].plot(t, tr["spin_angle_deg"], color="0.3")
            axes[2].set_ylabel("spin [deg]")
        else:
            axes[1].plot(t, tr["omega_z_radps"], color=SECOND_COLOR)
            axes[1].set_ylabel("omega_z [rad/s]")
            if "damper_displacement_m" in tr:
                axes[2].plot(t, tr["damper_displacement_m"], color="0.3")
                axes[2].set_ylabel("damper xi [m]")
        axes[2].set_xlabel(xlabel)
        axes[0].set_title(f"{result.case_name}: 3-1-3 angles of body vs rlp frame")
        paths.append(save_figure(fig, plots / "attitude_angles.png"))
        fig, ax = new_figure()
        for axis, c in zip("xyz", (TRAJECTORY_COLOR, SECOND_COLOR, "0.3"), strict=True):
            ax.plot(t, tr[f"omega_{axis}_radps"], color=c, label=f"omega_{axis}")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("body rate [rad/s]")
        ax.legend()
        paths.append(save_figure(fig, plots / "body_rates.png"))
    return paths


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
        ax.set_xlabel("spin rate [rpm]")
        ax.set_ylabel("time to 0.01 deg [s]")
        ax.set_title("Time for the spin axis to leave the ecliptic normal (Fig. 7)")
        ax.legend()
        return [save_figure(fig, plots / "spin_rate_sweep.png")]


def _pid_sweep(result: Result, plots: Path) -> list[Path]:
    grid = result.extras["pid_grid"]
    boundary = result.extras["pid_boundary"]
    paths = []
    with figure_style():
        for column, name, label in (
            ("time_to_tenth_amplitude_s", "pid_time_to_tenth.png", "time to 1/10 amplitude [s]"),
            ("control_effort_to_tenth_Nms", "pid_control_effort.png", "control effort [N m s]"),
        ):
            fig, ax = new_figure()
            table = grid.pivot(index="ki", columns="kd", values=column).astype(float)
            mesh = ax.pcolormesh(table.columns, table.index, table.to_numpy(), shading="nearest")
            fig.colorbar(mesh, ax=ax, label=label)
            ax.set_xlabel("kd [N m s/rad]")
            ax.set_ylabel("ki [N m/(rad s)]")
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
            label="Routh: kp kd / I3",
        )
        ax.set_xlabel("kd [N m s/rad]")
        ax.set_ylabel("largest stable ki [N m/(rad s)]")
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
        ax.set_xlabel("damper axis angle from body 2-axis [deg]")
        ax.set_ylabel("final nutation [deg]")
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
