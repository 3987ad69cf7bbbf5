"""Attitude and CR3BP case keys are checked against their physical range; a rejection
names the key path, the value written and the file (issue 7, section 1)."""

from __future__ import annotations

from pathlib import Path

import pytest

from spaceflight.cli.main import main
from spaceflight.io.casefile import read_case, write_case
from spaceflight.io.errors import CaseError

# (shipped case, overrides, deleted keys, key path named, fragment of what is allowed)
BAD = [
    ("isee3-nominal-spin", {"initial.quaternion": [0.0, 0.0, 0.0, 1.0]}, (),
     "initial.quaternion", "euler_313 or as quaternion, not both"),
    ("isee3-nominal-spin", {"initial.omega_BI_B": ["0 rad/s", "0 rad/s", "1 rad/s"]}, (),
     "initial.omega_BI_B", "not both"),
    ("isee3-nominal-spin", {"simulation.step": "-0.01 s"}, (), "simulation.step",
     "greater than 0"),
    ("isee3-nominal-spin", {"simulation.step": "0 s"}, (), "simulation.step", "greater than 0"),
    ("isee3-nominal-spin", {"simulation.step": "inf s"}, (), "simulation.step",
     "not a quantity"),
    ("isee3-nominal-spin", {"simulation.tolerance": float("inf")}, (), "simulation.tolerance",
     "finite"),
    ("isee3-nominal-spin", {"simulation.duration": "-5 s"}, (), "simulation.duration",
     "greater than 0"),
    ("isee3-nominal-spin", {"simulation.duration": "0.01 s"}, (), "simulation.output_interval",
     "must not exceed duration"),
    ("isee3-nominal-spin", {"simulation.step": "1e6 s"}, (), "simulation.step",
     "must not exceed output_interval"),
    ("isee3-nominal-spin", {"simulation.step": "0.03 s"}, (), "simulation.step",
     "whole number of steps"),
    ("isee3-nominal-spin", {"simulation.duration": "60.01 s"}, (), "simulation.duration",
     "whole number of output intervals"),
    ("isee3-nominal-spin", {"simulation.tolerance": 10.0}, (), "simulation.tolerance",
     "less than 0.001"),
    ("isee3-nominal-spin", {"simulation.tolerance": float("nan")}, (), "simulation.tolerance",
     "finite"),
    ("isee3-pid", {"control.kd": "-1 N*m*s/rad"}, (), "control.kd", "greater than or equal"),
    ("isee3-damper", {"damper.mass": "0 kg"}, (), "damper.mass", "greater than 0"),
    ("isee3-spin-sweep", {"sweep.spin_rates": {"values": [], "unit": "rpm"}}, (),
     "sweep.spin_rates", "at least one value"),
    ("isee3-spin-sweep", {"sweep.spin_rates": {"values": [1.0, -2.0], "unit": "rpm"}}, (),
     "sweep.spin_rates[1]", ">= 0"),
    ("isee3-spin-sweep", {"sweep.threshold_angle": "0 deg"}, (), "sweep.threshold_angle",
     "greater than 0"),
    ("isee3-l1-linear", {"propagation.duration": "-1 day"}, (), "propagation.duration",
     "greater than 0"),
    ("isee3-l1-linear", {"propagation.output_step": "1000 day"}, (), "propagation.output_step",
     "must not exceed duration"),
    ("isee3-l1-linear", {"propagation.relative_tolerance": 10.0}, (),
     "propagation.relative_tolerance", "less than 0.001"),
    ("isee3-halo", {"halo.tolerance": 0.0}, (), "halo.tolerance", "greater than 0"),
    ("isee3-halo", {"halo.max_abs_z": "-120000 km"}, (), "halo.max_abs_z", "greater than 0"),
    ("isee3-stability-nonspinning", {"chart.x.start": -1.5}, (), "chart.x.start", "(-1, 1)"),
    ("isee3-stability-nonspinning", {"chart.y.stop": -1.0}, (), "chart.y.stop", "must exceed"),
    ("isee3-stability-spinning", {"chart.x.stop": 2.5}, (), "chart.x.stop", "(0, 2]"),
]


@pytest.mark.parametrize(("name", "overrides", "deleted", "key_path", "fragment"), BAD,
                         ids=[f"{b[3]}#{i}" for i, b in enumerate(BAD)])
def test_out_of_range_key_is_rejected_with_its_key_path(
    name: str, overrides: dict, deleted: tuple, key_path: str, fragment: str, tmp_path: Path
) -> None:
    raw = read_case(name).raw
    path = write_case(tmp_path / f"{name}.toml", raw, overrides)
    with pytest.raises(CaseError) as info:
        read_case(path)
    paths = [issue.key_path for issue in info.value.issues]
    assert key_path in paths, str(info.value)
    issue = info.value.issues[paths.index(key_path)]
    assert fragment in issue.expected, str(info.value)
    assert str(path) in str(info.value)


def test_cli_exit_2_names_key_and_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write_case(
        tmp_path / "bad.toml", read_case("isee3-l1-linear").raw, {"propagation.duration": "0 s"}
    )
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f"case file '{path}': propagation.duration = '0 s'" in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "name",
    ["isee3-nominal-spin", "isee3-pid", "isee3-damper", "isee3-spin-sweep", "isee3-l1-linear",
     "isee3-halo", "isee3-stability-nonspinning", "isee3-stability-spinning",
     "isee3-damper-orientation", "isee3-nutation-nonspinning", "isee3-nutation-spinning"],
)
def test_shipped_cases_are_within_range(name: str) -> None:
    assert read_case(name).model.name
