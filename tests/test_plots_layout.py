"""Every shipped case's figures: no clipped title or label, no label over another.

Each figure is checked when it is saved, from matplotlib's own layout (text window
extents after ``figure.canvas.draw()``, :func:`spaceflight.plots.layout_check
.layout_problems`). The slow cases run reduced here (shorter durations, fewer sweep
points: the same figures with fewer samples); the full-size damper run, whose figures
hold the most samples, is marked slow.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.figure import Figure

import spaceflight
from spaceflight.io.casefile import list_cases
from spaceflight.plots import plot_result
from spaceflight.plots.layout_check import layout_problems

Reducer = Callable[[Any], Any]


def _update(model: Any, section: str, **values: Any) -> Any:
    """A copy of a case model with keys of one section replaced (SI values)."""
    part = getattr(model, section).model_copy(update=values)
    return model.model_copy(update={section: part})


def _shorter(duration_s: float) -> Reducer:
    return lambda case: _update(case, "simulation", duration=duration_s)


def _sweep(**values: Any) -> Reducer:
    def reduce(case: Any) -> Any:  # in this process: no worker start-up
        swept = _update(case, "sweep", workers=1, **values)
        return _update(swept, "simulation", duration=2000.0)

    return reduce


def _collocated(case: Any, segments: int) -> Any:
    """An ``optimize`` case with every phase by Hermite-Simpson on ``segments``."""
    from spaceflight.mission.optimize_case import HermiteSimpsonSpec

    spec = HermiteSimpsonSpec(method="hermite-simpson", segments=segments)
    phases = [p.model_copy(update={"transcription": spec}) for p in case.optimize.phases]
    return case.model_copy(update={"optimize": case.optimize.model_copy(update={"phases": phases})})


#: Reduced versions of the cases that take more than a few seconds at full size.
REDUCED: dict[str, Reducer] = {
    "isee3-damper": _shorter(20_000.0),  # hours axis, aliased samples: same figure kinds
    "isee3-pid": lambda case: _update(
        _update(case, "sweep", kd_values=[400.0, 2000.0], ki_values=[0.5, 8.0], workers=1),
        "simulation",
        duration=600.0,
        step=0.25,  # the PID closed loop's periods are tens of seconds
    ),
    "isee3-spin-sweep": _sweep(spin_rates=[0.0, 1.0e-4, 0.1, 2.0943951023931953]),
    "isee3-damper-orientation": _sweep(damper_angles=[0.0, 0.7853981633974483, 1.5707963267948966]),
    "ssto-sizing": lambda case: _collocated(case, 20),  # the same figures, 10 s not 150 s
    "ssto-sso-sizing": lambda case: _collocated(case, 20),
    "ssto-payload-sweep": lambda case: _collocated(case, 20),
    "ssto-sso-payload-sweep": lambda case: _collocated(case, 20),
    "ssto-sso-vehicle-payload-sweep": lambda case: _collocated(case, 20),
    "ssto-upper-stage": lambda case: _collocated(case, 10),
}
SHIPPED = [name for name, _ in list_cases()]


@pytest.fixture
def checked_figures(monkeypatch: pytest.MonkeyPatch) -> Iterator[dict[str, list[str]]]:
    """Check every figure as it is saved: file name -> layout problems."""
    found: dict[str, list[str]] = {}
    original = Figure.savefig

    def savefig(self: Figure, fname: Any, *args: Any, **kwargs: Any) -> Any:
        found[Path(fname).name] = layout_problems(self)
        return original(self, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    monkeypatch.setenv("SPACEFLIGHT_SERIAL_PLOTS", "1")  # every figure in this process
    yield found


def _render(name: str, out: Path, full: bool = False) -> list[Path]:
    case = spaceflight.load_case(name)
    if not full and name in REDUCED:
        case = REDUCED[name](case)
    return plot_result(spaceflight.run(case), out)


def test_every_shipped_case_is_rendered_here() -> None:
    assert set(REDUCED) <= set(SHIPPED)
    assert len(SHIPPED) >= 14


@pytest.mark.parametrize("name", SHIPPED)
def test_figures_of_shipped_case_have_a_clean_layout(
    name: str, tmp_path: Path, checked_figures: dict[str, list[str]]
) -> None:
    written = _render(name, tmp_path)
    assert written, f"{name} wrote no figure"
    assert {p.name for p in written} == set(checked_figures)
    problems = {f: p for f, p in checked_figures.items() if p}
    assert not problems, problems


@pytest.mark.slow
@pytest.mark.parametrize("name", ["isee3-damper"])  # 250,000 s: the aliased-sample figure
def test_full_size_figures_have_a_clean_layout(
    name: str, tmp_path: Path, checked_figures: dict[str, list[str]]
) -> None:
    _render(name, tmp_path, full=True)
    problems = {f: p for f, p in checked_figures.items() if p}
    assert not problems, problems


def test_dispersion_figures_are_clean_and_draw_the_case_limits(
    tmp_path: Path, checked_figures: dict[str, list[str]], monkeypatch: pytest.MonkeyPatch
) -> None:
    from spaceflight.analysis.dispersion import monte_carlo
    from spaceflight.plots.dispersion import plot_dispersion

    case = spaceflight.load_case("hermes-aoa-bank")
    runs = monte_carlo(case, runs=6).runs
    vertical_lines: list[list[float]] = []
    check = Figure.savefig

    def record(self: Figure, fname: Any, *args: Any, **kwargs: Any) -> Any:
        vertical_lines[:] = [
            [float(line.get_xdata()[0]) for line in axes.lines if np.ptp(line.get_xdata()) == 0]
            for axes in self.axes
        ]
        return check(self, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", record)
    written = plot_dispersion(runs, case.name, tmp_path, constraints=case.constraints)
    assert [p.name for p in written] == ["dispersion_endpoints.png", "dispersion_peaks.png"]
    assert not {f: p for f, p in checked_figures.items() if p}
    # the peaks figure (saved last): heat flux and dynamic pressure limits, in kW/m^2, kPa
    assert 440.0 in vertical_lines[1]
    assert 14.4 in vertical_lines[2]


def test_pid_response_figure_has_a_clean_layout(
    tmp_path: Path, checked_figures: dict[str, list[str]]
) -> None:
    """No shipped case is a single PID run; a made-up decay stands in (plotting data)."""
    import pandas as pd

    from spaceflight.simulate.result import Result

    time_s = np.linspace(0.0, 1500.0, 301)
    decay = np.exp(-time_s / 300.0)
    columns: dict[str, Any] = {"time_s": time_s, "nutation_angle_deg": decay}
    for k, axis in enumerate("xyz", start=1):
        columns[f"theta{k}_deg"] = k * decay * np.cos(time_s / 40.0)
        columns[f"control_{axis}_Nm"] = -0.1 * k * decay
        columns[f"omega_{axis}_radps"] = 1e-4 * decay
    result = Result("pid-made-up", "attitude", pd.DataFrame(columns), {"events": []})
    written = plot_result(result, tmp_path)
    assert [p.name for p in written] == ["pid_response.png"]
    assert checked_figures == {"pid_response.png": []}


def test_the_check_finds_the_faults_it_is_meant_to_find() -> None:
    """A figure made bad on purpose: clipped peak label, two labels on top of each other,
    a label in a white box over the data, a title wider than the figure."""
    from spaceflight.plots.style import new_figure

    figure, axes = new_figure()
    axes.plot([0.0, 10.0], [0.0, 1.0])
    axes.set_xlim(0.0, 10.0)
    axes.annotate("max 51.13 kPa at 472 s", (9.9, 0.9), xytext=(6, -12), textcoords="offset points")
    axes.text(5.0, 0.5, "target_reached", bbox={"facecolor": "white"})
    axes.text(5.0, 0.5, "target_mach_reached")
    axes.set_title("a title much too long for a figure of this width " * 2)
    problems = " / ".join(layout_problems(figure))
    assert "annotation 'max 51.13 kPa at 472 s' is clipped" in problems
    assert "reaches" in problems  # ... and leaves its axes
    assert "'target_reached' overlaps text 'target_mach_reached'" in problems
    assert "opaque box" in problems
    assert "title 'a title much too long" in problems
