"""The Python API: dispatch of ``run`` by case kind, progress, outputs, shipped cases.

A toy case kind and runner are registered in the kind registry with monkeypatch so that
these tests check the API's own behaviour without running any physics.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Literal

import pandas as pd
import pytest

import spaceflight
from spaceflight import api
from spaceflight.io.casefile import shipped_case_names
from spaceflight.io.errors import CaseError
from spaceflight.mission.quantity import CaseModel, Length
from spaceflight.runners import registry
from spaceflight.simulate.result import Event, Result, make_summary


class ToyCase(CaseModel):
    kind: Literal["toy"]
    name: str
    description: str = ""
    altitude: Length


def run_toy(case: ToyCase, progress=None) -> Result:
    """Toy runner: a two-sample straight descent from ``case.altitude``."""
    trajectory = pd.DataFrame({"time_s": [0.0, 10.0], "altitude_m": [case.altitude, 0.0]})
    if progress is not None:
        progress(5.0, 10.0)
        progress(10.0, 10.0)
    summary = make_summary(case.name, trajectory, [Event("impact", 10.0)])
    return Result(case_name=case.name, kind=case.kind, trajectory=trajectory, summary=summary)


def _toy_runner():
    return run_toy  # looked up when called, so tests may monkeypatch run_toy


TOY = registry.CaseKind(
    "toy", "test-only kind", lambda: ToyCase, _toy_runner, None, commands=("run", "target")
)


@pytest.fixture
def toy_kind(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(registry.KINDS, "toy", TOY)


def _toy_file(tmp_path: Path) -> Path:
    path = tmp_path / "toy.toml"
    path.write_text('kind = "toy"\nname = "toy"\naltitude = "2 km"\n', encoding="utf-8")
    return path


def test_top_level_api_is_lazy_and_complete(toy_kind: None, tmp_path: Path) -> None:
    case = spaceflight.load_case(_toy_file(tmp_path))
    assert case.altitude == 2000.0
    result = spaceflight.run(case)
    assert result.ok
    assert list(result.trajectory["altitude_m"]) == [2000.0, 0.0]
    assert result.summary["events"] == [{"name": "impact", "time_s": 10.0}]


def test_progress_callback_is_passed_to_runners_that_accept_it(
    toy_kind: None, tmp_path: Path
) -> None:
    reports: list[tuple[float, float]] = []
    api.run(api.load_case(_toy_file(tmp_path)), progress=lambda d, t=None: reports.append((d, t)))
    assert reports == [(5.0, 10.0), (10.0, 10.0)]


def test_run_accepts_a_loaded_case(toy_kind: None, tmp_path: Path) -> None:
    loaded = api.read_case(_toy_file(tmp_path))
    assert api.run(loaded).case_name == "toy"


def test_unknown_kind_has_no_runner() -> None:
    class Stray(CaseModel):
        kind: str = "stray"

    with pytest.raises(CaseError, match="'stray': case kind has no runner; allowed kinds: point-m"):
        api.run(Stray())


def test_run_accepts_a_name_or_a_path(toy_kind: None, tmp_path: Path) -> None:
    assert api.run(_toy_file(tmp_path)).case_name == "toy"
    assert spaceflight.run(str(_toy_file(tmp_path))).case_name == "toy"
    result = spaceflight.run("isee3-stability-spinning")
    assert result.summary["case"] == "isee3-stability-spinning"


def test_write_outputs_without_plots(toy_kind: None, tmp_path: Path) -> None:
    result = api.run(api.load_case(_toy_file(tmp_path)))
    outputs = api.write_outputs(result, tmp_path / "out", plots=False)
    assert outputs.plots == ()
    assert outputs.files["trajectory"] == tmp_path / "out" / "trajectory.csv"
    summary = json.loads(outputs.files["summary"].read_text())
    assert summary["case"] == "toy"
    assert summary["max"]["altitude_m"] == 2000.0


@pytest.mark.parametrize("name", shipped_case_names())
def test_every_shipped_case_validates(name: str) -> None:
    case = api.load_case(name)
    assert case.kind in registry.KINDS
    assert isinstance(case.name, str) and case.name


@pytest.mark.parametrize("kind", registry.kind_names())
def test_every_kind_schema_runner_and_plotter_exist(kind: str) -> None:
    """The one kind table names classes and functions that exist."""
    entry = registry.KINDS[kind]
    model = entry.schema()
    assert isinstance(model, type) and "kind" in model.model_fields
    assert model.model_fields["kind"].default == kind
    assert callable(entry.runner())
    assert entry.plotter() is None or callable(entry.plotter())
    assert set(entry.commands) <= set(registry.COMMANDS) and "run" in entry.commands


def test_every_shipped_kind_is_shipped_once_at_least() -> None:
    shipped = {api.load_case(name).kind for name in shipped_case_names()}
    assert shipped == set(registry.kind_names())


def test_import_spaceflight_loads_no_numeric_stack() -> None:
    import subprocess
    import sys

    code = (
        "import sys, spaceflight; spaceflight.CaseError; "
        "import spaceflight.runners; "
        "print([m for m in ('numpy', 'pandas', 'casadi', 'matplotlib', 'pint', 'pydantic')"
        " if m in sys.modules])"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.stdout.strip() == "[]", done.stderr


def test_public_api_names() -> None:
    for name in spaceflight.__all__:
        assert getattr(spaceflight, name) is not None
    assert spaceflight.write_outputs is api.write_outputs
    assert issubclass(spaceflight.CaseError, spaceflight.SpaceflightError)
    assert issubclass(spaceflight.OutputError, OSError)
    assert issubclass(spaceflight.OptionError, ValueError)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        spaceflight.nope  # noqa: B018


@pytest.mark.parametrize("name", shipped_case_names())
def test_every_shipped_case_survives_a_write_and_read(name: str, tmp_path: Path) -> None:
    """Writing a shipped case back (the targeting output path) loses nothing."""
    from spaceflight.io.casefile import write_case

    loaded = api.read_case(name)
    path = write_case(tmp_path / f"{name}.toml", loaded.raw, data_dir=loaded.folder)
    again = api.read_case(path)
    assert _normalised(again.model.model_dump()) == _normalised(loaded.model.model_dump())
    if not loaded.folder.joinpath(name).is_dir():  # no data files beside the case
        assert again.raw == loaded.raw


def _normalised(value):
    """Data-file paths resolved, so that the same file compares equal."""
    if isinstance(value, dict):
        return {k: _normalised(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_normalised(v) for v in value]
    if isinstance(value, str) and Path(value).is_absolute():
        return str(Path(value).resolve())
    return value


def test_no_import_by_string_in_the_package() -> None:
    """Kinds are imported by plain statements that import-linter sees (no importlib)."""
    package = Path(spaceflight.__file__).parent
    offenders = [
        str(path.relative_to(package))
        for path in package.rglob("*.py")
        if "import_module(" in path.read_text() or "__import__(" in path.read_text()
    ]
    assert offenders == []
