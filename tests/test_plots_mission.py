"""Multi-phase figures: phases coloured and named, spawned bodies drawn and labelled.

The shipped two-stage case is rendered through the public dispatch and every saved
figure's line labels, texts and layout are recorded as it is saved; single-phase runs
must keep their figures free of phase and body legends.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

import spaceflight
from spaceflight.plots import plot_result
from spaceflight.plots.layout_check import layout_problems
from spaceflight.plots.mission import (
    BODY_LINESTYLE,
    PHASE_COLORS,
    mission_bodies,
    phase_pieces,
    time_extent,
)
from spaceflight.plots.style import TRAJECTORY_COLOR
from spaceflight.simulate.result import Result

TWO_STAGE = "two-stage-sounding-rocket"
#: Figures that draw every spawned body.
BODY_FIGURES = {
    "altitude.png",
    "mach.png",
    "drag.png",
    "heat_flux.png",
    "dynamic_pressure.png",
    "aoa_bank.png",
    "groundtrack.png",
    "view3d.png",
    "satellite.png",
}


def _record(figure: Figure) -> dict[str, Any]:
    lines = [line for axes in figure.axes for line in axes.get_lines()]
    legends = [axes.get_legend() for axes in figure.axes if axes.get_legend() is not None]
    return {
        "labels": [str(line.get_label()) for line in lines],
        "styles": {str(line.get_label()): line.get_linestyle() for line in lines},
        "legend": [text.get_text() for legend in legends for text in legend.get_texts()],
        "texts": [text.get_text() for axes in figure.axes for text in axes.texts],
        "problems": layout_problems(figure),
    }


@pytest.fixture
def saved(monkeypatch: pytest.MonkeyPatch) -> Iterator[dict[str, dict[str, Any]]]:
    """File name -> what the figure held when it was saved."""
    found: dict[str, dict[str, Any]] = {}
    original = Figure.savefig

    def savefig(self: Figure, fname: Any, *args: Any, **kwargs: Any) -> Any:
        found[Path(fname).name] = _record(self)
        return original(self, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    monkeypatch.setenv("SPACEFLIGHT_SERIAL_PLOTS", "1")  # every figure in this process
    yield found


def test_two_stage_figures_draw_a_line_per_body_and_per_phase(
    tmp_path: Path, saved: dict[str, dict[str, Any]]
) -> None:
    result = spaceflight.run(spaceflight.load_case(TWO_STAGE))
    bodies = [row["name"] for row in result.summary["bodies"]]
    assert bodies == ["stage-1"]
    phases = [row["name"] for row in result.summary["phases"]]
    plot_result(result, tmp_path)
    for name in BODY_FIGURES:
        figure = saved[name]
        assert not figure["problems"], (name, figure["problems"])
        for body in bodies:
            assert f"{body} (separated)" in figure["labels"], name
            assert f"{body} (separated)" in figure["legend"], name
            assert figure["styles"][f"{body} (separated)"] == BODY_LINESTYLE, name
        for phase in phases:
            assert f"{phase} phase" in figure["legend"], name
    # lift is zero for every body: drawn all the same, one line per body
    assert "stage-1 (separated)" in saved["lift.png"]["labels"]
    # the spent stage's impact point on the map, with its downrange distance
    row = result.summary["bodies"][0]
    expected = f"stage-1 impact, {row['impact_downrange_km']:.1f} km"
    assert expected in saved["groundtrack.png"]["texts"]
    assert expected.startswith("stage-1 impact, 27.")


def test_single_phase_figures_have_no_phase_or_body_legend(
    tmp_path: Path, saved: dict[str, dict[str, Any]]
) -> None:
    plot_result(spaceflight.run(spaceflight.load_case("hermes-vega-suborbital")), tmp_path)
    for name, figure in saved.items():
        assert not any(e.endswith(" phase") for e in figure["legend"]), name
        assert not any(e.endswith("(separated)") for e in figure["legend"]), name
    assert saved["altitude.png"]["legend"] == []  # no limit, no phases: no legend


def _made_up(rows: int = 200) -> Result:
    """Two phases (one met twice) and a body whose track crosses the antimeridian
    (plotting test data, not physics)."""
    time_s = np.linspace(0.0, 600.0, rows)
    phase = np.where(time_s < 100.0, "boost", np.where(time_s < 400.0, "coast", "boost"))
    main = pd.DataFrame(
        {
            "time_s": time_s,
            "altitude_m": 1e5 * np.sin(np.pi * time_s / 600.0),
            "latitude_deg": 10.0 + 0.01 * time_s,
            "longitude_deg": 175.0 + 0.02 * time_s,
            "mach": 5.0 + 0.0 * time_s,
            "phase": phase,
        }
    )
    body_time = np.linspace(100.0, 700.0, 80)  # outlives the main body
    body = pd.DataFrame(
        {
            "time_s": body_time,
            "altitude_m": 4e4 * np.sin(np.pi * (body_time - 100.0) / 600.0),
            "latitude_deg": 11.0 + 0.005 * body_time,
            "longitude_deg": 177.0 + 0.01 * body_time,
            "mach": 3.0 + 0.0 * body_time,
            "phase": "falling",
        }
    )
    summary = {
        "case": "made-up",
        "events": [{"name": "separation", "time_s": 100.0}],
        "bodies": [
            {"name": "booster", "spawn_time_s": 100.0, "end_event": "impact"},
        ],
    }
    return Result("made-up", "point-mass", main, summary, extras={"bodies": {"booster": body}})


def test_phase_pieces_join_and_colour_each_phase_once() -> None:
    pieces = phase_pieces(_made_up().trajectory)
    assert [p.label for p in pieces] == ["boost phase", "coast phase", None]
    assert pieces[0].color == pieces[2].color == PHASE_COLORS[0] != pieces[1].color
    for before, after in zip(pieces, pieces[1:], strict=False):
        assert before.rows[-1] == after.rows[0]  # no gap between phases
    assert pieces[-1].rows[-1] == 199


def test_one_phase_is_one_piece_in_the_trajectory_colour() -> None:
    frame = pd.DataFrame({"time_s": [0.0, 1.0, 2.0], "phase": ["flight"] * 3})
    (piece,) = phase_pieces(frame, "Ground track")
    assert piece.label == "Ground track" and piece.color == TRAJECTORY_COLOR
    assert list(piece.rows) == [0, 1, 2]
    assert len(phase_pieces(frame.drop(columns="phase"))) == 1


def test_bodies_without_downrange_are_labelled_by_their_end_event(tmp_path: Path) -> None:
    result = _made_up()
    (body,) = mission_bodies(result)
    assert body.label == "booster (separated)"
    assert body.end_label == "booster impact"
    np.testing.assert_allclose(time_extent(result.trajectory, [body]), [0.0, 700.0])


def test_made_up_mission_figures_are_clean(
    tmp_path: Path, saved: dict[str, dict[str, Any]]
) -> None:
    written = plot_result(_made_up(), tmp_path)
    assert {p.name for p in written} == {
        "altitude.png",
        "mach.png",
        "groundtrack.png",
        "view3d.png",
        "satellite.png",
    }
    for name, figure in saved.items():
        assert not figure["problems"], (name, figure["problems"])
        assert "booster (separated)" in figure["labels"], name
    assert "booster impact" in saved["groundtrack.png"]["texts"]
