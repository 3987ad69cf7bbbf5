"""Tests of spaceflight.vehicle.data_files (long-format CSV grid tables, units to SI)."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import numpy as np
import pytest

from spaceflight.vehicle.data_files import DataFileError, read_grid_csv

ROOT = Path(__file__).resolve().parents[1]
HERMES_CSV = ROOT / "src/spaceflight/data/winged_reentry/hermes_aero.csv"


def _write(tmp_path: Path, text: str, name: str = "table.csv") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


GOOD = """# provenance: hand-made 3 x 2 grid
mach,angle_of_attack_deg,CL,CD,comment
2.0,10.0,0.4,0.12,x
0.5,0.0,0.0,0.03,y

0.5,10.0,0.5,0.10,z
1.0,0.0,0.0,0.05,
1.0,10.0,0.45,0.11,
2.0,0.0,0.0,0.04,
"""


def test_reads_grid_in_any_row_order_with_units(tmp_path: Path) -> None:
    grids, values = read_grid_csv(_write(tmp_path, GOOD), ("mach", "angle_of_attack"),
                                  ("CL", "CD"))
    np.testing.assert_array_equal(grids[0], [0.5, 1.0, 2.0])
    np.testing.assert_array_equal(grids[1], [0.0, math.radians(10.0)])
    np.testing.assert_array_equal(values["CL"], [[0.0, 0.5], [0.0, 0.45], [0.0, 0.4]])
    np.testing.assert_array_equal(values["CD"], [[0.03, 0.10], [0.05, 0.11], [0.04, 0.12]])


def test_one_axis_and_unit_conversions(tmp_path: Path) -> None:
    text = (
        "time_s,thrust_vacuum_kN,mass_flow_kg_s,altitude_km,pressure_kPa,mass_kg,length_m\n"
        "1.5,2.5,3.0,12.0,101.325,7.0,4.0\n"
        "0,1.0,2.0,0.5,50.0,6.0,3.0\n"
    )
    grids, v = read_grid_csv(
        _write(tmp_path, text), ("time",),
        ("thrust_vacuum", "mass_flow", "altitude", "pressure", "mass", "length"),
    )
    np.testing.assert_array_equal(grids[0], [0.0, 1.5])
    np.testing.assert_allclose(v["thrust_vacuum"], [1000.0, 2500.0], rtol=1e-15)
    np.testing.assert_array_equal(v["mass_flow"], [2.0, 3.0])
    np.testing.assert_allclose(v["altitude"], [500.0, 12000.0], rtol=1e-15)
    np.testing.assert_allclose(v["pressure"], [50e3, 101325.0], rtol=1e-15)
    np.testing.assert_array_equal(v["mass"], [6.0, 7.0])
    np.testing.assert_array_equal(v["length"], [3.0, 4.0])


def test_radians_and_byte_order_mark(tmp_path: Path) -> None:
    path = tmp_path / "bom.csv"
    path.write_bytes("\ufeffangle_of_attack_rad,CD\n0.0,0.1\n0.5,0.2\n".encode())
    grids, v = read_grid_csv(path, ("angle_of_attack",), ("CD",))
    np.testing.assert_array_equal(grids[0], [0.0, 0.5])
    np.testing.assert_array_equal(v["CD"], [0.1, 0.2])


def test_hermes_data_set_shape() -> None:
    grids, v = read_grid_csv(HERMES_CSV, ("mach", "angle_of_attack"), ("CL", "CD"))
    assert v["CL"].shape == (21, 19)
    assert grids[1][-1] == np.deg2rad(45.0)
    # first data row of the shipped file: 0.3,0.0,0.0,0.035
    assert v["CD"][0, 0] == 0.035


# ----------------------------------------------------------------- bad files
def _error(path: Path, axes=("mach", "angle_of_attack"), columns=("CL", "CD")) -> DataFileError:
    with pytest.raises(DataFileError) as info:
        read_grid_csv(path, axes, columns)
    err = info.value
    assert err.path == str(path)
    assert str(path) in str(err)
    return err


def test_missing_file(tmp_path: Path) -> None:
    err = _error(tmp_path / "nope.csv")
    assert "not found" in str(err)
    assert isinstance(err, ValueError)


def test_directory(tmp_path: Path) -> None:
    assert "directory" in str(_error(tmp_path))


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin1.csv"
    path.write_bytes("mach,CD\n0.5,0.1\n1.0,0.2 \xb0\n".encode("latin-1"))
    assert "UTF-8" in str(_error(path, ("mach",), ("CD",)))


def test_empty_file_and_header_only(tmp_path: Path) -> None:
    assert "empty" in str(_error(_write(tmp_path, "# nothing\n\n")))
    assert "no data rows" in str(_error(_write(tmp_path, "mach,CD\n", "h.csv"), ("mach",),
                                        ("CD",)))


def test_missing_column_lists_headers(tmp_path: Path) -> None:
    err = _error(_write(tmp_path, "mach,alpha_deg,CL,CD\n0,0,0,0\n"))
    assert err.column == "angle_of_attack"
    assert "['mach', 'alpha_deg', 'CL', 'CD']" in str(err)
    assert "_deg" in str(err)


def test_unknown_unit_suffix_is_missing(tmp_path: Path) -> None:
    err = _error(_write(tmp_path, "time_min,thrust_N\n0,1\n1,2\n"), ("time",), ("thrust",))
    assert err.column == "time"


def test_ambiguous_headers(tmp_path: Path) -> None:
    err = _error(_write(tmp_path, "time_s,thrust_N,thrust_kN\n0,1,1\n1,2,2\n"), ("time",),
                 ("thrust",))
    assert err.column == "thrust" and "several" in str(err)


def test_wrong_field_count(tmp_path: Path) -> None:
    err = _error(_write(tmp_path, "mach,CD\n0.5,0.1\n1.0\n"), ("mach",), ("CD",))
    assert err.line == 3 and "line 3" in str(err)


@pytest.mark.parametrize("bad", ["abc", "nan", "inf", "-inf", ""])
def test_non_numeric_or_non_finite_value(tmp_path: Path, bad: str) -> None:
    text = f"mach,angle_of_attack_deg,CL,CD\n0,0,0,0.1\n0,5,0,0.1\n1,0,0,0.1\n1,5,{bad},0.1\n"
    err = _error(_write(tmp_path, text))
    assert err.column == "CL"
    assert err.line == 5 and "line 5" in str(err)


def test_not_rectangular(tmp_path: Path) -> None:
    text = "mach,angle_of_attack_deg,CL,CD\n0,0,0,0.1\n0,5,0,0.1\n1,0,0,0.1\n"
    err = _error(_write(tmp_path, text))
    assert "rectangular" in str(err)
    assert "mach=1, angle_of_attack_deg=5" in str(err)
    assert err.column == "mach, angle_of_attack"


def test_duplicate_grid_point(tmp_path: Path) -> None:
    text = "mach,angle_of_attack_deg,CL,CD\n0,0,0,0.1\n0,5,0,0.1\n1,0,0,0.1\n0,5,1,0.2\n"
    err = _error(_write(tmp_path, text))
    assert "duplicate" in str(err) and "line 3" in str(err)
    assert "(mach=0, angle_of_attack_deg=5)" in str(err)
    assert err.line == 5


def test_axis_with_one_node(tmp_path: Path) -> None:
    err = _error(_write(tmp_path, "mach,angle_of_attack_deg,CL,CD\n0,0,0,0.1\n0,5,0,0.1\n"))
    assert err.column == "mach" and "at least 2" in str(err)


def test_bad_requests_raise_value_error(tmp_path: Path) -> None:
    path = _write(tmp_path, GOOD)
    with pytest.raises(ValueError, match="at least one axis"):
        read_grid_csv(path, (), ("CL",))
    with pytest.raises(ValueError, match="once"):
        read_grid_csv(path, ("mach",), ("mach",))


def test_error_pickles_for_batch_workers(tmp_path: Path) -> None:
    err = DataFileError(tmp_path / "x.csv", "bad", column="CD", line=4)
    again = pickle.loads(pickle.dumps(err))
    assert str(again) == str(err) and again.column == "CD" and again.line == 4


def test_hermes_table_bit_identical_to_a_plain_csv_parse() -> None:
    # The table hermes_aero_table() built before it used read_grid_csv: csv.DictReader,
    # numpy.unique grids, degrees converted by numpy.deg2rad.
    import csv

    from spaceflight.vehicle.hermes import hermes_aero_table

    rows = list(csv.DictReader(HERMES_CSV.read_text(encoding="utf-8").splitlines()))
    mach = np.array([float(r["mach"]) for r in rows])
    alpha_deg = np.array([float(r["angle_of_attack_deg"]) for r in rows])
    mach_grid, alpha_grid = np.unique(mach), np.unique(alpha_deg)
    i, j = np.searchsorted(mach_grid, mach), np.searchsorted(alpha_grid, alpha_deg)
    table = hermes_aero_table()
    assert table.grids[0].tobytes() == mach_grid.tobytes()
    assert table.grids[1].tobytes() == np.deg2rad(alpha_grid).tobytes()
    for name in ("CL", "CD"):
        block = np.full((mach_grid.size, alpha_grid.size), np.nan)
        block[i, j] = [float(r[name]) for r in rows]
        assert table.coefficients[name].tobytes() == block.tobytes()
