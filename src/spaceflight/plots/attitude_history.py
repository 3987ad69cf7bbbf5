"""Time-history figures of an ISEE-3 attitude run (seed 002, Figs. 5, 6, 12, PID).

``attitude_angles.png``: the 3-1-3 angles of the body frame B relative to the rotating
libration-point frame R. The nutation is always drawn. Precession and spin are drawn
where they are defined (nutation of at least
:data:`~spaceflight.plots.angles.SEPARABLE_NUTATION_DEG`), cut at their wraps; where
they are not, the region is shaded and their sum (the rotation about the 3-axis, always
defined) is drawn instead. When the body turns more between output samples than a
wrapped angle can follow, the angles are not drawn at all (they would be aliased): the
figure shows the spin rate (and the damper displacement) and says why.

``body_rates.png``: the body rates omega_BI_B, transverse and spin in separate panels.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from spaceflight.plots.angles import (
    MAX_TURN_PER_SAMPLE_DEG,
    SEPARABLE_NUTATION_DEG,
    break_at_wraps,
    largest_turn_per_sample_deg,
    runs_of,
    separable,
)
from spaceflight.plots.style import (
    SECOND_COLOR,
    TRAJECTORY_COLOR,
    add_footnote,
    new_figure,
    reserve_top,
    save_figure,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from spaceflight.simulate.result import Result

__all__ = ["plot_angle_history", "plot_body_rates", "plot_pid_response", "time_axis"]

#: Frame names written on the figures.
FRAME_R = "rotating libration-point frame R"
THIRD_COLOR = "0.3"
UNDEFINED_COLOR = "0.9"
#: Margins of the stacked-panel figures (fractions of the figure).
PANEL_MARGINS = {"left": 0.13, "right": 0.97, "bottom": 0.08, "top": 0.88, "hspace": 0.12}
#: The nutation floor as written on the figures (``1e-05`` as :math:`10^{-5}`).
_FLOOR = (
    f"$10^{{{int(np.log10(SEPARABLE_NUTATION_DEG))}}}$°"
    if float(np.log10(SEPARABLE_NUTATION_DEG)).is_integer()
    else f"{SEPARABLE_NUTATION_DEG:g}°"
)
#: Room above the top panel for a two-line figure title, [pt].
SUPTITLE_ROOM_PT = 46.0


def time_axis(time_s: np.ndarray) -> tuple[np.ndarray, str]:
    """Time in hours for runs longer than 20,000 s, else in seconds, and its label."""
    if time_s.size and time_s[-1] > 20_000:
        return time_s / 3600.0, "Time [h]"
    return time_s, "Time [s]"


def _samples(axes: Axes, x: np.ndarray, y: np.ndarray, aliased: bool, **style: Any) -> None:
    """A curve, or (aliased samples) unjoined points that show the envelope only."""
    if aliased:
        axes.plot(x, y, linestyle="none", marker=".", markersize=1.5, **style)
    else:
        axes.plot(x, y, **style)


def _shade_undefined(axes: Axes, x: np.ndarray, defined: np.ndarray) -> None:
    for start, stop in runs_of(~defined):
        right = x[min(stop, x.size - 1)]
        axes.axvspan(x[start], right, color=UNDEFINED_COLOR, zorder=0, lw=0)


def _euler_panels(top: Axes, bottom: Axes, tr: Any, x: np.ndarray) -> None:
    """Precession and spin where defined (cut at wraps); their sum where not."""
    from matplotlib.patches import Patch

    defined = separable(tr["nutation_angle_deg"].to_numpy(dtype=float))
    precession = tr["precession_angle_deg"].to_numpy(dtype=float)
    spin = tr["spin_angle_deg"].to_numpy(dtype=float)
    total = np.mod(precession + spin + 180.0, 360.0) - 180.0
    undefined_patch = Patch(color=UNDEFINED_COLOR, label=f"undefined: nutation < {_FLOOR}")
    for axes, angle, color, name in (
        (top, precession, SECOND_COLOR, r"Precession $\phi$ [deg]"),
        (bottom, spin, THIRD_COLOR, r"Spin $\psi$ [deg]"),
    ):
        _shade_undefined(axes, x, defined)
        axes.plot(*break_at_wraps(x, np.where(defined, angle, np.nan)), color=color)
        axes.set_ylim(-200.0, 200.0)
        axes.set_yticks([-180, -90, 0, 90, 180])
        axes.set_ylabel(name)
    handles = [undefined_patch] if not defined.all() else []
    if not defined.any():
        top.text(
            0.5,
            0.5,
            r"$\phi$ and $\psi$ undefined: nutation below "
            f"{_FLOOR} throughout\n"
            r"(only their sum $\phi + \psi$ is defined, see below)",
            transform=top.transAxes,
            ha="center",
            va="center",
            fontsize=8.5,
        )
        handles = []
    if not defined.all():
        (line,) = bottom.plot(
            *break_at_wraps(x, np.where(defined, np.nan, total)),
            color=TRAJECTORY_COLOR,
            linestyle="--",
            linewidth=1.2,
            label=r"$\phi + \psi$ where $\phi, \psi$ are undefined",
        )
        bottom.legend(handles=[line, undefined_patch], loc="best", fontsize=7.5)
    if handles:
        top.legend(handles=handles, loc="best", fontsize=7.5)


def plot_angle_history(result: Result, path: Path) -> Path:
    """Write ``attitude_angles.png`` (see the module docstring).

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        An attitude result with ``time_s``, ``nutation_angle_deg``,
        ``omega_{x,y,z}_radps`` and, when present, ``precession_angle_deg``,
        ``spin_angle_deg`` and ``damper_displacement_m``.
    path : pathlib.Path
        Destination PNG.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    tr = result.trajectory
    time_s = tr["time_s"].to_numpy(dtype=float)
    x, xlabel = time_axis(time_s)
    omega = tr[[f"omega_{a}_radps" for a in "xyz"]].to_numpy(dtype=float)
    turn = largest_turn_per_sample_deg(time_s, omega)
    aliased = turn > MAX_TURN_PER_SAMPLE_DEG
    has_euler = "precession_angle_deg" in tr and "spin_angle_deg" in tr
    draw_euler = has_euler and not aliased
    has_damper = "damper_displacement_m" in tr
    rows = 3 if draw_euler or has_damper else 2
    figure, axes = new_figure(
        rows, 1, figsize=(6.4, 2.0 + 1.9 * rows), sharex=True, margins=PANEL_MARGINS
    )
    axes[0].plot(x, tr["nutation_angle_deg"].to_numpy(dtype=float), color=TRAJECTORY_COLOR)
    axes[0].set_ylabel(r"Nutation $\theta$ [deg]")
    if draw_euler:
        _euler_panels(axes[1], axes[2], tr, x)
        title = f"{result.case_name}: 3-1-3 angles of the body B\nrelative to the {FRAME_R}"
    else:
        spin_rpm = omega[:, 2] * 60.0 / (2.0 * np.pi)
        axes[1].plot(x, spin_rpm, color=SECOND_COLOR)
        axes[1].set_ylabel(r"Spin rate $\omega_z$ [rpm]")
        axes[1].ticklabel_format(axis="y", useOffset=False)
        if has_damper:
            _samples(
                axes[2],
                x,
                tr["damper_displacement_m"].to_numpy(dtype=float),
                aliased,
                color=THIRD_COLOR,
            )
            axes[2].set_ylabel(r"Damper $\xi$ [m]")
        title = (
            f"{result.case_name}: nutation and spin rate of the body B\n"
            r"$\theta$ relative to the " + FRAME_R + r", $\omega_z$ to inertial space"
        )
        if has_euler:
            step = float(np.median(np.diff(time_s))) if time_s.size > 1 else 0.0
            add_footnote(
                figure,
                f"Precession and spin not drawn: the body turns up to {turn:,.0f}° between "
                f"output samples ({step:g} s apart), so they would be aliased"
                + ("; damper samples not joined." if has_damper else "."),
            )
    axes[-1].set_xlabel(xlabel)
    figure.suptitle(title, fontsize=11.0)
    reserve_top(figure, SUPTITLE_ROOM_PT)
    return save_figure(figure, path)


def plot_body_rates(result: Result, path: Path) -> Path:
    """Write ``body_rates.png``: transverse rates and spin rate of omega_BI_B.

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        An attitude result with ``omega_{x,y,z}_radps`` (omega_BI_B, body axes).
    path : pathlib.Path
        Destination PNG.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    tr = result.trajectory
    time_s = tr["time_s"].to_numpy(dtype=float)
    x, xlabel = time_axis(time_s)
    omega = tr[[f"omega_{a}_radps" for a in "xyz"]].to_numpy(dtype=float)
    aliased = largest_turn_per_sample_deg(time_s, omega) > MAX_TURN_PER_SAMPLE_DEG
    figure, (top, bottom) = new_figure(2, 1, figsize=(6.4, 5.2), sharex=True, margins=PANEL_MARGINS)
    if aliased:  # the components alias; their magnitude varies slowly
        top.plot(
            x,
            np.hypot(omega[:, 0], omega[:, 1]),
            color=TRAJECTORY_COLOR,
            label=r"$|\omega_\perp| = (\omega_x^2 + \omega_y^2)^{1/2}$",
        )
    else:
        every = max(1, x.size // 12)
        for k, (axis, color, style, marker) in enumerate(
            (("x", TRAJECTORY_COLOR, "-", "o"), ("y", SECOND_COLOR, "--", "s"))
        ):
            top.plot(
                x,
                omega[:, k],
                linestyle=style,
                marker=marker,
                markevery=every,
                markersize=4,
                markerfacecolor="none",
                color=color,
                label=rf"$\omega_{axis}$",
            )
    top.set_ylabel("Transverse rates [rad/s]")
    top.legend(loc="best", fontsize=8.0)
    bottom.plot(x, omega[:, 2], color=THIRD_COLOR, label=r"$\omega_z$")
    bottom.ticklabel_format(axis="y", useOffset=False)
    bottom.set_ylabel(r"Spin rate $\omega_z$ [rad/s]")
    bottom.legend(loc="best", fontsize=8.0)
    bottom.set_xlabel(xlabel)
    figure.suptitle(
        f"{result.case_name}: body rates " + r"$\omega_{BI}$" + " in body axes B", fontsize=11.0
    )
    if aliased:
        add_footnote(
            figure,
            "The transverse components turn faster than the output interval resolves: "
            "their magnitude is drawn instead.",
        )
    reserve_top(figure, 0.75 * SUPTITLE_ROOM_PT)
    return save_figure(figure, path)


def plot_pid_response(result: Result, path: Path) -> Path:
    """Write ``pid_response.png``: 2-1-3 angles and control torques of a PID run.

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        An attitude result with ``theta{1,2,3}_deg`` and ``control_{x,y,z}_Nm``.
    path : pathlib.Path
        Destination PNG.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    tr = result.trajectory
    x, xlabel = time_axis(tr["time_s"].to_numpy(dtype=float))
    figure, (top, bottom) = new_figure(2, 1, figsize=(6.4, 5.6), sharex=True, margins=PANEL_MARGINS)
    styles = ((TRAJECTORY_COLOR, "-"), (SECOND_COLOR, "--"), (THIRD_COLOR, ":"))
    for k, (color, style) in enumerate(styles, start=1):
        top.plot(x, tr[f"theta{k}_deg"], color=color, linestyle=style, label=rf"$\theta_{k}$")
    for axis, (color, style) in zip("xyz", styles, strict=True):
        bottom.plot(
            x, tr[f"control_{axis}_Nm"], color=color, linestyle=style, label=f"Torque {axis}"
        )
    top.set_ylabel("2-1-3 Euler angle [deg]")
    bottom.set_ylabel("Control torque [N m]")
    bottom.set_xlabel(xlabel)
    top.legend(loc="best", fontsize=8.0)
    bottom.legend(loc="best", fontsize=8.0)
    figure.suptitle(
        f"{result.case_name}: PID on the 2-1-3 Euler angles\nof the body B relative to the "
        f"{FRAME_R}",
        fontsize=11.0,
    )
    reserve_top(figure, SUPTITLE_ROOM_PT)
    return save_figure(figure, path)
