"""Figures of ``kind = "launcher-6dof"`` results (seed 004, Figs. 5-12).

``pitch_yaw.png``: pitch and yaw against their reference (Figs. 5-7); ``mach.png``: Mach
against time with the transonic window (Fig. 8); ``dynamic_pressure.png``: dynamic
pressure against time with MaxQ and the HighQ region (Figs. 9-10);
``dynamic_pressure_altitude.png``: the same against altitude (Fig. 9); ``altitude.png``:
altitude against time for the vehicle and every spent body (Figs. 11, 18, 23);
``altitude_range.png``: altitude against the ground range from the pad (Figs. 12, 19,
24; range along the geodesic of the WGS-84 spheroid); ``velocity.png``: Earth-relative
speed against time (Figs. 16, 22); ``temperature.png``: the ambient (kinetic)
temperature of the atmosphere model along the flight, against time and against altitude
(Fig. 17; the ``temperature_K`` column); ``groundtrack.png``: the ground track with
every spent body's impact point.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from spaceflight.environment.geodesic import inverse_geodesic
from spaceflight.environment.shapes import WGS84
from spaceflight.plots.groundtrack import plot_groundtrack
from spaceflight.plots.mission import BODY_LINESTYLE, mission_bodies
from spaceflight.plots.style import (
    SECOND_COLOR,
    TRAJECTORY_COLOR,
    figure_style,
    new_figure,
    save_figure,
)

if TYPE_CHECKING:
    from spaceflight.simulate.result import Result

__all__ = ["plot_launcher"]


def plot_launcher(result: Result, out_dir: Path) -> list[Path]:
    """Write the module's figures to ``out_dir/plots/`` and return their paths."""
    t = result.trajectory
    loads = result.summary.get("loads", {})
    folder = Path(out_dir) / "plots"
    paths = []
    with figure_style():
        figure, ax = new_figure()
        time = t["time_s"]
        ax.plot(time, t["pitch_deg"], color=TRAJECTORY_COLOR, label="pitch")
        ax.plot(time, t["pitch_reference_deg"], color=TRAJECTORY_COLOR, linestyle="--",
                label="pitch reference")  # fmt: skip
        ax.plot(time, t["yaw_deg"], color=SECOND_COLOR, label="yaw")
        ax.plot(time, t["yaw_reference_deg"], color=SECOND_COLOR, linestyle="--",
                label="yaw reference")  # fmt: skip
        ax.set_xlabel("Time [s]")
        ax.set_ylabel("Angle from the launch frame [deg]")
        ax.set_title("Pitch and yaw (2-3-1) against the reference")
        ax.legend(loc="best")
        paths.append(save_figure(figure, folder / "pitch_yaw.png"))

        figure, ax = new_figure()
        ax.plot(time, t["mach"], color=TRAJECTORY_COLOR)
        start, end = loads.get("transonic_start_s"), loads.get("transonic_end_s")
        if start is not None and end is not None:
            ax.axvspan(start, end, color="0.9", label=f"Mach 0.8-1.2: {start:.1f}-{end:.1f} s")
            ax.legend(loc="best")
        ax.set_xlabel("Time [s]")
        ax.set_ylabel("Mach number")
        ax.set_title("Mach number and the transonic window")
        paths.append(save_figure(figure, folder / "mach.png"))

        figure, ax = new_figure()
        ax.plot(time, t["dynamic_pressure_Pa"] / 1e3, color=TRAJECTORY_COLOR)
        if loads.get("highq_start_s") is not None and loads.get("highq_end_s") is not None:
            ax.axvspan(loads["highq_start_s"], loads["highq_end_s"], color="0.9",
                       label="HighQ (above 90 % of MaxQ)")  # fmt: skip
        if "max_q_Pa" in loads:
            max_q = loads["max_q_Pa"] / 1e3
            ax.plot([loads["max_q_time_s"]], [max_q], "o", color=SECOND_COLOR,
                    label=f"MaxQ {max_q:.1f} kPa")  # fmt: skip
        ax.legend(loc="best")
        ax.set_xlabel("Time [s]")
        ax.set_ylabel("Dynamic pressure [kPa]")
        ax.set_title("Dynamic pressure, MaxQ and HighQ")
        paths.append(save_figure(figure, folder / "dynamic_pressure.png"))

        paths.append(_vehicle_and_bodies(
            result, lambda f: f["time_s"], lambda f: f["altitude_m"] / 1e3,
            ("Time [s]", "Altitude [km]", "Altitude of the vehicle and the spent bodies"),
            folder / "altitude.png",
        ))  # fmt: skip
        paths += _more_figures(result, folder)
    return paths


def _vehicle_and_bodies(result: Result, x: Callable[[pd.DataFrame], Any],
                        y: Callable[[pd.DataFrame], Any], labels: tuple[str, str, str],
                        path: Path) -> Path:  # fmt: skip
    """``y`` against ``x`` (functions of a trajectory frame) for the vehicle and every
    spent body, labelled ``(x label, y label, title)``; the figure saved at ``path``."""
    figure, ax = new_figure()
    t = result.trajectory
    ax.plot(x(t), y(t), color=TRAJECTORY_COLOR, label="vehicle")
    for body in mission_bodies(result):
        ax.plot(x(body.trajectory), y(body.trajectory), color=body.color,
                linestyle=BODY_LINESTYLE, label=body.name)  # fmt: skip
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_title(labels[2])
    ax.legend(loc="best")
    return save_figure(figure, path)


def _ground_range_km(frame: pd.DataFrame, origin: tuple[float, float]) -> np.ndarray:
    """Distance [km] from the pad along the WGS-84 geodesic of every sample."""
    lat0, lon0 = origin
    return np.array([
        inverse_geodesic(WGS84, lat0, lon0, math.radians(la), math.radians(lo))[0] / 1e3
        for la, lo in zip(frame["latitude_deg"], frame["longitude_deg"], strict=True)
    ])  # fmt: skip


def _more_figures(result: Result, folder: Path) -> list[Path]:
    """Figs. 9 (against altitude), 12/19/24, 16/22 and the ground track."""
    t = result.trajectory
    loads = result.summary.get("loads", {})
    paths = []
    figure, ax = new_figure()
    ax.plot(t["altitude_m"] / 1e3, t["dynamic_pressure_Pa"] / 1e3, color=TRAJECTORY_COLOR)
    if "max_q_Pa" in loads:
        ax.plot([loads["max_q_altitude_m"] / 1e3], [loads["max_q_Pa"] / 1e3], "o",
                color=SECOND_COLOR, label=f"MaxQ {loads['max_q_Pa'] / 1e3:.1f} kPa")  # fmt: skip
        ax.legend(loc="best")
    ax.set_xlabel("Altitude [km]")
    ax.set_ylabel("Dynamic pressure [kPa]")
    ax.set_title("Dynamic pressure against altitude")
    paths.append(save_figure(figure, folder / "dynamic_pressure_altitude.png"))

    first = t.iloc[0]
    origin = (math.radians(first["latitude_deg"]), math.radians(first["longitude_deg"]))
    paths.append(_vehicle_and_bodies(
        result, lambda f: _ground_range_km(f, origin), lambda f: f["altitude_m"] / 1e3,
        ("Ground range from the pad [km]", "Altitude [km]",
         "Altitude against range, vehicle and spent bodies"),
        folder / "altitude_range.png",
    ))  # fmt: skip
    paths.append(_vehicle_and_bodies(
        result, lambda f: f["time_s"], lambda f: f["velocity_mps"] / 1e3,
        ("Time [s]", "Earth-relative speed [km/s]", "Speed of the vehicle and the spent bodies"),
        folder / "velocity.png",
    ))  # fmt: skip

    if "temperature_K" in t:
        paths.append(_temperature_figure(t, folder))
    paths.append(plot_groundtrack(
        t, folder / "groundtrack.png", title="Ground track and impact points",
        events=result.summary.get("events", ()), zoom=True, bodies=mission_bodies(result),
    ))  # fmt: skip
    return paths


def _temperature_figure(t: pd.DataFrame, folder: Path) -> Path:
    """Fig. 17: the air temperature [K] along the flight, against time and altitude."""
    margins = {"left": 0.075, "right": 0.985, "bottom": 0.125, "top": 0.915, "wspace": 0.25}
    figure, (left, right) = new_figure(ncols=2, figsize=(10.0, 4.0), margins=margins)
    left.plot(t["time_s"], t["temperature_K"], color=TRAJECTORY_COLOR)
    left.set_xlabel("Time [s]")
    left.set_ylabel("Ambient temperature [K]")
    left.set_title("Temperature along the flight")
    right.plot(t["temperature_K"], t["altitude_m"] / 1e3, color=TRAJECTORY_COLOR)
    right.set_xlabel("Ambient temperature [K]")
    right.set_ylabel("Altitude [km]")
    right.set_title("Temperature against altitude")
    return save_figure(figure, folder / "temperature.png")
