"""Result files: trajectory.csv round trip, strict-JSON summary.json, failed runs."""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from spaceflight.io.errors import OutputError
from spaceflight.io.results import (
    json_safe,
    read_summary,
    read_trajectory,
    write_result,
)
from spaceflight.simulate.result import ConstraintReport, Event, Result, make_summary


def _strict_json(text: str) -> object:
    """Parse JSON refusing the NaN/Infinity extensions that RFC 8259 does not allow."""

    def refuse(constant: str) -> None:
        raise AssertionError(f"non-standard JSON constant {constant} in summary.json")

    return json.loads(text, parse_constant=refuse)


def _result(failure: str | None = None) -> Result:
    """A small made-up point-mass result (test data for file writing, not physics)."""
    time_s = np.linspace(0.0, 100.0, 11)
    trajectory = pd.DataFrame(
        {
            "time_s": time_s,
            "altitude_m": 120e3 - 1e3 * time_s,
            "mach": 25.0 - 0.2 * time_s,
            "heat_flux_W_m2": np.full(time_s.size, np.nan),  # a quantity never computed
        }
    )
    summary = make_summary(
        "synthetic",
        trajectory,
        events=[Event("target_reached", 100.0)],
        constraints=[ConstraintReport("heat_flux", 440e3, 3.0e5, 50.0)],
        extra={"peak_np": np.float64(2.5), "flags": np.array([True, False]), "bad": math.nan},
        failure=None,
    )
    return Result("synthetic", "point-mass", trajectory, summary, failure=failure)


def test_write_result_writes_both_files_and_returns_their_paths(tmp_path: Path) -> None:
    out_dir = tmp_path / "runs" / "a"  # parents created
    paths = write_result(_result(), out_dir)
    assert paths == {"trajectory": out_dir / "trajectory.csv", "summary": out_dir / "summary.json"}
    assert all(p.is_file() and p.stat().st_size > 0 for p in paths.values())
    assert read_summary(out_dir)["files"] == ["trajectory.csv"]
    assert sorted(p.name for p in out_dir.iterdir()) == ["summary.json", "trajectory.csv"]


def test_trajectory_csv_has_no_index_column_and_round_trips(tmp_path: Path) -> None:
    result = _result()
    write_result(result, tmp_path)
    header = (tmp_path / "trajectory.csv").read_text().splitlines()[0]
    assert header == "time_s,altitude_m,mach,heat_flux_W_m2"
    pd.testing.assert_frame_equal(read_trajectory(tmp_path), result.trajectory, check_exact=True)


finite_or_not = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=40, deadline=None)
@given(
    values=arrays(
        np.float64, st.tuples(st.integers(1, 30), st.integers(1, 4)), elements=finite_or_not
    )
)
def test_trajectory_csv_round_trips_every_double_exactly(values: np.ndarray) -> None:
    # Full float precision: each IEEE-754 double (NaN and +/-inf included) reads back
    # bit-for-bit equal.
    columns = ["time_s", "altitude_m", "velocity_mps", "bank_angle_deg"][: values.shape[1]]
    frame = pd.DataFrame(values, columns=columns)
    result = Result("p", "point-mass", frame, {"case": "p"})
    with tempfile.TemporaryDirectory() as directory:
        write_result(result, Path(directory))
        back = read_trajectory(Path(directory) / "trajectory.csv")
    pd.testing.assert_frame_equal(back, frame, check_exact=True)


def test_summary_json_is_strict_json_with_nan_as_null(tmp_path: Path) -> None:
    write_result(_result(), tmp_path)
    text = (tmp_path / "summary.json").read_text()
    data = _strict_json(text)
    assert isinstance(data, dict)
    assert text.startswith('{\n  "case"')  # indent=2
    assert data["max"]["heat_flux_W_m2"] is None  # all-NaN column
    assert data["bad"] is None
    assert data["peak_np"] == 2.5
    assert data["flags"] == [True, False]
    assert data["events"] == [{"name": "target_reached", "time_s": 100.0}]
    assert data["constraints"][0]["satisfied"] is True
    assert read_summary(tmp_path / "summary.json") == data
    assert read_summary(tmp_path) == data  # a run directory works too


def test_json_safe_maps_non_finite_to_none_and_numpy_to_python() -> None:
    cleaned = json_safe({"a": [np.inf, -np.inf, np.nan, 1.5], 2: (np.int64(3), Path("x"))})
    assert cleaned == {"a": [None, None, None, 1.5], "2": [3, "x"]}
    assert type(cleaned["2"][0]) is int
    json.dumps(cleaned, allow_nan=False)


def test_json_safe_rejects_unknown_types_naming_them() -> None:
    with pytest.raises(ValueError, match="object"):
        json_safe({"value": object()})


def test_failed_result_still_writes_files_and_records_the_failure(tmp_path: Path) -> None:
    failure = "t = 53.20 s: NaN in altitude_m (state left the atmosphere table)"
    result = _result(failure=failure)
    assert "failure" not in result.summary
    paths = write_result(result, tmp_path)
    data = _strict_json(paths["summary"].read_text())
    assert data["failure"] == failure
    assert len(read_trajectory(paths["trajectory"])) == len(result.trajectory)
    assert "failure" not in result.summary  # the result itself is not modified


def test_out_dir_that_is_a_file_is_refused(tmp_path: Path) -> None:
    a_file = tmp_path / "not_a_dir"
    a_file.write_text("x")
    with pytest.raises(OutputError, match="is a file, not a folder"):
        write_result(_result(), a_file)


def test_read_summary_errors_name_the_path(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="no summary file"):
        read_summary(tmp_path / "missing.json")
    (tmp_path / "list.json").write_text("[1, 2]")
    with pytest.raises(ValueError, match="summary is an object"):
        read_summary(tmp_path / "list.json")
    (tmp_path / "broken.json").write_text("{")
    with pytest.raises(ValueError, match="not valid JSON"):
        read_summary(tmp_path / "broken.json")
    with pytest.raises(ValueError, match="no trajectory file"):
        read_trajectory(tmp_path)


def test_czml_holds_time_tagged_cartographic_positions(tmp_path: Path) -> None:
    from datetime import UTC, datetime

    from spaceflight.io.czml import trajectory_to_czml, write_czml

    frame = pd.DataFrame(
        {
            "time_s": [0.0, 10.0, 20.0],
            "longitude_deg": [179.0, -179.5, -178.0],
            "latitude_deg": [0.0, 1.0, 2.0],
            "altitude_m": [120e3, 110e3, np.nan],  # last row dropped (not finite)
        }
    )
    epoch = datetime(2024, 3, 1, 0, 0, 0, tzinfo=UTC)
    document, entity = trajectory_to_czml(frame, "glide", epoch)
    assert document["id"] == "document" and document["version"] == "1.0"
    assert entity["position"]["cartographicDegrees"] == [
        0.0,
        179.0,
        0.0,
        120e3,
        10.0,
        -179.5,
        1.0,
        110e3,
    ]
    assert entity["availability"] == "2024-03-01T00:00:00.000000Z/2024-03-01T00:00:10.000000Z"
    path = write_czml(Result("glide", "point-mass", frame, {}), tmp_path / "t.czml", epoch)
    assert _strict_json(path.read_text())[1]["id"] == "glide"
    with pytest.raises(ValueError, match="naive"):
        trajectory_to_czml(frame, "glide", datetime(2024, 3, 1))
    with pytest.raises(ValueError, match="altitude_m"):
        trajectory_to_czml(frame.drop(columns="altitude_m"), "glide", epoch)


def test_spawned_bodies_are_written_beside_the_trajectory(tmp_path: Path) -> None:
    base = _result()
    body = pd.DataFrame({"time_s": [0.0, 5.0], "altitude_m": [60e3, 0.0]})
    result = Result(base.case_name, base.kind, base.trajectory, base.summary,
                    extras={"bodies": {"stage 1": body}})
    write_result(result, tmp_path)
    assert read_summary(tmp_path)["files"] == ["bodies/stage-1.csv", "trajectory.csv"]
    pd.testing.assert_frame_equal(read_trajectory(tmp_path / "bodies" / "stage-1.csv"), body)
    write_result(_result(), tmp_path)  # a later run without bodies leaves none behind
    assert not (tmp_path / "bodies").exists()
