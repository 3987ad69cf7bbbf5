"""The ``spaceflight`` command: version, case list, input errors, run and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from test_api import toy_kind  # noqa: F401  (fixture registering a toy kind and runner)

import spaceflight
from spaceflight.cli.main import main
from spaceflight.io.casefile import shipped_case_names


def _cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "spaceflight.cli.main", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
    )


def test_version() -> None:
    done = _cli("--version")
    assert done.returncode == 0
    assert done.stdout.strip() == f"spaceflight {spaceflight.__version__}"


def test_cli_import_does_not_load_the_numeric_stack() -> None:
    code = (
        "import sys, spaceflight.cli.main; "
        "print([m for m in ('numpy', 'pandas', 'casadi', 'matplotlib', 'pint', 'pydantic')"
        " if m in sys.modules])"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.stdout.strip() == "[]"


def test_cases_lists_every_shipped_case() -> None:
    done = _cli("cases")
    assert done.returncode == 0
    for name in shipped_case_names():
        assert name in done.stdout


def test_bad_case_file_exits_2_without_traceback(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text('kind = "point-mass"\nname = "bad"\nno_such_key = 1\n', encoding="utf-8")
    done = _cli("run", str(path))
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert "no_such_key" in done.stderr and "unknown key" in done.stderr
    assert str(path) in done.stderr


def test_unknown_kind_exits_2_without_traceback(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text('kind = "rocket"\nname = "bad"\n', encoding="utf-8")
    done = _cli("run", str(path))
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert "kind = 'rocket': unknown kind; allowed kinds: 'point-mass'" in done.stderr


def test_unknown_case_name_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "no-such-case"]) == 2
    assert "not a shipped case" in capsys.readouterr().err


@pytest.mark.usefixtures("toy_kind")
def test_run_writes_outputs_and_prints_summary(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = tmp_path / "toy.toml"
    case.write_text('kind = "toy"\nname = "toy"\naltitude = "2 km"\n', encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out), "--no-plots"]) == 0
    printed = capsys.readouterr().out
    assert "impact" in printed and "altitude_m" in printed
    assert (out / "trajectory.csv").is_file()
    assert json.loads((out / "summary.json").read_text())["case"] == "toy"


@pytest.mark.usefixtures("toy_kind")
def test_physics_failure_exits_1_and_still_writes(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    import dataclasses

    import test_api

    working = test_api.run_toy

    def failing(case, progress=None):
        result = working(case)
        return dataclasses.replace(result, failure="t = 4.000 s: the state became NaN/inf")

    monkeypatch.setattr(test_api, "run_toy", failing)
    case = tmp_path / "toy.toml"
    case.write_text('kind = "toy"\nname = "toy"\naltitude = "2 km"\n', encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out), "--no-plots"]) == 1
    assert "physics failure: t = 4.000 s" in capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text())["failure"].startswith("t = 4.000 s")


def test_no_command_prints_help_and_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    assert "usage: spaceflight" in capsys.readouterr().err


@pytest.mark.usefixtures("toy_kind")
def test_target_prints_miss_and_writes_the_targeted_case(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    import types

    import test_api

    def target_case(case, raw):
        targeted = {**raw, "altitude": "3 km"}
        return types.SimpleNamespace(
            converged=True,
            parameters={"bank_end": 1.3700834628155487, "aoa_scale": 1.02},
            miss={"final_altitude_m": 0.4},
            margins={"heat_flux_W_m2": 1.5e4},
            result=test_api.run_toy(case),
            targeted_raw=targeted,
        )

    fake = types.ModuleType("spaceflight.optimize.targeting")
    fake.target_case = target_case
    monkeypatch.setitem(sys.modules, "spaceflight.optimize.targeting", fake)
    case = tmp_path / "toy.toml"
    case.write_text('kind = "toy"\nname = "toy"\naltitude = "2 km"\n', encoding="utf-8")
    written = tmp_path / "targeted.toml"
    status = main(
        [
            "target",
            str(case),
            "--out",
            str(tmp_path / "out"),
            "--no-plots",
            "--write-case",
            str(written),
        ]
    )
    assert status == 0
    printed = capsys.readouterr().out
    assert "converged" in printed and "final_altitude_m" in printed and "heat_flux_W_m2" in printed
    assert "78.5 deg" in printed and "1.02" in printed
    assert spaceflight.load_case(written).altitude == 3000.0
    assert (tmp_path / "out" / "summary.json").is_file()


def test_console_script_is_installed() -> None:
    script = Path(sys.executable).with_name("spaceflight")
    if not script.exists():
        pytest.skip(f"console script not installed next to {sys.executable}")
    done = subprocess.run([str(script), "--version"], capture_output=True, text=True)
    assert done.returncode == 0 and "spaceflight" in done.stdout


def test_target_parameters_are_printed_with_the_units_of_their_keys() -> None:
    from spaceflight.cli.commands import _parameter_rows

    case = spaceflight.load_case("hermes-aoa-bank")
    rows = dict(
        _parameter_rows(
            case,
            {
                "guidance.bank.end_value": 1.3700834628155487,
                "guidance.angle_of_attack.angle_of_attack[2]": 0.5,
                "guidance.angle_of_attack.scale": 1.02,
                "guidance.bank.start_time": 12.0,
            },
        )
    )
    assert rows["guidance.bank.end_value"] == "78.5 deg"
    assert rows["guidance.angle_of_attack.angle_of_attack[2]"] == "28.6479 deg"
    assert rows["guidance.angle_of_attack.scale"] == "1.02"
    assert rows["guidance.bank.start_time"] == "12 s"
