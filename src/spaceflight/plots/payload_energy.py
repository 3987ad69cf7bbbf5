"""Figs. 1-2 of seed 003: payload and mass fraction against the orbit's characteristic
energy, with the dry-mass limits; the SSTO against the SSTO with its upper stage.

The tables come from :func:`spaceflight.analysis.payload_energy.payload_energy_table`
(SI); energies are shown in km^2/s^2 and masses in kg here only.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from spaceflight.analysis.payload_energy import EnergySeries
from spaceflight.plots.style import figure_style, new_figure, save_figure

__all__ = ["plot_payload_energy", "plot_upper_stage_energy"]

_COLORS = ("#1f4e99", "#c0392b", "#27ae60", "#8e44ad", "#d35400")
_MARKERS = ("o", "s", "^", "D", "v")
_C3_LABEL = "characteristic energy $C_3$ [km$^2$/s$^2$]"


def _legend_below(axes) -> None:  # noqa: ANN001 - matplotlib Axes
    """The legend of ``axes`` under the figure's panels (the curves fill the panels)."""
    handles, labels = axes.get_legend_handles_labels()
    axes.figure.legend(handles, labels, loc="outside lower center", ncol=3, fontsize="small")


def _finish(figure, panels, right_tag: str, title: str, path: Path) -> Path:  # noqa: ANN001
    """C3 axes, panel tags, the legend under the panels, the title; the figure saved."""
    for ax, tag in zip(panels, ("(a)", right_tag), strict=True):
        ax.set_xlabel(_C3_LABEL)
        ax.set_title(tag, loc="left")
    _legend_below(panels[0])
    figure.suptitle(title)
    return save_figure(figure, Path(path))


def _curve(ax, series: EnergySeries, column: str, k: int, label: str) -> None:  # noqa: ANN001
    """``series``' ``column`` against C3 [km^2/s^2] on ``ax``, in the k-th colour/marker."""
    x = series.table["c3_m2_s2"].to_numpy() * 1e-6
    ax.plot(x, series.table[column], color=_COLORS[k % 5], marker=_MARKERS[k % 5], label=label)


def _panels():  # noqa: ANN202 - matplotlib Figure and two Axes
    """The two side-by-side panels of Figs. 1-2."""
    figure, (left, right) = new_figure(1, 2, figsize=(11.0, 5.0), margins=None)
    return figure, left, right


def plot_payload_energy(series: Sequence[EnergySeries], path: Path) -> Path:
    """Seed Fig. 1: (a) residual payload and (b) mass fraction against C3, the dry-mass
    limits dashed (payload 0 and each vehicle's dry fraction).

    Parameters
    ----------
    series : sequence of EnergySeries
        Sized vehicles (tables with ``payload_kg``, ``mass_fraction``, ``dry_fraction``).
    path : pathlib.Path
        PNG file to write.

    Returns
    -------
    pathlib.Path
    """
    with figure_style():
        figure, left, right = _panels()
        for k, s in enumerate(series):
            _curve(left, s, "payload_kg", k, s.label)
            _curve(right, s, "mass_fraction", k, s.label)
            if len(s.table):
                dry = float(s.table["dry_fraction"].iloc[0])
                right.axhline(dry, color=_COLORS[k % 5], ls="--", lw=1.0)
        left.axhline(0.0, color="0.3", ls="--", lw=1.0, label="dry-mass limit")
        left.set_ylabel("payload (final minus dry mass) [kg]")
        right.set_ylabel("final mass fraction $m_f/m_0$ [-] (dashed: dry fraction)")
        return _finish(
            figure, (left, right), "(b)",
            "SSTO payload against the target orbit's energy (seed 003 Fig. 1)", path,
        )  # fmt: skip


def plot_upper_stage_energy(
    ssto: Sequence[EnergySeries], staged: Sequence[EnergySeries], path: Path
) -> Path:
    """Seed Fig. 2: (a) final mass in orbit against C3, the SSTO alone (payload above its
    dry mass) and with the upper stage (the stage's final mass); (b) the upper stage's
    points magnified.

    Parameters
    ----------
    ssto : sequence of EnergySeries
        SSTO sweeps (``payload_kg``).
    staged : sequence of EnergySeries
        Upper-stage sweeps (``final_mass_kg``).
    path : pathlib.Path
        PNG file to write.

    Returns
    -------
    pathlib.Path
    """
    with figure_style():
        figure, left, right = _panels()
        for k, s in enumerate(ssto):
            _curve(left, s, "payload_kg", k, f"{s.label} (payload)")
        for j, s in enumerate(staged, start=len(ssto)):
            for ax in (left, right):
                _curve(ax, s, "final_mass_kg", j, s.label)
        left.axhline(0.0, color="0.3", ls="--", lw=1.0, label="dry-mass limit")
        left.set_ylabel("mass delivered [kg]")
        right.set_ylabel("upper stage final mass [kg]")
        return _finish(
            figure, (left, right), "(b) upper stage",
            "SSTO and SSTO with upper stage (seed 003 Fig. 2)", path,
        )  # fmt: skip
